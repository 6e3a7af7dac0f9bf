#pragma once
// terrainfo report as a library call (docs/report.md): an offline HTML report of a channel run
// (and optionally of enhance and bestviews runs) with a WebGL viewer, written to a folder.
#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>

#include "src/app/job.h"

namespace terrainfo::app {

struct ReportOptions {
  std::string channel;             // folder written by terrainfo channel (required)
  std::string enhance;             // folder written by terrainfo enhance ("" none)
  std::string bestviews;           // folder written by terrainfo bestviews ("" none)
  size_t max_triangles = 500'000;  // the viewer's triangle budget, 100 to 100000000 (larger
                                   // meshes are decimated)
  std::string texture;       // a DEM input's orthophoto shown as its texture ("": the runs' own)
  int obscurance_rays = 32;  // obscurance in the viewer: rays per triangle (0: none)
  double obscurance_distance = 0.25;  // d_max as a fraction of the bounding radius
  int threads = 0;                    // worker threads for the obscurances (0 = every core)
  bool quiet = false;                 // the front end's, for the JobProgress it passes
  std::string out;                    // the report folder (created; written only on success)

  // FieldError naming the first wrong field (channel, out, max_triangles).
  void Check() const;
};

struct ReportResult {
  std::string out;              // the report folder as given
  std::string index;            // its index.html (absolute, as recorded)
  size_t triangles = 0;         // of the channel's model
  size_t viewer_triangles = 0;  // in the viewer
  bool decimated = false;       // by vertex clustering, over max_triangles
  bool libraries = false;       // the viewer's vendored libraries were found and copied
  double seconds = 0;
  nlohmann::json report;  // what report.json holds
};

// Writes the report and commits its folder. Throws InputError (FieldError for an option) for bad
// input before any output exists, IoError when writing fails.
ReportResult RunReport(const ReportOptions& options, const JobProgress& progress);

}  // namespace terrainfo::app
