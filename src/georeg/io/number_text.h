#pragma once
// Numbers as text for the text formats (CSV, TUM): strict parsing (the whole
// field must be the number) and the shortest text that reads back bit-exactly.
#include <string>
#include <string_view>

namespace georeg::io {

/// Parses a decimal / scientific double; also "nan", "inf", "-inf" (any case).
/// Leading '+' allowed; no surrounding spaces. False when the text is not exactly one number.
bool parse_double_text(std::string_view text, double& out);
/// Parses a decimal integer (leading '+' allowed). False when not exactly one
/// integer or out of the range of long long.
bool parse_int_text(std::string_view text, long long& out);
/// Shortest text that parses back to exactly `v` ("nan", "inf", "-inf" for non-finite).
std::string format_shortest(double v);
/// A time stamp: "%.9f" (ns) when that reads back bit-exactly, else the
/// shortest exact fixed-point text. Never an exponent.
std::string format_time(double t);

}  // namespace georeg::io
