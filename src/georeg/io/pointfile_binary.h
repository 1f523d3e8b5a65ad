#pragma once
// Buffered, bounds-checked reading of binary/text point files from a stream.
// Every failure is a georeg::InputError naming the source and the byte offset.
#include <bit>
#include <cstdint>
#include <cstring>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "georeg/io/pointfile_table.h"

namespace georeg::io::detail {

/// Longest header line accepted by the text headers of PLY and PCD; a longer
/// one means the file is not a header at all (binary garbage without '\n').
inline constexpr std::size_t kMaxHeaderLine = 1 << 16;
/// Longest ASCII number token accepted by the PLY and PCD readers.
inline constexpr std::size_t kMaxToken = 512;
/// Bytes decoded or encoded per block of fixed-size binary records.
inline constexpr std::size_t kBlockBytes = std::size_t{1} << 20;

/// Whitespace-separated words of a header or data line.
std::vector<std::string> split_ws(const std::string& s);
/// Parses one ASCII value of type t (an optional leading '+' is accepted, as
/// strtod and PCL do); false when tok is not a valid t: bad syntax, trailing
/// characters, or outside the type's range (a finite float32 beyond FLT_MAX).
bool parse_ascii_scalar(const std::string& tok, ScalarType t, double& v);

class ByteReader {
 public:
  ByteReader(std::istream& in, std::string source, std::size_t buffer_size = std::size_t{1} << 16);

  const std::string& source() const { return source_; }
  /// Offset of the next unread byte from where the stream stood at construction.
  std::uint64_t offset() const { return base_ + pos_; }
  /// Total size of the stream (from the construction point) when it is seekable.
  std::optional<std::uint64_t> size() const { return size_; }
  /// Bytes left when the size is known.
  std::optional<std::uint64_t> remaining() const;

  /// n contiguous bytes (valid until the next call); throws InputError
  /// "unexpected end of file, expected <n> bytes of <what>" otherwise.
  const unsigned char* take(std::size_t n, const std::string& what);
  /// Copies n bytes into dst (any n; streams through the buffer).
  void read(void* dst, std::size_t n, const std::string& what);
  /// Skips n bytes; throws at end of file.
  void skip(std::uint64_t n, const std::string& what);
  /// Moves to an absolute offset (needs a seekable stream unless the target
  /// is ahead); throws when it lies beyond the end.
  void seek(std::uint64_t offset, const std::string& what);
  /// True when no byte is left.
  bool at_end();
  /// Next byte without consuming it, or -1 at the end.
  int peek();
  /// Reads a line up to '\n' (excluded, a trailing '\r' is removed). Returns
  /// false at end of file with nothing read. Throws when the line is longer than max_len.
  bool getline(std::string& line, std::size_t max_len, const std::string& what);

  /// Next whitespace-separated token (text bodies). Counts '\n' into `line`.
  /// Returns false at end of file. Throws when a token exceeds max_len.
  bool next_token(std::string& token, std::size_t max_len, std::size_t& line);

  [[noreturn]] void fail(std::uint64_t at, const std::string& message) const;

 private:
  bool fill(std::size_t n);  // ensures n bytes buffered; false at EOF

  std::istream& in_;
  std::string source_;
  std::vector<unsigned char> buf_;
  std::size_t pos_ = 0, end_ = 0;
  std::uint64_t base_ = 0;  // stream offset of buf_[0]
  std::optional<std::uint64_t> size_;
  std::streamoff start_ = 0;
  bool eof_ = false;
};

/// Reverses the bytes of one value in place.
inline void byteswap_inplace(unsigned char* p, std::size_t n) {
  for (std::size_t i = 0; i < n / 2; ++i) {
    const unsigned char t = p[i];
    p[i] = p[n - 1 - i];
    p[n - 1 - i] = t;
  }
}

/// Loads a T stored little-endian at p (unaligned).
template <class T>
T load_le(const unsigned char* p) {
  T v;
  if constexpr (std::endian::native == std::endian::little) {
    std::memcpy(&v, p, sizeof(T));
  } else {
    unsigned char b[sizeof(T)];
    std::memcpy(b, p, sizeof(T));
    byteswap_inplace(b, sizeof(T));
    std::memcpy(&v, b, sizeof(T));
  }
  return v;
}

/// Stores v little-endian at p (unaligned).
template <class T>
void store_le(unsigned char* p, T v) {
  std::memcpy(p, &v, sizeof(T));
  if constexpr (std::endian::native != std::endian::little) byteswap_inplace(p, sizeof(T));
}

/// Value of scalar type t stored at p in the given byte order, as double.
double load_scalar(const unsigned char* p, ScalarType t, bool little_endian);

/// Stores v at p as scalar type t in the given byte order (integers rounded
/// and clamped to the type's range, NaN → 0; floats beyond float range → ±inf).
void store_scalar(unsigned char* p, ScalarType t, double v, bool little_endian);

/// Number of bytes from the current position to the end of `in`, or nullopt
/// when the stream cannot seek. Leaves the position unchanged.
std::optional<std::uint64_t> stream_remaining(std::istream& in);

/// Shortest decimal text that reads back to exactly v (std::to_chars).
std::string format_double(double v);
std::string format_float(float v);

}  // namespace georeg::io::detail
