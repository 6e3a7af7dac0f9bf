#pragma once
// The memory budget that sizes read from files or options are checked against before anything is
// allocated (docs/cli.md, "Limits"): $TERRAINFO_MAX_MEMORY_MB if set, else three quarters of the
// machine's physical memory.
#include <cstddef>
#include <string>

namespace terrainfo {

size_t MemoryBudgetBytes();
// "12.8 GB", "640 MB": for messages.
std::string FormatBytes(double bytes);
// The budget stated for messages: "the memory budget of 18.0 GB (TERRAINFO_MAX_MEMORY_MB)".
std::string MemoryBudgetText();

}  // namespace terrainfo
