#pragma once
// YAML configuration for the `describe(V&, Config&)` convention.
//
// Every module's tunables live in a plain struct with a free function template
//
//   template <class V> void describe(V& v, FooConfig& c) {
//     v.field("radius_m", c.radius_m, "grid search radius R [m] ([P] III-C)").range(0.0, 100.0);
//     v.field("mode", c.mode, "...");              // enum, see enum_entries() below
//     v.section("sub", c.sub, "nested section");    // calls describe(v', c.sub)
//   }
//
// This header provides the visitors that read and write such structs as YAML:
//   load_config(node, cfg, source)   unknown key, wrong type, value out of range or
//                                    missing required key -> georeg::InputError
//                                    "<file>:line N: key 'a.b': <what was expected>"
//   load_config_file(path, cfg)
//   dump_config(cfg)                 complete YAML, each field preceded by its doc
//                                    as a comment, with the current values
//   apply_config_overrides(cfg, {"a.b=3"})  command-line style overrides
//
// Field types: bool, every integral type (int, unsigned, std::size_t, ...),
// float, double, std::string, std::vector<double|float|int|...|std::string>,
// Eigen::Vector3d ([x, y, z]), Eigen::Quaterniond ([qx, qy, qz, qw], TUM order;
// must have unit norm within 1e-3 and is normalized), enums, nested sections.
//
// Field modifiers (the visitor's field() returns an object offering them; any
// other visitor must do the same, they may be no-ops there):
//   .range(lo, hi)   value (each element of a vector) must lie in [lo, hi];
//                    checked when the key is present in the YAML
//   .required()      the key must be present (e.g. `crs` in dataset.yaml)
//
// Enums: declare, next to the enum and in its namespace (found by ADL, no
// include needed),
//   constexpr auto enum_entries(Mode) {
//     return std::array{std::pair{Mode::kA, "a"}, std::pair{Mode::kB, "b"}};
//   }
// YAML then holds the names; anything else is an error listing the names.
//
// Doubles are written in the shortest form that reads back bit-exactly, so a
// world-CRS origin survives dump -> load unchanged.
#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>
#include <cstddef>
#include <limits>
#include <set>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "georeg/common/error.h"

