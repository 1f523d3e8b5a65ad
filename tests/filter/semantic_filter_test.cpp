#include "georeg/filter/semantic_filter.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <Eigen/Geometry>
#include <limits>

#include "filter/synthetic_scene.h"
#include "georeg/common/error.h"
#include "georeg/filter/evaluation.h"

namespace georeg::filter {
namespace {

using sensors::Label;
using test::SceneBuilder;

FilterConfig geometric() {
  FilterConfig c;
  c.mode = FilterMode::kGeometric;
  return c;
}

double kept_fraction(const KeepScore& s, Label l) {
  const auto i = static_cast<std::size_t>(l);
  return s.total[i] == 0 ? 0.0 : static_cast<double>(s.kept[i]) / static_cast<double>(s.total[i]);
}

TEST(SemanticFilter, LabelsModeKeepsExactlyGroundAndBuilding) {
  const sensors::PointCloud cloud = SceneBuilder::standard_scene(1);
  FilterConfig c;
  c.mode = FilterMode::kLabels;
  FilterStats st;
  const auto mask = keep_mask(cloud, c, &st);
  ASSERT_EQ(mask.size(), cloud.size());
  std::size_t expect_kept = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const bool want = cloud.label[i] == 1 || cloud.label[i] == 2;
    ASSERT_EQ(mask[i], want ? 1 : 0) << "point " << i << " label " << int(cloud.label[i]);
    expect_kept += want;
  }
  EXPECT_EQ(st.kept, expect_kept);
  EXPECT_EQ(st.mode_used, FilterMode::kLabels);
  EXPECT_EQ(st.ground + st.building, expect_kept);
  EXPECT_EQ(st.ground + st.building + st.clutter, cloud.size());

  // keep_ground = false keeps the building only.
  c.keep_ground = false;
  const auto only_building = keep_mask(cloud, c);
  for (std::size_t i = 0; i < cloud.size(); ++i) ASSERT_EQ(only_building[i], cloud.label[i] == 2 ? 1 : 0);
}

TEST(SemanticFilter, AutoUsesLabelsWhenPresentElseGeometric) {
  sensors::PointCloud cloud = SceneBuilder::standard_scene(2);
  FilterStats st;
  keep_mask(cloud, FilterConfig{}, &st);
  EXPECT_EQ(st.mode_used, FilterMode::kLabels);
  // Labels that contradict the geometry: auto follows them.
  for (auto& l : cloud.label) l = static_cast<std::uint8_t>(Label::kVegetation);
  const auto none = keep_mask(cloud, FilterConfig{}, &st);
  EXPECT_EQ(st.kept, 0u);
  cloud.label.clear();
  const auto geo = keep_mask(cloud, FilterConfig{}, &st);
  EXPECT_EQ(st.mode_used, FilterMode::kGeometric);
  EXPECT_GT(st.kept, cloud.size() / 2);
}

TEST(SemanticFilter, GeometricPrecisionRecallOnSyntheticScene) {
  const sensors::PointCloud cloud = SceneBuilder::standard_scene(3);
  sensors::PointCloud unlabelled = cloud;
  unlabelled.label.clear();
  FilterStats st;
  const auto mask = keep_mask(unlabelled, FilterConfig{}, &st);
  const KeepScore s = score_keep_mask(mask, cloud.label, FilterConfig{});
  // Keeping everything would score the share of ground+building points.
  const double trivial_precision =
      static_cast<double>(s.true_positive + s.false_negative) / static_cast<double>(cloud.size());
  ASSERT_LT(trivial_precision, 0.85);
  EXPECT_GE(s.precision(), 0.95) << "recall " << s.recall();
  EXPECT_GE(s.recall(), 0.9) << "precision " << s.precision();
  EXPECT_GE(kept_fraction(s, Label::kGround), 0.95);
  EXPECT_GE(kept_fraction(s, Label::kBuilding), 0.8);
  EXPECT_LE(kept_fraction(s, Label::kVegetation), 0.15);
  EXPECT_LE(kept_fraction(s, Label::kPerson), 0.2);
  EXPECT_LE(kept_fraction(s, Label::kVehicle), 0.2);
  EXPECT_LE(kept_fraction(s, Label::kOther), 0.2);
  EXPECT_GT(st.building_segments, 0u);
  EXPECT_EQ(st.mode_used, FilterMode::kGeometric);
}

TEST(SemanticFilter, GeometricUsesTheUpDirectionOfATiltedSensor) {
  const sensors::PointCloud cloud = SceneBuilder::standard_scene(4);
  // The sensor is rolled by 25 degrees and shifted: points in its frame.
  const Eigen::Matrix3f R = Eigen::AngleAxisf(0.436f, Eigen::Vector3f::UnitX()).toRotationMatrix();
  sensors::PointCloud tilted = cloud;
  tilted.label.clear();
  for (auto& p : tilted.xyz) p = R.transpose() * (p - Eigen::Vector3f(1, 2, 30));
  const Eigen::Vector3f up = R.transpose() * Eigen::Vector3f::UnitZ();
  const KeepScore with_up = score_keep_mask(keep_mask(tilted, up, geometric()), cloud.label, geometric());
  EXPECT_GE(with_up.precision(), 0.95);
  EXPECT_GE(with_up.recall(), 0.9);
  // Ground is recognised as ground only in the gravity-aligned frame: assuming
  // z up on a 25-degree tilt sees a steep plane (which the segments then keep
  // as a big planar structure, so the keep mask alone would not tell).
  auto ground_share = [&](const std::vector<Label>& cls) {
    std::size_t g = 0, n = 0;
    for (std::size_t i = 0; i < cls.size(); ++i)
      if (cloud.label[i] == static_cast<std::uint8_t>(Label::kGround)) {
        ++n;
        g += cls[i] == Label::kGround;
      }
    return static_cast<double>(g) / static_cast<double>(n);
  };
  EXPECT_GE(ground_share(classify(tilted, up, geometric())), 0.95);
  EXPECT_LE(ground_share(classify(tilted, Eigen::Vector3f::UnitZ(), geometric())), 0.5);
}

TEST(SemanticFilter, NonFinitePointsAreDroppedAndCounted) {
  sensors::PointCloud cloud = SceneBuilder::standard_scene(5);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const std::size_t n_bad = 50;
  for (std::size_t k = 0; k < n_bad; ++k) cloud.xyz[k * 97] = Eigen::Vector3f(nan, 0, 0);
  cloud.xyz[1] = Eigen::Vector3f(0, std::numeric_limits<float>::infinity(), 0);
  cloud.xyz[2] = Eigen::Vector3f(1e30f, 0, 0);  // finite, but far beyond any voxel key
  for (FilterMode m : {FilterMode::kLabels, FilterMode::kGeometric}) {
    FilterConfig c;
    c.mode = m;
    FilterStats st;
    const auto mask = keep_mask(cloud, c, &st);
    EXPECT_EQ(st.non_finite, n_bad + 1) << mode_name(m);
    for (std::size_t k = 0; k < n_bad; ++k) EXPECT_EQ(mask[k * 97], 0);
    EXPECT_EQ(mask[1], 0);
    if (m == FilterMode::kGeometric) {
      EXPECT_EQ(st.out_of_range, 1u);
      EXPECT_EQ(mask[2], 0);
    }
    EXPECT_EQ(st.ground + st.building + st.clutter + st.non_finite + st.out_of_range, cloud.size()) << mode_name(m);
  }
}

TEST(SemanticFilter, EmptyAndAllNaNClouds) {
  sensors::PointCloud empty;
  FilterStats st;
  for (FilterMode m : {FilterMode::kAuto, FilterMode::kGeometric}) {
    FilterConfig c;
    c.mode = m;
    EXPECT_TRUE(keep_mask(empty, c, &st).empty());
    EXPECT_EQ(st.kept, 0u);
    EXPECT_TRUE(filter_cloud(empty, c).empty());
  }
  sensors::PointCloud nans;
  nans.xyz.assign(100, Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN()));
  const auto mask = keep_mask(nans, geometric(), &st);
  ASSERT_EQ(mask.size(), 100u);
  for (auto m : mask) EXPECT_EQ(m, 0);
  EXPECT_EQ(st.non_finite, 100u);
  EXPECT_EQ(st.kept, 0u);
}

