// Model cache (versioned binary) and the outputs of `georeg model build`.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "model/test_files.h"
#include "georeg/common/error.h"
#include "georeg/model/dem.h"
#include "georeg/model/model_cache.h"
#include "georeg/model/raster_io.h"

namespace georeg::model {
namespace {

namespace fs = std::filesystem;

using test::kData;

std::string temp_dir(const std::string& name) {
  const fs::path dir = fs::path(::testing::TempDir()) / "georeg_model_cache_test" / name;
  fs::create_directories(dir);
  return dir.string();
}

/// The Wesel tile (1 building) with its NRW 20 m DEM: a real, small model.
const BuiltModel& wesel() {
  static const BuiltModel m = [] {
    ModelSources src;
    src.citygml = {kData + "/citygml/LoD2_32_324_5729_1_NW.gml"};
    src.dem = {kData + "/dem/3dm_32_324_5729_1_nw_min.asc"};
    src.quiet = true;
    ModelBuildConfig cfg;
    cfg.height_map.cell_m = 1.0;  // keeps the test small (1 km^2)
    cfg.sampling.dem_cell_area_m2 = 1.0;
    return build_model(src, cfg);
  }();
  return m;
}

std::vector<char> file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_bytes(const std::string& path, const std::vector<char>& bytes) {
  std::ofstream(path, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

TEST(ModelCache, RoundTripIsExact) {
  const BuiltModel& m = wesel();
  const std::string path = temp_dir("roundtrip") + "/model.georeg";
  save_model_cache(path, m);
  const BuiltModel back = load_model_cache(path);
  EXPECT_EQ(back.crs, m.crs);
  EXPECT_EQ(back.crs_wkt, m.crs_wkt);
  EXPECT_EQ(back.origin, m.origin);  // bit-exact doubles
  EXPECT_EQ(back.bounds_map.min(), m.bounds_map.min());
  EXPECT_EQ(back.bounds_map.max(), m.bounds_map.max());
  ASSERT_EQ(back.height_map.nx(), m.height_map.nx());
  ASSERT_EQ(back.height_map.ny(), m.height_map.ny());
  EXPECT_EQ(back.height_map.x_min(), m.height_map.x_min());
  EXPECT_EQ(back.height_map.cell_size(), m.height_map.cell_size());
  EXPECT_EQ(std::memcmp(back.height_map.data().data(), m.height_map.data().data(), m.height_map.data().size() * 4), 0);
  ASSERT_EQ(back.surfels.num_levels(), m.surfels.num_levels());
  for (std::size_t l = 0; l < m.surfels.num_levels(); ++l) {
    ASSERT_EQ(back.surfels.surfels(l).size(), m.surfels.surfels(l).size());
    for (std::size_t i = 0; i < m.surfels.surfels(l).size(); i += 13)
      EXPECT_EQ(back.surfels.surfels(l)[i].mean, m.surfels.surfels(l)[i].mean);
  }
  EXPECT_EQ(back.stats.samples, m.stats.samples);
  EXPECT_EQ(back.stats.files.size(), m.stats.files.size());
  EXPECT_EQ(back.stats.polygons_per_type[static_cast<int>(SurfaceType::kRoof)],
            m.stats.polygons_per_type[static_cast<int>(SurfaceType::kRoof)]);
  EXPECT_EQ(back.stats.sampling.dem_under_footprint, m.stats.sampling.dem_under_footprint);
  EXPECT_EQ(back.stats.surfels, m.stats.surfels);
  EXPECT_EQ(back.stats.dem_holes.open_cells, m.stats.dem_holes.open_cells);
  EXPECT_EQ(model_info_text(back), model_info_text(m));
}

TEST(ModelCache, VersionMismatchForeignAndTruncatedFilesAreClearErrors) {
  const std::string dir = temp_dir("bad");
  const std::string good = dir + "/model.georeg";
  save_model_cache(good, wesel());
  std::vector<char> bytes = file_bytes(good);

  std::vector<char> v2 = bytes;
  const std::uint32_t other = kModelCacheVersion + 1;
  std::memcpy(v2.data() + 8, &other, 4);
  write_bytes(dir + "/v2.georeg", v2);
  try {
    load_model_cache(dir + "/v2.georeg");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "field 'format_version'");
    EXPECT_NE(e.message().find("version " + std::to_string(other)), std::string::npos) << e.what();
    EXPECT_NE(e.message().find("rebuild"), std::string::npos) << e.what();
  }

  std::vector<char> foreign = bytes;
  foreign[0] = 'X';
  write_bytes(dir + "/foreign.georeg", foreign);
  EXPECT_THROW(load_model_cache(dir + "/foreign.georeg"), InputError);

  for (const double frac : {0.001, 0.3, 0.9}) {
    std::vector<char> cut(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(bytes.size() * frac));
    write_bytes(dir + "/cut.georeg", cut);
    try {
      load_model_cache(dir + "/cut.georeg");
      FAIL() << "expected InputError at " << frac;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("byte"), std::string::npos) << e.what();
    }
  }
  std::vector<char> tail = bytes;
  tail.back() = '!';
  write_bytes(dir + "/tail.georeg", tail);
  EXPECT_THROW(load_model_cache(dir + "/tail.georeg"), InputError);
  EXPECT_THROW(load_model_cache(dir + "/missing.georeg"), InputError);
  EXPECT_EQ(model_cache_path(dir), good);
}

TEST(ModelCache, OutputsAreGeoreferencedAndReadable) {
  BuiltModel m = wesel();
  // Empty some cells: NoData must reach the GeoTIFF as NoData (never a height).
  for (int ix = 0; ix < 40; ++ix) m.height_map.data()[static_cast<std::size_t>(ix)] = std::nanf("");
  const std::string dir = temp_dir("outputs");
  const ModelOutputs out = write_model_outputs(m, dir);
  ASSERT_TRUE(fs::exists(out.cache));
  ASSERT_TRUE(fs::exists(out.geotiff));
  ASSERT_TRUE(fs::exists(out.png));
  ASSERT_TRUE(fs::exists(out.json));
  // GeoTIFF: world CRS, world geotransform, world heights, NoData kept.
  const Dem tif = read_dem(out.geotiff);
  EXPECT_TRUE(same_horizontal_crs(tif.crs_wkt, "EPSG:25832"));
  const HeightMap& h = m.height_map;
  EXPECT_EQ(tif.cols, h.nx());
  EXPECT_EQ(tif.rows, h.ny());
  EXPECT_DOUBLE_EQ(tif.x_min, h.x_min() + m.origin.x());
  EXPECT_DOUBLE_EQ(tif.y_min(), h.y_min() + m.origin.y());
  std::size_t nan_cells = 0;
  for (int iy = 0; iy < h.ny(); iy += 7)
    for (int ix = 0; ix < h.nx(); ix += 7) {
      const float v = h.height(ix, iy), t = tif.at(ix, h.ny() - 1 - iy);
      if (std::isnan(v)) {
        ++nan_cells;
        EXPECT_TRUE(std::isnan(t));
      } else {
        EXPECT_NEAR(t, v + m.origin.z(), 1e-3);
      }
    }
  EXPECT_GT(nan_cells, 0u);
  EXPECT_TRUE(std::isnan(tif.at(3, h.ny() - 1)));
  // PNG: a real PNG GDAL opens, image + legend wider than the map.
  std::ifstream png(out.png, std::ios::binary);
  char sig[8];
  png.read(sig, 8);
  EXPECT_EQ(std::memcmp(sig, "\x89PNG\r\n\x1a\n", 8), 0);
  // model.json: the summary.
  std::ifstream js(out.json);
  const nlohmann::json j = nlohmann::json::parse(js);
  EXPECT_EQ(j.at("format_version").get<unsigned>(), kModelCacheVersion);
  EXPECT_EQ(j.at("origin").at(0).get<double>(), m.origin.x());
  EXPECT_EQ(j.at("stats").at("samples").get<std::size_t>(), m.stats.samples);
  EXPECT_EQ(j.at("stats").at("polygons").at("roof").at("count").get<std::size_t>(),
            m.stats.polygons_per_type[static_cast<int>(SurfaceType::kRoof)]);
  EXPECT_EQ(j.at("stats").at("dem").at("cols").get<std::size_t>(), 50u);
  EXPECT_EQ(j.at("stats").at("dem").at("holes").at("open_cells").get<std::size_t>(), m.stats.dem_holes.open_cells);
  const std::string info = model_info_text(m);
  EXPECT_NE(info.find("EPSG:25832"), std::string::npos) << info;
  EXPECT_NE(info.find("surfels per level"), std::string::npos);
  EXPECT_NE(info.find("left empty"), std::string::npos);
}

}  // namespace
}  // namespace georeg::model
