#include "georeg/io/refined_gnss.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <sstream>

#include "georeg/common/error.h"

namespace georeg::io {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

std::vector<RefinedGnssRow> sample_rows() {
  RefinedGnssRow a;
  a.t = 1700000000.123456789;
  a.p_world = {477269.50812345, 5551009.575987, 112.4567};
  a.q_world_body = Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.1, 0.2, 1.0).normalized()));
  a.accepted = true;
  a.score = 0.91;
  a.kappa_model = 12.5;
  a.kappa_local = 20.25;
  a.n_hypotheses = 49;
  a.search_ms = 180.5;
  RefinedGnssRow b;  // rejected, nothing to report
  b.t = a.t + 10.0;
  b.reason = "no GNSS within the local map's window, \"quoted\"";
  RefinedGnssRow c = a;  // rejected after the search: best pose kept, kappa inf
  c.t = b.t + 10.0;
  c.accepted = false;
  c.kappa_local = kInf;
  c.reason = "kappa_local inf >= tau 100";
  return {a, b, c};
}

std::vector<RefinedGnssRow> parse_refined(const std::string& text) {
  std::istringstream in(text);
  return read_refined_gnss(in, "refined_gnss.csv");
}

std::string error_of(const std::string& text) {
  try {
    parse_refined(text);
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), "refined_gnss.csv");
    return e.what();
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return "";
}

const std::string kHeader = "t,x,y,z,qx,qy,qz,qw,accepted,score,kappa_model,kappa_local,n_hypotheses,search_ms,reason\n";

TEST(RefinedGnss, RoundTripIsBitExact) {
  const auto rows = sample_rows();
  std::ostringstream out;
  write_refined_gnss(out, rows);
  const auto back = parse_refined(out.str());
  ASSERT_EQ(back.size(), rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(back[i].t, rows[i].t);
    EXPECT_EQ(back[i].accepted, rows[i].accepted);
    EXPECT_EQ(back[i].n_hypotheses, rows[i].n_hypotheses);
    EXPECT_EQ(back[i].search_ms, rows[i].search_ms);
    EXPECT_EQ(back[i].reason, rows[i].reason);
    for (int k = 0; k < 3; ++k) {
      if (std::isnan(rows[i].p_world[k])) {
        EXPECT_TRUE(std::isnan(back[i].p_world[k]));
      } else {
        EXPECT_EQ(back[i].p_world[k], rows[i].p_world[k]);  // world CRS in full double precision
      }
    }
    if (rows[i].accepted) {
      EXPECT_NEAR(back[i].q_world_body.angularDistance(rows[i].q_world_body), 0.0, 1e-12);
    }
    EXPECT_EQ(std::isnan(back[i].score), std::isnan(rows[i].score));
  }
  EXPECT_EQ(back[0].kappa_model, 12.5);
  EXPECT_TRUE(std::isinf(back[2].kappa_local));
  EXPECT_TRUE(std::isnan(back[1].q_world_body.w()));
}

TEST(RefinedGnss, WriterRefusesWhatTheReaderWouldRefuse) {
  auto rows = sample_rows();
  std::ostringstream out;
  rows[0].p_world.x() = kNaN;  // accepted with no position
  EXPECT_THROW(write_refined_gnss(out, rows), std::invalid_argument);
  rows = sample_rows();
  rows[1].t = rows[0].t;  // repeated stamp
  EXPECT_THROW(write_refined_gnss(out, rows), std::invalid_argument);
}

TEST(RefinedGnss, ColumnsMayComeInAnyOrder) {
  const auto rows = parse_refined(
      "reason,accepted,t,x,y,z,qw,qx,qy,qz,score,kappa_model,kappa_local,n_hypotheses,search_ms\n"
      ",1,5.0,1,2,3,1,0,0,0,0.9,10,11,25,3.5\n");
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_TRUE(rows[0].accepted);
  EXPECT_EQ(rows[0].p_world, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(rows[0].q_world_body.w(), 1.0);
  EXPECT_EQ(rows[0].n_hypotheses, 25);
}

TEST(RefinedGnss, BadInputNamesLineAndColumn) {
  const std::string good_acc = "1.0,1,2,3,0,0,0,1,1,0.9,10,11,25,3.5,\n";
  EXPECT_NE(error_of("t,x,y,z\n1,2,3,4\n").find("qx"), std::string::npos);  // missing column named
  std::string e = error_of(kHeader + good_acc + "2.0,1,2,3,0,0,0,1,2,0.9,10,11,25,3.5,\n");
  EXPECT_NE(e.find("line 3"), std::string::npos) << e;
  EXPECT_NE(e.find("accepted"), std::string::npos) << e;
  e = error_of(kHeader + good_acc + "0.5,1,2,3,0,0,0,1,0,0.9,10,11,25,3.5,x\n");  // back in time
  EXPECT_NE(e.find("line 3"), std::string::npos) << e;
  EXPECT_NE(e.find("back in time"), std::string::npos) << e;
  e = error_of(kHeader + "1.0,nan,2,3,0,0,0,1,1,0.9,10,11,25,3.5,\n");  // accepted, no position
  EXPECT_NE(e.find("'x'"), std::string::npos) << e;
  e = error_of(kHeader + "1.0,1,2,3,0,0,0,2,1,0.9,10,11,25,3.5,\n");  // accepted, not a unit quaternion
  EXPECT_NE(e.find("unit quaternion"), std::string::npos) << e;
  e = error_of(kHeader + "1.0,1,2,3,0,0,0,1,1,0.9,10,11,-1,3.5,\n");
  EXPECT_NE(e.find("n_hypotheses"), std::string::npos) << e;
  e = error_of(kHeader + "1.0,1,2,3,0,0,0,1,1,0.9,10,11,2,abc,\n");
  EXPECT_NE(e.find("search_ms"), std::string::npos) << e;
  // a rejected row may have no pose
  EXPECT_EQ(parse_refined(kHeader + "1.0,nan,nan,nan,nan,nan,nan,nan,0,nan,nan,nan,0,0,no GNSS\n").size(), 1u);
}

}  // namespace
}  // namespace georeg::io
