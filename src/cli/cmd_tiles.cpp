// terrainfo tiles: the command line of app::RunTiles (app/tiles.h, docs/tiles.md).
#include <cstdio>
#include <memory>

#include "src/app/tiles.h"
#include "src/cli/commands.h"
#include "src/core/error.h"

namespace terrainfo::cli {

void AddTilesCommand(CLI::App& app, Action& action) {
  auto args = std::make_shared<app::TilesOptions>();
  CLI::App* cmd = app.add_subcommand(
      "tiles",
      "Write an OGC 3D Tiles 1.1 tileset with levels of detail of an enhanced model (--enhanced\n"
      "DIR of terrainfo enhance) or of a DEM or mesh (with --views: enhanced first, into\n"
      "OUT/enhanced): tileset.json, tiles/*.glb (per-tile textures, the measures as vertex\n"
      "attributes _I1, _I2, _I3) and a viewer page index.html (docs/tiles.md).");
  CLI::Option* enhanced = cmd->add_option(
      "--enhanced", args->enhanced,
      "Output folder of an earlier terrainfo enhance run (its enhanced textures; the measures of "
      "its channel run)");
  AddInputOptions(*cmd, args->enhance.channel_job.input);
  enhanced->excludes(cmd->get_option("--dem"))->excludes(cmd->get_option("--mesh"));
  cmd->add_option("--texture", args->enhance.texture,
                  "With --dem: orthophoto (any GDAL raster, 8-bit grey/RGB[A]) draped on the DEM");
  cmd->add_option("--views", args->enhance.channel_job.views,
                  "With --dem/--mesh: view set of the channel (as terrainfo channel --views); "
                  "then enhance runs first and the tiles carry I1, I2, I3. Without it: the model's "
                  "own textures, no measures");
  cmd->add_option("--measure", args->enhance.measure,
                  "With --views: the measure enhance blends (i1, i2, i3, i1_tsallis, i2_tsallis)")
      ->capture_default_str();
  cmd->add_option("--mode", args->enhance.mode,
                  "With --views: enhance's blend mode (grey, thermal, multiply, overlay, "
                  "softlight, luminosity, equalize)")
      ->capture_default_str();
  cmd->add_option("--texture-size", args->enhance.texture_size,
                  "Largest side of the orthophoto texture draped on a DEM, texels")
      ->capture_default_str();
  cmd->add_option("--leaf-triangles", args->tileset.leaf_triangles,
                  "Triangle budget of every tile (leaves hold the model's triangles; inner tiles "
                  "are simplified to it), 256 to 4000000")
      ->capture_default_str();
  cmd->add_option("--split", args->tileset.split,
                  "Hierarchy: auto (quadtree for a DEM, octree for a mesh), quadtree or octree")
      ->capture_default_str();
  cmd->add_option("--tile-texture-size", args->tileset.texture_size,
                  "Largest side of a tile's texture, texels (64 to 16384)")
      ->capture_default_str();
  cmd->add_option("--image-format", args->tileset.image_format,
                  "Tile textures: jpeg or png (textures with alpha are always PNG)")
      ->capture_default_str();
  cmd->add_option("--jpeg-quality", args->tileset.jpeg_quality, "JPEG quality, 1 to 100")
      ->capture_default_str();
  cmd->add_option("--threads", args->enhance.channel_job.threads,
                  "Worker threads of the channel, enhance and tiling jobs (0 = all cores)")
      ->capture_default_str();
  cmd->add_flag("--quiet,-q", args->enhance.channel_job.quiet,
                "No progress on stderr (warnings and errors still print)");
  cmd->add_option("--out", args->out, "Output folder (created; files written only on success)")
      ->required();
  cmd->callback([args, &action, enhanced] {
    if (enhanced->count() == 0) RequireInput(args->enhance.channel_job.input);
    action = [args] {
      const bool quiet = args->enhance.channel_job.quiet;
      const app::TilesResult r = app::RunTiles(*args, app::JobProgress(quiet));
      if (!quiet) {
        std::fprintf(stderr,
                     "terrainfo: %zu triangles -> %zu tiles (%zu leaves, %zu levels, %s), root %zu "
                     "triangles, %.1f MB, %s, %.1f s\n",
                     r.triangles, r.stats.tiles, r.stats.leaves, r.stats.levels,
                     r.stats.split.c_str(), r.stats.root_triangles, r.stats.bytes / 1e6,
                     r.stats.georeferenced ? "on the WGS84 ellipsoid" : "local frame (no CRS)",
                     r.seconds);
      }
      std::printf("terrainfo tiles: %s/tileset.json\n", r.out.c_str());
      return kExitOk;
    };
  });
}

}  // namespace terrainfo::cli
