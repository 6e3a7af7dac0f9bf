#pragma once
// Transitional: the CLI's names for app/input.h while the commands move to src/app.
#include "app/input.h"
#include "cli/input_options.h"

namespace terrainfo::cli {
using InputArgs = app::InputOptions;
using app::GuardOutput;
using app::JobInput;
using app::LoadInput;
using app::NamedInputs;
using app::RecordedInputs;
using app::ViewSpecPath;
}  // namespace terrainfo::cli
