#pragma once
// One function per subcommand (CONVENTIONS.md: thin main). Each registers its options on the CLI11
// app and returns the action to run after parsing.
#include <CLI/CLI.hpp>

#include <functional>
#include <string>

#include "channel/channel.h"
#include "cli/input.h"
#include "viewsets/load_views.h"

namespace terrainfo::cli {

using Action = std::function<int()>;

// Options shared by the channel and demo subcommands.
struct ChannelArgs {
  InputArgs input;  // --dem or --mesh (demo: the bundled DEM)
  std::string views = "hemisphere:642";
  int resolution_px = -1;  // -1: 640 (generated sets) or 1024 (photo sets); 0: photo size
  std::string image_size;  // --image-size WxH for Bundler poses without readable images
  std::string cull = "back";
  std::string area =
      "analytic";               // area mode: pixels, analytic, supersample:K (docs/convergence.md)
  std::string engine = "auto";  // auto, raster, embree, osmesa (docs/engines.md)
  double alpha = 0.6;
  double distance_factor = 3.0;
  double near_m = 1e-3;
  int threads = 0;
  long long store_mb = -1;  // sparse-store budget for pass 2 in MiB; -1 = a quarter of the RAM
  bool quiet = false;
  bool keep_channel = false;  // channel --keep-channel: also write channel.tfc (docs/bestviews.md)
  std::string
      polygonal_from;  // channel --polygonal-from DIR: I1-I3 of an earlier run (docs/cli.md)
  std::string
      texture;  // channel/enhance --texture ORTHO: orthophoto draped on a DEM (docs/enhance.md)
  std::string mpi_accumulate = "owners";  // channel --mpi-accumulate (MPI builds only, docs/mpi.md)
  std::string out;
};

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
// (cmd_report.cpp).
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
void AddReportCommand(CLI::App& app, Action& action);
// Writes the report; returns the process exit code (throws InputError/IoError like the others).
int RunReport(const ReportArgs& args);

// The sparse-store budget of --store-mb: -1 = a quarter of the physical memory, otherwise MiB
// (0 = always re-render); below -1 is an InputError.
size_t StoreBudget(long long store_mb);

// The channel options shared by channel and converge, checked (--store-mb, then --threads and
// --alpha: InputError naming the first wrong one).
ChannelOptions MakeChannelOptions(int threads, double alpha, bool quiet, long long store_mb);

// Runs the whole channel job and writes its outputs; returns the process exit code.
int RunChannelJob(const ChannelArgs& args);

// terrainfo views and the view loading channel shares (cmd_views.cpp).
void AddViewsCommand(CLI::App& app, Action& action);
// --resolution N or 'full' (stored as 0).
void AddResolutionOption(CLI::App& cmd, int& resolution_px, const std::string& what);
// args with resolution_px -1 replaced by 640 (generated sets) or 1024 (photo sets).
ChannelArgs WithDefaultResolution(const ChannelArgs& args);
// The view options of --views, --resolution, --distance, --image-size, checked.
ViewSourceOptions MakeViewSourceOptions(const ChannelArgs& args);
// The views of args.views in the mesh frame; dropped cameras and reader notes become warnings.
ViewSet LoadChannelViews(const ChannelArgs& args, const Mesh& mesh, const ViewSourceOptions& o);
// The longest image side among the cameras (for --resolution full).
int LongestSide(const std::vector<Camera>& cameras);

}  // namespace terrainfo::cli
