#include "georeg/io/config.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <fstream>

namespace georeg::io {
namespace {

enum class Kernel { kHuber, kCauchy, kNone };
constexpr auto enum_entries(Kernel) {
  return std::array{std::pair{Kernel::kHuber, "huber"}, std::pair{Kernel::kCauchy, "cauchy"},
                    std::pair{Kernel::kNone, "none"}};
}

struct GridConfig {
  double radius_m = 8.0;
  double step_m = 2.0;
  int yaw_steps = 0;
};
template <class V>
void describe(V& v, GridConfig& c) {
  v.field("radius_m", c.radius_m, "grid search radius R [m] ([P] III-C)").range(0.0, 100.0);
  v.field("step_m", c.step_m, "grid step s [m]").range(0.01, 50.0);
  v.field("yaw_steps", c.yaw_steps, "yaw hypotheses (0 = magnetometer yaw only)").range(0, 360);
}

struct Inner {
  std::string name = "inner";
};
template <class V>
void describe(V& v, Inner& c) {
  v.field("name", c.name, "a name");
}

struct Middle {
  Inner inner;
  bool flag = false;
};
template <class V>
void describe(V& v, Middle& c) {
  v.section("inner", c.inner, "innermost");
  v.field("flag", c.flag, "a flag");
}

struct TestConfig {
  bool enabled = true;
  int count = 3;
  unsigned seed = 42;
  std::size_t big = 7;
  std::int8_t small = -2;
  float ratio = 0.25f;
  double weight = 0.5;
  std::string label = "default";
  std::vector<double> levels{0.25, 0.5, 1.0};
  std::vector<int> ids{1, 2};
  std::vector<std::string> names{"a", "b"};
  Eigen::Vector3d origin{0.0, 0.0, 0.0};
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  Kernel kernel = Kernel::kHuber;
  GridConfig grid_search;
  Middle middle;
};
template <class V>
void describe(V& v, TestConfig& c) {
  v.field("enabled", c.enabled, "switch");
  v.field("count", c.count, "a count").range(0, 100);
  v.field("seed", c.seed, "random seed");
  v.field("big", c.big, "size");
  v.field("small", c.small, "int8");
  v.field("ratio", c.ratio, "a float").range(0.0, 1.0);
  v.field("weight", c.weight, "w in c_p = w c_ray + (1 - w) c_hit ([P] III-D)\nsecond doc line")
      .range(0.0, 1.0);
  v.field("label", c.label, "free text");
  v.field("levels", c.levels, "surfel cell sizes [m]").range(0.01, 10.0);
  v.field("ids", c.ids, "ints");
  v.field("names", c.names, "strings");
  v.field("origin", c.origin, "map origin [x, y, z] [m]");
  v.field("q", c.q, "rotation [qx, qy, qz, qw]");
  v.field("kernel", c.kernel, "robust kernel");
  v.section("grid_search", c.grid_search, "grid search ([P] III-C)");
  v.section("middle", c.middle, "nesting");
}

struct RequiredConfig {
  std::string crs;
  int n = 0;
};
template <class V>
void describe(V& v, RequiredConfig& c) {
  v.field("crs", c.crs, "CRS").required();
  v.field("n", c.n, "n");
}

InputError load_error(const std::string& yaml) {
  TestConfig c;
  try {
    load_config(parse_yaml(yaml, "test.yaml"), c, "test.yaml");
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for:\n" << yaml;
  return InputError("", "", "");
}

TEST(Config, DumpLoadRoundTripIsExact) {
  TestConfig c;
  c.enabled = false;
  c.count = 17;
  c.seed = 4000000000u;
  c.big = 1ull << 40;
  c.small = -128;
  c.ratio = 0.1f;
  c.weight = 0.1 + 0.2;  // not representable in short decimal
  c.label = "quote \" backslash \\ newline\n tab\t colon: # hash ümlaut";
  c.levels = {0.1, 1.0 / 3.0, 2.0};
  c.ids = {-5, 0, 2147483647};
  c.names = {"", "x y", "[not a list]"};
  c.origin = {477269.50812345678, 5551009.5748, 112.345};
  c.q = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()));
  c.kernel = Kernel::kCauchy;
  c.grid_search.radius_m = 12.5;
  c.grid_search.yaw_steps = 36;
  c.middle.inner.name = "deep";
  c.middle.flag = true;

