#pragma once
// Process memory figures from /proc/self/status (Linux).
#include <fstream>
#include <string>

namespace terrainfo::bench {

// Value of a "Name:   123 kB" line of /proc/self/status, in bytes (0 if absent).
inline double StatusBytes(const std::string& name) {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(name + ":", 0) == 0) return std::stod(line.substr(name.size() + 1)) * 1024.0;
  }
  return 0;
}

// Resets the peak resident set size (VmHWM) to the current RSS (Linux ≥ 4.0).
inline void ResetPeakRss() {
  std::ofstream out("/proc/self/clear_refs");
  out << "5";
}

}  // namespace terrainfo::bench
