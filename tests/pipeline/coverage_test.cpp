// The model-covers-the-flight check that runs before any long work.
#include <gtest/gtest.h>

#include "georeg/common/error.h"
#include "georeg/pipeline/coverage.h"
#include "georeg/pipeline/online.h"

namespace georeg::pipeline {
namespace {

const Eigen::AlignedBox3d kModel(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(100, 200, 30));

TEST(Coverage, FixesInsideTheGrownExtentCountNonFiniteOnesAreIgnored) {
  CoverageConfig cfg;
  cfg.margin_m = 10.0;
  const std::vector<Eigen::Vector3d> fixes{{50, 50, 0},  {-9, 205, 0}, {-11, 50, 0},
                                           {50, 211, 0}, {1e5, 0, 0},  {std::nan(""), 0, 0}};
  const Coverage c = model_coverage(fixes, kModel, cfg);
  EXPECT_EQ(c.fixes, 5u);
  EXPECT_EQ(c.inside, 2u);
  EXPECT_DOUBLE_EQ(c.fraction(), 0.4);
}

TEST(Coverage, AModelOfAnotherPlaceIsAnErrorNamingTheModelAndAPartialOneAWarning) {
  CoverageConfig cfg;
  Coverage none;
  none.fixes = 100;
  try {
    require_coverage(none, kModel, cfg, "models/other_town");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), "models/other_town");
    EXPECT_EQ(e.where(), "field 'extent'");
    EXPECT_NE(e.message().find("0 of 100 GNSS fixes"), std::string::npos) << e.what();
  }
  EXPECT_THROW(require_coverage(Coverage{}, kModel, cfg, "m"), InputError);  // no fix at all
  Coverage part;
  part.fixes = 100;
  part.inside = 30;  // above min_fraction 0.05, below warn_fraction 0.5
  EXPECT_NE(require_coverage(part, kModel, cfg, "m").find("only part"), std::string::npos);
  part.inside = 90;
  EXPECT_TRUE(require_coverage(part, kModel, cfg, "m").empty());
}

TEST(Online, QuantileIsTheNearestRank) {
  EXPECT_EQ(quantile({}, 0.5), 0.0);
  EXPECT_EQ(quantile({3.0, 1.0, 2.0}, 0.5), 2.0);
  EXPECT_EQ(quantile({5.0, 1.0, 4.0, 2.0, 3.0, 6.0, 7.0, 8.0, 9.0, 10.0}, 0.95), 10.0);
  EXPECT_EQ(quantile({5.0, 1.0, 4.0, 2.0, 3.0, 6.0, 7.0, 8.0, 9.0, 10.0}, 0.9), 9.0);
  EXPECT_EQ(quantile({7.0}, 0.0), 7.0);
}

}  // namespace
}  // namespace georeg::pipeline
