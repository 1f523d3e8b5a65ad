#include <gtest/gtest.h>

#include "georeg/common/error.h"
#include "georeg/geo/map_frame.h"
#include "georeg/geo/wkt.h"

namespace georeg::geo {
namespace {

TEST(Wkt, EpsgCodes) {
  const std::string w1 = epsg_to_wkt(25832);
  EXPECT_EQ(w1.rfind("PROJCS[\"ETRS89 / UTM zone 32N\"", 0), 0u) << w1;
  EXPECT_NE(w1.find("AUTHORITY[\"EPSG\",\"25832\"]"), std::string::npos) << w1;
  EXPECT_EQ(w1.find('\n'), std::string::npos);  // single line (LAS VLR, .prj)
  EXPECT_EQ(epsg_to_wkt(25832, WktFlavor::kWkt2).rfind("PROJCRS[", 0), 0u);
  EXPECT_NE(epsg_to_wkt(25832, WktFlavor::kWkt1Esri).find("ETRS_1989_UTM_Zone_32N"), std::string::npos);
  EXPECT_EQ(epsg_to_wkt(7837).rfind("VERT_CS[", 0), 0u);
  EXPECT_THROW(epsg_to_wkt(0), InputError);
  EXPECT_THROW(epsg_to_wkt(1234567), InputError);
}

TEST(Wkt, CompoundFromSrsName) {
  const std::string w = crs_to_wkt("urn:adv:crs:ETRS89_UTM32*DE_DHHN2016_NH*GCG2016");
  EXPECT_EQ(w.rfind("COMPD_CS[", 0), 0u) << w;
  EXPECT_NE(w.find("DHHN2016"), std::string::npos);
  EXPECT_NE(w.find("UTM zone 32N"), std::string::npos);
  EXPECT_EQ(crs_to_wkt("EPSG:25833"), epsg_to_wkt(25833));
  EXPECT_THROW(crs_to_wkt("garbage"), InputError);
}

TEST(MapFrame, KeepsMillimetresInFloat) {
  const Eigen::Vector3d world(477269.508, 5551009.575, 112.345);
  const MapFrame f = MapFrame::around(world);
  EXPECT_EQ(f.origin, Eigen::Vector3d(477200.0, 5551000.0, 100.0));
  const Eigen::Vector3f m = f.to_map_f(world);
  EXPECT_LT((f.to_world(m) - world).cwiseAbs().maxCoeff(), 1e-5);
  EXPECT_EQ(f.to_world(f.to_map(world)), world);
  // The naive float cast of the world coordinate loses decimetres.
  EXPECT_GT(std::abs(static_cast<double>(static_cast<float>(world.y())) - world.y()), 0.05);
  const MapFrame g = MapFrame::around(Eigen::Vector3d(-0.5, 1234.0, 99.9), 10.0);
  EXPECT_EQ(g.origin, Eigen::Vector3d(-10.0, 1230.0, 90.0));
}

}  // namespace
}  // namespace georeg::geo
