// libFuzzer target: the YAML config loader (yaml-cpp + the describe()
// visitors) on arbitrary bytes, for a struct with every supported field type
// plus the real DatasetInfo and GeoConfig. Only georeg::InputError may escape.
// Whatever loads must dump, and the dump must load back to the same dump.
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

#include "georeg/common/error.h"
#include "georeg/geo/converter.h"
#include "georeg/io/config.h"
#include "georeg/io/dataset.h"

namespace fuzzcfg {
enum class Mode { kA, kB };
constexpr auto enum_entries(Mode) { return std::array{std::pair{Mode::kA, "a"}, std::pair{Mode::kB, "b"}}; }

struct Inner {
  std::vector<std::string> names;
  std::vector<int> ids;
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
};
template <class V>
void describe(V& v, Inner& c) {
  v.field("names", c.names, "strings");
  v.field("ids", c.ids, "ints");
  v.field("q", c.q, "quaternion");
}

struct All {
  bool b = false;
  int i = 0;
  unsigned u = 0;
  std::size_t z = 0;
  std::int8_t i8 = 0;
  float f = 0;
  double d = 0.5;
  std::string s;
  std::vector<double> vd;
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Mode m = Mode::kA;
  Inner inner;
  georeg::io::DatasetInfo dataset;
  georeg::geo::GeoConfig geo;
};
template <class V>
void describe(V& v, All& c) {
  v.field("b", c.b, "bool");
  v.field("i", c.i, "int").range(-1000, 1000);
  v.field("u", c.u, "unsigned");
  v.field("z", c.z, "size");
  v.field("i8", c.i8, "int8");
  v.field("f", c.f, "float");
  v.field("d", c.d, "double").range(0.0, 1.0);
  v.field("s", c.s, "string");
  v.field("vd", c.vd, "doubles");
  v.field("p", c.p, "vector");
  v.field("m", c.m, "enum");
  v.section("inner", c.inner, "nested");
  v.section("dataset", c.dataset, "dataset.yaml");
  v.section("geo", c.geo, "geo");
}
}  // namespace fuzzcfg

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  fuzzcfg::All cfg;
  try {
    georeg::io::load_config(georeg::io::parse_yaml(text, "fuzz.yaml"), cfg, "fuzz.yaml");
  } catch (const georeg::InputError&) {
    return 0;
  }
  const std::string dump = georeg::io::dump_config(cfg);
  fuzzcfg::All again;
  georeg::io::load_config(georeg::io::parse_yaml(dump, "dump.yaml"), again, "dump.yaml");
  if (georeg::io::dump_config(again) != dump) std::abort();
  return 0;
}
