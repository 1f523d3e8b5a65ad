#include "georeg/io/pointfile_binary.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <istream>
#include <limits>
#include <sstream>

#include "georeg/common/error.h"

namespace georeg::io::detail {

std::optional<std::uint64_t> stream_remaining(std::istream& in) {
  const std::streampos here = in.tellg();
  if (here == std::streampos(-1)) {
    in.clear();
    return std::nullopt;
  }
  in.seekg(0, std::ios::end);
  const std::streampos end = in.tellg();
  in.clear();
  in.seekg(here);
  if (end == std::streampos(-1) || end < here) return std::nullopt;
  return static_cast<std::uint64_t>(end - here);
}

ByteReader::ByteReader(std::istream& in, std::string source, std::size_t buffer_size)
    : in_(in), source_(std::move(source)), buf_(std::max<std::size_t>(buffer_size, 64)) {
  size_ = stream_remaining(in_);
  const std::streampos here = in_.tellg();
  start_ = here == std::streampos(-1) ? 0 : static_cast<std::streamoff>(here);
  in_.clear();
}

std::optional<std::uint64_t> ByteReader::remaining() const {
  if (!size_) return std::nullopt;
  return offset() >= *size_ ? 0 : *size_ - offset();
}

void ByteReader::fail(std::uint64_t at, const std::string& message) const {
  throw InputError(source_, InputError::byte(at), message);
}

bool ByteReader::fill(std::size_t n) {
  if (end_ - pos_ >= n) return true;
  if (pos_ > 0) {  // compact
    std::memmove(buf_.data(), buf_.data() + pos_, end_ - pos_);
    base_ += pos_;
    end_ -= pos_;
    pos_ = 0;
  }
  if (buf_.size() < n) buf_.resize(n);
  while (end_ < n && !eof_) {
    in_.read(reinterpret_cast<char*>(buf_.data() + end_), static_cast<std::streamsize>(buf_.size() - end_));
    const auto got = static_cast<std::size_t>(in_.gcount());
    end_ += got;
    if (got == 0 || !in_) eof_ = true;
  }
  return end_ >= n;
}

const unsigned char* ByteReader::take(std::size_t n, const std::string& what) {
  if (!fill(n)) {
    fail(offset(), "unexpected end of file: expected " + std::to_string(n) + " bytes of " + what + ", " +
                       std::to_string(end_ - pos_) + " left");
  }
  const unsigned char* p = buf_.data() + pos_;
  pos_ += n;
  return p;
}

void ByteReader::read(void* dst, std::size_t n, const std::string& what) {
  auto* out = static_cast<unsigned char*>(dst);
  const std::uint64_t start = offset();
  while (n > 0) {
    if (pos_ == end_ && !fill(1)) {
      fail(start, "unexpected end of file: expected " + std::to_string(n + (offset() - start)) + " bytes of " +
                      what + ", " + std::to_string(offset() - start) + " left");
    }
    const std::size_t k = std::min(n, end_ - pos_);
    std::memcpy(out, buf_.data() + pos_, k);
    pos_ += k;
    out += k;
    n -= k;
  }
}

void ByteReader::skip(std::uint64_t n, const std::string& what) {
  const std::uint64_t start = offset();
  if (size_ && (n > *size_ || start > *size_ - n)) {
    fail(start, "unexpected end of file: expected " + std::to_string(n) + " bytes of " + what + ", " +
                    std::to_string(*size_ - std::min(start, *size_)) + " left");
  }
  while (n > 0) {
    if (pos_ == end_ && !fill(1)) {
      fail(start, "unexpected end of file: expected " + std::to_string(n + (offset() - start)) + " bytes of " +
                      what + ", " + std::to_string(offset() - start) + " left");
    }
    const std::size_t k = static_cast<std::size_t>(std::min<std::uint64_t>(n, end_ - pos_));
    pos_ += k;
    n -= k;
  }
}

void ByteReader::seek(std::uint64_t target, const std::string& what) {
  if (size_ && target > *size_) {
    fail(target, what + " starts beyond the end of the file (" + std::to_string(*size_) + " bytes)");
  }
  if (target >= base_ && target <= base_ + end_) {
    pos_ = static_cast<std::size_t>(target - base_);
    return;
  }
  if (target > offset()) {
    skip(target - offset(), what);
    return;
  }
  if (!size_) fail(target, "cannot seek back to " + what + " in a non-seekable stream");
  in_.clear();
  in_.seekg(start_ + static_cast<std::streamoff>(target));
  if (!in_) fail(target, "cannot seek to " + what);
  base_ = target;
  pos_ = end_ = 0;
  eof_ = false;
}

bool ByteReader::at_end() { return !fill(1); }

int ByteReader::peek() { return fill(1) ? buf_[pos_] : -1; }

bool ByteReader::getline(std::string& line, std::size_t max_len, const std::string& what) {
  line.clear();
  const std::uint64_t start = offset();
  bool any = false;
  while (true) {
    if (pos_ == end_ && !fill(1)) break;
    any = true;
    const unsigned char* b = buf_.data() + pos_;
    const unsigned char* e = buf_.data() + end_;
    const unsigned char* nl = std::find(b, e, static_cast<unsigned char>('\n'));
    line.append(reinterpret_cast<const char*>(b), static_cast<std::size_t>(nl - b));
    pos_ += static_cast<std::size_t>(nl - b);
    if (line.size() > max_len) {
      fail(start, what + " longer than " + std::to_string(max_len) + " bytes (no line break): not a text header");
    }
    if (nl != e) {
      ++pos_;  // the '\n'
      break;
    }
  }
  if (!line.empty() && line.back() == '\r') line.pop_back();
  return any;
}

bool ByteReader::next_token(std::string& token, std::size_t max_len, std::size_t& line) {
  token.clear();
  // Skip whitespace.
  while (true) {
    if (pos_ == end_ && !fill(1)) return false;
    const unsigned char c = buf_[pos_];
    if (c == '\n') {
      ++line;
    } else if (!(c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v')) {
      break;
    }
    ++pos_;
  }
  const std::uint64_t start = offset();
  while (true) {
    if (pos_ == end_ && !fill(1)) break;
    const unsigned char c = buf_[pos_];
    if (c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v') break;
    token.push_back(static_cast<char>(c));
    ++pos_;
    if (token.size() > max_len) {
      throw InputError(source_, InputError::line(line),
                       "token longer than " + std::to_string(max_len) + " characters at byte " +
                           std::to_string(start) + ": expected a number");
    }
  }
  return true;
}

double load_scalar(const unsigned char* p, ScalarType t, bool little_endian) {
  unsigned char b[8];
  const std::size_t n = scalar_size(t);
  std::memcpy(b, p, n);
  if (little_endian != (std::endian::native == std::endian::little)) byteswap_inplace(b, n);
  auto as = [&b]<class T>(T) {
    T v;
    std::memcpy(&v, b, sizeof(T));
    return static_cast<double>(v);
  };
  switch (t) {
    case ScalarType::kInt8: return as(std::int8_t{});
    case ScalarType::kUInt8: return as(std::uint8_t{});
    case ScalarType::kInt16: return as(std::int16_t{});
    case ScalarType::kUInt16: return as(std::uint16_t{});
    case ScalarType::kInt32: return as(std::int32_t{});
    case ScalarType::kUInt32: return as(std::uint32_t{});
    case ScalarType::kInt64: return as(std::int64_t{});
    case ScalarType::kUInt64: return as(std::uint64_t{});
    case ScalarType::kFloat32: return as(float{});
    case ScalarType::kFloat64: return as(double{});
  }
  return 0.0;
}

std::string format_double(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, r.ptr);
}
std::string format_float(float v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, r.ptr);
}

std::vector<std::string> split_ws(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream is(s);
  std::string w;
  while (is >> w) out.push_back(w);
  return out;
}

namespace {

template <class T>
bool parse_int_token(const std::string& tok, T& out) {
  const auto [p, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), out);
  return ec == std::errc() && p == tok.data() + tok.size();
}

}  // namespace

