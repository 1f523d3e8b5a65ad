#pragma once
// Errors that name the input, where in it, and what was expected.
#include <cstdint>
#include <stdexcept>
#include <string>

namespace georeg {

/// Thrown for bad input. what() reads "<source>:<where>: <message>", e.g.
/// "scans.csv:line 12: expected 2 columns (index, stamp), got 1".
class InputError : public std::runtime_error {
 public:
  InputError(std::string source, std::string where, std::string message)
      : std::runtime_error(format(source, where, message)),
        source_(std::move(source)),
        where_(std::move(where)),
        message_(std::move(message)) {}

  const std::string& source() const { return source_; }
  const std::string& where() const { return where_; }
  const std::string& message() const { return message_; }

  static std::string line(std::size_t n) { return "line " + std::to_string(n); }
  static std::string byte(std::uint64_t offset) { return "byte " + std::to_string(offset); }
  static std::string field(const std::string& name) { return "field '" + name + "'"; }

 private:
  static std::string format(const std::string& s, const std::string& w, const std::string& m) {
    std::string out = s;
    if (!w.empty()) out += ":" + w;
    return out + ": " + m;
  }
  std::string source_, where_, message_;
};

}  // namespace georeg
