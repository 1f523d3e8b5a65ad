#include "georeg/io/number_text.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <system_error>

namespace georeg::io {

bool parse_double_text(std::string_view t, double& out) {
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);
  if (t.empty()) return false;
  const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), out);
  if (ec != std::errc() || ptr != t.data() + t.size()) return false;
  // from_chars also accepts "infinity" and "nan(chars)"; keep the plain spellings only.
  for (char c : t)
    if (std::isalpha(static_cast<unsigned char>(c)) && c != 'e' && c != 'E')
      return t.size() <= 4 && (std::isnan(out) || std::isinf(out));
  return true;
}

bool parse_int_text(std::string_view t, long long& out) {
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);
  if (t.empty()) return false;
  const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), out);
  return ec == std::errc() && ptr == t.data() + t.size();
}

std::string format_shortest(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  const auto [ptr, ec] = std::to_chars(buf, buf + sizeof(buf), v);
  return ec == std::errc() ? std::string(buf, ptr) : std::string();
}

std::string format_time(double t) {
  if (!std::isfinite(t)) return format_shortest(t);
  char buf[512];
  const int n = std::snprintf(buf, sizeof(buf), "%.9f", t);
  double back = 0.0;
  if (n > 0 && n < static_cast<int>(sizeof(buf)) && parse_double_text(std::string_view(buf, n), back) &&
      back == t)
    return std::string(buf, static_cast<std::size_t>(n));
  const auto [ptr, ec] = std::to_chars(buf, buf + sizeof(buf), t, std::chars_format::fixed);
  return ec == std::errc() ? std::string(buf, ptr) : format_shortest(t);
}

}  // namespace georeg::io
