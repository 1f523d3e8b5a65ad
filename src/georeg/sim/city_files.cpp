#include "georeg/sim/city_files.h"

#include <filesystem>
#include <memory>

#include "georeg/sim/dem_writer.h"
#include "georeg/sim/world.h"

namespace georeg::sim {

CityFiles write_city_files(const City& city, const std::string& dir, const RayCaster* truth,
                           const CityFilesConfig& config, std::uint64_t seed) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create " + dir + ": " + ec.message());
  CityFiles files;
  const std::filesystem::path d(dir);
  if (config.citygml) {
    files.citygml = (d / "city.gml").string();
    write_citygml(files.citygml, city.lod2, city.crs, config.citygml_options);
  }
  if (config.dem) {
    files.dem = (d / "dem.tif").string();
    write_dem_geotiff(files.dem, city.dem, city.crs);
  }
  if (config.als) {
    std::unique_ptr<World> world;
    std::unique_ptr<RayCaster> own;
    if (!truth) {
      world = std::make_unique<World>(build_world(city, WorldConfig{}, seed));
      own = std::make_unique<RayCaster>(*world);
      truth = own.get();
    }
    files.als = (d / "als.las").string();
    write_als_las(files.als, simulate_als(*truth, config.als_config, seed));
  }
  return files;
}

}  // namespace georeg::sim
