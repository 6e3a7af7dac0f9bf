#pragma once
// Command-line options shared by the commands that read a view set (channel, converge, views).
#include <CLI/CLI.hpp>

#include <string>

namespace terrainfo::cli {

// --resolution PIXELS|full: a side from 16 to 16384 px, or "full" (each photo's own size, stored
// as 0); anything else is a usage error naming the value. `what`: the help text.
void AddResolutionOption(CLI::App& cmd, int& resolution_px, const std::string& what);

}  // namespace terrainfo::cli