namespace georeg::io {

namespace config_detail {

template <class T>
struct is_vector : std::false_type {};
template <class T, class A>
struct is_vector<std::vector<T, A>> : std::true_type {};

template <class T>
struct element {
  using type = T;
};
template <class T, class A>
struct element<std::vector<T, A>> {
  using type = T;
};

template <class E>
concept HasEnumEntries = std::is_enum_v<E> && requires(E e) { enum_entries(e); };

// Non-template helpers (config.cpp).
/// "file:line N" style location of a node (yaml-cpp marks are 0-based).
std::string where(const YAML::Mark& mark);
std::string where_key(const YAML::Mark& mark, const std::string& key_path);
[[noreturn]] void fail(const std::string& source, const YAML::Mark& mark,
                       const std::string& key_path, const std::string& message);
/// Scalar text of a node, or an error when it is not a scalar.
std::string scalar_text(const YAML::Node& node, const std::string& source,
                        const std::string& key_path, const char* expected);
bool parse_bool(const YAML::Node& node, const std::string& source, const std::string& key_path);
long long parse_signed(const YAML::Node& node, const std::string& source,
                       const std::string& key_path, long long lo, long long hi, const char* type);
unsigned long long parse_unsigned(const YAML::Node& node, const std::string& source,
                                  const std::string& key_path, unsigned long long hi,
                                  const char* type);
double parse_double(const YAML::Node& node, const std::string& source, const std::string& key_path);
std::string parse_string(const YAML::Node& node, const std::string& source,
                         const std::string& key_path);
/// Shortest text that parses back to exactly `v` (".nan", ".inf", "-.inf" for non-finite).
std::string format_double(double v);
/// A YAML double-quoted scalar.
std::string quote(const std::string& s);
std::string format_range(double lo, double hi, bool integral = false);
template <class T>
std::string format_range_for(double lo, double hi) {
  return format_range(lo, hi, std::is_integral_v<typename element<T>::type>);
}

// ---- reading one value ----------------------------------------------------
template <class T>
void read_value(const YAML::Node& node, T& out, const std::string& source, const std::string& key);

template <class T>
void read_scalar(const YAML::Node& node, T& out, const std::string& source, const std::string& key) {
  if constexpr (std::is_same_v<T, bool>) {
    out = parse_bool(node, source, key);
  } else if constexpr (HasEnumEntries<T>) {
    const std::string text = scalar_text(node, source, key, "one of the names");
    std::string names;
    for (const auto& [value, name] : enum_entries(T{})) {
      if (text == name) {
        out = value;
        return;
      }
      if (!names.empty()) names += ", ";
      names += name;
    }
    fail(source, node.Mark(), key, std::string("expected one of ") + names + ", got '" + text + "'");
  } else if constexpr (std::is_enum_v<T>) {
    static_assert(HasEnumEntries<T>, "declare enum_entries(E) next to the enum (see config.h)");
  } else if constexpr (std::is_integral_v<T> && std::is_signed_v<T>) {
    out = static_cast<T>(parse_signed(node, source, key, std::numeric_limits<T>::min(),
                                      std::numeric_limits<T>::max(), "an integer"));
  } else if constexpr (std::is_integral_v<T>) {
    out = static_cast<T>(parse_unsigned(node, source, key, std::numeric_limits<T>::max(),
                                        "a non-negative integer"));
  } else if constexpr (std::is_floating_point_v<T>) {
    const double d = parse_double(node, source, key);
    if (std::isfinite(d) && std::abs(d) > static_cast<double>(std::numeric_limits<T>::max()))
      fail(source, node.Mark(), key, std::string("value ") + format_double(d) + " does not fit a float");
    out = static_cast<T>(d);
  } else if constexpr (std::is_same_v<T, std::string>) {
    out = parse_string(node, source, key);
  } else {
    static_assert(!sizeof(T*), "unsupported config field type");
  }
}

template <class T>
void read_value(const YAML::Node& node, T& out, const std::string& source, const std::string& key) {
  if constexpr (is_vector<T>::value) {
    if (!node.IsSequence())
      fail(source, node.Mark(), key, "expected a sequence [a, b, ...]");
    T values;
    values.resize(node.size());
    for (std::size_t i = 0; i < node.size(); ++i)
      read_scalar(node[i], values[i], source, key + "[" + std::to_string(i) + "]");
    out = std::move(values);
  } else if constexpr (std::is_same_v<T, Eigen::Vector3d>) {
    if (!node.IsSequence() || node.size() != 3)
      fail(source, node.Mark(), key, "expected a sequence of 3 numbers [x, y, z]");
    for (int i = 0; i < 3; ++i)
      out[i] = parse_double(node[i], source, key + "[" + std::to_string(i) + "]");
  } else if constexpr (std::is_same_v<T, Eigen::Quaterniond>) {
    if (!node.IsSequence() || node.size() != 4)
      fail(source, node.Mark(), key, "expected a quaternion [qx, qy, qz, qw]");
    double c[4];
    for (int i = 0; i < 4; ++i)
      c[i] = parse_double(node[i], source, key + "[" + std::to_string(i) + "]");
    Eigen::Quaterniond q(c[3], c[0], c[1], c[2]);
    const double n = q.norm();
    if (!std::isfinite(n) || std::abs(n - 1.0) > 1e-3)
      fail(source, node.Mark(), key,
           std::string("expected a unit quaternion [qx, qy, qz, qw], got norm ") + format_double(n));
    if (std::abs(n - 1.0) > 1e-12) q.normalize();  // keep a dumped unit quaternion bit-exact
    out = q;
  } else {
    read_scalar(node, out, source, key);
  }
}

// ---- writing one value ----------------------------------------------------
template <class T>
std::string format_scalar(const T& v) {
  if constexpr (std::is_same_v<T, bool>) {
    return v ? "true" : "false";
  } else if constexpr (HasEnumEntries<T>) {
    for (const auto& [value, name] : enum_entries(T{}))
      if (value == v) return name;
    return quote(std::string("<unnamed enum value ") + std::to_string(static_cast<long long>(v)) + ">");
  } else if constexpr (std::is_integral_v<T>) {
    return std::to_string(v);
  } else if constexpr (std::is_floating_point_v<T>) {
    return format_double(static_cast<double>(v));
  } else if constexpr (std::is_same_v<T, std::string>) {
    return quote(v);
  } else {
    static_assert(!sizeof(T*), "unsupported config field type");
  }
}

template <class T>
std::string format_value(const T& v) {
  if constexpr (is_vector<T>::value) {
    std::string s = "[";
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (i) s += ", ";
      s += format_scalar(v[i]);
    }
    return s + "]";
  } else if constexpr (std::is_same_v<T, Eigen::Vector3d>) {
    return std::string("[") + format_double(v.x()) + ", " + format_double(v.y()) + ", " + format_double(v.z()) + "]";
  } else if constexpr (std::is_same_v<T, Eigen::Quaterniond>) {
    return std::string("[") + format_double(v.x()) + ", " + format_double(v.y()) + ", " + format_double(v.z()) +
           std::string(", ") + format_double(v.w()) + "]";
  } else {
    return format_scalar(v);
  }
}

template <class T>
bool in_range(const T& v, double lo, double hi) {
  if constexpr (is_vector<T>::value) {
    for (const auto& e : v)
      if (!in_range(e, lo, hi)) return false;
    return true;
  } else if constexpr (std::is_same_v<T, Eigen::Vector3d>) {
    return in_range(v.x(), lo, hi) && in_range(v.y(), lo, hi) && in_range(v.z(), lo, hi);
  } else if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>) {
    const double d = static_cast<double>(v);
    return d >= lo && d <= hi;  // NaN is out of every range
  } else {
    static_assert(!sizeof(T*), "range() needs a numeric field");
  }
}

}  // namespace config_detail

