// Test helper: a describe() visitor that records every config field (name
// with its section prefix, doc, address, whether the default lies in its
// declared range) so a module's test can check its config is fully documented.
#pragma once

#include <gtest/gtest.h>

#include <map>
#include <set>
#include <string>
#include <type_traits>

namespace georeg::testing {

struct RecordingVisitor {
  std::string prefix;
  std::map<std::string, std::string> docs;
  std::set<const void*> addresses;
  std::map<std::string, bool> in_range;

  struct Field {
    RecordingVisitor* v;
    std::string name;
    double value;
    bool numeric;
    Field& range(double lo, double hi) {
      v->in_range[name] = numeric && value >= lo && value <= hi;
      return *this;
    }
  };
  template <class T>
  Field field(const char* name, T& value, const char* doc) {
    EXPECT_TRUE(docs.emplace(prefix + name, doc).second) << "duplicate " << prefix + name;
    EXPECT_GT(std::string(doc).size(), 10u) << name;
    addresses.insert(&value);
    if constexpr (std::is_arithmetic_v<T>)
      return {this, prefix + name, static_cast<double>(value), true};
    else
      return {this, prefix + name, 0.0, false};
  }
  template <class S>
  void section(const char* name, S& sub, const char* doc) {
    EXPECT_GT(std::string(doc).size(), 5u);
    const std::string saved = prefix;
    prefix += std::string(name) + ".";
    describe(*this, sub);
    prefix = saved;
  }
};

}  // namespace georeg::testing
