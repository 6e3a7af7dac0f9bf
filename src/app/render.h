#pragma once
// terrainfo render as a library call: offscreen renders (OSMesa) of the model, original or
// enhanced, or shaded with a polygonal measure, from named views, a free camera or an overview, and
// view-sphere images (docs/render.md). Writes render_<view>.png and summary.json.
#include <string>
#include <vector>

#include "src/app/input.h"
#include "src/app/job.h"

namespace terrainfo::app {

// (RenderOptions is the renderer's, render/renderer.h.)
struct RenderJobOptions {
  InputOptions input;    // the original model (or, with channel, instead of its recorded one)
  std::string enhanced;  // a terrainfo enhance output folder: renders its enhanced.obj
  std::string channel;   // a terrainfo channel output folder (measure shading, view sphere)
  std::string measure;   // i1, i2 or i3: the grey shading of channel's polygonal.csv
  double power = 1.0;    // g = (1 - s)^power (docs/method.md §6)
  std::string colormap = "grey";          // measure colours: grey or thermal
  std::string views;                      // a view set or pose file, with view_names
  std::vector<std::string> view_names;    // the views of `views` to render
  std::string eye, target, up = "0,0,1";  // free camera, X,Y,Z (CRS coordinates, metres)
  double fov_deg = 40;                    // free camera vertical field of view
  std::string size;                       // WxH ("": free camera 1024x768, views 1024 long side)
  std::string view_sphere;  // vmi, i2, i3, vq1, vq2 or vq3: channel's viewpoints drawn coloured
  std::string background = "255,255,255";  // R,G,B (0..255)
  bool legend = false;                     // a colour bar at the right edge
  bool headlight = false;  // Lambert shading with a light at the eye (off: exact colours)
  bool quiet = false;      // for the front end's JobProgress
  std::string out;         // the output folder

  // Every option checked without reading anything (FieldError naming the first wrong one; an
  // InputError naming two that exclude or need each other); up is checked with the free camera.
  void Check() const;
};

// One image written.
struct RenderedView {
  std::string file;  // render_<view>.png in the output folder
  std::string view;  // the camera's name
  int width = 0, height = 0;
  double seconds = 0;
  std::string gl_renderer;
};

struct RenderJobResult {
  std::string out;      // the output folder (its destination)
  std::string terrain;  // the model rendered (a DEM or mesh file)
  std::vector<RenderedView> renders;
  std::vector<std::string> notes;  // warnings (missing textures, downsampled textures)
};

// Renders and commits the output folder. Throws InputError (FieldError for an option) for bad
// input before any output exists, Error when no OSMesa context can be created, IoError when
// writing fails.
RenderJobResult RunRender(const RenderJobOptions& options, const JobProgress& progress);

}  // namespace terrainfo::app
