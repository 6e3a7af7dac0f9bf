#pragma once
// The command-line options of a job's terrain input: --dem or --mesh and the mesh import flags.
#include <CLI/CLI.hpp>

#include "src/app/input.h"

namespace terrainfo::cli {

// Registers --dem, --mesh and the mesh options; --dem and --mesh exclude each other and the mesh
// options need --mesh (usage errors, exit 2).
void AddInputOptions(CLI::App& cmd, app::InputOptions& input);
// Call from the subcommand's callback: a usage error (exit 2) when neither --dem nor --mesh is
// given.
void RequireInput(const app::InputOptions& input);

}  // namespace terrainfo::cli
