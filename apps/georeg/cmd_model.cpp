// `georeg model build|info`: builds the georeferenced model ([P] III-A) from
// CityGML / CityJSON / DEM / ALS files and inspects a built one.
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "commands.h"
#include "georeg/common/error.h"
#include "georeg/common/log.h"
#include "georeg/io/config.h"
#include "georeg/model/model_builder.h"
#include "georeg/model/model_cache.h"

namespace georeg::cli {

void add_model_command(CLI::App& app) {
  auto* model = app.add_subcommand("model", "build or inspect the georeferenced model (buildings + DEM, [P] III-A)");
  model->require_subcommand(1);

  // ---- model build ----
  struct BuildArgs {
    model::ModelSources sources;
    std::vector<double> origin;
    std::string out, config_file, cloud_format = "ply";
    std::vector<std::string> overrides;
    bool cloud = false, reproject_dem = false, print_config = false;
  };
  auto args = std::make_shared<BuildArgs>();
  auto* build = model->add_subcommand(
      "build", "build the model surfel map, height map and cache from CityGML/CityJSON, DEM and ALS files");
  build->add_option("--citygml", args->sources.citygml, "CityGML 1.0/2.0 files (several tiles are merged)")
      ->check(CLI::ExistingFile);
  build->add_option("--cityjson", args->sources.cityjson, "CityJSON / CityJSONSeq files")->check(CLI::ExistingFile);
  build->add_option("--dem", args->sources.dem, "DEM tiles: GeoTIFF, ESRI ASCII grid, XYZ (mosaicked)")
      ->check(CLI::ExistingFile);
  build->add_option("--als", args->sources.als, "LAS files; roof-class points become fallback buildings")
      ->check(CLI::ExistingFile);
  build->add_option("--crs", args->sources.crs, "world CRS, e.g. EPSG:25832 (for inputs that declare none)");
  build->add_option("--origin", args->origin, "map origin X,Y,Z in the world CRS (default: lower-left corner "
                                              "rounded down to 100 m)")
      ->delimiter(',')
      ->expected(3);
  build->add_flag("--cloud", args->cloud, "also write every sample as model_cloud.<format>");
  build->add_option("--cloud-format", args->cloud_format, "ply or las")
      ->check(CLI::IsMember({"ply", "las"}))
      ->capture_default_str();
  build->add_flag("--reproject-dem", args->reproject_dem, "warp DEMs in another CRS into the world CRS (dem.reproject)");
  build->add_option("--config", args->config_file, "YAML file with model build settings (see --print-config)")
      ->check(CLI::ExistingFile);
  build->add_option("--set", args->overrides, "override a setting, e.g. --set sampling.max_triangle_area_m2=0.05");
  build->add_flag("--print-config", args->print_config, "print the settings (commented YAML) and exit");
  build->add_option("--out", args->out, "output folder");
  build->callback([args] {
    model::ModelBuildConfig cfg;
    if (!args->config_file.empty()) io::load_config_file(args->config_file, cfg);
    io::apply_config_overrides(cfg, args->overrides);
    if (args->reproject_dem) cfg.dem.reproject = true;
    if (args->print_config) {
      std::printf("%s", io::dump_config(cfg).c_str());
      return;
    }
    if (args->out.empty()) throw CLI::RequiredError("--out");
    model::ModelSources sources = args->sources;
    if (!args->origin.empty()) sources.origin = Eigen::Vector3d(args->origin[0], args->origin[1], args->origin[2]);
    sources.keep_cloud = args->cloud;
    sources.quiet = global_options().quiet;
    const model::BuiltModel built = model::build_model(sources, cfg);
    model::ModelOutputOptions out_opts;
    if (args->cloud) out_opts.cloud = args->cloud_format;
    const model::ModelOutputs written = model::write_model_outputs(built, args->out, out_opts);
    std::printf("%s", model::model_info_text(built).c_str());
    std::printf("wrote %s, %s, %s, %s%s%s\n", written.cache.c_str(), written.geotiff.c_str(), written.png.c_str(),
                written.json.c_str(), written.cloud.empty() ? "" : ", ", written.cloud.c_str());
  });

  // ---- model info ----
  auto dir = std::make_shared<std::string>();
  auto* info = model->add_subcommand("info", "print what a built model contains (CRS, origin, counts, surfels, memory)");
  info->add_option("dir", *dir, "output folder of `georeg model build` (or its model.georeg)")->required();
  info->callback([dir] {
    const std::string path = model::model_cache_path(*dir);
    Stopwatch sw;
    const model::BuiltModel m = model::load_model_cache(path);
    const double load_s = sw.seconds();
    std::printf("model cache: %s (format %u, %.1f MiB, loaded in %.3f s)\n", path.c_str(), model::kModelCacheVersion,
                static_cast<double>(std::filesystem::file_size(path)) / (1024.0 * 1024.0), load_s);
    std::printf("%s", model::model_info_text(m).c_str());
  });
}

}  // namespace georeg::cli
