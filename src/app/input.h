#pragma once
// The terrain a job reads: a DEM or an imported mesh (docs/terrain.md), and the guards every job
// runs on its inputs and output folder before any work.
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "src/core/mesh.h"
#include "terrain/dem.h"
#include "terrain/mesh_import.h"

namespace terrainfo::app {

struct InputOptions {
  std::string dem;         // a DEM raster (any GDAL format)
  DemOptions dem_options;  // with dem: band, nodata in place of the file's, elevation factor
  std::string mesh;        // or a mesh (.obj with its .mtl, .ply, .vtp); exclusive with dem
  bool allow_missing_textures = false;
  bool allow_outside_textures = false;
  bool repair = false;
};

struct JobInput {
  std::string path;                    // the file as given
  DemOptions dem_options;              // how the DEM was read (with dem)
  std::optional<DemResult> dem;        // set for --dem
  std::optional<ImportedMesh> meshed;  // set for --mesh
  double seconds = 0;                  // wall time of the import

  const Mesh& mesh() const { return dem ? dem->mesh : meshed->mesh; }
  // "1478 triangles (30×25 cells, CRS ...)" or "1368 triangles (obj, 5 materials, CRS ...)".
  std::string Describe() const;
  // summary.json "input" (docs/cli.md): the DEM's grid, or the mesh's format, counts, materials,
  // orientation.
  nlohmann::json Json() const;
  // How the DEM was read, as "input" records it (band, z_scale, nodata, nodata_given; with dem):
  // RecordedDemOptions reads it back.
  nlohmann::json DemReadJson() const;
  // Warnings the import printed (mesh import only), for summary.json.
  std::vector<std::string> Warnings() const;
};

// Reads the DEM or the mesh; InputError (exit 3) for bad input.
JobInput LoadInput(const InputOptions& options);

// The DEM options a summary.json's or channel.tfc's "input" records (band, nodata given, z_scale;
// the defaults where absent), so that a later command reads the DEM as the channel did.
DemOptions RecordedDemOptions(const nlohmann::json& input);

// (name, path) pairs of a command's inputs, for GuardOutput; names as OptionName gives them.
using NamedInputs = std::vector<std::pair<std::string, std::string>>;
// The file or folder a view spec names ("" for generated sets such as hemisphere:642).
std::string ViewSpecPath(const std::string& spec);
// The inputs a terrainfo output folder records in its summary.json (the DEM or mesh, the draped
// texture), named "NAME DIR's input" for messages; none when it has no readable summary.
NamedInputs RecordedInputs(const std::string& flag, const std::string& dir);
// Refuses, before any work (InputError, exit 3), an output folder that is an input folder or holds
// an input: replacing it would delete that input (core/output_dir.h).
void GuardOutput(const std::string& out, const NamedInputs& inputs);

}  // namespace terrainfo::app
