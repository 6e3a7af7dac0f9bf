#include "src/core/memory_budget.h"

#include <sys/mman.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>

namespace terrainfo {

size_t MemoryBudgetBytes() {
  if (const char* env = std::getenv("TERRAINFO_MAX_MEMORY_MB")) {
    char* end = nullptr;
    const double mb = std::strtod(env, &end);
    if (end != env && *end == '\0' && mb > 0) return static_cast<size_t>(mb * 1024.0 * 1024.0);
  }
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGESIZE);
  if (pages <= 0 || page <= 0) return size_t{8} << 30;
  return static_cast<size_t>(static_cast<double>(pages) * static_cast<double>(page) * 0.75);
}

std::string FormatBytes(double bytes) {
  char s[32];
  if (bytes >= 1e9) {
    std::snprintf(s, sizeof s, "%.1f GB", bytes / 1e9);
  } else {
    std::snprintf(s, sizeof s, "%.0f MB", bytes / 1e6);
  }
  return s;
}

std::string MemoryBudgetText() {
  const char* env = std::getenv("TERRAINFO_MAX_MEMORY_MB");
  return "the memory budget of " + FormatBytes(static_cast<double>(MemoryBudgetBytes())) +
         (env && *env ? " (TERRAINFO_MAX_MEMORY_MB)"
                      : " (three quarters of the RAM; TERRAINFO_MAX_MEMORY_MB sets it)");
}

void AdviseHugePages(const void* p, size_t bytes) {
  constexpr uintptr_t kHuge = uintptr_t{2} << 20;
  const uintptr_t begin = (reinterpret_cast<uintptr_t>(p) + kHuge - 1) & ~(kHuge - 1);
  const uintptr_t end = (reinterpret_cast<uintptr_t>(p) + bytes) & ~(kHuge - 1);
  if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
}

}  // namespace terrainfo
