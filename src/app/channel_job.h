#pragma once
// terrainfo channel as a library call: a DEM or mesh and a view set in, the visibility channel's
// measures written to an output folder (docs/cli.md, docs/channel.md). Also what converge, enhance
// and bestviews take from it: the checked channel options and the store budget.
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "src/app/input.h"
#include "src/app/job.h"
#include "src/app/view_loading.h"
#include "src/channel/channel.h"
#include "src/channel/channel_file.h"
#include "src/channel/channel_runner.h"
#include "src/channel/rasterizer.h"
#include "src/core/output_dir.h"
#include "src/engines/engine_select.h"

namespace terrainfo::app {

struct ChannelCapture;

struct ChannelJobOptions {
  InputOptions input;
  std::string views = "hemisphere:642";  // generated set or [FORMAT:]FILE of camera poses
  int resolution_px = -1;  // -1: 640 (generated sets) or 1024 (photo sets); 0: each photo's size
  std::string image_size;  // Bundler poses without readable images: WIDTHxHEIGHT
  std::string cull = "back";
  std::string area = "analytic";  // pixels, analytic, supersample:K (docs/convergence.md)
  std::string engine = "auto";    // auto, raster, embree, osmesa (docs/engines.md)
  double alpha = 0.6;             // Tsallis entropic index
  double distance_factor = 3.0;   // generated sets: camera distance in bounding-sphere radii
  double near_m = 1e-3;
  int threads = 0;          // 0: every core
  long long store_mb = -1;  // sparse-store budget for pass 2 in MiB; -1 = a quarter of the RAM
  bool quiet = false;
  bool keep_channel = false;  // also write channel.tfc (docs/bestviews.md)
  // Measure the agreement on this mesh from a sample of views at 2x the resolution
  // (summary.json measured_agreement, docs/convergence.md); one process only.
  bool measure_agreement = true;
  std::string polygonal_from;             // an earlier run's folder whose I1-I3 are kept
  std::string texture;                    // orthophoto draped on a DEM (docs/enhance.md)
  std::string mpi_accumulate = "owners";  // distributed runs: owners, rows or sums (docs/mpi.md)
  std::string out;
  // Where the channel runs (ThisProcessChannelRunner); null: in this process. Across MPI ranks
  // every process runs the job and the leader alone speaks and writes; the output folder is then
  // created once every rank has finished both passes, so that a failing rank leaves nothing.
  std::shared_ptr<ChannelRunner> runner;
  // For tests: ChannelOptions::fault_hook of the computation (a failure injected at a view); for
  // in-process front ends, a per-view hook of pass 1 (progress, cancellation by throwing).
  std::function<void(int rank, size_t view)> fault_hook;
  // For in-process front ends (the Python module, python/): the terrain already read by
  // LoadInput(input) (null: read here; `input` still names it for the messages and channel.tfc's
  // metadata), and where the job leaves what it computed. With `capture` set `out` may be empty:
  // the channel is then computed and captured and nothing is written.
  std::shared_ptr<const JobInput> loaded_input;
  ChannelCapture* capture = nullptr;

  ViewLoadOptions ViewLoad() const { return {views, resolution_px, distance_factor, image_size}; }
};

// The runner of this process (channel/channel_runner.h): across the ranks of an MPI job when an MPI
// build was started by mpirun (accumulation: owners, rows or sums, else a FieldError of
// mpi_accumulate), else in this process. Chosen once, by the front end; collective under MPI.
std::shared_ptr<ChannelRunner> ThisProcessChannelRunner(const std::string& accumulation);
// Whether this build can distribute the channel at all (an MPI build).
bool CanDistribute();

struct ChannelJobResult {
  std::string out;          // the output folder as given ("" on an MPI rank other than 0)
  std::string input_path;   // the DEM or mesh
  std::string description;  // the input described (triangles, grid or format, frame)
  size_t views = 0;         // views in the set
  int resolution_px = 0;    // the resolution used
  std::string engine;       // the engine's name
  double mutual_information_bits = 0;
  size_t seen_triangles = 0, triangles = 0;
  double seconds = 0;
  nlohmann::json summary;  // what summary.json holds
  bool wrote = false;      // false on an MPI rank other than 0
};

// What a channel job computed, for in-process front ends (ChannelJobOptions::capture): the input,
// the views, the measures and summary.json's content (without "outputs" when nothing was
// written), and with `rows` set beforehand every pass-1 row and the header channel.tfc gets.
struct ChannelCapture {
  bool rows = false;  // in: also keep the channel's rows in `channel`
  // in: called once the views are loaded, before pass 1, with their number (e.g. for progress).
  std::function<void(size_t views)> on_views;
  std::shared_ptr<const JobInput> input;
  ViewSet views;
  bool photos = false;  // the views are camera poses (not a generated set)
  ChannelResult result;
  SparseChannel channel;     // rows = true: every view's row, in view order
  ChannelFileHeader header;  // rows = true: the header of the channel file of this run
  nlohmann::json summary;
};

// Runs the whole channel job and commits its output folder. Throws InputError (FieldError for an
// option) for bad input before any output exists, IoError when writing fails.
ChannelJobResult RunChannel(const ChannelJobOptions& options, const JobProgress& progress);

// The sparse-store budget: -1 = a quarter of the physical memory, else MiB (0 = always re-render);
// below -1 is a FieldError of store_mb.
size_t StoreBudget(long long store_mb);

// The channel options shared by channel and converge, checked (store_mb, then threads and alpha:
// FieldError naming the first wrong one).
ChannelOptions MakeChannelOptions(int threads, double alpha, bool quiet, long long store_mb);

// The render buffers of one worker for the largest view, checked against the memory budget before
// anything is drawn (docs/cli.md, "Limits"): one worker over the budget is an InputError naming the
// resolution; with threads 0 the worker count is lowered to what fits (a warning); explicit threads
// that do not fit are an InputError. Returns the threads to use.
int FitRenderThreads(const std::vector<Camera>& cameras, const AreaSpec& area, int requested,
                     int resolution);

}  // namespace terrainfo::app
