#pragma once
// terrainfo views as a library call: a view set (generated or read from a pose file) exported for
// checking in GIS and 3-D viewers (docs/cli.md, docs/viewsets.md). Writes cameras.json (world
// coordinates, the origin added back), frusta.ply and, with a terrain, footprints.geojson; with a
// terrain the photo cameras that cannot see it are dropped, by name.
#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>

#include "src/app/input.h"
#include "src/app/job.h"
#include "src/app/view_loading.h"

namespace terrainfo::app {

struct ViewsOptions {
  InputOptions input;  // the terrain (DEM or mesh): optional for pose files, needed for generated
                       // sets
  std::string views;   // sphere:N, hemisphere:N, cap:..., or [FORMAT:]FILE of camera poses
  int resolution_px = -1;  // generated sets: square side (-1: 640); photos keep their own size
  double distance_factor = 3.0;  // generated sets: camera distance in bounding-sphere radii
  std::string image_size;        // Bundler: WIDTHxHEIGHT when the listed images cannot be read
  bool quiet = false;            // for the front end's JobProgress
  std::string out;               // the output folder

  // How the views are read: photos at their own size (resolution 0), generated sets at
  // resolution_px.
  ViewLoadOptions ViewLoad() const;
  // The options checked without reading anything: the view options (FieldError naming the field),
  // out, and a terrain for a generated set (InputError naming both inputs).
  void Check() const;
};

struct ViewsResult {
  std::string out;          // the output folder (its destination)
  std::string format;       // the pose format read, or "generated"
  size_t views = 0;         // cameras exported
  size_t dropped = 0;       // photo cameras dropped (cannot see the terrain)
  bool footprints = false;  // footprints.geojson written (a terrain was given)
  nlohmann::json summary;   // summary.json as written, its "outputs" list aside
};

// Exports the view set and commits the output folder. Throws InputError (FieldError for an option)
// for bad input before any output exists, IoError when writing fails.
ViewsResult RunViews(const ViewsOptions& options, const JobProgress& progress);

}  // namespace terrainfo::app
