#pragma once
// One function per subcommand (CONVENTIONS.md: thin main). Each registers its options on the CLI11
// app and returns the action to run after parsing.
#include <CLI/CLI.hpp>

#include <functional>
#include <string>

#include "app/channel_job.h"
#include "channel/channel.h"
#include "cli/input.h"
#include "cli/view_options.h"  // AddResolutionOption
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
// terrainfo enhance: measures blended into textures, baked and exported (cmd_enhance.cpp).
void AddEnhanceCommand(CLI::App& app, Action& action);
// terrainfo render: offscreen renders with OSMesa, view-sphere images (cmd_render.cpp,
// docs/render.md).
void AddRenderCommand(CLI::App& app, Action& action);

// terrainfo report: the offline HTML report of a channel (and enhance, bestviews) run
// (cmd_report.cpp, app/report.h).
void AddReportCommand(CLI::App& app, Action& action);
// Transitional, for cmd_demo.cpp until it calls app::RunReport: app::ReportOptions and whether to
// print the index's path.
struct ReportArgs {
  std::string channel;             // --channel DIR (terrainfo channel output)
  std::string enhance;             // --enhance DIR (optional)
  std::string bestviews;           // --bestviews DIR (optional)
  size_t max_triangles = 500'000;  // the viewer's triangle budget (larger meshes are decimated)
  std::string texture;       // --texture ORTHO: the orthophoto of a DEM input (else the runs' own)
  int obscurance_rays = 32;  // --obscurance-rays (0: no obscurance in the viewer)
  double obscurance_distance = 0.25;  // --obscurance-distance (fraction of the bounding radius)
  int threads = 0;
  bool quiet = false;
  bool print_path = true;  // print "terrainfo report: INDEX" (the demo prints it after its commit)
  std::string out;
};
// app::RunReport with its final lines; returns the process exit code.
int RunReport(const ReportArgs& args);

using app::MakeChannelOptions;
using app::StoreBudget;

// app::RunChannel with the job's notes and final line on stderr; returns the process exit code.
int RunChannelJob(const ChannelArgs& args);

// terrainfo views: a view set exported for checking (cmd_views.cpp, app/views.h).
void AddViewsCommand(CLI::App& app, Action& action);

// Transitional (channel_views_compat.cpp, forwarding to app/view_loading.h); no command uses them
// any more.
// args with resolution_px -1 replaced by 640 (generated sets) or 1024 (photo sets).
ChannelArgs WithDefaultResolution(const ChannelArgs& args);
// The view options of --views, --resolution, --distance, --image-size, checked.
ViewSourceOptions MakeViewSourceOptions(const ChannelArgs& args);
// The views of args.views in the mesh frame; dropped cameras and reader notes become warnings.
ViewSet LoadChannelViews(const ChannelArgs& args, const Mesh& mesh, const ViewSourceOptions& o);
// The longest image side among the cameras (for --resolution full).
int LongestSide(const std::vector<Camera>& cameras);

}  // namespace terrainfo::cli
