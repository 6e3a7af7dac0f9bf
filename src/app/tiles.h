#pragma once
// terrainfo tiles as a library call (docs/tiles.md): an OGC 3D Tiles 1.1 tileset with levels of
// detail of an enhanced model (an enhance output folder, or the enhance job run first), with the
// measures I1, I2, I3 as vertex attributes and a viewer page (index.html) beside it.
#include <nlohmann/json.hpp>
#include <string>

#include "src/app/enhance.h"
#include "src/app/job.h"
#include "src/tiles/tileset.h"

namespace terrainfo::app {

struct TilesOptions {
  // The output folder of an earlier terrainfo enhance run: its enhanced textures, and the
  // measures of the channel run it blended. Empty: the input of `enhance` (a DEM or a mesh).
  std::string enhanced;
  // Without `enhanced`: the enhance job's options (input, view set, texture, measure, mode, ...;
  // its out is this job's). With a view set the enhance job runs first, into out/enhanced; without
  // one (views empty) the model is tiled with its own textures (or the orthophoto) and no measures.
  EnhanceOptions enhance;
  tiles::TilesetOptions tileset;  // leaf budget, split, tile texture size, image format
  std::string out;                // the output folder (created; written only on success)

  // FieldError naming the first wrong field (the tileset's, enhance's, out).
  void Check() const;
};

struct TilesResult {
  std::string out;
  tiles::TilesetStats stats;
  size_t triangles = 0;      // of the model
  bool ran_enhance = false;  // the enhance job ran into out/enhanced
  bool measures = false;     // _I1, _I2, _I3 written
  bool textured = false;
  double seconds = 0;
  nlohmann::json summary;
};

// Runs the whole job and commits the output folder. InputError (FieldError for an option) for bad
// input before any output exists, IoError when writing fails.
TilesResult RunTiles(const TilesOptions& options, const JobProgress& progress);

}  // namespace terrainfo::app
