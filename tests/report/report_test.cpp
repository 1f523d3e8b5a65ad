// The report's pieces: base64, PNG encoding (decoded back with GDAL), the
// bitmap font, the figures' geometry, and write_report on a hand-made result
// folder without dataset or model.
#include <gdal_priv.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/temp_dir.h"
#include "georeg/common/error.h"
#include "georeg/io/refined_gnss.h"
#include "georeg/io/tum.h"
#include "georeg/report/figures.h"
#include "georeg/report/png.h"
#include "georeg/report/report.h"

namespace georeg::report {
namespace {

namespace fs = std::filesystem;

TEST(Report, Base64MatchesTheRfc4648Vectors) {
  EXPECT_EQ(base64(""), "");
  EXPECT_EQ(base64("f"), "Zg==");
  EXPECT_EQ(base64("fo"), "Zm8=");
  EXPECT_EQ(base64("foo"), "Zm9v");
  EXPECT_EQ(base64("foob"), "Zm9vYg==");
  EXPECT_EQ(base64("fooba"), "Zm9vYmE=");
  EXPECT_EQ(base64("foobar"), "Zm9vYmFy");
  EXPECT_EQ(base64(std::string("\xff\xfe\x00", 3)), "//4A");
}

TEST(Report, PngDecodesToTheSamePixels) {
  Image img(37, 21);
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x)
      img.set(x, y, {static_cast<std::uint8_t>(7 * x), static_cast<std::uint8_t>(11 * y), static_cast<std::uint8_t>(x ^ y)});
  const std::string png = encode_png(img);
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  const fs::path path = georeg::testing::test_temp_dir() / "pattern.png";
  write_png(img, path.string());
  GDALAllRegister();
  GDALDataset* ds = static_cast<GDALDataset*>(GDALOpen(path.string().c_str(), GA_ReadOnly));
  ASSERT_NE(ds, nullptr);
  ASSERT_EQ(ds->GetRasterXSize(), img.width());
  ASSERT_EQ(ds->GetRasterYSize(), img.height());
  ASSERT_EQ(ds->GetRasterCount(), 3);
  std::vector<std::uint8_t> back(img.rgb().size());
  int bands[3] = {1, 2, 3};
  ASSERT_EQ(ds->RasterIO(GF_Read, 0, 0, img.width(), img.height(), back.data(), img.width(), img.height(), GDT_Byte, 3,
                         bands, 3, static_cast<GSpacing>(img.width()) * 3, 1, nullptr),
            CE_None);
  GDALClose(ds);
  EXPECT_EQ(back, img.rgb());
  EXPECT_THROW(write_png(img, (georeg::testing::test_temp_dir() / "no_dir" / "x.png").string()), InputError);
}

TEST(Report, TextIsDrawnGlyphByGlyph) {
  Image img(40, 10);
  const Rgb ink{10, 20, 30};
  draw_text(img, 0, 0, "1", ink);
  // '1': the stem is column 2 of rows 0-6, the base row 6 spans columns 1-3.
  for (int y = 0; y < 7; ++y) EXPECT_EQ(img.at(2, y), ink) << y;
  for (int x = 1; x <= 3; ++x) EXPECT_EQ(img.at(x, 6), ink) << x;
  EXPECT_EQ(img.at(0, 3), (Rgb{255, 255, 255}));
  EXPECT_EQ(img.at(4, 3), (Rgb{255, 255, 255}));
  // Lower case is upper case; an unknown character is a box.
  Image a(12, 8), b(12, 8), box(12, 8);
  draw_text(a, 0, 0, "m", ink);
  draw_text(b, 0, 0, "M", ink);
  EXPECT_EQ(a.rgb(), b.rgb());
  draw_text(box, 0, 0, "~", ink);
  for (int y = 0; y < 7; ++y) EXPECT_EQ(box.at(0, y), ink) << y;
  EXPECT_EQ(text_width("abc", 2), 36);
}

TEST(Report, ErrorPlotPutsLargerErrorsHigherOnALogAxis) {
  FigureConfig cfg;
  Series low{"LOW", {255, 0, 0}, {0, 10, 20}, {0.1, 0.1, 0.1}};
  Series high{"HIGH", {0, 0, 255}, {0, 10, 20}, {10.0, 10.0, 10.0}};
  const Image img = error_over_time({low, high}, "TEST", cfg);
  EXPECT_EQ(img.width(), cfg.plot_width_px);
  // The mean row of each colour's pixels in the middle column.
  const auto row_of = [&](Rgb c) {
    double sum = 0.0;
    int n = 0;
    for (int y = 40; y < img.height(); ++y)
      if (img.at(img.width() / 2, y) == c) sum += y, ++n;
    return n > 0 ? sum / n : -1.0;
  };
  const double y_low = row_of(low.colour), y_high = row_of(high.colour);
  ASSERT_GT(y_low, 0.0);
  ASSERT_GT(y_high, 0.0);
  EXPECT_LT(y_high, y_low);  // 10 m above 0.1 m
  // Two decades apart on a log axis spanning 0.1 .. 10: the plot's full height.
  EXPECT_GT(y_low - y_high, 0.8 * (cfg.plot_height_px - 44 - 34));
}

TEST(Report, TopDownPlacesHeightsPointsAndMarkersAtTheirWorldPositions) {
  model::HeightMap hm(0.0, 0.0, 1.0, 100, 100);  // map frame; world = map + origin
  for (int y = 0; y < 100; ++y)
    for (int x = 0; x < 100; ++x) hm.raise(x, y, 40.0f);
  for (int y = 60; y < 80; ++y)
    for (int x = 20; x < 40; ++x) hm.raise(x, y, 60.0f);  // a tall block at world (1020..1040, 2060..2080)
  TopDownInputs in;
  in.height_map = &hm;
  in.model_origin = Eigen::Vector3d(1000.0, 2000.0, 0.0);
  in.trajectory = {{1010.0, 2010.0}, {1090.0, 2090.0}};
  in.accepted = {{1050.0, 2030.0}};
  in.rejected = {{1080.0, 2020.0}};
  in.points = {{"P", {255, 0, 255}, {{1070.0, 2075.0}}}};
  FigureConfig cfg;
  cfg.topdown_margin_m = 10.0;
  cfg.topdown_size_px = 200;  // 80 m + 2 x 10 m over 200 px: 0.5 m per pixel
  Eigen::Vector4d ext;
  const Image img = top_down(in, cfg, &ext);
  const double pix = (ext[2] - ext[0]) / img.width();
  EXPECT_NEAR(ext[0], 1000.0, 1e-6);
  EXPECT_NEAR(ext[1], 2000.0, 1e-6);
  const int legend = img.height() - static_cast<int>(std::lround((ext[3] - ext[1]) / pix));
  const auto px = [&](double wx, double wy) {
    return std::pair{static_cast<int>((wx - ext[0]) / pix), legend + static_cast<int>((ext[3] - wy) / pix)};
  };
  const auto [bx, by] = px(1030.0, 2070.0);
  EXPECT_EQ(img.at(bx, by), height_colour(1.0));  // the block: top of the colour ramp
  const auto [gx, gy] = px(1040.0, 2050.0);
  EXPECT_EQ(img.at(gx, gy), height_colour(0.0));  // the ground
  const auto [mx, my] = px(1070.0, 2075.0);
  EXPECT_EQ(img.at(mx, my), (Rgb{255, 0, 255}));
  const auto [ax, ay] = px(1050.0, 2030.0);
  EXPECT_EQ(img.at(ax, ay), (Rgb{40, 200, 60}));
  const auto [rx, ry] = px(1080.0, 2020.0);
  EXPECT_EQ(img.at(rx, ry), (Rgb{220, 30, 30}));
}

TEST(Report, WritesAnHtmlWithEmbeddedFiguresAndNotesWithoutDatasetOrModel) {
  const fs::path dir = georeg::testing::test_temp_dir() / "result";
  fs::create_directories(dir);
  sensors::Trajectory tr;
  for (int i = 0; i < 50; ++i) {
    sensors::StampedPose p;
    p.t = 0.1 * i;
    p.p = Eigen::Vector3d(356000.0 + i, 5655000.0 + 0.5 * i, 60.0);
    tr.push_back(p);
  }
  io::write_tum((dir / "trajectory.tum").string(), tr);
  io::RefinedGnssRow row;
  row.t = 2.0;
  row.p_world = Eigen::Vector3d(356020.0, 5655010.0, 60.0);
  row.q_world_body = Eigen::Quaterniond::Identity();
  row.accepted = true;
  row.score = 0.9;
  io::write_refined_gnss((dir / "refined_gnss.csv").string(), {row});
  std::ofstream(dir / "summary.json") << R"({"stages":[{"name":"odometry+refine","seconds":12.5},{"name":"map","seconds":1.5}],"crs":"EPSG:25832"})";
  ReportInputs in;
  in.result_dir = dir.string();
  in.name = "hand <made>";
  const ReportOutput out = write_report(in);
  EXPECT_FALSE(out.has_table_one);
  ASSERT_EQ(out.pngs.size(), 3u);
  for (const auto& p : out.pngs) EXPECT_TRUE(fs::exists(p)) << p;
  std::ifstream f(out.html);
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string html = ss.str();
  EXPECT_NE(html.find("hand &lt;made&gt;"), std::string::npos);  // escaped
  std::size_t imgs = 0;
  for (std::size_t p = html.find("<img src=\"data:image/png;base64,iVBORw0KGgo"); p != std::string::npos;
       p = html.find("<img src=\"data:image/png;base64,iVBORw0KGgo", p + 1))
    ++imgs;
  EXPECT_EQ(imgs, 3u);
  EXPECT_NE(html.find("no dataset"), std::string::npos);
  EXPECT_NE(html.find("odometry+refine"), std::string::npos);
  // Not a result folder: an error naming it.
  const fs::path empty = georeg::testing::test_temp_dir() / "empty";
  fs::create_directories(empty);
  in.result_dir = empty.string();
  try {
    write_report(in);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), empty.string());
  }
}

}  // namespace
}  // namespace georeg::report
