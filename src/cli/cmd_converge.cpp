// terrainfo converge: the command line of the convergence study (app/converge.h): how close the
// polygonal information of each area mode and resolution is to a converged reference (issue 3).
#include <cstdio>
#include <memory>

#include "src/app/converge.h"
#include "src/cli/commands.h"
#include "src/cli/input_options.h"
#include "src/core/error.h"

namespace terrainfo::cli {

void AddConvergeCommand(CLI::App& app, Action& action) {
  auto a = std::make_shared<app::ConvergeOptions>();
  CLI::App* cmd = app.add_subcommand(
      "converge",
      "Convergence study: compute the channel of a DEM (--dem) or a mesh (--mesh) for every\n"
      "area mode and resolution and compare\n"
      "the scaled I1, I2, I3 with a reference (pixel counting at the finest resolution): Spearman\n"
      "rank correlation, mean absolute difference, cost in ms per view. Outputs in --out:\n"
      "converge.csv, converge.svg, summary.json (docs/cli.md).");
  AddInputOptions(*cmd, a->input);
  cmd->add_option("--views", a->views,
                  "View set: sphere:N, hemisphere:N or cap:N:EL0:EL1:AZ0:AZ1 (N = 12, 42, 162, "
                  "642, 2562, ...), or camera poses [FORMAT:]FILE, rendered at each resolution as "
                  "the photos' long side")
      ->required();
  cmd->add_option("--resolutions", a->resolutions,
                  "Comma-separated square image sides in pixels (16 to 16384, each once); the "
                  "finest, counted in pixels, is the reference")
      ->capture_default_str();
  cmd->add_option("--area", a->area,
                  "Comma-separated area modes to compare: pixels, analytic, supersample:K (K = 2 "
                  "to 16); each runs at every resolution")
      ->capture_default_str();
  cmd->add_option("--reference", a->reference,
                  "Area mode of the reference run at the finest resolution: pixels (the thesis's "
                  "count), supersample:K for pixel counting at K x the finest resolution when "
                  "the finest pixel run is itself not converged, or analytic (self-convergence, "
                  "for meshes too dense for either)")
      ->capture_default_str();
  cmd->add_option("--out", a->out, "Output folder (created; files written only on success)")
      ->required();
  cmd->add_option(
         "--engine", a->engine,
         "Visibility engine for every run: auto, raster, embree or osmesa (docs/engines.md)")
      ->capture_default_str();
  cmd->add_option("--cull", a->cull,
                  "Face handling: back (back faces neither count nor occlude) or none")
      ->capture_default_str();
  cmd->add_option("--alpha", a->alpha, "Tsallis entropic index (> 0, != 1)")->capture_default_str();
  cmd->add_option("--distance", a->distance_factor,
                  "Camera distance in bounding-sphere radii (> 1); fov = 2 asin(1/d)")
      ->capture_default_str();
  cmd->add_option("--near", a->near_m, "Near-plane distance in metres")->capture_default_str();
  cmd->add_option("--threads", a->threads, "Worker threads (0 = all cores)")->capture_default_str();
  cmd->add_option("--store-mb", a->store_mb,
                  "Memory budget in MiB for keeping the channel rows for pass 2; -1 = a quarter "
                  "of the RAM, 0 = re-render instead")
      ->capture_default_str();
  cmd->add_flag("--quiet,-q", a->quiet, "No progress on stderr (warnings and errors still print)");
  cmd->callback([a, &action] {
    RequireInput(a->input);
    action = [a] {
      const app::ConvergeResult r = app::RunConverge(*a, app::JobProgress(a->quiet));
      if (!a->quiet) {
        std::fprintf(stderr, "terrainfo converge: %zu runs in %.1f s; outputs in %s\n", r.runs,
                     r.seconds, r.out.c_str());
      }
      return kExitOk;
    };
  });
}

}  // namespace terrainfo::cli
