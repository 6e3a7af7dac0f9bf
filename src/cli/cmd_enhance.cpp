// terrainfo enhance: the command line of app::RunEnhance (app/enhance.h, docs/enhance.md).
#include <memory>

#include "src/app/enhance.h"
#include "src/cli/commands.h"
#include "src/cli/results.h"
#include "src/core/error.h"

namespace terrainfo::cli {

void AddEnhanceCommand(CLI::App& app, Action& action) {
  auto args = std::make_shared<app::EnhanceOptions>();
  CLI::App* cmd = app.add_subcommand(
      "enhance",
      "Blend a polygonal measure (or obscurances) into the model's own textures (docs/method.md "
      "§6),\n"
      "bake it into its texture atlas and export enhanced.obj/.mtl, enhanced.ply, enhanced.glb,\n"
      "frame.json (their georeference), the new textures (PNG) and, for a DEM with --texture,\n"
      "orthophoto_enhanced.tif "
      "(docs/enhance.md). Reads a channel folder (--channel DIR) or runs the channel itself.");
  CLI::Option* channel =
      cmd->add_option("--channel", args->channel,
                      "Output folder of an earlier terrainfo channel run (its summary.json "
                      "names the input; polygonal.csv holds the measures)");
  AddInputOptions(*cmd, args->channel_job.input);
  channel->excludes(cmd->get_option("--dem"))->excludes(cmd->get_option("--mesh"));
  AddChannelOptions(*cmd, args->channel_job);
  cmd->add_option("--texture", args->texture,
                  "Orthophoto (GeoTIFF or any GDAL raster, 8-bit grey/RGB[A]) draped on the DEM; "
                  "reprojected and resampled when its CRS or grid differs");
  cmd->add_option("--measure", args->measure, "i1, i2, i3, i1_tsallis, i2_tsallis or obscurance")
      ->capture_default_str();
  cmd->add_option("--mode", args->mode,
                  "grey, thermal, multiply, overlay, softlight, luminosity or equalize (the "
                  "image-space baseline)")
      ->capture_default_str();
  cmd->add_option("--power", args->power, "Grey exponent p of g = (1 - s)^p (> 0)")
      ->capture_default_str();
  cmd->add_option("--weight", args->weight, "Blend weight w of grey and thermal, 0 to 1")
      ->capture_default_str();
  cmd->add_option("--opacity", args->opacity,
                  "Opacity of multiply, overlay, softlight, luminosity, equalize, 0 to 1")
      ->capture_default_str();
  cmd->add_option("--interpolation", args->interpolation,
                  "vertex (area-weighted vertex values, interpolated barycentrically) or face")
      ->capture_default_str();
  cmd->add_option("--clip", args->clip,
                  "Clip fraction c of the display scaling (quantiles c/2, 1 - c/2)")
      ->capture_default_str();
  cmd->add_option("--obscurance-rays", args->obscurance_rays, "Obscurance: rays per triangle")
      ->capture_default_str();
  cmd->add_option("--obscurance-distance", args->obscurance_distance,
                  "Obscurance: d_max as a fraction of the bounding radius")
      ->capture_default_str();
  cmd->add_option("--texture-size", args->texture_size,
                  "Largest side of the orthophoto texture draped on a DEM, texels")
      ->capture_default_str();
  cmd->add_option("--obj-up", args->obj_up,
                  "Up axis of enhanced.obj: z (the CRS's axes, as the PLY) or y ((x, z, -y), as "
                  "the GLB; Blender's OBJ import then shows the terrain lying flat)")
      ->capture_default_str();
  cmd->add_option("--out", args->out, "Output folder (created; files written only on success)")
      ->required();
  cmd->callback([args, &action, channel] {
    if (channel->count() == 0) RequireInput(args->channel_job.input);
    action = [args] {
      const bool quiet = args->channel_job.quiet;
      PrintEnhanceResult(app::RunEnhance(*args, app::JobProgress(quiet)), quiet);
      return kExitOk;
    };
  });
}

}  // namespace terrainfo::cli
