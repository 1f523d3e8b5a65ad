// CityGML 1.0/2.0 reading with libcitygml ([P] III-A): semantics kept, each
// polygon once, closure surfaces skipped, real files consistent.
#include "georeg/model/citygml_reader.h"

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "georeg/common/error.h"
#include "georeg/model/cityjson_reader.h"
#include "reader_test_util.h"

namespace georeg::model {
namespace {

using test::kData;
namespace fs = std::filesystem;

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// ---- a small CityGML 2.0 building, written here ------------------------------------------

std::string poly(const std::string& id, const std::vector<std::array<double, 3>>& ext,
                 const std::vector<std::array<double, 3>>& hole = {}) {
  auto ring = [](const std::vector<std::array<double, 3>>& r) {
    std::string s = "<gml:LinearRing><gml:posList srsDimension=\"3\">";
    for (std::size_t i = 0; i <= r.size(); ++i) {
      const auto& v = r[i % r.size()];  // GML repeats the first vertex
      s += std::to_string(v[0]) + " " + std::to_string(v[1]) + " " + std::to_string(v[2]) + " ";
    }
    return s + "</gml:posList></gml:LinearRing>";
  };
  std::string s = "<gml:Polygon" + (id.empty() ? std::string() : " gml:id=\"" + id + "\"") + "><gml:exterior>" +
                  ring(ext) + "</gml:exterior>";
  if (!hole.empty()) s += "<gml:interior>" + ring(hole) + "</gml:interior>";
  return s + "</gml:Polygon>";
}

std::string surface(const std::string& type, const std::string& polygon) {
  return "<bldg:boundedBy><bldg:" + type + "><bldg:lod2MultiSurface><gml:MultiSurface><gml:surfaceMember>" + polygon +
         "</gml:surfaceMember></gml:MultiSurface></bldg:lod2MultiSurface></bldg:" + type + "></bldg:boundedBy>";
}

const double X0 = 356000.0, Y0 = 5655000.0;

std::string synthetic_building() {
  using P = std::vector<std::array<double, 3>>;
  const P wall = {{X0, Y0, 0}, {X0 + 10, Y0, 0}, {X0 + 10, Y0, 3}, {X0, Y0, 3}};
  const P roof = {{X0, Y0, 3}, {X0 + 10, Y0, 3}, {X0 + 10, Y0 + 10, 3}, {X0, Y0 + 10, 3}};
  const P roof_hole = {{X0 + 4, Y0 + 4, 3}, {X0 + 4, Y0 + 6, 3}, {X0 + 6, Y0 + 6, 3}, {X0 + 6, Y0 + 4, 3}};
  const P ground = {{X0, Y0, 0}, {X0, Y0 + 10, 0}, {X0 + 10, Y0 + 10, 0}, {X0 + 10, Y0, 0}};
  const P closure = {{X0, Y0 + 10, 0}, {X0, Y0 + 10, 3}, {X0 + 10, Y0 + 10, 3}, {X0 + 10, Y0 + 10, 0}};
  const P untyped = {{X0, Y0, 0}, {X0, Y0, 3}, {X0, Y0 + 10, 3}, {X0, Y0 + 10, 0}};
  const P degenerate = {{X0, Y0, 0}, {X0 + 1, Y0, 0}, {X0 + 2, Y0, 0}};
  const P part_wall = {{X0 + 20, Y0, 0}, {X0 + 25, Y0, 0}, {X0 + 25, Y0, 4}, {X0 + 20, Y0, 4}};
  std::string s =
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<core:CityModel xmlns:core=\"http://www.opengis.net/citygml/2.0\" "
      "xmlns:bldg=\"http://www.opengis.net/citygml/building/2.0\" xmlns:gml=\"http://www.opengis.net/gml\" "
      "xmlns:xlink=\"http://www.w3.org/1999/xlink\">\n"
      "<gml:boundedBy><gml:Envelope srsName=\"urn:ogc:def:crs:EPSG::25832\"><gml:lowerCorner>0 0 0</gml:lowerCorner>"
      "<gml:upperCorner>1 1 1</gml:upperCorner></gml:Envelope></gml:boundedBy>\n"
      "<core:cityObjectMember><bldg:Building gml:id=\"B1\">\n"
      // The solid comes first in the file (as in NRW tiles) and references the surfaces.
      "<bldg:lod2Solid><gml:Solid><gml:exterior><gml:CompositeSurface>"
      "<gml:surfaceMember xlink:href=\"#P_wall\"/><gml:surfaceMember xlink:href=\"#P_roof\"/>"
      "<gml:surfaceMember xlink:href=\"#P_ground\"/><gml:surfaceMember xlink:href=\"#P_closure\"/>"
      "<gml:surfaceMember>" + poly("P_untyped", untyped) + "</gml:surfaceMember>"
      "</gml:CompositeSurface></gml:exterior></gml:Solid></bldg:lod2Solid>\n" +
      surface("WallSurface", poly("P_wall", wall)) + "\n" + surface("RoofSurface", poly("P_roof", roof, roof_hole)) +
      "\n" + surface("GroundSurface", poly("P_ground", ground)) + "\n" +
      surface("ClosureSurface", poly("P_closure", closure)) + "\n" +
      surface("WallSurface", poly("P_degenerate", degenerate)) + "\n" +
      "<bldg:consistsOfBuildingPart><bldg:BuildingPart gml:id=\"BP1\">" +
      surface("WallSurface", poly("", part_wall)) +
      "</bldg:BuildingPart></bldg:consistsOfBuildingPart>\n"
      "</bldg:Building></core:cityObjectMember>\n</core:CityModel>\n";
  return s;
}

const Polygon* find_gml_polygon(const CityModel& m, const std::string& id) {
  for (const auto& p : m.polygons)
    if (p.id == id) return &p;
  return nullptr;
}

TEST(CityGmlReader, SyntheticBuildingKeepsSemanticsAndCountsEachPolygonOnce) {
  const CityModel m = read_citygml_string(synthetic_building(), "synthetic.gml");
  EXPECT_EQ(m.crs, "EPSG:25832");
  EXPECT_EQ(m.crs_source, "urn:ogc:def:crs:EPSG::25832");
  EXPECT_EQ(m.stats.buildings, 1u);
  EXPECT_EQ(m.stats.notes.at("building_parts"), 1u);
  ASSERT_EQ(m.polygons.size(), 5u);  // wall, roof, ground, untyped solid face, part wall
  EXPECT_EQ(m.stats.duplicates_skipped, 4u);  // the four xlinks of the solid
  EXPECT_EQ(m.stats.closure_skipped, 1u);
  EXPECT_EQ(m.stats.degenerate_skipped, 1u);
  EXPECT_EQ(m.stats.polygons_read, 5u);

  const Polygon* wall = find_gml_polygon(m, "P_wall");
  const Polygon* roof = find_gml_polygon(m, "P_roof");
  const Polygon* ground = find_gml_polygon(m, "P_ground");
  const Polygon* untyped = find_gml_polygon(m, "P_untyped");
  ASSERT_TRUE(wall && roof && ground && untyped);
  EXPECT_EQ(wall->type, SurfaceType::kWall);
  EXPECT_EQ(roof->type, SurfaceType::kRoof);
  EXPECT_EQ(ground->type, SurfaceType::kGround);
  EXPECT_EQ(untyped->type, SurfaceType::kOther);
  EXPECT_EQ(wall->building, "B1");
  ASSERT_EQ(wall->rings.size(), 1u);
  EXPECT_EQ(wall->rings[0].size(), 4u);  // closing vertex dropped
  EXPECT_EQ(wall->rings[0][1], Eigen::Vector3d(X0 + 10, Y0, 0));
  ASSERT_EQ(roof->rings.size(), 2u);
  EXPECT_NEAR(test::newell_area(*roof), 96.0, 1e-9);

  const Polygon* part = nullptr;
  for (const auto& p : m.polygons)
    if (p.building == "BP1") part = &p;
  ASSERT_NE(part, nullptr);
  EXPECT_EQ(part->type, SurfaceType::kWall);
  EXPECT_EQ(part->id.rfind("genID_", 0), 0u) << part->id;  // no gml:id: libcitygml's generated one, path-free
  EXPECT_EQ(part->id.find('/'), std::string::npos);

  const auto s = test::sums_of(m);
  EXPECT_NEAR(s.triangle_area[static_cast<int>(SurfaceType::kRoof)], 96.0, 1e-6);
  EXPECT_NEAR(s.triangle_area[static_cast<int>(SurfaceType::kWall)], 30.0 + 20.0, 1e-6);
}

TEST(CityGmlReader, OptionsKeepClosureDropUntypedOverrideCrs) {
  ReaderOptions o;
  o.keep_closure = true;
  o.keep_untyped = false;
  o.crs_override = "EPSG:25833";
  const CityModel m = read_citygml_string(synthetic_building(), "synthetic.gml", o);
  ASSERT_NE(find_gml_polygon(m, "P_closure"), nullptr);
  EXPECT_EQ(find_gml_polygon(m, "P_closure")->type, SurfaceType::kClosure);
  EXPECT_EQ(find_gml_polygon(m, "P_untyped"), nullptr);
  EXPECT_EQ(m.stats.notes.at("untyped_skipped"), 1u);
  EXPECT_EQ(m.stats.closure_skipped, 0u);
  EXPECT_EQ(m.crs, "EPSG:25833");
  o.max_lod = 1.0;  // nothing of LoD <= 1 in the file
  const CityModel lod1 = read_citygml_string(synthetic_building(), "synthetic.gml", o);
  EXPECT_TRUE(lod1.polygons.empty());
  EXPECT_GT(lod1.stats.notes.at("polygons_of_other_lod_skipped"), 0u);
  EXPECT_EQ(lod1.stats.notes.at("units_without_lod_le_max"), 2u);  // the building and its part
}

TEST(CityGmlReader, ReadCityModelDispatchesOnExtensionAndContent) {
  const fs::path dir = fs::temp_directory_path() / ("georeg_citygml_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path noext = dir / "model_without_extension";
  std::ofstream(noext) << synthetic_building();
  EXPECT_EQ(read_city_model(noext.string()).polygons.size(), 5u);
  const fs::path junk = dir / "junk";
  std::ofstream(junk) << "hello";
  EXPECT_THROW(read_city_model(junk.string()), InputError);
  fs::remove_all(dir);
}

// ---- real files ---------------------------------------------------------------------------

struct Parsed {
  CityModel model;
  test::TypeSums sums;
  double seconds = 0;
};

Parsed parse(const std::string& file) {
  const auto t0 = std::chrono::steady_clock::now();
  Parsed p{read_citygml(kData + "/citygml/" + file), {}, 0};
  p.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  p.sums = test::sums_of(p.model);
  test::print_summary(file, p.model, p.sums, p.seconds);
  return p;
}

std::size_t count(const test::TypeSums& s, SurfaceType t) { return s.polygons[static_cast<int>(t)]; }
double tri_area(const test::TypeSums& s, SurfaceType t) { return s.triangle_area[static_cast<int>(t)]; }

// Distinct gml:ids of polygons inside each kind of boundary surface, found in
// the file text independently of libcitygml.
std::map<std::string, std::set<std::string>> boundary_polygon_ids(const std::string& text) {
  std::map<std::string, std::set<std::string>> out;
  static const std::regex open("<bldg:(Wall|Roof|Ground|Closure)Surface[ >]");
  static const std::regex id("<gml:Polygon gml:id=\"([^\"]+)\"");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), open); it != std::sregex_iterator(); ++it) {
    const std::string kind = (*it)[1].str();
    const std::size_t begin = static_cast<std::size_t>(it->position());
    const std::size_t end = text.find("</bldg:" + kind + "Surface>", begin);
    const std::string block = text.substr(begin, end - begin);
    for (auto j = std::sregex_iterator(block.begin(), block.end(), id); j != std::sregex_iterator(); ++j)
      out[kind].insert((*j)[1].str());
  }
  return out;
}

