#pragma once
// The memory budget that sizes read from files or options are checked against before anything is
// allocated (docs/cli.md, "Limits"): $TERRAINFO_MAX_MEMORY_MB if set, else three quarters of the
// machine's physical memory.
#include <algorithm>
#include <cstddef>
#include <string>
#include <vector>

#include "src/core/stop.h"

namespace terrainfo {

size_t MemoryBudgetBytes();
// "12.8 GB", "640 MB": for messages.
std::string FormatBytes(double bytes);
// The budget stated for messages: "the memory budget of 18.0 GB (TERRAINFO_MAX_MEMORY_MB)".
std::string MemoryBudgetText();

// Asks the kernel to back the whole 2 MiB pages inside [p, p + bytes) with transparent huge pages
// (madvise MADV_HUGEPAGE; nothing where the kernel does not offer them). For large arrays filled at
// once: they then fault in 2 MiB at a time instead of 4 KiB, which on a virtual machine is most of
// the cost of filling them.
void AdviseHugePages(const void* p, size_t bytes);

// v.resize(n), the new storage advised as above before it is first touched. Filled 64 MiB at a
// time with a stop check between (core/stop.h): filling gigabytes takes seconds.
template <class T>
void ResizeOnHugePages(std::vector<T>& v, size_t n) {
  v.reserve(n);
  AdviseHugePages(v.data(), n * sizeof(T));
  const size_t step = std::max<size_t>(1, (size_t{64} << 20) / sizeof(T));
  while (v.size() + step < n) {
    v.resize(v.size() + step);
    CheckStop();
  }
  v.resize(n);
}

}  // namespace terrainfo
