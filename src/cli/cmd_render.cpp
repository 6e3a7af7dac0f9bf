// terrainfo render: the command line of the offscreen renders (app/render.h): the model, original
// or enhanced, or shaded with a polygonal measure, from named views or a free camera, and
// view-sphere images (docs/render.md).
#include <memory>

#include "src/app/render.h"
#include "src/cli/commands.h"
#include "src/cli/input_options.h"
#include "src/core/error.h"

namespace terrainfo::cli {

void AddRenderCommand(CLI::App& app, Action& action) {
  auto a = std::make_shared<app::RenderJobOptions>();
  CLI::App* cmd = app.add_subcommand(
      "render",
      "Offscreen renders (OSMesa, no display) of the model, original (--mesh/--dem), enhanced\n"
      "(--enhanced DIR) or shaded with a polygonal measure (--channel DIR --measure i2), from "
      "named\n"
      "views (--views SPEC --view NAME ...), a free camera (--eye X,Y,Z --target X,Y,Z --fov DEG,\n"
      "CRS coordinates) or an overview; --view-sphere MEASURE draws the viewpoints coloured by a\n"
      "viewpoint measure. Writes render_<view>.png and summary.json into --out (docs/render.md).");
  AddInputOptions(*cmd, a->input);
  cmd->add_option("--enhanced", a->enhanced,
                  "A terrainfo enhance output folder (renders its enhanced.obj)");
  cmd->add_option("--channel", a->channel,
                  "A terrainfo channel output folder (for --measure and --view-sphere)");
  cmd->add_option("--measure", a->measure,
                  "Shade with this polygonal measure of --channel: i1, i2 or i3");
  cmd->add_option("--power", a->power, "Grey exponent p of g = (1 - s)^p (docs/method.md §6)")
      ->capture_default_str();
  cmd->add_option("--colormap", a->colormap, "Measure colours: grey or thermal")
      ->capture_default_str();
  cmd->add_option("--views", a->views,
                  "View set or pose file (sphere:N, hemisphere:N, cap:..., FILE)");
  cmd->add_option("--view", a->view_names, "Name of a view of --views to render (repeatable)");
  cmd->add_option("--eye", a->eye, "Free camera position X,Y,Z (CRS coordinates, metres)");
  cmd->add_option("--target", a->target, "Free camera target X,Y,Z (CRS coordinates, metres)");
  cmd->add_option("--up", a->up, "Free camera up hint X,Y,Z")->capture_default_str();
  cmd->add_option("--fov", a->fov_deg, "Free camera vertical field of view, degrees")
      ->capture_default_str();
  cmd->add_option("--size", a->size,
                  "Image size WxH (free camera: default 1024x768; named views: long side max(W, "
                  "H), the photo's aspect kept)");
  cmd->add_option("--view-sphere", a->view_sphere,
                  "Draw the viewpoints of --channel coloured by vmi, i2, i3, vq1, vq2 or vq3");
  cmd->add_option("--background", a->background, "Background colour R,G,B (0..255)")
      ->capture_default_str();
  cmd->add_flag("--legend", a->legend,
                "Draw a colour bar (thermal or grey, 1 at the top) at the right edge");
  cmd->add_flag("--headlight", a->headlight,
                "Lambert shading with a light at the eye (off: exact colours)");
  cmd->add_option("--out", a->out, "Output folder (created; files written only on success)")
      ->required();
  cmd->add_flag("--quiet,-q", a->quiet, "No progress on stderr (warnings and errors still print)");
  cmd->callback([a, &action] {
    action = [a] {
      app::RunRender(*a, app::JobProgress(a->quiet));
      return kExitOk;
    };
  });
}

}  // namespace terrainfo::cli
