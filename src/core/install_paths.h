#pragma once
// Where the running binary finds the files it needs at run time (docs/install.md).
//
// Installed or in the build tree, the layout is the same: the binary in PREFIX/bin, its data in
// PREFIX/share/terrainfo (web/ for the report's viewer and libraries, samples/ for the demo). The
// binary finds PREFIX from its own location (/proc/self/exe), so a prefix moved or copied as a
// whole keeps working; no source or build path is compiled in.
#include <filesystem>

namespace terrainfo {

// The absolute path of the running executable (resolved through symlinks).
std::filesystem::path ExecutablePath();

// PREFIX/share/terrainfo for the running binary; $TERRAINFO_SHARE overrides it.
std::filesystem::path ShareDir();

// ShareDir()/samples, or $TERRAINFO_SAMPLES.
std::filesystem::path SamplesDir();

// ShareDir()/web, or $TERRAINFO_REPORT_WEB.
std::filesystem::path ReportWebDir();

}  // namespace terrainfo
