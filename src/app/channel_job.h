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

#include "app/input.h"
#include "app/job.h"
#include "app/view_loading.h"
#include "channel/channel.h"
#include "channel/rasterizer.h"
#include "core/output_dir.h"
#include "engines/engine_select.h"

namespace terrainfo::app {

class ChannelDistribution;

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
  bool keep_channel = false;              // also write channel.tfc (docs/bestviews.md)
  std::string polygonal_from;             // an earlier run's folder whose I1-I3 are kept
  std::string texture;                    // orthophoto draped on a DEM (docs/enhance.md)
  std::string mpi_accumulate = "owners";  // distributed runs: owners, rows or sums (docs/mpi.md)
  std::string out;
  std::shared_ptr<ChannelDistribution> distribution;  // null: computed in this process

  ViewLoadOptions ViewLoad() const { return {views, resolution_px, distance_factor, image_size}; }
};

struct KeptChannel;

// The channel computed across processes (docs/mpi.md) instead of in this one. Every process runs
// the job; the leader (rank 0) alone speaks and writes. ThisProcessDistribution() gives the
// distribution the program was started in: none (null) unless this is an MPI build under mpirun.
class ChannelDistribution {
 public:
  virtual ~ChannelDistribution() = default;
  // This process prints and writes the outputs.
  virtual bool Leader() const = 0;
  // Before the computation, on every process: checks the accumulation (mpi_accumulate) and shares
  // an automatic store budget among the processes of a node.
  virtual void Prepare(const ChannelJobOptions& options, ChannelOptions& channel) = 0;
  // The channel across the processes. The leader creates `out` only once every process has
  // finished both passes (a failing process leaves no output) and calls on_created with it (the job
  // names its files); with keep_channel it then writes
  // channel.tfc from the rows the processes send in view order. Fills summary.json's "mpi" block.
  virtual ChannelResult Compute(const ChannelJobOptions& options,
                                const std::vector<Camera>& cameras, const Mesh& mesh,
                                const VisibilityEngine& engine, const ChannelOptions& channel,
                                const std::string& metadata_json,
                                const std::function<void(OutputDir&)>& on_created,
                                std::optional<OutputDir>& out, KeptChannel& kept,
                                nlohmann::json& mpi_json) = 0;
  // Threads for writing the outputs on the leader: its own, plus the cores of the node's other
  // processes, done by then (the leader is bound to them).
  virtual int WriteThreads(int run_threads) = 0;
};

// The distribution of this process: null unless an MPI build runs under mpirun with more than one
// rank (src/app/distribution_mpi.cpp; src/app/distribution_none.cpp otherwise).
std::shared_ptr<ChannelDistribution> ThisProcessDistribution();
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
