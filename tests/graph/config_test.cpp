// GraphConfig's describe(): every field documented once, the defaults inside
// their declared ranges (so the io module's YAML loader accepts a dumped
// default config), the paper's defaults.
#include <gtest/gtest.h>

#include <map>
#include <set>
#include <string>
#include <type_traits>

#include "common/config_recorder.h"
#include "georeg/graph/config.h"

namespace georeg::graph {
namespace {

using testing::RecordingVisitor;


TEST(GraphConfigTest, EveryFieldDescribedAndDefaultsInRange) {
  GraphConfig c;
  RecordingVisitor v;
  describe(v, c);
  EXPECT_EQ(v.addresses.size(), v.docs.size());
  EXPECT_GE(v.docs.size(), 40u);
  for (const auto& [name, ok] : v.in_range) EXPECT_TRUE(ok) << name << " default outside its range";
  EXPECT_TRUE(v.addresses.count(&c.knot_dt_s));
  EXPECT_TRUE(v.addresses.count(&c.gnss.gate_m));
  EXPECT_TRUE(v.addresses.count(&c.loop.gate_fraction));
  EXPECT_TRUE(v.addresses.count(&c.imu.bias_segment_s));
  EXPECT_TRUE(v.docs.count("huber.imu"));
  EXPECT_TRUE(v.docs.count("anchor_alignment.robust.inlier_threshold_m"));
}

TEST(GraphConfigTest, PaperDefaults) {
  const GraphConfig c;
  EXPECT_DOUBLE_EQ(c.knot_dt_s, 0.1);            // [P] III-E knot spacing
  EXPECT_DOUBLE_EQ(c.loop.gate_fraction, 0.05);  // [P] III-E 5 % gate
  EXPECT_EQ(c.gauge, Gauge::kFixFirstKnot);
  // Huber thresholds sqrt(chi^2_0.95(dim)).
  EXPECT_NEAR(c.huber.absolute_position, 2.8, 0.01);  // 3-D: sqrt(7.81)
  EXPECT_NEAR(c.huber.odometry, 3.55, 0.01);          // 6-D: sqrt(12.59)
  EXPECT_NEAR(c.huber.imu, 4.11, 0.01);               // 9-D: sqrt(16.92)
}

}  // namespace
}  // namespace georeg::graph
