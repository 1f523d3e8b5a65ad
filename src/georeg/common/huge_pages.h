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

/// Allocator settings for a long-running process: glibc hands blocks above its
/// (dynamic, ≤ 32 MiB) mmap threshold back to the kernel on free and trims the
/// heap top beyond its trim threshold, so per-scan working arrays of a few MiB
/// come back as fresh pages every scan — ~10^3 page faults per scan, 11 % of
/// the odometry's CPU (`georeg odometry` on campus: 153 k → 35 k minor faults
/// per 100 scans). Raising both keeps freed memory for reuse; peak RSS is
/// unchanged, the resident size just no longer falls between stages.
/// Called once by the CLI's main(); a no-op where mallopt is unavailable.
inline constexpr std::size_t kMallocMmapThresholdBytes = std::size_t{256} << 20;  ///< larger blocks still use mmap
inline constexpr std::size_t kMallocTrimThresholdBytes = std::size_t{1} << 30;    ///< free heap kept before trimming
void keep_freed_memory_for_reuse();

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