  const std::string yaml = dump_config(c);
  TestConfig r;
  load_config(parse_yaml(yaml, "dump"), r, "dump");
  EXPECT_EQ(r.enabled, c.enabled);
  EXPECT_EQ(r.count, c.count);
  EXPECT_EQ(r.seed, c.seed);
  EXPECT_EQ(r.big, c.big);
  EXPECT_EQ(r.small, c.small);
  EXPECT_EQ(r.ratio, c.ratio);
  EXPECT_EQ(r.weight, c.weight);  // bit-exact
  EXPECT_EQ(r.label, c.label);
  EXPECT_EQ(r.levels, c.levels);
  EXPECT_EQ(r.ids, c.ids);
  EXPECT_EQ(r.names, c.names);
  EXPECT_EQ(r.origin, c.origin);
  EXPECT_NEAR(r.q.angularDistance(c.q), 0.0, 1e-15);
  EXPECT_EQ(r.kernel, c.kernel);
  EXPECT_EQ(r.grid_search.radius_m, 12.5);
  EXPECT_EQ(r.grid_search.step_m, 2.0);
  EXPECT_EQ(r.grid_search.yaw_steps, 36);
  EXPECT_EQ(r.middle.inner.name, "deep");
  EXPECT_TRUE(r.middle.flag);
  // And the dump of what was read is the same text.
  EXPECT_EQ(dump_config(r), yaml);
}

TEST(Config, DumpHasDocCommentsAndValues) {
  const std::string yaml = dump_config(TestConfig{});
  EXPECT_NE(yaml.find("# grid search radius R [m] ([P] III-C) [0.0, 100.0]\n  radius_m: 8.0\n"),
            std::string::npos) << yaml;
  EXPECT_NE(yaml.find("# w in c_p = w c_ray + (1 - w) c_hit ([P] III-D)\n# second doc line [0.0, 1.0]\nweight: 0.5\n"),
            std::string::npos) << yaml;
  EXPECT_NE(yaml.find("# robust kernel {huber | cauchy | none}\nkernel: huber\n"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("# grid search ([P] III-C)\ngrid_search:\n"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("middle:\n  # innermost\n  inner:\n    # a name\n    name: \"inner\"\n"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("levels: [0.25, 0.5, 1.0]\n"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("q: [0.0, 0.0, 0.0, 1.0]\n"), std::string::npos) << yaml;
}

TEST(Config, PartialYamlKeepsDefaults) {
  TestConfig c;
  load_config(parse_yaml("count: 5\ngrid_search:\n  step_m: 4\n", "t"), c, "t");
  EXPECT_EQ(c.count, 5);
  EXPECT_EQ(c.grid_search.step_m, 4.0);
  EXPECT_EQ(c.grid_search.radius_m, 8.0);
  EXPECT_EQ(c.weight, 0.5);
  TestConfig d;
  load_config(parse_yaml("", "empty"), d, "empty");  // empty document = all defaults
  EXPECT_EQ(dump_config(d), dump_config(TestConfig{}));
}

TEST(Config, UnknownKeyNamesFileLineAndKeyPath) {
  const InputError e = load_error("count: 1\ngrid_search:\n  radius_m: 4\n  radius_mm: 3\n");
  EXPECT_EQ(e.source(), "test.yaml");
  EXPECT_EQ(e.where(), "line 4: key 'grid_search.radius_mm'");
  EXPECT_NE(e.message().find("unknown key"), std::string::npos) << e.what();
  EXPECT_NE(e.message().find("radius_m"), std::string::npos) << e.what();  // lists the known ones
  EXPECT_EQ(std::string(e.what()).rfind("test.yaml:line 4: key 'grid_search.radius_mm': unknown key", 0), 0u)
      << e.what();

  const InputError top = load_error("weigth: 0.3\n");
  EXPECT_EQ(top.where(), "line 1: key 'weigth'");
  const InputError deep = load_error("middle:\n  inner:\n    nam: x\n");
  EXPECT_EQ(deep.where(), "line 3: key 'middle.inner.nam'");
}

TEST(Config, TypeErrors) {
  struct Bad {
    const char* yaml;
    const char* where;
    const char* message;
  };
  const Bad cases[] = {
      {"weight: abc\n", "line 1: key 'weight'", "expected a number, got 'abc'"},
      {"weight: nanx\n", "line 1: key 'weight'", "expected a number"},
      {"weight: infinity\n", "line 1: key 'weight'", "expected a number"},
      {"weight: 1e999\n", "line 1: key 'weight'", "out of the range of a double"},
      {"count: 1.5\n", "line 1: key 'count'", "expected an integer, got '1.5'"},
      {"count: 99999999999\n", "line 1: key 'count'", "out of range"},
      {"seed: -1\n", "line 1: key 'seed'", "expected a non-negative integer, got '-1'"},
      {"small: 200\n", "line 1: key 'small'", "out of range [-128, 127]"},
      {"enabled: maybe\n", "line 1: key 'enabled'", "expected true or false, got 'maybe'"},
      {"enabled: [true]\n", "line 1: key 'enabled'", "got a sequence"},
      {"label: {a: 1}\n", "line 1: key 'label'", "got a mapping"},
      {"levels: 0.5\n", "line 1: key 'levels'", "expected a sequence"},
      {"levels: [0.5, x]\n", "line 1: key 'levels[1]'", "expected a number, got 'x'"},
      {"ids: [1, 2.5]\n", "line 1: key 'ids[1]'", "expected an integer"},
      {"origin: [1, 2]\n", "line 1: key 'origin'", "3 numbers"},
      {"q: [0, 0, 0, 2]\n", "line 1: key 'q'", "unit quaternion"},
      {"kernel: tukey\n", "line 1: key 'kernel'", "expected one of huber, cauchy, none, got 'tukey'"},
      {"grid_search: 5\n", "line 1: key 'grid_search'", "expected a mapping"},
      {"\n\ngrid_search:\n  radius_m: 200\n", "line 4: key 'grid_search.radius_m'",
       "expected a value in [0.0, 100.0], got 200.0"},
      {"weight: -0.1\n", "line 1: key 'weight'", "expected a value in [0.0, 1.0]"},
      {"weight: .nan\n", "line 1: key 'weight'", "expected a value in [0.0, 1.0], got .nan"},
      {"levels: [0.5, 20]\n", "line 1: key 'levels'", "expected a value in [0.01, 10.0]"},
      {"count: 1\ncount: 2\n", "line 2: key 'count'", "duplicate key"},
  };
  for (const Bad& b : cases) {
    SCOPED_TRACE(b.yaml);
    const InputError e = load_error(b.yaml);
    EXPECT_EQ(e.source(), "test.yaml");
    EXPECT_EQ(e.where(), b.where) << e.what();
    EXPECT_NE(e.message().find(b.message), std::string::npos) << e.what();
  }
}

TEST(Config, NonMappingDocumentIsAnError) {
  const InputError e = load_error("- 1\n- 2\n");
  EXPECT_NE(e.message().find("expected a mapping"), std::string::npos) << e.what();
}

TEST(Config, RequiredKey) {
  RequiredConfig c;
  try {
    load_config(parse_yaml("n: 3\n", "dataset.yaml"), c, "dataset.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("missing required key 'crs'"), std::string::npos) << e.what();
    EXPECT_EQ(e.source(), "dataset.yaml");
  }
  load_config(parse_yaml("crs: EPSG:25832\n", "dataset.yaml"), c, "dataset.yaml");
  EXPECT_EQ(c.crs, "EPSG:25832");
  EXPECT_NE(dump_config(c).find("# CRS (required)\ncrs: \"EPSG:25832\""), std::string::npos);
}

TEST(Config, FileErrors) {
  TestConfig c;
  try {
    load_config_file("/nonexistent/georeg.yaml", c);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), "/nonexistent/georeg.yaml");
  }
  const std::string path = std::string(GEOREG_BINARY_DIR) + "/config_test_syntax.yaml";
  {
    std::ofstream out(path);
    out << "count: 1\nlevels: [1, 2\nweight: 0.5\n";
  }
  try {
    load_config_file(path, c);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), path);
    EXPECT_EQ(e.where().rfind("line ", 0), 0u) << e.what();
    EXPECT_NE(e.message().find("YAML syntax error"), std::string::npos) << e.what();
  }
  {
    std::ofstream out(path);
    out << dump_config(TestConfig{});
  }
  TestConfig d;
  d.count = 99;
  load_config_file(path, d);
  EXPECT_EQ(d.count, 3);
}

TEST(Config, CommandLineOverrides) {
  TestConfig c;
  apply_config_overrides(c, {"grid_search.radius_m=4", "origin=[1, 2, 3.5]", "middle.inner.name=x y",
                             "grid_search.step_m=1", "kernel=none"});
  EXPECT_EQ(c.grid_search.radius_m, 4.0);
  EXPECT_EQ(c.grid_search.step_m, 1.0);
  EXPECT_EQ(c.origin, Eigen::Vector3d(1, 2, 3.5));
  EXPECT_EQ(c.middle.inner.name, "x y");
  EXPECT_EQ(c.kernel, Kernel::kNone);
  EXPECT_THROW(apply_config_overrides(c, {"grid_search.radius=4"}), InputError);
  EXPECT_THROW(apply_config_overrides(c, {"novalue"}), InputError);
  EXPECT_THROW(apply_config_overrides(c, {"count=1", "count.x=2"}), InputError);
  EXPECT_THROW(apply_config_overrides(c, {"grid_search..radius_m=1"}), InputError);
  try {
    apply_config_overrides(c, {"weight=2"});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("key 'weight'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace georeg::io
