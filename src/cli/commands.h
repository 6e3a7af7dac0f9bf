#pragma once
// One function per subcommand (CONVENTIONS.md: thin main). Each registers its options on the CLI11
// app and returns the action to run after parsing.
#include <CLI/CLI.hpp>

#include <functional>
#include <string>

#include "src/app/channel_job.h"
#include "src/channel/channel.h"
#include "src/cli/input_options.h"
#include "src/cli/view_options.h"  // AddResolutionOption
#include "viewsets/load_views.h"

namespace terrainfo::cli {

using Action = std::function<int()>;

// The channel job's options (app/channel_job.h), under the name the commands used.
using ChannelArgs = app::ChannelJobOptions;

void AddChannelCommand(CLI::App& app, Action& action);
// The options common to channel and demo (all but the input and --out).
void AddChannelOptions(CLI::App& cmd, ChannelArgs& args);
void AddDemoCommand(CLI::App& app, Action& action);
// terrainfo converge: the convergence study of area modes and resolutions (docs/cli.md).
void AddConvergeCommand(CLI::App& app, Action& action);
// terrainfo bestviews: N best views from a kept channel, coverage, survey planning
// (cmd_bestviews.cpp).
void AddBestviewsCommand(CLI::App& app, Action& action);
// terrainfo enhance: measures blended into textures, baked and exported (cmd_enhance.cpp,
// app/enhance.h).
void AddEnhanceCommand(CLI::App& app, Action& action);
// terrainfo render: offscreen renders with OSMesa, view-sphere images (cmd_render.cpp,
// docs/render.md).
void AddRenderCommand(CLI::App& app, Action& action);

// terrainfo report: the offline HTML report of a channel (and enhance, bestviews) run
// (cmd_report.cpp, app/report.h).
void AddReportCommand(CLI::App& app, Action& action);
// terrainfo tiles: an OGC 3D Tiles tileset with levels of detail and its viewer page
// (cmd_tiles.cpp, app/tiles.h, docs/tiles.md).
void AddTilesCommand(CLI::App& app, Action& action);

using app::MakeChannelOptions;
using app::StoreBudget;

// app::RunChannel with the job's notes and final line on stderr; returns the process exit code.
int RunChannelJob(const ChannelArgs& args);

// terrainfo views: a view set exported for checking (cmd_views.cpp, app/views.h).
void AddViewsCommand(CLI::App& app, Action& action);

}  // namespace terrainfo::cli