/// Reads a YAML mapping into a described struct (see the header comment).
class YamlLoader {
 public:
  /// What field() returns: applies .range() / .required() to the value just read.
  template <class T>
  class Field {
   public:
    Field(const YamlLoader& l, T& v, std::string key, bool present, YAML::Mark mark)
        : loader_(l), value_(v), key_(std::move(key)), present_(present), mark_(mark) {}
    Field& range(double lo, double hi) {
      if (present_ && !config_detail::in_range(value_, lo, hi))
        config_detail::fail(loader_.source_, mark_, key_,
                            std::string("expected a value in ") + config_detail::format_range_for<T>(lo, hi) +
                                std::string(", got ") + config_detail::format_value(value_));
      return *this;
    }
    Field& required() {
      if (!present_)
        config_detail::fail(loader_.source_, loader_.node_.Mark(), key_,
                            std::string("missing required key '") + key_ + "'");
      return *this;
    }

   private:
    const YamlLoader& loader_;
    T& value_;
    std::string key_;
    bool present_;
    YAML::Mark mark_;
  };

  /// `node` must be a mapping or null (= all defaults). `prefix` is the key
  /// path of this mapping ("" at the top, "grid_search." below).
  YamlLoader(YAML::Node node, std::string source, std::string prefix = "");

  template <class T>
  Field<T> field(const char* key, T& value, const char* /*doc*/) {
    const std::string path = prefix_ + key;
    seen_.insert(key);
    const YAML::Node n = child(key);
    if (!n) return Field<T>(*this, value, path, false, node_.Mark());
    config_detail::read_value(n, value, source_, path);
    return Field<T>(*this, value, path, true, n.Mark());
  }

