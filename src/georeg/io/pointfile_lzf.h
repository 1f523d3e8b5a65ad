#pragma once
// LZF (liblzf's format, used by PCD "binary_compressed"), written from the
// format description:
//   control byte c < 32:   literal run, the next c + 1 bytes are copied;
//   otherwise:             back reference, len = c >> 5 (7 means "add the next
//                          byte"), offset = ((c & 31) << 8 | next byte) + 1;
//                          copy len + 2 bytes from out_pos - offset (may overlap).
#include <cstddef>
#include <stdexcept>
#include <vector>

namespace georeg::io::detail {

/// Malformed LZF input; `offset` is the byte position in the compressed input.
class LzfError : public std::runtime_error {
 public:
  LzfError(std::size_t offset, const std::string& what) : std::runtime_error(what), offset(offset) {}
  std::size_t offset;
};

/// Largest output an LZF stream can produce per input byte (a 3-byte back
/// reference copies at most 264 bytes), used to refuse decompression bombs.
inline constexpr std::size_t kLzfMaxExpansion = 88;

/// Decompresses exactly `out_size` bytes; throws LzfError when the stream is
/// malformed (reference before the start, run past the input end) or its
/// output size differs from out_size.
std::vector<unsigned char> lzf_decompress(const unsigned char* in, std::size_t in_size, std::size_t out_size);

/// Compresses (greedy, 3-byte hash matches). Never fails; empty in → empty out.
std::vector<unsigned char> lzf_compress(const unsigned char* in, std::size_t in_size);

}  // namespace georeg::io::detail
