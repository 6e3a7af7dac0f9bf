// terrainfo views: the command line of the view set export (app/views.h): cameras.json, frusta.ply,
// footprints.geojson (docs/cli.md).
#include <cstdio>
#include <memory>

#include "src/app/views.h"
#include "src/cli/commands.h"
#include "src/cli/input_options.h"
#include "src/cli/view_options.h"
#include "src/core/error.h"

namespace terrainfo::cli {

void AddViewsCommand(CLI::App& app, Action& action) {
  auto a = std::make_shared<app::ViewsOptions>();
  CLI::App* cmd = app.add_subcommand(
      "views",
      "Export a view set for checking: a generated set (sphere:N, hemisphere:N, cap:...) or\n"
      "camera poses read from a file (CSV, COLMAP text or binary model, OpenSfM/OpenDroneMap\n"
      "reconstruction.json, Metashape XML, Bundler .out, anchor text, or a COLMAP/ODM project\n"
      "folder; FORMAT:FILE forces the format). Writes cameras.json (world coordinates,\n"
      "origin added back), frusta.ply (faces and edges) and, with --dem or --mesh,\n"
      "footprints.geojson and footprints.gpkg (the photos' outlines on the terrain, in its CRS)\n"
      "and drops the cameras that cannot see the terrain, by name (docs/cli.md, "
      "docs/viewsets.md).");
  cmd->add_option(
         "--views", a->views,
         "View set: sphere:N, hemisphere:N, cap:N:EL0:EL1:AZ0:AZ1, or a pose file "
         "[FORMAT:]FILE with FORMAT csv, colmap, opensfm, metashape, bundler or anchor, or a "
         "COLMAP or OpenDroneMap project folder")
      ->required();
  AddInputOptions(*cmd, a->input);
  AddResolutionOption(*cmd, a->resolution_px,
                      "Generated sets: square image side in pixels (default 640); photos are "
                      "exported at their own size");
  cmd->add_option("--distance", a->distance_factor,
                  "Generated sets: camera distance in bounding-sphere radii (> 1)")
      ->capture_default_str();
  cmd->add_option("--image-size", a->image_size,
                  "Bundler: photo size WIDTHxHEIGHT when the listed images cannot be read");
  cmd->add_option("--out", a->out, "Output folder (created; files written only on success)")
      ->required();
  cmd->add_flag("--quiet,-q", a->quiet, "No progress on stderr (warnings and errors still print)");
  cmd->callback([a, &action] {
    if (!IsPoseSpec(a->views) && a->input.dem.empty() && a->input.mesh.empty()) {
      throw CLI::RequiredError("--dem or --mesh (generated view set " + a->views + ")");
    }
    action = [a] {
      const app::ViewsResult r = app::RunViews(*a, app::JobProgress(a->quiet));
      if (!a->quiet) {
        std::fprintf(stderr, "terrainfo views: %zu views (%s), %zu dropped, written to %s\n",
                     r.views, r.format.c_str(), r.dropped, r.out.c_str());
      }
      return kExitOk;
    };
  });
}

}  // namespace terrainfo::cli