bool parse_ascii_scalar(const std::string& tok, ScalarType t, double& v) {
  if (is_float(t)) {
    const char* b = tok.data();
    if (!tok.empty() && tok[0] == '+') ++b;  // from_chars rejects a leading '+'
    const auto [p, ec] = std::from_chars(b, tok.data() + tok.size(), v);
    if (ec != std::errc() || p != tok.data() + tok.size()) return false;
    if (t == ScalarType::kFloat32 && std::isfinite(v) && std::abs(v) > std::numeric_limits<float>::max()) return false;
    return true;
  }
  std::string s = tok;
  if (!s.empty() && s[0] == '+') s.erase(0, 1);
  if (is_signed(t)) {
    std::int64_t x;
    if (!parse_int_token(s, x)) return false;
    const std::size_t bits = 8 * scalar_size(t);
    if (bits < 64) {  // every int64 fits (and 1 << 63 would overflow)
      const std::int64_t lo = -(std::int64_t{1} << (bits - 1)), hi = (std::int64_t{1} << (bits - 1)) - 1;
      if (x < lo || x > hi) return false;
    }
    v = static_cast<double>(x);
  } else {
    std::uint64_t x;
    if (!parse_int_token(s, x)) return false;
    if (scalar_size(t) < 8 && x >> (8 * scalar_size(t))) return false;
    v = static_cast<double>(x);
  }
  return true;
}

}  // namespace georeg::io::detail