TEST(SemanticFilter, BadInputIsAnInputErrorNamingTheField) {
  sensors::PointCloud cloud = SceneBuilder::standard_scene(6);
  sensors::PointCloud no_labels = cloud;
  no_labels.label.clear();
  FilterConfig c;
  c.mode = FilterMode::kLabels;
  try {
    keep_mask(no_labels, c);
    FAIL() << "mode labels on an unlabelled cloud must throw";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("field 'label'"), std::string::npos) << e.what();
  }
  cloud.label[7] = 42;
  try {
    keep_mask(cloud, c);
    FAIL() << "label 42 must throw";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("point 7"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("42"), std::string::npos) << e.what();
  }
  FilterConfig bad = geometric();
  bad.geometric.voxel_size_m = 0.0;
  try {
    keep_mask(no_labels, bad);
    FAIL() << "voxel size 0 must throw";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("geometric.voxel_size_m"), std::string::npos) << e.what();
  }
  sensors::PointCloud inconsistent = no_labels;
  inconsistent.time_s.assign(3, 0.f);
  EXPECT_THROW(keep_mask(inconsistent, geometric()), std::invalid_argument);
  EXPECT_THROW(keep_mask(no_labels, Eigen::Vector3f::Zero(), geometric()), std::invalid_argument);
}

TEST(SemanticFilter, FilterCloudCarriesEveryField) {
  sensors::PointCloud cloud = SceneBuilder::standard_scene(7);
  cloud.time_s.resize(cloud.size());
  cloud.ring.resize(cloud.size());
  cloud.intensity.resize(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    cloud.time_s[i] = static_cast<float>(i);
    cloud.ring[i] = static_cast<std::uint16_t>(i % 128);
    cloud.intensity[i] = static_cast<float>(2 * i);
  }
  const auto mask = keep_mask(cloud, FilterConfig{});
  const sensors::PointCloud out = filter_cloud(cloud, FilterConfig{});
  out.check_consistent();
  std::size_t j = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (!mask[i]) continue;
    ASSERT_LT(j, out.size());
    EXPECT_EQ(out.time_s[j], cloud.time_s[i]);
    EXPECT_EQ(out.intensity[j], cloud.intensity[i]);
    EXPECT_EQ(out.label[j], cloud.label[i]);
    ++j;
  }
  EXPECT_EQ(j, out.size());
  EXPECT_THROW(apply_mask(cloud, std::vector<std::uint8_t>(3, 1)), std::invalid_argument);
}

TEST(SemanticFilter, GeometricResultDoesNotDependOnThreads) {
  sensors::PointCloud cloud = SceneBuilder::standard_scene(8);
  cloud.label.clear();
  const auto parallel = keep_mask(cloud, FilterConfig{});
  std::vector<std::uint8_t> serial;
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    serial = keep_mask(cloud, FilterConfig{});
  }
  EXPECT_EQ(parallel, serial);
}

}  // namespace
}  // namespace georeg::filter
