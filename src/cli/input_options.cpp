#include "src/cli/input_options.h"

namespace terrainfo::cli {

void AddInputOptions(CLI::App& cmd, app::InputOptions& a) {
  CLI::Option* dem = cmd.add_option("--dem", a.dem, "DEM raster (any GDAL format; band 1)");
  CLI::Option* mesh = cmd.add_option(
      "--mesh", a.mesh,
      "Triangle or polygon mesh instead of a DEM: .obj (with its .mtl and textures), .ply "
      "(ascii or binary) or .vtp");
  dem->excludes(mesh);
  cmd.add_option("--band", a.dem_options.band, "With --dem: the raster band of elevations (from 1)")
      ->capture_default_str()
      ->needs(dem);
  cmd.add_option_function<double>(
         "--nodata", [&a](double v) { a.dem_options.nodata = v; },
         "With --dem: cells equal to this value are holes, in place of the nodata the file "
         "declares (or where it declares none)")
      ->needs(dem);
  cmd.add_option("--z-scale", a.dem_options.z_scale,
                 "With --dem: factor from the raster's elevation unit to metres (0.3048 for "
                 "elevations in feet on a metre grid)")
      ->capture_default_str()
      ->needs(dem);
  cmd.add_flag("--allow-missing-textures", a.allow_missing_textures,
               "With --mesh: go on (with a warning) when an MTL or texture file is missing")
      ->needs(mesh);
  cmd.add_flag("--allow-outside-textures", a.allow_outside_textures,
               "With --mesh: use (with a warning) MTL and texture files outside the model's "
               "folder; refused otherwise")
      ->needs(mesh);
  cmd.add_flag("--repair", a.repair,
               "With --mesh: orient the faces consistently (CGAL), outward for closed parts and "
               "facing up (+z) for open ones, so that --cull back is meaningful")
      ->needs(mesh);
}

void RequireInput(const app::InputOptions& a) {
  if (a.dem.empty() && a.mesh.empty()) throw CLI::RequiredError("--dem or --mesh");
}

}  // namespace terrainfo::cli
