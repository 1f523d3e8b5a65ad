// CityJSON 1.0/1.1/2.0 and CityJSONSeq reading ([P] III-A).
#include "georeg/model/cityjson_reader.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "georeg/common/error.h"
#include "reader_test_util.h"

namespace georeg::model {
namespace {

using test::kData;
using json = nlohmann::json;

const Polygon* find_json_polygon(const CityModel& m, const std::string& id) {
  for (const auto& p : m.polygons)
    if (p.id == id) return &p;
  return nullptr;
}

// A 10 x 10 x 3 box (vertices 0-7) and a 4 x 4 square with a 2 x 2 hole at z = 5 (8-15).
json box_vertices(double x0, double y0) {
  json v = json::array();
  for (double z : {0.0, 3.0})
    for (auto [x, y] : std::vector<std::pair<double, double>>{{0, 0}, {10, 0}, {10, 10}, {0, 10}})
      v.push_back({x0 + x, y0 + y, z});
  for (auto [x, y] : std::vector<std::pair<double, double>>{{0, 0}, {4, 0}, {4, 4}, {0, 4}}) v.push_back({x0 + x, y0 + y, 5.0});
  for (auto [x, y] : std::vector<std::pair<double, double>>{{1, 1}, {1, 3}, {3, 3}, {3, 1}}) v.push_back({x0 + x, y0 + y, 5.0});
  return v;
}

json v10_document() {
  json d = json::parse(R"({
    "type": "CityJSON", "version": "1.0",
    "metadata": {"referenceSystem": "urn:ogc:def:crs:EPSG::7415"},
    "CityObjects": {
      "b1": {"type": "Building", "children": ["b1p"], "geometry": [
        {"type": "Solid", "lod": 1, "boundaries": [[[[0, 1, 2, 3]]]]},
        {"type": "Solid", "lod": 2, "boundaries": [[[[0, 3, 2, 1]], [[4, 5, 6, 7]], [[0, 1, 5, 4]], [[2, 3, 7, 6]]]],
         "semantics": {"surfaces": [{"type": "GroundSurface"}, {"type": "RoofSurface"}, {"type": "WallSurface"}],
                       "values": [[0, 1, 2, null]]}}]},
      "b1p": {"type": "BuildingPart", "parents": ["b1"], "geometry": [
        {"type": "MultiSurface", "lod": 2, "boundaries": [[[8, 9, 10, 11], [12, 13, 14, 15]]],
         "semantics": {"surfaces": [{"type": "RoofSurface"}], "values": [0]}}]},
      "tree": {"type": "SolitaryVegetationObject", "geometry": [
        {"type": "MultiSurface", "lod": 2, "boundaries": [[[0, 1, 2]]]}]},
      "inst": {"type": "Building", "geometry": [
        {"type": "GeometryInstance", "template": 0, "boundaries": [0],
         "transformationMatrix": [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1]}]}
    }})");
  d["vertices"] = box_vertices(85000.0, 446000.0);
  return d;
}

TEST(CityJsonReader, Version10SolidSemanticsPartsTemplatesAndUrnCrs) {
  const CityModel m = read_cityjson_string(v10_document().dump(), "v10.json");
  EXPECT_EQ(m.crs, "EPSG:28992");  // horizontal part of the compound EPSG:7415 (RD New + NAP)
  EXPECT_EQ(m.crs_source, "urn:ogc:def:crs:EPSG::7415");
  EXPECT_EQ(m.stats.buildings, 2u);
  EXPECT_EQ(m.stats.notes.at("building_parts"), 1u);
  EXPECT_EQ(m.stats.notes.at("geometry_templates_ignored"), 1u);
  EXPECT_EQ(m.stats.notes.at("objects_skipped_SolitaryVegetationObject"), 1u);
  EXPECT_EQ(m.stats.notes.at("geometries_of_other_lod_skipped"), 1u);  // the LoD1 solid
  ASSERT_EQ(m.polygons.size(), 5u);
  const Polygon* ground = find_json_polygon(m, "b1/1/0");
  const Polygon* roof = find_json_polygon(m, "b1/1/1");
  const Polygon* wall = find_json_polygon(m, "b1/1/2");
  const Polygon* none = find_json_polygon(m, "b1/1/3");
  const Polygon* part = find_json_polygon(m, "b1p/0/0");
  ASSERT_TRUE(ground && roof && wall && none && part);
  EXPECT_EQ(ground->type, SurfaceType::kGround);
  EXPECT_EQ(roof->type, SurfaceType::kRoof);
  EXPECT_EQ(wall->type, SurfaceType::kWall);
  EXPECT_EQ(none->type, SurfaceType::kOther);  // null semantic value
  EXPECT_EQ(part->type, SurfaceType::kRoof);
  EXPECT_EQ(part->building, "b1p");
  EXPECT_EQ(wall->rings[0][2], Eigen::Vector3d(85010.0, 446000.0, 3.0));  // raw coordinates (no transform)
  ASSERT_EQ(part->rings.size(), 2u);
  EXPECT_NEAR(test::newell_area(*part), 12.0, 1e-9);
  const auto s = test::sums_of(m);
  EXPECT_NEAR(s.triangle_area[static_cast<int>(SurfaceType::kRoof)], 100.0 + 12.0, 1e-6);
  EXPECT_NEAR(s.triangle_area[static_cast<int>(SurfaceType::kWall)], 30.0, 1e-6);
}

json v11_document() {
  // Integer vertices with transform; three LoDs of one MultiSurface; a MultiSolid.
  json vertices = json::array();
  for (const auto& v : box_vertices(0.0, 0.0)) vertices.push_back({v[0].get<double>() * 1000, v[1].get<double>() * 1000, v[2].get<double>() * 1000});
  return json{{"type", "CityJSON"},
              {"version", "1.1"},
              {"transform", {{"scale", {0.001, 0.001, 0.001}}, {"translate", {2680000.0, 1250000.0, 400.0}}}},
              {"metadata", {{"referenceSystem", "https://www.opengis.net/def/crs/EPSG/0/2056"}}},
              {"vertices", vertices},
              {"CityObjects",
               {{"x", {{"type", "Building"},
                       {"geometry", json::parse(R"([
                          {"type": "MultiSurface", "lod": "1.2", "boundaries": [[[0, 1, 2, 3]]]},
                          {"type": "MultiSurface", "lod": "2.2", "boundaries": [[[4, 5, 6, 7]], [[0, 1, 5, 4]]],
                           "semantics": {"surfaces": [{"type": "RoofSurface"}, {"type": "OuterCeilingSurface"}], "values": [0, 1]}},
                          {"type": "MultiSurface", "lod": "3.0", "boundaries": [[[0, 1, 5, 4]]]}])")}}},
                {"ms", {{"type", "BuildingPart"},
                        {"geometry", json::parse(R"([
                          {"type": "MultiSolid", "lod": "2", "boundaries": [[[[[0, 1, 2, 3]]]], [[[[4, 5, 6, 7]], [[8, 9, 10, 11], [12, 13, 14, 15]]]]],
                           "semantics": {"surfaces": [{"type": "GroundSurface"}, {"type": "ClosureSurface"}],
                                         "values": [[[0]], [[null, 1]]]}}])")}}}}}};
}

TEST(CityJsonReader, Version11TransformLodSelectionMultiSolidAndUrlCrs) {
  const CityModel m = read_cityjson_string(v11_document().dump(), "v11.json");
  EXPECT_EQ(m.crs, "EPSG:2056");
  EXPECT_EQ(m.crs_source, "https://www.opengis.net/def/crs/EPSG/0/2056");
  const Polygon* roof = find_json_polygon(m, "x/1/0");
  ASSERT_NE(roof, nullptr);  // LoD 2.2 chosen over 1.2 and 3.0
  EXPECT_EQ(roof->type, SurfaceType::kRoof);
  EXPECT_EQ(find_json_polygon(m, "x/1/1")->type, SurfaceType::kRoof);  // OuterCeilingSurface -> roof
  EXPECT_EQ(find_json_polygon(m, "x/0/0"), nullptr);
  EXPECT_EQ(find_json_polygon(m, "x/2/0"), nullptr);
  EXPECT_EQ(roof->rings[0][1], Eigen::Vector3d(2680010.0, 1250000.0, 403.0));  // scale * v + translate
  // MultiSolid: surfaces numbered over both solids; the closure surface skipped.
  EXPECT_EQ(find_json_polygon(m, "ms/0/0")->type, SurfaceType::kGround);
  EXPECT_EQ(find_json_polygon(m, "ms/0/1")->type, SurfaceType::kOther);
  EXPECT_EQ(find_json_polygon(m, "ms/0/2"), nullptr);
  EXPECT_EQ(m.stats.closure_skipped, 1u);

  ReaderOptions lod1;
  lod1.max_lod = 1.5;
  const CityModel m1 = read_cityjson_string(v11_document().dump(), "v11.json", lod1);
  EXPECT_NE(find_json_polygon(m1, "x/0/0"), nullptr);
  EXPECT_EQ(find_json_polygon(m1, "x/1/0"), nullptr);
  ReaderOptions lod3;
  lod3.max_lod = 3.0;
  lod3.keep_closure = true;
  const CityModel m3 = read_cityjson_string(v11_document().dump(), "v11.json", lod3);
  EXPECT_NE(find_json_polygon(m3, "x/2/0"), nullptr);
  EXPECT_EQ(find_json_polygon(m3, "ms/0/2")->type, SurfaceType::kClosure);
  EXPECT_EQ(find_json_polygon(m3, "ms/0/2")->rings.size(), 2u);
}

TEST(CityJsonReader, CityJsonSeqFeaturesWithTheirOwnVertices) {
  const std::string header =
      R"({"type":"CityJSON","version":"2.0","transform":{"scale":[0.01,0.01,0.01],"translate":[100,200,0]},)"
      R"("metadata":{"referenceSystem":"https://www.opengis.net/def/crs/EPSG/0/7415"},"CityObjects":{},"vertices":[]})";
  const std::string f1 =
      R"({"type":"CityJSONFeature","id":"a","CityObjects":{"a":{"type":"Building","geometry":[{"type":"MultiSurface","lod":"2.2","boundaries":[[[0,1,2]]],"semantics":{"surfaces":[{"type":"WallSurface"}],"values":[0]}}]}},"vertices":[[0,0,0],[100,0,0],[100,0,100]]})";
  const std::string f2 =
      R"({"type":"CityJSONFeature","id":"b","CityObjects":{"b":{"type":"Building","children":["b-1"]},"b-1":{"type":"BuildingPart","parents":["b"],"geometry":[{"type":"MultiSurface","lod":"2.2","boundaries":[[[0,1,2,3]]]}]}},"vertices":[[0,0,0],[200,0,0],[200,200,0],[0,200,0]]})";
  const CityModel m = read_cityjson_string(header + "\n" + f1 + "\n\n" + f2 + "\n", "seq.jsonl");
  EXPECT_EQ(m.crs, "EPSG:28992");
  EXPECT_EQ(m.stats.notes.at("cityjsonseq_features"), 2u);
  EXPECT_EQ(m.stats.buildings, 2u);
  ASSERT_EQ(m.polygons.size(), 2u);
  EXPECT_EQ(find_json_polygon(m, "a/0/0")->rings[0][2], Eigen::Vector3d(101.0, 200.0, 1.0));
  EXPECT_NEAR(test::newell_area(*find_json_polygon(m, "b-1/0/0")), 4.0, 1e-12);
  // An error in a feature names its line.
  const std::string bad = std::string(f2).replace(f2.find("[0,1,2,3]"), 9, "[0,1,2,9]");
  try {
    read_cityjson_string(header + "\n" + f1 + "\n\n" + bad + "\n", "seq.jsonl");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "line 4, field 'CityObjects.b-1.geometry[0].boundaries[0][0][3]'");
    EXPECT_NE(e.message().find("vertex index < 4"), std::string::npos);
  }
}

std::string error_of(const std::string& text) {
  try {
    read_cityjson_string(text, "bad.json");
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), "bad.json");
    return e.where() + " | " + e.message();
  }
  return "accepted";
}

TEST(CityJsonReader, MalformedInputNamesLineColumnOrField) {
  EXPECT_EQ(error_of("{\n  \"type\": \"CityJSON\",\n  \"version\" \"1.1\"\n}").substr(0, 21), "line 3, column 17 | m");
  EXPECT_EQ(error_of("{\"type\": \"CityJSON\"").substr(0, 7), "line 1,");
  json d = v10_document();
  d["version"] = "0.9";
  EXPECT_NE(error_of(d.dump()).find("field 'version' | CityJSON version '0.9': expected 1.0, 1.1 or 2.0"),
            std::string::npos);
  d = v10_document();
  d["CityObjects"]["b1"]["geometry"][1]["semantics"]["values"] = json::parse("[[0, 1, 2]]");
  EXPECT_NE(error_of(d.dump()).find("semantics.values[0]' | has 3 entries: expected 4"), std::string::npos);
  d = v10_document();
  d["CityObjects"]["b1"]["geometry"][1]["semantics"]["values"] = json::parse("[[0, 1, 7, null]]");
  EXPECT_NE(error_of(d.dump()).find("semantics.values[0][2]' | expected null or an index < 3"), std::string::npos);
  d = v10_document();
  d["CityObjects"]["b1"]["geometry"][1]["boundaries"][0][1][0][0] = -1;
  EXPECT_NE(error_of(d.dump()).find("boundaries[0][1][0][0]' | expected a vertex index < 16"), std::string::npos);
  d = v10_document();
  d["CityObjects"]["b1"]["geometry"][1]["type"] = "Sphere";
  EXPECT_NE(error_of(d.dump()).find("geometry type 'Sphere'"), std::string::npos);
  d = v10_document();
  d["vertices"][3] = json::array({1, "x", 3});
  EXPECT_NE(error_of(d.dump()).find("field 'vertices[3][1]' | expected a number, got string"), std::string::npos);
  d = v10_document();
  d["type"] = "FeatureCollection";
  EXPECT_NE(error_of(d.dump()).find("field 'type' | expected \"CityJSON\""), std::string::npos);
  EXPECT_NE(error_of("[1, 2]").find("expected a JSON object"), std::string::npos);
  EXPECT_NE(error_of("").find("malformed JSON"), std::string::npos);
}

// ---- real files ---------------------------------------------------------------------------

// Polygons per semantic type of the LoD 2 geometries, counted straight from
// the JSON (independent of the reader).
std::map<std::string, std::size_t> semantic_counts(const json& d) {
  std::map<std::string, std::size_t> out;
  for (const auto& [id, o] : d["CityObjects"].items()) {
    if (!o.contains("geometry")) continue;
    for (const auto& g : o["geometry"]) {
      const std::string type = g["type"];
      const int depth = type == "Solid" ? 1 : (type == "MultiSolid" || type == "CompositeSolid") ? 2 : 0;
      std::vector<std::pair<const json*, const json*>> level{{&g["boundaries"], g.contains("semantics") ? &g["semantics"]["values"] : nullptr}};
      for (int k = 0; k < depth; ++k) {
        std::vector<std::pair<const json*, const json*>> next;
        for (auto [b, v] : level)
          for (std::size_t i = 0; i < b->size(); ++i) next.emplace_back(&(*b)[i], v && v->is_array() ? &(*v)[i] : nullptr);
        level = next;
      }
      for (auto [b, v] : level)
        for (std::size_t i = 0; i < b->size(); ++i) {
          const json* val = v && v->is_array() ? &(*v)[i] : nullptr;
          const std::string t =
              val && !val->is_null() ? g["semantics"]["surfaces"][val->get<std::size_t>()]["type"].get<std::string>() : "none";
          // Exterior rings with < 3 distinct vertices (zero-width walls in Rotterdam) are skipped by the reader.
          const auto& ext = (*b)[i][0];
          const std::set<std::size_t> distinct(ext.begin(), ext.end());
          ++out[distinct.size() < 3 ? "degenerate" : t];
        }
    }
  }
  return out;
}

void check_real_file(const std::string& file, const std::string& crs) {
  const std::string path = kData + "/cityjson/" + file;
  const auto t0 = std::chrono::steady_clock::now();
  const CityModel m = read_city_model(path);  // dispatch by extension
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto s = test::sums_of(m);
  test::print_summary(file, m, s, seconds);
  EXPECT_EQ(m.crs, crs);
  if (crs.empty()) {
    EXPECT_EQ(m.stats.notes.at("crs_missing"), 1u);
  }
  std::ifstream in(path);
  const json d = json::parse(in);
  const auto expected = semantic_counts(d);
  auto get = [&](const char* k) { return expected.count(k) ? expected.at(k) : 0u; };
  EXPECT_EQ(s.polygons[static_cast<int>(SurfaceType::kWall)], get("WallSurface"));
  EXPECT_EQ(s.polygons[static_cast<int>(SurfaceType::kRoof)], get("RoofSurface"));
  EXPECT_EQ(s.polygons[static_cast<int>(SurfaceType::kGround)], get("GroundSurface"));
  EXPECT_EQ(m.stats.degenerate_skipped, get("degenerate"));
  EXPECT_EQ(m.stats.closure_skipped, get("ClosureSurface"));
  EXPECT_EQ(m.polygons.size(), get("WallSurface") + get("RoofSurface") + get("GroundSurface") + get("none"));
  std::size_t buildings = 0;
  for (const auto& [id, o] : d["CityObjects"].items()) buildings += o["type"] == "Building";
  EXPECT_EQ(m.stats.buildings, buildings);
  EXPECT_EQ(m.stats.duplicates_skipped, 0u);
  test::expect_consistent(m, s);
}

TEST(CityJsonRealFiles, ZurichLod2BuildingParts) { check_real_file("zurich_subset_lod2.json", "EPSG:2056"); }
TEST(CityJsonRealFiles, RotterdamVersion20) { check_real_file("rotterdam_subset.json", ""); }
TEST(CityJsonRealFiles, DenHaagSolids) { check_real_file("DH_01_subs.city.json", ""); }

TEST(CityJsonRealFiles, CrsOverrideForFilesWithoutReferenceSystem) {
  ReaderOptions o;
  o.crs_override = "EPSG:7415";
  EXPECT_EQ(read_cityjson(kData + "/cityjson/rotterdam_subset.json", o).crs, "EPSG:28992");
}

}  // namespace
}  // namespace georeg::model
