// Linked into every bench executable: the process runs with the allocator
// settings of the georeg CLI (apps/georeg/main.cpp), so that a bench measures
// what the tool does. Without them glibc returns every freed block above its
// mmap threshold to the kernel, and a solver that allocates its matrices anew
// in every iteration pays a page fault per 4 KiB page each time (the 1 h pose
// graph: 30.5 s without, 21 s with).
#include "georeg/common/huge_pages.h"

namespace {
const bool kBenchAllocatorSettings = (georeg::keep_freed_memory_for_reuse(), true);
}  // namespace
