// terrainfo channel: the command line of app::RunChannel (src/app/channel_job.h).
#include <cstdio>
#include <memory>

#include "src/app/channel_job.h"
#include "src/cli/commands.h"
#include "src/cli/input_options.h"
#include "src/cli/results.h"
#include "src/core/error.h"

namespace terrainfo::cli {

int RunChannelJob(const ChannelArgs& args) {
  app::ChannelJobOptions options = args;
  options.runner = app::ThisProcessChannelRunner(options.mpi_accumulate);
  PrintChannelResult(app::RunChannel(options, app::JobProgress(args.quiet)), args.quiet);
  return kExitOk;
}

void AddChannelOptions(CLI::App& cmd, ChannelArgs& a) {
  cmd.add_option("--views", a.views,
                 "View set: sphere:N, hemisphere:N or cap:N:EL0:EL1:AZ0:AZ1 (N = 12, 42, 162, 642, "
                 "2562, ...), camera poses [FORMAT:]FILE (csv, colmap, opensfm, metashape, "
                 "bundler, anchor) or a COLMAP/OpenDroneMap project folder (docs/viewsets.md)")
      ->capture_default_str();
  AddResolutionOption(cmd, a.resolution_px,
                      "Image side in pixels: generated sets square (default 640); photo sets at "
                      "the photo's aspect ratio with this long side (default 1024), 'full' = the "
                      "photo's own size");
  cmd.add_option("--image-size", a.image_size,
                 "Bundler poses: photo size WIDTHxHEIGHT when the listed images cannot be read");
  cmd.add_option("--area", a.area,
                 "How a triangle's area in a view is measured: pixels (count of pixel centres), "
                 "supersample:K (pixel centres at K x resolution, in tiles), analytic (exact "
                 "projected area x visible fraction)")
      ->capture_default_str();
  cmd.add_option("--engine", a.engine,
                 "Visibility engine: raster (Terrainfo's CPU rasterizer), embree (Embree ray "
                 "casting), osmesa (OpenGL item buffer on Mesa's llvmpipe, the reference method), "
                 "or auto (by mesh size and area mode; docs/engines.md)")
      ->capture_default_str();
  cmd.add_option("--cull", a.cull,
                 "Face handling: back (back faces neither count nor occlude) or none")
      ->capture_default_str();
  cmd.add_option("--alpha", a.alpha, "Tsallis entropic index (> 0, != 1)")->capture_default_str();
  cmd.add_option("--distance", a.distance_factor,
                 "Camera distance in bounding-sphere radii (> 1); fov = 2 asin(1/d)")
      ->capture_default_str();
  cmd.add_option("--near", a.near_m, "Near-plane distance in metres")->capture_default_str();
  cmd.add_option("--threads", a.threads,
                 "Worker threads, for the views and for writing the outputs (0 = all cores)")
      ->capture_default_str();
  cmd.add_option("--store-mb", a.store_mb,
                 "Memory budget in MiB for keeping the channel rows for pass 2 (per visible "
                 "triangle per view about 2.5 bytes for pixel counts, 3 for analytic areas); "
                 "-1 = a quarter of the RAM, 0 = re-render instead")
      ->capture_default_str();
  cmd.add_flag("--quiet,-q", a.quiet, "No progress on stderr (warnings and errors still print)");
}

void AddChannelCommand(CLI::App& app, Action& action) {
  auto args = std::make_shared<ChannelArgs>();
  CLI::App* cmd = app.add_subcommand(
      "channel",
      "Compute the visibility channel between a view set and a DEM (--dem) or a mesh (--mesh)\n"
      "and write the polygonal information I1, I2, I3 (and Tsallis variants) per triangle and\n"
      "the viewpoint measures (VMI, I2, I3, VQ1-3) per view. Outputs in --out: summary.json,\n"
      "polygonal.csv, viewpoints.csv, cameras.json, polygonal.ply, polygonal.vtp, and for a DEM "
      "also i1.tif,\n"
      "i2.tif, i3.tif, i2_grey.png (docs/cli.md).");
  AddInputOptions(*cmd, args->input);
  cmd->add_option(
      "--texture", args->texture,
      "With --dem: orthophoto draped on the DEM (checked and recorded in summary.json for "
      "terrainfo enhance; docs/enhance.md)");
  args->views.clear();  // required here: no default to show
  AddChannelOptions(*cmd, *args);
  cmd->get_option("--views")->required();
  cmd->add_option("--out", args->out, "Output folder (created; files written only on success)")
      ->required();
  cmd->add_option(
      "--polygonal-from", args->polygonal_from,
      "Keep I1, I2, I3 (and the Tsallis variants) of an earlier channel run on the same "
      "mesh (its output folder) and compute only the viewpoint measures on --views, e.g. "
      "a flight set scored with a hemisphere's information");
  if (app::CanDistribute()) {  // an MPI build (docs/mpi.md)
    cmd->add_option("--mpi-accumulate", args->mpi_accumulate,
                    "Under mpirun: owners (each rank owns a range of triangles and adds their part "
                    "of every view in view order: the single-process result, bit for bit), rows "
                    "(rank 0 accumulates every view in view order: bit for bit too, but serial on "
                    "rank 0) or sums (per-rank sums reduced in a fixed order: equal to about 1e-14 "
                    "of each measure's range; docs/mpi.md)")
        ->default_val("owners");
  }
  cmd->add_flag("--keep-channel", args->keep_channel,
                "Also write channel.tfc, every view's row (triangle ids and areas), for terrainfo "
                "bestviews (docs/bestviews.md)");
  cmd->add_flag_callback(
      "--no-measure-agreement", [args] { args->measure_agreement = false; },
      "Skip the agreement measured on this mesh (by default one image tile of each of a sample "
      "of the views is rendered again at the run's and at 2x the resolution, about 7-10 % of "
      "the run; summary.json measured_agreement, docs/convergence.md)");
  cmd->callback([args, &action] {
    RequireInput(args->input);
    action = [args] { return RunChannelJob(*args); };
  });
}

}  // namespace terrainfo::cli
