// The config structs expose every field through describe() (the io module's
// YAML visitors rely on it): names are unique, docs are present, and the
// references point at the struct's own fields.
#include <gtest/gtest.h>

#include <map>
#include <set>
#include <string>

#include "common/config_recorder.h"
#include "georeg/geometry/alignment.h"
#include "georeg/geometry/b_spline.h"

namespace georeg::geometry {
namespace {

using testing::RecordingVisitor;


TEST(GeometryConfig, SplineFitDescribesEveryField) {
  SplineFitConfig c;
  RecordingVisitor v;
  describe(v, c);
  EXPECT_EQ(v.docs.size(), 4u);
  EXPECT_TRUE(v.addresses.count(&c.dt_s));
  EXPECT_TRUE(v.addresses.count(&c.smoothness_weight));
  EXPECT_TRUE(v.addresses.count(&c.max_iterations));
  EXPECT_TRUE(v.addresses.count(&c.tolerance_rad));
  EXPECT_DOUBLE_EQ(c.dt_s, 0.1);  // [P] III-E knot spacing
}

TEST(GeometryConfig, AlignmentDescribesEveryFieldWithNestedRobust) {
  AlignmentConfig c;
  RecordingVisitor v;
  describe(v, c);
  EXPECT_EQ(v.docs.size(), 4u + 7u);
  EXPECT_TRUE(v.docs.count("robust.kernel"));
  EXPECT_TRUE(v.docs.count("robust.seed"));
  EXPECT_TRUE(v.addresses.count(&c.robust.inlier_threshold_m));
  EXPECT_TRUE(v.addresses.count(&c.estimate_z));
  EXPECT_FALSE(c.with_scale);  // scale off by default
}

}  // namespace
}  // namespace georeg::geometry
