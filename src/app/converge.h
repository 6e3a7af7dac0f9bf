#pragma once
// terrainfo converge as a library call: how close the polygonal information of each area mode and
// resolution is to a converged reference (pixel counting at the finest resolution), and what it
// costs (docs/convergence.md, docs/cli.md). Writes converge.csv, converge.svg and summary.json.
#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "src/app/input.h"
#include "src/app/job.h"

namespace terrainfo::app {

struct ConvergeOptions {
  InputOptions input;  // the DEM or mesh
  std::string views;   // generated set, or [FORMAT:]FILE of poses (each resolution its long side)
  std::string resolutions = "320,640,1280,2560";  // comma-separated image sides, each once
  std::string area = "pixels,analytic";           // comma-separated area modes, each once
  std::string reference = "pixels";  // area mode of the reference run at the finest resolution
  std::string cull = "back";
  std::string engine = "auto";  // visibility engine of every run (docs/engines.md)
  double alpha = 0.6;           // Tsallis entropic index
  double distance_factor = 3.0;
  double near_m = 1e-3;
  int threads = 0;          // 0: every core
  long long store_mb = -1;  // sparse-store budget for pass 2 in MiB; -1 = a quarter of the RAM
  bool quiet = false;       // for the front end's JobProgress
  std::string out;          // the output folder

  // The options checked without reading anything, as the job checks them before it loads its
  // input: resolutions, area, cull, near_m, distance_factor, store_mb, threads, alpha, out
  // (FieldError naming the first wrong one). The reference and engine are checked once the views
  // are known, with the input.
  void Check() const;
};

// One (area mode, resolution) run compared with the reference: a row of converge.csv.
struct ConvergeRow {
  std::string area;
  int resolution = 0;
  double ms_per_view = 0;
  double pixels_per_visible_triangle = 0;
  double mutual_information_bits = 0;
  size_t seen_triangles = 0;
  size_t views = 0;                         // views used (a_t(v) > 0)
  std::array<double, 3> spearman{}, mad{};  // scaled I1, I2, I3 against the reference
  double seconds_pass1 = 0, seconds_pass2 = 0;
  bool second_pass_from_store = false;
};

struct ConvergeResult {
  std::string out;                // the output folder (its destination)
  std::vector<ConvergeRow> rows;  // as converge.csv holds them
  ConvergeRow reference;          // the reference run
  std::vector<int> resolutions;   // ascending
  size_t runs = 0;                // channel computations made
  std::string view_spec;          // the view set (at the finest resolution)
  size_t views_in_set = 0;
  double seconds = 0;  // the whole job, commit included
};

// Runs the study and commits its output folder. Throws InputError (FieldError for an option) for
// bad input before any output exists, IoError when writing fails.
ConvergeResult RunConverge(const ConvergeOptions& options, const JobProgress& progress);

}  // namespace terrainfo::app
