#include "georeg/io/pointfile_lzf.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <string>

namespace georeg::io::detail {

namespace {
constexpr std::size_t kMaxLiteral = 32;          // literal run length field: 5 bits, +1
constexpr std::size_t kMaxOffset = 1 << 13;      // 13-bit offset, +1
constexpr std::size_t kMaxMatch = 7 + 255 + 2;   // 3-bit length, 7 = extended by a byte, +2
constexpr std::size_t kMinMatch = 3;             // shorter matches do not pay off
constexpr int kHashBits = 14;
}  // namespace

std::vector<unsigned char> lzf_decompress(const unsigned char* in, std::size_t in_size, std::size_t out_size) {
  std::vector<unsigned char> out(out_size);
  std::size_t ip = 0, op = 0;
  while (ip < in_size) {
    const std::size_t token = ip;
    const unsigned c = in[ip++];
    if (c < 32) {
      const std::size_t len = c + 1;
      if (len > in_size - ip) {
        throw LzfError(token, "literal run of " + std::to_string(len) + " bytes runs past the end of the input");
      }
      if (len > out_size - op) {
        throw LzfError(token, "output longer than the declared " + std::to_string(out_size) + " bytes");
      }
      std::memcpy(out.data() + op, in + ip, len);
      ip += len;
      op += len;
      continue;
    }
    std::size_t len = c >> 5;
    if (len == 7) {
      if (ip >= in_size) throw LzfError(token, "back reference cut off by the end of the input");
      len += in[ip++];
    }
    if (ip >= in_size) throw LzfError(token, "back reference cut off by the end of the input");
    const std::size_t offset = ((static_cast<std::size_t>(c & 31) << 8) | in[ip++]) + 1;
    len += 2;
    if (offset > op) {
      throw LzfError(token, "back reference " + std::to_string(offset) + " bytes behind output position " +
                                std::to_string(op) + " (before the start)");
    }
    if (len > out_size - op) {
      throw LzfError(token, "output longer than the declared " + std::to_string(out_size) + " bytes");
    }
    // Byte by byte: source and destination may overlap (run-length style).
    for (std::size_t k = 0; k < len; ++k, ++op) out[op] = out[op - offset];
  }
  if (op != out_size) {
    throw LzfError(in_size, "stream ends after " + std::to_string(op) + " bytes of output, expected " +
                                std::to_string(out_size));
  }
  return out;
}

std::vector<unsigned char> lzf_compress(const unsigned char* in, std::size_t n) {
  std::vector<unsigned char> out;
  out.reserve(n + n / kMaxLiteral + 1);
  std::vector<std::size_t> table(std::size_t{1} << kHashBits, SIZE_MAX);  // last position of a 3-byte hash
  auto hash = [&](std::size_t p) {
    const std::uint32_t v = (std::uint32_t(in[p]) << 16) | (std::uint32_t(in[p + 1]) << 8) | in[p + 2];
    return (v * 2654435761u) >> (32 - kHashBits);
  };
  std::size_t lit_start = 0;  // first byte of the pending literal run
  auto flush_literals = [&](std::size_t end) {
    while (lit_start < end) {
      const std::size_t len = std::min(kMaxLiteral, end - lit_start);
      out.push_back(static_cast<unsigned char>(len - 1));
      out.insert(out.end(), in + lit_start, in + lit_start + len);
      lit_start += len;
    }
  };
  std::size_t p = 0;
  while (p + kMinMatch <= n) {
    const std::uint32_t h = hash(p);
    const std::size_t cand = table[h];
    table[h] = p;
    std::size_t len = 0;
    if (cand != SIZE_MAX && p - cand <= kMaxOffset) {
      const std::size_t limit = std::min(kMaxMatch, n - p);
      while (len < limit && in[cand + len] == in[p + len]) ++len;
    }
    if (len < kMinMatch) {
      ++p;
      continue;
    }
    flush_literals(p);
    const std::size_t off = p - cand - 1;
    const std::size_t l = len - 2;
    if (l < 7) {
      out.push_back(static_cast<unsigned char>((l << 5) | (off >> 8)));
    } else {
      out.push_back(static_cast<unsigned char>((7 << 5) | (off >> 8)));
      out.push_back(static_cast<unsigned char>(l - 7));
    }
    out.push_back(static_cast<unsigned char>(off & 0xff));
    for (std::size_t k = 1; k < len && p + k + kMinMatch <= n; ++k) table[hash(p + k)] = p + k;
    p += len;
    lit_start = p;
  }
  flush_literals(n);
  return out;
}

}  // namespace georeg::io::detail
