#include "georeg/geo/srs.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <sstream>

#include "georeg/common/error.h"

namespace georeg::geo {
namespace {

struct Case {
  const char* name;
  int horizontal;
  int vertical;
};

TEST(SrsName, ParsesEveryFormFoundInRealFiles) {
  const Case cases[] = {
      {"EPSG:25832", 25832, 0},
      {"epsg:25833", 25833, 0},
      {"EPSG::25832", 25832, 0},
      {"EPSG:2056", 2056, 0},
      {"EPSG:25832+7837", 25832, 7837},
      {"urn:ogc:def:crs:EPSG::25832", 25832, 0},
      {"urn:ogc:def:crs:EPSG:6.12:25832", 25832, 0},
      {"urn:x-ogc:def:crs:EPSG:25833", 25833, 0},
      {"urn:ogc:def:crs,crs:EPSG::25832,crs:EPSG::7837", 25832, 7837},
      {"urn:ogc:def:crs,crs:EPSG:6.12:25833,crs:EPSG:6.12:5783", 25833, 5783},
      {"urn:adv:crs:ETRS89_UTM32*DE_DHHN2016_NH*GCG2016", 25832, 7837},
      {"urn:adv:crs:ETRS89_UTM32*DE_DHHN92_NH", 25832, 5783},
      {"urn:adv:crs:ETRS89_UTM33*DE_DHHN2016_NH", 25833, 7837},
      {"urn:adv:crs:ETRS89_UTM33*DE_DHHN92_NH", 25833, 5783},
      {"urn:adv:crs:ETRS89_UTM32", 25832, 0},
      {"http://www.opengis.net/def/crs/EPSG/0/7415", 28992, 5709},  // compound code, split
      {"https://www.opengis.net/def/crs/EPSG/0/2056", 2056, 0},
      {"http://www.opengis.net/def/crs-compound?1=http://www.opengis.net/def/crs/EPSG/0/25832"
       "&2=http://www.opengis.net/def/crs/EPSG/0/7837",
       25832, 7837},
      {"  EPSG:25832 ", 25832, 0},
      {"urn:ogc:def:crs:OGC:1.3:CRS84", 4326, 0},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const SrsInfo s = parse_srs_name(c.name);
    EXPECT_EQ(s.horizontal_epsg, c.horizontal);
    EXPECT_EQ(s.vertical_epsg, c.vertical);
    EXPECT_EQ(s.normalized, "EPSG:" + std::to_string(c.horizontal));
    EXPECT_EQ(s.has_vertical(), c.vertical != 0);
    EXPECT_EQ(s.vertical_name.empty(), c.vertical == 0);
    EXPECT_EQ(s.original, c.name);
    if (c.vertical)
      EXPECT_EQ(s.compound(), "EPSG:" + std::to_string(c.horizontal) + "+" + std::to_string(c.vertical));
    else
      EXPECT_EQ(s.compound(), s.normalized);
  }
}

TEST(SrsName, AdvNameKeepsHeightSystemAndGeoid) {
  const SrsInfo s = parse_srs_name("urn:adv:crs:ETRS89_UTM32*DE_DHHN2016_NH*GCG2016");
  EXPECT_EQ(s.vertical_name, "DHHN2016 height");
  EXPECT_EQ(s.geoid_name, "GCG2016");
  EXPECT_EQ(parse_srs_name("urn:adv:crs:ETRS89_UTM32*DE_DHHN92_NH").vertical_name, "DHHN92 height");
  EXPECT_TRUE(parse_srs_name("EPSG:25832").geoid_name.empty());
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The srsName / referenceSystem strings of the real test files, read from the files.
TEST(SrsName, ParsesTheSharedDataFiles) {
  const std::string dir = GEOREG_SHARED_DATA_DIR;
  struct FileCase {
    const char* file;
    const char* key;
    int horizontal;
    int vertical;
  };
  const FileCase files[] = {
      {"/citygml/LoD2_32_356_5655_1_NW.gml", "srsName", 25832, 7837},
      {"/citygml/LoD2_32_324_5729_1_NW.gml", "srsName", 25832, 7837},
      {"/citygml/berlin_open_data_sample_data.citygml", "srsName", 25833, 0},
      {"/citygml/FZK-Haus-LoD2-KIT-IAI-KHH-B36-V1.gml", "srsName", 25832, 5783},
      {"/cityjson/zurich_subset_lod2.json", "referenceSystem", 2056, 0},
  };
  for (const auto& f : files) {
    SCOPED_TRACE(f.file);
    const std::string all = read_file(dir + f.file);
    ASSERT_FALSE(all.empty()) << "missing shared data file";
    // srsName="..." near the start of a CityGML file, "referenceSystem": "..."
    // near the end of a CityJSON one: the first quoted string after the key.
    const std::size_t at = all.find(f.key);
    ASSERT_NE(at, std::string::npos) << "no CRS name in the file";
    const std::size_t open = all.find('"', at + std::strlen(f.key) + 1);
    ASSERT_NE(open, std::string::npos);
    const std::size_t close = all.find('"', open + 1);
    ASSERT_NE(close, std::string::npos);
    const std::string name = all.substr(open + 1, close - open - 1);
    const SrsInfo s = parse_srs_name(name, f.file);
    EXPECT_EQ(s.horizontal_epsg, f.horizontal);
    EXPECT_EQ(s.vertical_epsg, f.vertical);
  }
}

TEST(SrsName, GarbageIsAClearError) {
  const char* bad[] = {
      "",                                  // empty
      "   ",                               // blank
      "foo",                               // no authority
      "ESRI:102100",                       // unsupported authority
      "EPSG:",                             // no code
      "EPSG:abc",                          // not a number
      "EPSG:25832x",                       // trailing garbage
      "EPSG:-5",                           // negative
      "EPSG:99999999",                     // too long
      "EPSG:1234567",                      // not in the database
      "EPSG:7030",                         // an ellipsoid, not a CRS
      "EPSG:7837",                         // a vertical CRS alone
      "EPSG:25832+25833",                  // two horizontal CRSs
      "EPSG:25832+7837+5783",              // two vertical CRSs
      "urn:ogc:def:crs:EPSG:6.x:25832",    // bad version
      "urn:ogc:def:crs,EPSG::25832",       // compound part without crs:
      "urn:adv:crs:ETRS89_UTM99",          // unknown AdV name
      "urn:adv:crs:ETRS89_UTM32*DE_FOO",   // unknown height system
      "urn:adv:crs:ETRS89_UTM32*DE_DHHN92_NH*",  // empty geoid
      "http://www.opengis.net/def/crs/EPSG/25832",  // missing version
      "http://www.opengis.net/def/crs-compound?1=x",  // bad compound URL
      "urn:ogc:def:crs:OGC:1.3:FOO",
  };
  for (const char* name : bad) {
    SCOPED_TRACE(name);
    try {
      parse_srs_name(name, "model.gml");
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.source(), "model.gml");
      EXPECT_EQ(e.where(), "field 'srsName'");
      EXPECT_NE(e.message().find("cannot use CRS name '" + std::string(name) + "'"), std::string::npos)
          << e.what();
    }
  }
}

TEST(SrsName, ErrorListsAcceptedForms) {
  try {
    parse_srs_name("garbage");
    FAIL();
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("EPSG:<code>"), std::string::npos) << m;
    EXPECT_NE(m.find("urn:adv:crs"), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace georeg::geo
