// Untrusted XML (issue 3 item 10): DTDs and entities are refused before
// libcitygml/Xerces sees the file; malformed XML is reported with its line.
#include "georeg/model/xml_guard.h"

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>

#include "georeg/common/error.h"
#include "georeg/model/citygml_reader.h"

namespace georeg::model {
namespace {

namespace fs = std::filesystem;

const char* kHead =
    "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    "<core:CityModel xmlns:core=\"http://www.opengis.net/citygml/2.0\" "
    "xmlns:bldg=\"http://www.opengis.net/citygml/building/2.0\" xmlns:gml=\"http://www.opengis.net/gml\">\n";

fs::path temp_file(const std::string& name, const std::string& text) {
  const fs::path dir = fs::temp_directory_path() / ("georeg_xml_guard_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path p = dir / name;
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

// Runs read_citygml on a file and returns the InputError (fails if none).
InputError read_error(const fs::path& p, double* seconds = nullptr) {
  const auto t0 = std::chrono::steady_clock::now();
  try {
    read_citygml(p.string());
  } catch (const InputError& e) {
    if (seconds) *seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return e;
  }
  ADD_FAILURE() << "no InputError for " << p;
  return InputError("", "", "");
}

TEST(XmlGuard, ExternalEntityToDevZeroIsRefusedQuickly) {
  const std::string text =
      "<?xml version=\"1.0\"?>\n"
      "<!DOCTYPE core:CityModel [ <!ENTITY zero SYSTEM \"file:///dev/zero\"> ]>\n" +
      std::string(kHead).substr(std::string(kHead).find('\n') + 1) + "<gml:name>&zero;</gml:name>\n</core:CityModel>\n";
  const fs::path p = temp_file("xxe.gml", text);
  double s = 99;
  const InputError e = read_error(p, &s);
  EXPECT_LT(s, 1.0);
  EXPECT_EQ(e.source(), p.string());
  EXPECT_EQ(e.where(), "line 2, byte 22");
  EXPECT_NE(e.message().find("CityGML never needs a DTD"), std::string::npos) << e.what();
}

TEST(XmlGuard, BillionLaughsIsRefusedQuickly) {
  std::string dtd = "<!DOCTYPE lolz [\n <!ENTITY lol \"lol\">\n";
  for (int i = 1; i <= 9; ++i) {
    dtd += " <!ENTITY lol" + std::to_string(i) + " \"";
    for (int k = 0; k < 10; ++k) dtd += "&lol" + (i == 1 ? std::string() : std::to_string(i - 1)) + ";";
    dtd += "\">\n";
  }
  dtd += "]>\n";
  const std::string text = "<?xml version=\"1.0\"?>\n" + dtd + "<lolz>&lol9;</lolz>\n";
  const fs::path p = temp_file("lol.gml", text);
  double s = 99;
  const InputError e = read_error(p, &s);
  EXPECT_LT(s, 1.0);
  EXPECT_EQ(e.where(), "line 2, byte 22");
  EXPECT_NE(e.message().find("DTD"), std::string::npos);
}

TEST(XmlGuard, EntityDeclarationAndLowerCaseDoctypeAreRefusedToo) {
  EXPECT_THROW(check_untrusted_xml("<a>\n<!ENTITY x \"y\">\n</a>", "t.gml"), InputError);
  try {
    check_untrusted_xml("<!doctype a>\n<a/>", "t.gml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "line 1, byte 0");
  }
}

std::string where_of(const std::string& text) {
  try {
    check_untrusted_xml(text, "t.gml");
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), "t.gml");
    return e.where() + " | " + e.message();
  }
  return "accepted";
}

TEST(XmlGuard, MalformedXmlIsReportedWithItsLine) {
  EXPECT_EQ(where_of("<a>\n <b>\n </c>\n</a>").substr(0, 17), "line 3, byte 10 |");
  EXPECT_NE(where_of("<a>\n <b>\n </c>\n</a>").find("expected </b> (opened at line 2)"), std::string::npos);
  EXPECT_NE(where_of("<a>\n<b>\n").find("<b> opened at line 2 is not closed"), std::string::npos);
  EXPECT_EQ(where_of("<a>\n<b x=1/>\n</a>").substr(0, 6), "line 2");
  EXPECT_NE(where_of("<a>&nbsp;</a>").find("undefined entity reference '&nbsp;'"), std::string::npos);
  EXPECT_NE(where_of("<a>x & y</a>").find("'&'"), std::string::npos);
  EXPECT_NE(where_of("<a/><b/>").find("second root element"), std::string::npos);
  EXPECT_NE(where_of("<a></a>junk").find("text outside the root"), std::string::npos);
  EXPECT_NE(where_of("").find("no root element"), std::string::npos);
  EXPECT_NE(where_of("<a><!-- open").find("unterminated comment"), std::string::npos);
  EXPECT_NE(where_of("<a x=\"1<\"/>").find("'<' in the value"), std::string::npos);
  EXPECT_NE(where_of("<a>\n\n<?xml version=\"1.0\"?></a>").find("only allowed at the very start"), std::string::npos);
  EXPECT_NE(where_of(std::string("<a>\0</a>", 8)).find("NUL byte"), std::string::npos);
  EXPECT_NE(where_of("<a>\x01</a>").find("control character 1"), std::string::npos);
  EXPECT_EQ(where_of("<a>\n\xC3\x28</a>").substr(0, 6), "line 2");  // invalid UTF-8
  EXPECT_NE(where_of("<a>\xC0\x80</a>").find("invalid UTF-8"), std::string::npos);  // overlong NUL
  EXPECT_NE(where_of("<a>\xE2\x82</a>").find("invalid UTF-8"), std::string::npos);  // truncated
  EXPECT_EQ(where_of("<a>\xC3\xA4 \xE2\x82\xAC \xF0\x9F\x8F\xA0</a>"), "accepted");  // a-umlaut, euro, house
  EXPECT_EQ(where_of("<?xml version='1.0' encoding='ISO-8859-1'?><a>\xE4</a>"), "accepted");
}

TEST(XmlGuard, NonAsciiCompatibleEncodingsAreRefused) {
  EXPECT_NE(where_of("\xFF\xFE<\0a\0/\0>\0").find("UTF-8"), std::string::npos);
  EXPECT_NE(where_of("<?xml version=\"1.0\" encoding=\"UTF-16\"?><a/>").find("encoding 'utf-16'"), std::string::npos);
  EXPECT_EQ(where_of("\xEF\xBB\xBF<?xml version='1.0' encoding='ISO-8859-1'?><a/>"), "accepted");
}

TEST(XmlGuard, DeepNestingIsRefused) {
  std::string deep;
  for (int i = 0; i < 300; ++i) deep += "<a>";
  for (int i = 0; i < 300; ++i) deep += "</a>";
  EXPECT_NE(where_of(deep).find("nested deeper than 256"), std::string::npos);
  XmlGuardConfig c;
  c.max_depth = 400;
  EXPECT_NO_THROW(check_untrusted_xml(deep, "t.gml", c));
}

TEST(XmlGuard, ValidDocumentReportsVersionRootAndSrsName) {
  const std::string text = std::string(kHead) +
                           "<!-- comment with <!DOCTYPE inside is fine -->\n"
                           "<gml:boundedBy><gml:Envelope srsName=\"EPSG:25832\"/></gml:boundedBy>\n"
                           "<gml:name><![CDATA[a < b & c]]> &amp; &#x41;&#66;</gml:name>\n"
                           "</core:CityModel>\n";
  const XmlInfo info = check_untrusted_xml(text, "ok.gml");
  EXPECT_EQ(info.root_name, "core:CityModel");
  EXPECT_EQ(info.citygml_version, "2.0");
  EXPECT_EQ(info.srs_name, "EPSG:25832");
  EXPECT_EQ(info.elements, 4u);
  EXPECT_EQ(check_untrusted_xml("<a xmlns=\"http://www.opengis.net/citygml/1.0\"/>", "x").citygml_version, "1.0");
}

TEST(XmlGuard, LineOfOffset) {
  EXPECT_EQ(line_of_offset("a\nb\nc", 0), 1u);
  EXPECT_EQ(line_of_offset("a\nb\nc", 2), 2u);
  EXPECT_EQ(line_of_offset("a\nb\nc", 4), 3u);
  EXPECT_EQ(line_of_offset("a\nb\nc", 400), 3u);
}

TEST(XmlGuard, CityGml3IsRefusedNamingTheVersion) {
  const std::string text =
      "<?xml version=\"1.0\"?>\n<core:CityModel xmlns:core=\"http://www.opengis.net/citygml/3.0\" "
      "xmlns:bldg=\"http://www.opengis.net/citygml/building/3.0\"/>\n";
  const InputError e = read_error(temp_file("v3.gml", text));
  EXPECT_NE(e.message().find("CityGML 3.0"), std::string::npos) << e.what();
  EXPECT_NE(e.message().find("expected CityGML 1.0 or 2.0"), std::string::npos);
}

TEST(XmlGuard, NonCityGmlAndXercesRejectionsBecomeInputErrors) {
  EXPECT_NE(std::string(read_error(temp_file("svg.gml", "<svg xmlns=\"http://www.w3.org/2000/svg\"/>")).what())
                .find("no CityGML namespace"),
            std::string::npos);
  // Passes the guard (it does not check attribute uniqueness), rejected by
  // Xerces: reported with Xerces' line and column, not a crash.
  const std::string dup = std::string(kHead) + "<gml:name a=\"1\" a=\"2\"/>\n</core:CityModel>\n";
  const InputError e = read_error(temp_file("dup.gml", dup));
  EXPECT_NE(e.message().find("malformed XML"), std::string::npos) << e.what();
  EXPECT_EQ(e.where().rfind("line 3, column ", 0), 0u) << e.what();
  // Missing file.
  try {
    read_citygml("/nonexistent/georeg.gml");
    FAIL();
  } catch (const InputError& e2) {
    EXPECT_EQ(e2.source(), "/nonexistent/georeg.gml");
    EXPECT_NE(e2.message().find("cannot open"), std::string::npos);
  }
}

}  // namespace
}  // namespace georeg::model
