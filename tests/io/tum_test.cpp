#include "georeg/io/tum.h"

#include <gtest/gtest.h>

#include <random>
#include <sstream>

#include "georeg/common/error.h"

namespace georeg::io {
namespace {

sensors::Trajectory parse_tum(const std::string& text, const TumReadOptions& o = {}) {
  std::istringstream in(text);
  return read_tum(in, "traj.tum", o);
}

InputError tum_error(const std::string& text) {
  try {
    parse_tum(text);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return InputError("", "", "");
}

TEST(Tum, ReadsPosesAndComments) {
  const auto tr = parse_tum(
      "# t x y z qx qy qz qw\n"
      "\n"
      "1.0 477269.508 5551009.575 112.5 0 0 0 1\r\n"
      "  2.0\t1 2 3 0 0 0.7071068 0.7071068\n");
  ASSERT_EQ(tr.size(), 2u);
  EXPECT_EQ(tr[0].t, 1.0);
  EXPECT_EQ(tr[0].p, Eigen::Vector3d(477269.508, 5551009.575, 112.5));
  EXPECT_EQ(tr[0].q.w(), 1.0);
  EXPECT_NEAR(tr[1].q.norm(), 1.0, 1e-15);  // normalised
  EXPECT_NEAR(tr[1].q.z(), std::sqrt(0.5), 1e-12);
  EXPECT_TRUE(parse_tum("").empty());
}

TEST(Tum, RoundTripIsBitExact) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  sensors::Trajectory tr;
  double t = 1.7e9;
  for (int i = 0; i < 500; ++i) {
    sensors::StampedPose p;
    t += 0.005 + 1e-7 * (u(rng) + 1.0);
    p.t = (i == 3) ? t + 0.123456789123e-3 : t;
    t = p.t;
    p.p = Eigen::Vector3d(477000.0 + 500 * u(rng), 5551000.0 + 500 * u(rng), 100 * u(rng));
    p.q = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized();
    tr.push_back(p);
  }
  tr[7].t = tr[6].t + 0.1234567891234;  // more than 9 decimals
  for (std::size_t i = 8; i < tr.size(); ++i) tr[i].t += 0.2;
  std::stringstream ss;
  write_tum(ss, tr);
  const auto back = read_tum(ss, "mem");
  ASSERT_EQ(back.size(), tr.size());
  for (std::size_t i = 0; i < tr.size(); ++i) {
    EXPECT_EQ(back[i].t, tr[i].t) << i;
    EXPECT_EQ(back[i].p, tr[i].p) << i;
    EXPECT_EQ(back[i].q.coeffs(), tr[i].q.coeffs()) << i;
  }
}

TEST(Tum, FileRoundTrip) {
  sensors::Trajectory tr(2);
  tr[0].t = 0.5;
  tr[1].t = 0.75;
  tr[1].p = Eigen::Vector3d(1.0 / 3.0, 2, 3);
  const std::string path = std::string(GEOREG_BINARY_DIR) + "/tum_test.tum";
  write_tum(path, tr);
  const auto back = read_tum(path);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[1].p, tr[1].p);
  EXPECT_THROW(read_tum("/nonexistent/x.tum"), InputError);
}

TEST(Tum, BadInputNamesTheLine) {
  InputError e = tum_error("1 0 0 0 0 0 0 1\n2 0 0 0 0 0 1\n");
  EXPECT_EQ(std::string(e.what()), "traj.tum:line 2: expected 8 fields (t x y z qx qy qz qw), got 7");
  e = tum_error("1 0 0 0 0 0 0 1 9\n");
  EXPECT_NE(e.message().find("got 9"), std::string::npos);
  e = tum_error("# c\n1 0 0 x 0 0 0 1\n");
  EXPECT_EQ(std::string(e.what()), "traj.tum:line 2, column 'z': expected a number, got 'x'");
  e = tum_error("1 0 nan 0 0 0 0 1\n");
  EXPECT_EQ(e.where(), "line 1, column 'y'");
  EXPECT_NE(e.message().find("finite"), std::string::npos);
  e = tum_error("1 0 0 0 0 0 0 1.1\n");
  EXPECT_EQ(e.where(), "line 1");
  EXPECT_NE(e.message().find("unit quaternion"), std::string::npos);
  e = tum_error("1 0 0 0 0 0 0 0\n");
  EXPECT_NE(e.message().find("unit quaternion"), std::string::npos);
  e = tum_error("1 0 0 0 0 0 0 1\n0.5 0 0 0 0 0 0 1\n");
  EXPECT_EQ(e.where(), "line 2, column 't'");
  EXPECT_NE(e.message().find("goes back in time"), std::string::npos) << e.what();
  e = tum_error("1 0 0 0 0 0 0 1\n1 0 0 0 0 0 0 1\n");
  EXPECT_NE(e.message().find("repeats"), std::string::npos) << e.what();
  e = tum_error("1,0,0,0,0,0,0,1\n");  // commas are not TUM
  EXPECT_EQ(e.where(), "line 1, column 't'");
  EXPECT_NE(e.message().find("expected a number"), std::string::npos);
}

TEST(Tum, QuaternionTolerance) {
  EXPECT_NO_THROW(parse_tum("1 0 0 0 0 0 0 1.0005\n"));
  TumReadOptions strict;
  strict.max_quaternion_norm_error = 1e-6;
  EXPECT_THROW(parse_tum("1 0 0 0 0 0 0 1.0005\n", strict), InputError);
}

TEST(Tum, WriterRefusesWhatTheReaderWould) {
  sensors::Trajectory tr(2);
  tr[0].t = 1.0;
  tr[1].t = 1.0;
  std::stringstream ss;
  EXPECT_THROW(write_tum(ss, tr), std::invalid_argument);
  tr[1].t = 2.0;
  tr[1].p.x() = NAN;
  EXPECT_THROW(write_tum(ss, tr), std::invalid_argument);
}

}  // namespace
}  // namespace georeg::io

namespace georeg::io {
namespace {
// The fuzzing seeds of fuzz/corpus/{tum,csv} are valid files (docs/fuzzing.md).
TEST(TextFuzzSeeds, AreValid) {
  const std::string corpus = std::string(GEOREG_SOURCE_DIR) + "/fuzz/corpus";
  EXPECT_EQ(read_tum(corpus + "/tum/two_poses.tum").size(), 2u);
}
}  // namespace
}  // namespace georeg::io