class NrwKoeln : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { parsed_ = new Parsed(parse("LoD2_32_356_5655_1_NW.gml")); }
  static void TearDownTestSuite() {
    delete parsed_;
    parsed_ = nullptr;
  }
  static Parsed* parsed_;
};
Parsed* NrwKoeln::parsed_ = nullptr;

TEST_F(NrwKoeln, BuildingsCrsAndSuppressedLogMessages) {
  const CityModel& m = parsed_->model;
  EXPECT_EQ(m.stats.buildings, 201u);
  EXPECT_EQ(m.crs, "EPSG:25832");
  EXPECT_EQ(m.crs_source, "urn:adv:crs:ETRS89_UTM32*DE_DHHN2016_NH*GCG2016");
  EXPECT_GT(m.stats.log_messages_suppressed, 201u);  // at least one per building's externalReference
  EXPECT_GE(m.stats.notes.at("libcitygml_external_reference_messages"), 201u);
}

TEST_F(NrwKoeln, EachBoundarySurfacePolygonOnceWithItsType) {
  const CityModel& m = parsed_->model;
  const auto ids = boundary_polygon_ids(slurp(kData + "/citygml/LoD2_32_356_5655_1_NW.gml"));
  const auto& s = parsed_->sums;
  EXPECT_EQ(count(s, SurfaceType::kWall), ids.at("Wall").size());
  EXPECT_EQ(count(s, SurfaceType::kRoof), ids.at("Roof").size());
  EXPECT_EQ(count(s, SurfaceType::kGround), ids.at("Ground").size());
  EXPECT_EQ(m.stats.closure_skipped, ids.count("Closure") ? ids.at("Closure").size() : 0u);
  EXPECT_EQ(count(s, SurfaceType::kOther), 0u);  // every solid face is an xlink to a boundary surface
  std::size_t boundary = 0;
  for (const auto& [k, v] : ids) boundary += v.size();
  EXPECT_EQ(m.polygons.size() + m.stats.closure_skipped + m.stats.degenerate_skipped, boundary);
  EXPECT_EQ(m.stats.duplicates_skipped, 1952u);  // one per xlink:href of the lod2Solids
  for (const auto& p : m.polygons) {
    const char* kind = p.type == SurfaceType::kWall ? "Wall" : p.type == SurfaceType::kRoof ? "Roof" : "Ground";
    EXPECT_TRUE(ids.at(kind).count(p.id)) << p.id << " is not a polygon of a " << kind << "Surface";
  }
  EXPECT_GT(m.stats.notes.at("building_parts"), 0u);
}

