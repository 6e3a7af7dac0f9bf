#pragma once
// Transitional: the CLI's names for app/channel_folder.h. No command includes it any more; the
// lead deletes it.
#include "app/channel_folder.h"
#include "cli/input.h"

namespace terrainfo::cli {

using app::CheckDrapedTexture;
using app::InputOfChannelFolder;
using app::ReadMeasureColumn;

}  // namespace terrainfo::cli
