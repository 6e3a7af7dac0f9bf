#pragma once
// Transitional: the CLI's names for app/channel_folder.h and the demo's enhance call, until
// cmd_render.cpp and cmd_demo.cpp use src/app directly; then this header goes.
#include <string>

#include "app/channel_folder.h"
#include "cli/input.h"

namespace terrainfo::cli {

using app::CheckDrapedTexture;
using app::InputOfChannelFolder;
using app::ReadMeasureColumn;

// terrainfo enhance with every option at its default on a channel folder (the demo), its final
// line on stderr unless quiet; returns the exit code like the command.
int RunEnhanceOfChannel(const std::string& channel_dir, const std::string& out, bool quiet);

}  // namespace terrainfo::cli