TEST_F(NrwKoeln, TriangleAreasMatchRingAreas) {
  test::expect_consistent(parsed_->model, parsed_->sums);
  EXPECT_EQ(parsed_->sums.tri.rejected, 0u);
  EXPECT_GT(tri_area(parsed_->sums, SurfaceType::kRoof), 1e4);  // a 1 km^2 tile of 201 buildings
}

TEST(CityGmlRealFiles, FzkHausGoldenAreas) {
  const Parsed p = parse("FZK-Haus-LoD2-KIT-IAI-KHH-B36-V1.gml");
  const auto& s = p.sums;
  EXPECT_EQ(p.model.crs, "EPSG:25832");
  EXPECT_EQ(p.model.stats.buildings, 1u);
  EXPECT_EQ(count(s, SurfaceType::kGround), 1u);
  EXPECT_EQ(count(s, SurfaceType::kRoof), 2u);
  EXPECT_EQ(count(s, SurfaceType::kWall), 4u);
  EXPECT_EQ(count(s, SurfaceType::kOther), 0u);
  EXPECT_EQ(p.model.stats.duplicates_skipped, 7u);
  // The house: 12 m x 10 m footprint at 111.8 m, eaves 3.63094 m above it,
  // gable roof of 30 deg pitch with the ridge along x in the middle.
  const double L = 12.0, W = 10.0, eaves = 115.430940107676 - 111.8, rise = (W / 2) * std::tan(M_PI / 6);
  EXPECT_NEAR(tri_area(s, SurfaceType::kGround), L * W, 1e-6);
  EXPECT_NEAR(tri_area(s, SurfaceType::kRoof), 2 * L * std::hypot(W / 2, rise), 1e-6);
  EXPECT_NEAR(tri_area(s, SurfaceType::kWall), 2 * L * eaves + 2 * (W * eaves + 0.5 * W * rise), 1e-6);
  test::expect_consistent(p.model, s);
}

