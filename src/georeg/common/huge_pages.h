#pragma once
// Transparent huge pages for large, freshly allocated arrays.
//
// Loading a model cache fills several hundred MiB of new memory; with 4 KiB
// pages that is ~10^5 page faults, which on a virtual machine cost more than
// reading the file. Where the kernel runs THP in "madvise" mode (the Debian
// default), asking for huge pages before the memory is first touched cuts the
// faults ~10x. Purely a hint: a kernel without THP ignores it, results are the
// same either way.
#include <cstddef>
#include <vector>

namespace georeg {

/// Arrays smaller than this are left alone (a huge page is 2 MiB).
inline constexpr std::size_t kHugePageMinBytes = std::size_t{8} << 20;

/// Advises the kernel to back [data, data + bytes) with huge pages (no-op for
/// small ranges or when the hint is unsupported).
void advise_huge_pages(void* data, std::size_t bytes);

/// v.reserve(n) followed by the advice on the new, still untouched storage.
template <class T, class A>
void reserve_huge(std::vector<T, A>& v, std::size_t n) {
  if (n <= v.capacity()) return;
  std::vector<T, A> fresh;
  fresh.reserve(n);
  advise_huge_pages(fresh.data(), n * sizeof(T));
  for (auto& x : v) fresh.push_back(std::move(x));
  v.swap(fresh);
}

}  // namespace georeg