  template <class S>
  void section(const char* key, S& sub, const char* /*doc*/) {
    const std::string path = prefix_ + key;
    seen_.insert(key);
    const YAML::Node n = child(key);
    if (!n) return;
    if (!n.IsMap() && !n.IsNull())
      config_detail::fail(source_, n.Mark(), path, std::string("expected a mapping (section '") + path + "')");
    YamlLoader inner(n, source_, path + ".");
    describe(inner, sub);
    inner.finish();
  }

  /// Throws for the first key of this mapping that no field()/section() named.
  void finish() const;

 private:
  YAML::Node child(const char* key) const;
  YAML::Node node_;
  std::string source_, prefix_;
  std::set<std::string> seen_;
};

/// Writes a described struct as commented YAML.
class YamlDumper {
 public:
  template <class T>
  class Field {
   public:
    Field(YamlDumper& d, std::size_t line) : d_(d), line_(line) {}
    Field& range(double lo, double hi) {
      d_.lines_[line_].comment += std::string(" ") + config_detail::format_range_for<T>(lo, hi);
      return *this;
    }
    Field& required() {
      d_.lines_[line_].comment += " (required)";
      return *this;
    }

   private:
    YamlDumper& d_;
    std::size_t line_;
  };

  template <class T>
  Field<T> field(const char* key, T& value, const char* doc) {
    std::string comment = doc;
    if constexpr (config_detail::HasEnumEntries<T>) {
      std::string names;
      for (const auto& [v, name] : enum_entries(T{})) {
        if (!names.empty()) names += " | ";
        names += name;
      }
      comment += std::string(" {") + names + "}";
    }
    lines_.push_back({indent_, std::move(comment), std::string(key) + ": " + config_detail::format_value(value)});
    return Field<T>(*this, lines_.size() - 1);
  }

  template <class S>
  void section(const char* key, S& sub, const char* doc) {
    lines_.push_back({indent_, doc, std::string(key) + ":"});
    indent_ += 2;
    describe(*this, sub);
    indent_ -= 2;
  }

  std::string str() const;

 private:
  struct Line {
    int indent;
    std::string comment, text;
  };
  std::vector<Line> lines_;
  int indent_ = 0;
};

/// Reads `node` (a mapping, or null for all defaults) into `cfg`. Keys absent
/// from the YAML keep their current value. `source_name` names the file in errors.
template <class T>
void load_config(const YAML::Node& node, T& cfg, const std::string& source_name) {
  YamlLoader loader(node, source_name);
  describe(loader, cfg);
  loader.finish();
}

/// Parses YAML text (syntax errors -> InputError with the line).
YAML::Node parse_yaml(const std::string& text, const std::string& source_name);
/// Reads a YAML file (missing file, syntax errors -> InputError naming it).
YAML::Node read_yaml_file(const std::string& path);

template <class T>
void load_config_file(const std::string& path, T& cfg) {
  load_config(read_yaml_file(path), cfg, path);
}

/// Complete YAML of `cfg`: every field with its doc as a comment and its value.
template <class T>
std::string dump_config(const T& cfg) {
  T copy = cfg;
  YamlDumper dumper;
  describe(dumper, copy);
  return dumper.str();
}

/// Applies "key.path=value" overrides (value in YAML syntax, e.g.
/// "grid_search.radius_m=4", "origin=[1, 2, 3]"), with the same checks as a
/// file; errors name "override N".
YAML::Node overrides_to_yaml(const std::vector<std::string>& overrides);
template <class T>
void apply_config_overrides(T& cfg, const std::vector<std::string>& overrides) {
  if (overrides.empty()) return;
  load_config(overrides_to_yaml(overrides), cfg, "command-line override");
}

}  // namespace georeg::io
