#pragma once
// terrainfo bestviews as a library call: N best views with coverage-quality discarding from a
// channel kept by the channel job (docs/method.md §7, docs/bestviews.md), the chapter-5 selections,
// two view sets compared, and survey planning with candidate viewpoints. Writes bestviews.csv and
// its plots, assignment.ply, uncovered.ply, for a DEM coverage.tif, for photo sets
// footprints.geojson, the renders of the selected views and summary.json (compare: compare.csv and
// its plots).
#include <cstddef>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "src/app/input.h"
#include "src/app/job.h"
#include "src/channel/channel_file.h"
#include "src/select/best_views.h"

namespace terrainfo::app {

class BestviewsDistribution;

// (BestViewsOptions is the selection's, select/best_views.h.)
struct BestviewsOptions {
  std::string channel;               // a channel output folder with channel.tfc (or the file)
  std::vector<std::string> compare;  // or two such folders, A and B: both selections in one figure
  std::string score = "vq1";         // viewpoint score weighing the triangles: vq1, vq2 or vq3
  std::string criterion = "quality:0.5";  // when a triangle is covered: any or quality:T
  int max_views = 10;                     // views to select (at most)
  double coverage_target = 0.9;           // in (0, 1]: stop when reached
  std::string candidates;  // candidate viewpoints (a generated set or a pose file) to plan with
  bool chapter5 = false;   // also the greedy I1 and EI1 selections and the exploratory tours
  double tour_stop =
      -1;              // tours stop at this fraction of the first EI1; -1: 0.25 (I'2), 0.15 (I'3)
  int threads = 0;     // threads rendering the candidates and building the selection (0: all)
  InputOptions input;  // the terrain, when it is no longer where the channel file says
  bool quiet = false;  // for the front end's JobProgress
  std::string out;     // the output folder
  std::shared_ptr<BestviewsDistribution> distribution;  // null: selected in this process

  // The selection's options, checked (FieldError naming score, criterion, max_views or
  // coverage_target).
  BestViewsOptions Selection() const;
  // The options checked without reading anything: channel or compare (exactly one, compare with two
  // folders), the selection, tour_stop, out (FieldError naming the first wrong field).
  void Check() const;
};

struct BestviewsResult {
  std::string out;          // the output folder as given
  bool compared = false;    // a compare run (compare.csv), no selection of its own
  bool wrote = false;       // false on a process of a distribution other than its leader
  size_t selected = 0;      // views selected
  std::string stop_reason;  // why the selection stopped
  double coverage = 0;      // coverage of the selected views (the initial one when none)
  double seconds = 0;       // the whole job, commit included
  nlohmann::json summary;   // summary.json as written, its "outputs" list aside
};

// Runs the job and commits its output folder. Throws InputError (FieldError for an option) for bad
// input before any output exists, IoError when writing fails.
BestviewsResult RunBestviews(const BestviewsOptions& options, const JobProgress& progress);

// What the distributed selection returns: the triangle statistics over every row and the
// selection, the counts of the whole channel, and summary.json's "mpi" block.
struct DistributedSelection {
  ChannelTriangleStats stats;
  std::vector<double> importance;  // ScaledImportance(stats, score)
  BestViewsResult result;          // steps on every process; best_view, best_quality on the leader
  size_t views_in_channel = 0, nonzeros = 0;
  nlohmann::json mpi;
};

// The selection spread over several processes (docs/mpi.md) instead of made in this one. Every
// process runs the job and holds the rows of its own views; the leader alone creates the output
// folder, once the selection is made (a process failing in it leaves no output), and writes.
// An MPI build gives one under mpirun (app/bestviews_mpi.h).
class BestviewsDistribution {
 public:
  virtual ~BestviewsDistribution() = default;
  // Whether this job is spread over the processes: compare, chapter5 and candidates need the whole
  // channel in one process (an InputError when there are several).
  virtual bool Spreads(const BestviewsOptions& options) const = 0;
  // This process writes the outputs.
  virtual bool Leader() const = 0;
  // Collective: reads and verifies the channel file; returns its header and size without rows
  // (they stay with the processes).
  virtual ChannelFile Read(const std::string& path) = 0;
  // Collective: the statistics and the selection (once, after Read).
  virtual DistributedSelection Select(const BestViewsOptions& selection) = 0;
};

}  // namespace terrainfo::app
