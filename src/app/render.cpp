#include "src/app/render.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <set>

#include "src/app/outputs.h"
#include "src/app/render_scene.h"
#include "src/core/error.h"
#include "src/core/output_dir.h"
#include "src/render/renderer.h"
#include "src/render/scene_style.h"
#include "texture/image_io.h"
#include "viewsets/viewsets.h"

namespace terrainfo::app {

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

constexpr const char* kViewMeasures[] = {"vmi", "i2", "i3", "vq1", "vq2", "vq3"};

// The choices: which model, which shading, which cameras (checked before the output guard).
void CheckChoices(const RenderJobOptions& a) {
  if (a.out.empty()) throw FieldError("out", "", "an output folder is required");
  const int sources =
      !a.enhanced.empty() + !a.channel.empty() + (!a.input.dem.empty() || !a.input.mesh.empty());
  if (sources == 0) {
    throw InputError("render: give the model with " + OptionName("mesh") + ", " +
                     OptionName("dem") + ", " + OptionName("enhanced") + " DIR or " +
                     OptionName("channel") + " DIR");
  }
  if (!a.enhanced.empty() && sources > 1) {
    throw FieldError("enhanced", "",
                     "excludes " + OptionName("channel") + ", " + OptionName("mesh") + " and " +
                         OptionName("dem"));
  }
  if (!a.measure.empty() && a.measure != "i1" && a.measure != "i2" && a.measure != "i3")
    throw FieldError("measure", a.measure, "expected i1, i2 or i3");
  if (!a.measure.empty() && a.channel.empty())
    throw FieldError("measure", "", "needs " + OptionName("channel") + " DIR (its polygonal.csv)");
  if (!(a.power > 0) || !std::isfinite(a.power))
    throw FieldError("power", "", "expected a positive number");
  if (a.colormap != "grey" && a.colormap != "thermal")
    throw FieldError("colormap", a.colormap, "expected grey or thermal");
  if (!a.view_sphere.empty()) {
    if (std::find(std::begin(kViewMeasures), std::end(kViewMeasures), a.view_sphere) ==
        std::end(kViewMeasures)) {
      throw FieldError("view_sphere", a.view_sphere, "expected vmi, i2, i3, vq1, vq2 or vq3");
    }
    if (a.channel.empty()) {
      throw FieldError("view_sphere", "",
                       "needs " + OptionName("channel") + " DIR (its viewpoints.csv)");
    }
  }
  if (!a.views.empty() && !a.eye.empty())
    throw InputError(OptionName("views") + " and " + OptionName("eye") + " exclude each other");
  if (!a.view_names.empty() && a.views.empty())
    throw FieldError("view_names", "", "needs " + OptionName("views") + " SPEC");
  if (!a.views.empty() && a.view_names.empty()) {
    throw FieldError("views", "",
                     "name the views to render with " + OptionName("view_names") + " NAME");
  }
  if (a.eye.empty() != a.target.empty())
    throw InputError(OptionName("eye") + " and " + OptionName("target") + ": give both");
  if (!(a.fov_deg > 0 && a.fov_deg < 180))
    throw FieldError("fov_deg", "", "expected degrees in (0, 180)");
}

// The values: background, eye, target and size (checked after the output guard, before loading).
RenderOptions CheckValues(const RenderJobOptions& a) {
  const auto bg = ParseNumbers(a.background, 3, "background");
  RenderOptions ro;
  for (size_t k = 0; k < 3; ++k) {
    if (bg[k] < 0 || bg[k] > 255) throw FieldError("background", "", "expected R,G,B in 0..255");
    ro.background[k] = static_cast<uint8_t>(bg[k]);
  }
  ro.headlight = a.headlight;
  if (!a.eye.empty()) ParseVec(a.eye, "eye"), ParseVec(a.target, "target");
  if (!a.size.empty()) ParseSize(a.size);
  return ro;
}

std::string SafeName(std::string s) {
  for (char& c : s) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_' && c != '.') c = '_';
  }
  return s;
}

}  // namespace

void RenderJobOptions::Check() const {
  CheckChoices(*this);
  CheckValues(*this);
}

RenderJobResult RunRender(const RenderJobOptions& a, const JobProgress& progress) {
  CheckChoices(a);
  NamedInputs inputs = {{OptionName("dem"), a.input.dem},
                        {OptionName("mesh"), a.input.mesh},
                        {OptionName("enhanced"), a.enhanced},
                        {OptionName("channel"), a.channel},
                        {OptionName("views"), ViewSpecPath(a.views)}};
  for (const auto& i : RecordedInputs(OptionName("channel"), a.channel)) inputs.push_back(i);
  GuardOutput(a.out, inputs);
  const RenderOptions ro = CheckValues(a);  // fail before loading
  RenderJobResult result;
  std::vector<std::string>& notes = result.notes;
  std::unique_ptr<RenderModel> m = LoadRenderModel(a, notes);
  std::vector<double> sphere_values;
  if (!a.view_sphere.empty()) {
    const BoundingSphere s = SmallestEnclosingSphere(m->input.mesh());
    m->scene.markers = ViewSphereMarkers(fs::path(a.channel) / "viewpoints.csv", a.view_sphere,
                                         m->input.mesh().frame, 0.025 * s.radius, sphere_values);
  }
  const std::vector<Camera> cams = RenderCameras(a, m->input.mesh(), m->scene.markers);
  OutputDir out(a.out);
  json renders = json::array();
  std::set<std::string> taken;  // "sub/a.JPG" and "sub_a.JPG" must not share a file
  for (const Camera& cam : cams) {
    RenderResult r = RenderView(m->scene, cam, ro);
    if (a.legend) DrawColourBar(r.image, a.colormap == "thermal" || !a.view_sphere.empty());
    std::string file = "render_" + SafeName(cam.name) + ".png";
    for (int k = 2; !taken.insert(file).second; ++k)
      file = "render_" + SafeName(cam.name) + "-" + std::to_string(k) + ".png";
    WritePng(out.File(file).string(), r.image);
    for (const std::string& n : r.notes) notes.push_back(n);
    result.renders.push_back({file, cam.name, cam.width, cam.height, r.seconds, r.gl_renderer});
    renders.push_back({{"file", file},
                       {"view", cam.name},
                       {"width", cam.width},
                       {"height", cam.height},
                       {"seconds", r.seconds},
                       {"gl_renderer", r.gl_renderer}});
    progress.Note("%s (%dx%d, %.2f s)", file.c_str(), cam.width, cam.height, r.seconds);
  }
  // Warnings always print: they change what the images show.
  for (const std::string& n : notes) std::fprintf(stderr, "terrainfo: warning: %s\n", n.c_str());
  json summary = NewSummary("render");
  summary["terrain"] = m->input.path;
  summary["measure"] = a.measure.empty() ? json() : json(a.measure);
  summary["view_sphere"] = a.view_sphere.empty() ? json() : json(a.view_sphere);
  summary["renders"] = renders;
  summary["notes"] = notes;
  WriteSummary(out, summary);
  out.Commit();
  result.out = out.destination().string();
  result.terrain = m->input.path;
  return result;
}

}  // namespace terrainfo::app