TEST(CityGmlRealFiles, BerlinLod2MultiSurfaces) {
  const Parsed p = parse("berlin_open_data_sample_data.citygml");
  const auto& s = p.sums;
  EXPECT_EQ(p.model.crs, "EPSG:25833");
  EXPECT_EQ(p.model.stats.buildings, 61u);
  EXPECT_EQ(count(s, SurfaceType::kGround), 83u);
  EXPECT_EQ(count(s, SurfaceType::kRoof), 249u);
  EXPECT_EQ(count(s, SurfaceType::kWall), 793u);
  EXPECT_EQ(p.model.stats.duplicates_skipped, 0u);
  std::size_t holes = 0;
  for (const auto& q : p.model.polygons) holes += q.rings.size() - 1;
  EXPECT_EQ(holes, 5u);  // the file's five gml:interior rings
  test::expect_consistent(p.model, s);
}

TEST(CityGmlRealFiles, NrwWeselSingleBuilding) {
  const Parsed p = parse("LoD2_32_324_5729_1_NW.gml");
  EXPECT_EQ(p.model.crs, "EPSG:25832");
  EXPECT_EQ(p.model.stats.buildings, 1u);
  EXPECT_EQ(p.model.polygons.size(), 9u);
  EXPECT_EQ(p.model.stats.duplicates_skipped, 9u);
  EXPECT_EQ(count(p.sums, SurfaceType::kGround), 1u);
  EXPECT_EQ(count(p.sums, SurfaceType::kRoof), 2u);
  EXPECT_EQ(count(p.sums, SurfaceType::kWall), 6u);
  test::expect_consistent(p.model, p.sums);
}

}  // namespace
}  // namespace georeg::model
