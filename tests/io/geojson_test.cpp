// GeoJSON output (RFC 7946): lon/lat order, closed rings, numbers that read back.
#include "common/temp_dir.h"
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "georeg/io/geojson.h"

namespace georeg::io {
namespace {

std::string slurp(const std::string& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string tmp_path(const std::string& name) {
  return (georeg::testing::test_temp_dir() / name).string();
}

TEST(GeoJson, TrajectoryIsALineStringInLonLatOrderWithItsStamps) {
  const std::string p = tmp_path("traj.geojson");
  write_trajectory_geojson(p, {{0.5, 7.1234567891, 50.987654321, 101.25}, {0.6, 7.2, 51.0, 102.0}}, "test \"q\"",
                           "EPSG:25832");
  const std::string s = slurp(p);
  EXPECT_NE(s.find("\"type\":\"LineString\""), std::string::npos);
  // Longitude first (RFC 7946 §3.1.1), 9 decimals.
  EXPECT_NE(s.find("[7.123456789,50.987654321,101.2500]"), std::string::npos) << s;
  EXPECT_NE(s.find("\"times\":[0.5,0.6]"), std::string::npos) << s;
  EXPECT_NE(s.find("\"name\":\"test \\\"q\\\"\""), std::string::npos) << s;
  EXPECT_NE(s.find("\"source_crs\":\"EPSG:25832\""), std::string::npos);
  std::remove(p.c_str());
}

TEST(GeoJson, BadTrajectoriesAreRefused) {
  const std::string p = tmp_path("bad.geojson");
  EXPECT_THROW(write_trajectory_geojson(p, {{0.0, 7.0, 50.0, 0.0}}, "one", "EPSG:25832"), std::invalid_argument);
  EXPECT_THROW(write_trajectory_geojson(p, {{0.0, 7.0, 50.0, 0.0}, {1.0, std::nan(""), 50.0, 0.0}}, "nan",
                                        "EPSG:25832"),
               std::invalid_argument);
  std::remove(p.c_str());
}

TEST(GeoJson, RegionsAreClosedPolygonsWithProperties) {
  const std::string p = tmp_path("regions.geojson");
  GeoRegion r;
  r.ring = {{0, 7.0, 50.0, 0.0}, {0, 7.001, 50.0, 0.0}, {0, 7.001, 50.001, 0.0}};
  r.numbers = {{"area_m2", 12.5}};
  r.strings = {{"kind", "new structure"}};
  write_regions_geojson(p, {r});
  const std::string s = slurp(p);
  EXPECT_NE(s.find("\"area_m2\":12.5"), std::string::npos) << s;
  EXPECT_NE(s.find("\"kind\":\"new structure\""), std::string::npos);
  // Closed: the first position repeats at the end.
  EXPECT_NE(s.find("[7.001000000,50.001000000,0.0000],[7.000000000,50.000000000,0.0000]]]"), std::string::npos) << s;
  r.ring.pop_back();
  EXPECT_THROW(write_regions_geojson(p, {r}), std::invalid_argument);
  std::remove(p.c_str());
}

}  // namespace
}  // namespace georeg::io
