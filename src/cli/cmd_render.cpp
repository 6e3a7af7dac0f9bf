// terrainfo render: offscreen renders (OSMesa) of the model, original or enhanced, or shaded with a
// polygonal measure, from named views or a free camera, and view-sphere images (docs/render.md).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <set>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "cli/enhance.h"
#include "cli/input.h"
#include "cli/outputs.h"
#include "core/error.h"
#include "core/output_dir.h"
#include "core/text.h"
#include "render/renderer.h"
#include "texture/blend.h"
#include "texture/image_io.h"
#include "texture/shading.h"
#include "viewsets/load_views.h"
#include "viewsets/raycast.h"
#include "viewsets/viewsets.h"

namespace terrainfo::cli {

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

constexpr const char* kViewMeasures[] = {"vmi", "i2", "i3", "vq1", "vq2", "vq3"};

struct RenderArgs {
  InputArgs input;       // --dem / --mesh: the original model
  std::string enhanced;  // --enhanced DIR: a terrainfo enhance output folder (enhanced.obj)
  std::string channel;   // --channel DIR: a terrainfo channel folder (measure shading, view sphere)
  std::string measure;   // --measure i1|i2|i3: grey shading from polygonal.csv
  double power = 1.0;    // --power: g = (1 - s)^power (SPEC.md §6)
  std::string colormap = "grey";
  std::string views;                    // --views SPEC
  std::vector<std::string> view_names;  // --view NAME ...
  std::string eye, target, up = "0,0,1";
  double fov_deg = 40;
  std::string size;         // --size WxH
  std::string view_sphere;  // --view-sphere MEASURE
  std::string background = "255,255,255";
  bool legend = false, headlight = false, quiet = false;
  std::string out;
};

std::vector<double> ParseNumbers(const std::string& text, size_t n, const std::string& option) {
  std::vector<double> v;
  std::stringstream ss(text);
  for (std::string f; std::getline(ss, f, ',');) {
    const auto d = ParseDouble(f);
    if (!d || !std::isfinite(*d)) break;
    v.push_back(*d);
  }
  if (v.size() != n || std::count(text.begin(), text.end(), ',') != static_cast<long>(n - 1)) {
    throw InputError(option + " '" + text + "': expected " + std::to_string(n) +
                     " comma-separated numbers");
  }
  return v;
}

Vec3d ParseVec(const std::string& text, const std::string& option) {
  const auto v = ParseNumbers(text, 3, option);
  return {v[0], v[1], v[2]};
}

std::array<int, 2> ParseSize(const std::string& text) {
  const size_t x = text.find('x');
  const auto w = x == std::string::npos ? std::nullopt : ParseDouble(text.substr(0, x));
  const auto h = x == std::string::npos ? std::nullopt : ParseDouble(text.substr(x + 1));
  if (!w || !h || *w < 1 || *h < 1 || *w > 16384 || *h > 16384 || *w != std::floor(*w) ||
      *h != std::floor(*h)) {
    throw InputError("--size '" + text +
                     "': expected WxH, 1 to 16384 pixels a side, e.g. 1024x768");
  }
  return {static_cast<int>(*w), static_cast<int>(*h)};
}

// The model and its colours: textures and images live here while the scene borrows them.
struct Model {
  JobInput input;
  std::vector<Image8> textures;
  RenderScene scene;
  json summary;  // the channel folder's summary.json (when --channel)
};

json ReadSummary(const fs::path& dir, const std::string& what) {
  const fs::path sj = dir / "summary.json";
  if (!fs::is_directory(dir)) ThrowInput(dir.string(), what + " folder not found");
  if (!fs::exists(sj))
    ThrowInput(sj.string(), "not found; expected the output folder of terrainfo " + what);
  json s = json::parse(ReadFileBytes(sj.string()), nullptr, false);
  if (s.is_discarded() || !s.is_object()) ThrowInput(sj.string(), "is not valid JSON");
  return s;
}

void AttachMaterials(Model& m, std::vector<std::string>& notes) {
  if (!m.input.meshed) return;
  const ImportedMesh& im = *m.input.meshed;
  m.scene.uvs = im.uvs;
  m.scene.triangle_uvs = im.triangle_uvs;
  m.scene.triangle_material = im.triangle_material;
  m.scene.vertex_colors = im.vertex_colors;
  m.textures.reserve(im.materials.size());
  for (const MeshMaterial& mat : im.materials) {
    const SrgbCodec codec;
    m.scene.material_colors.push_back(
        {codec.Encode(mat.diffuse[0]), codec.Encode(mat.diffuse[1]), codec.Encode(mat.diffuse[2])});
    m.textures.push_back(mat.texture_found ? ReadImage(mat.texture_path) : Image8{});
    if (!mat.texture.empty() && !mat.texture_found)
      notes.push_back(mat.texture + ": texture not found, drawn in its colour");
  }
  for (const Image8& t : m.textures)
    m.scene.material_textures.push_back(t.pixels.empty() ? nullptr : &t);
}

void AttachMeasure(Model& m, const RenderArgs& a, const fs::path& dir) {
  const std::vector<double> values =
      ReadMeasureColumn(dir / "polygonal.csv", a.measure, m.input.mesh().NumTriangles());
  std::vector<double> g = GreyShading(values, a.power);
  if (a.colormap == "thermal") {
    const SrgbCodec codec;
    for (size_t z = 0; z < g.size(); ++z) {
      const Rgb c = std::isfinite(g[z]) ? Thermal(g[z]) : Rgb{0.02, 0.02, 0.02};
      m.scene.triangle_colors.push_back(
          {codec.Encode(c[0]), codec.Encode(c[1]), codec.Encode(c[2])});
    }
  } else {
    m.scene.triangle_grey = std::move(g);
  }
}

std::unique_ptr<Model> LoadModel(const RenderArgs& a, std::vector<std::string>& notes) {
  auto m = std::make_unique<Model>();
  if (!a.enhanced.empty()) {
    ReadSummary(a.enhanced, "enhance");
    const fs::path obj = fs::path(a.enhanced) / "enhanced.obj";
    if (!fs::exists(obj))
      ThrowInput(obj.string(), "not found; expected the enhanced.obj of terrainfo enhance");
    InputArgs in;
    in.mesh = obj.string();
    m->input = LoadInput(in);
  } else if (!a.channel.empty()) {
    m->summary = ReadSummary(a.channel, "channel");
    m->input = LoadInput(a.input.dem.empty() && a.input.mesh.empty()
                             ? InputOfChannelFolder(a.channel, m->summary)
                             : a.input);
  } else {
    m->input = LoadInput(a.input);
  }
  m->scene.mesh = &m->input.mesh();
  if (!a.measure.empty()) {
    AttachMeasure(*m, a, a.channel);
  } else {
    AttachMaterials(*m, notes);
  }
  return m;
}

// Viewpoint positions (mesh frame) and one measure column of viewpoints.csv.
std::vector<RenderMarker> ViewSphereMarkers(const fs::path& csv, const std::string& measure,
                                            const Frame& frame, double radius_m,
                                            std::vector<double>& values) {
  std::ifstream in(csv, std::ios::binary);
  if (!in) ThrowInput(csv.string(), "not found; expected the viewpoints.csv of terrainfo channel");
  static constexpr const char* kCols[] = {"x",  "y",  "z",   "p",   "vmi",
                                          "i2", "i3", "vq1", "vq2", "vq3"};
  const size_t col = static_cast<size_t>(std::find(std::begin(kCols), std::end(kCols), measure) -
                                         std::begin(kCols));
  std::string line;
  std::getline(in, line);
  if (line.rfind("view,name,x,y,z,p,vmi,i2,i3,vq1,vq2,vq3", 0) != 0)
    ThrowInput(csv.string() + ":1", "unexpected header");
  std::vector<Vec3d> pos;
  for (size_t no = 2; std::getline(in, line); ++no) {
    if (line.empty()) continue;
    std::array<double, 10> f{};  // the last ten fields, from the right (names may hold commas)
    size_t end = line.size();
    for (int k = 0; k < 10; ++k) {
      const size_t comma = line.rfind(',', end - 1);
      if (comma == std::string::npos)
        ThrowInput(csv.string() + ":" + std::to_string(no), "too few columns");
      const std::string field = line.substr(comma + 1, end - comma - 1);
      f[static_cast<size_t>(9 - k)] = field == "nan" ? NAN : ParseDouble(field).value_or(NAN);
      end = comma;
    }
    pos.push_back(Vec3d{f[0], f[1], f[2]} - frame.origin);
    values.push_back(f[col]);
  }
  double lo = INFINITY, hi = -INFINITY;
  for (double v : values)
    if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  const SrgbCodec codec;
  std::vector<RenderMarker> markers(pos.size());
  for (size_t k = 0; k < pos.size(); ++k) {
    const double s = !std::isfinite(values[k]) ? -1 : hi > lo ? (values[k] - lo) / (hi - lo) : 0.5;
    const Rgb c = s < 0 ? Rgb{0.05, 0.05, 0.05} : Thermal(s);
    markers[k].center = pos[k];
    markers[k].radius_m = radius_m;
    markers[k].color = {codec.Encode(c[0]), codec.Encode(c[1]), codec.Encode(c[2])};
  }
  return markers;
}

// A camera framing `sphere` from the south-east, above (used when no view or eye is given).
Camera OverviewCamera(const BoundingSphere& sphere, double reach_m, std::array<int, 2> size,
                      double fov_deg) {
  const Vec3d dir = Vec3d{0.55, -0.65, 0.52}.Normalized();
  const double dist = reach_m / std::sin(0.5 * fov_deg * M_PI / 180.0) * 1.05;
  return LookAtCamera("overview", sphere.center + dir * dist, sphere.center, {0, 0, 1}, fov_deg,
                      size[0], size[1]);
}

// A vertical colour bar at the right edge: g = 1 at the top, 0 at the bottom, black frame.
void DrawLegend(Image8& img, bool thermal) {
  const int w = std::max(8, img.width / 40), h = img.height / 2;
  const int x0 = img.width - 2 * w, y0 = img.height / 4;
  const SrgbCodec codec;
  for (int y = y0 - 1; y <= y0 + h; ++y) {
    for (int x = x0 - 1; x <= x0 + w; ++x) {
      if (x < 0 || y < 0 || x >= img.width || y >= img.height) continue;
      uint8_t* p = img.At(x, y);
      const bool frame = x == x0 - 1 || x == x0 + w || y == y0 - 1 || y == y0 + h;
      const double g = 1.0 - static_cast<double>(y - y0) / std::max(1, h - 1);
      const Rgb c = thermal ? Thermal(std::clamp(g, 0.0, 1.0))
                            : Rgb{SrgbToLinear(g), SrgbToLinear(g), SrgbToLinear(g)};
      for (int k = 0; k < 3; ++k) p[k] = frame ? 0 : codec.Encode(c[static_cast<size_t>(k)]);
      p[3] = 255;
    }
  }
}

std::string SafeName(std::string s) {
  for (char& c : s) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_' && c != '.') c = '_';
  }
  return s;
}

void CheckArgs(const RenderArgs& a) {
  if (a.out.empty()) throw InputError("--out: an output folder is required");
  const int sources =
      !a.enhanced.empty() + !a.channel.empty() + (!a.input.dem.empty() || !a.input.mesh.empty());
  if (sources == 0)
    throw InputError("render: give the model with --mesh, --dem, --enhanced DIR or --channel DIR");
  if (!a.enhanced.empty() && sources > 1)
    throw InputError("--enhanced: excludes --channel, --mesh and --dem");
  if (!a.measure.empty() && a.measure != "i1" && a.measure != "i2" && a.measure != "i3") {
    throw InputError("--measure " + a.measure + ": expected i1, i2 or i3");
  }
  if (!a.measure.empty() && a.channel.empty())
    throw InputError("--measure: needs --channel DIR (its polygonal.csv)");
  if (!(a.power > 0) || !std::isfinite(a.power))
    throw InputError("--power: expected a positive number");
  if (a.colormap != "grey" && a.colormap != "thermal")
    throw InputError("--colormap " + a.colormap + ": expected grey or thermal");
  if (!a.view_sphere.empty()) {
    if (std::find(std::begin(kViewMeasures), std::end(kViewMeasures), a.view_sphere) ==
        std::end(kViewMeasures)) {
      throw InputError("--view-sphere " + a.view_sphere +
                       ": expected vmi, i2, i3, vq1, vq2 or vq3");
    }
    if (a.channel.empty())
      throw InputError("--view-sphere: needs --channel DIR (its viewpoints.csv)");
  }
  if (!a.views.empty() && !a.eye.empty()) throw InputError("--views and --eye exclude each other");
  if (!a.view_names.empty() && a.views.empty()) throw InputError("--view: needs --views SPEC");
  if (!a.views.empty() && a.view_names.empty())
    throw InputError("--views: name the views to render with --view NAME");
  if (a.eye.empty() != a.target.empty()) throw InputError("--eye and --target: give both");
  if (!(a.fov_deg > 0 && a.fov_deg < 180)) throw InputError("--fov: expected degrees in (0, 180)");
}

std::vector<Camera> Cameras(const RenderArgs& a, const Model& m,
                            const std::vector<RenderMarker>& markers) {
  const Mesh& mesh = m.input.mesh();
  const std::optional<std::array<int, 2>> size =
      a.size.empty() ? std::nullopt : std::optional(ParseSize(a.size));
  const std::array<int, 2> free_size = size.value_or(std::array<int, 2>{1024, 768});
  if (!a.eye.empty()) {
    const Vec3d eye = ParseVec(a.eye, "--eye") - mesh.frame.origin;
    const Vec3d target = ParseVec(a.target, "--target") - mesh.frame.origin;
    const Vec3d up = ParseVec(a.up, "--up");
    const Vec3d d = target - eye;
    if (!(d.Norm() > 0)) throw InputError("--eye and --target: the same point");
    if (!(d.Normalized().Cross(up).Norm() > 1e-6))
      throw InputError("--up: parallel to the viewing direction");
    return {LookAtCamera("free", eye, target, up, a.fov_deg, free_size[0], free_size[1])};
  }
  if (a.views.empty()) {
    const BoundingSphere s = SmallestEnclosingSphere(mesh);
    double reach = s.radius;
    for (const RenderMarker& k : markers)
      reach = std::max(reach, (k.center - s.center).Norm() + k.radius_m);
    return {OverviewCamera(s, reach, free_size, a.fov_deg)};
  }
  ViewSourceOptions vo;
  vo.generated.resolution_px = size ? std::max((*size)[0], (*size)[1]) : 1024;
  vo.photo_long_side_px = vo.generated.resolution_px;
  const RayCaster caster(mesh);
  const LoadedViews lv = LoadViews(a.views, mesh, caster, vo);
  std::vector<Camera> out;
  for (const std::string& name : a.view_names) {
    const auto it = std::find_if(lv.set.cameras.begin(), lv.set.cameras.end(),
                                 [&](const Camera& c) { return c.name == name; });
    if (it == lv.set.cameras.end()) {
      const bool dropped = std::any_of(lv.dropped.begin(), lv.dropped.end(),
                                       [&](const DroppedView& d) { return d.name == name; });
      throw InputError(
          "--view " + name + ": " +
          (dropped ? "dropped (it cannot see the terrain)" : "no such view in " + a.views) +
          (lv.set.cameras.empty() ? "" : " (e.g. " + lv.set.cameras.front().name + ")"));
    }
    out.push_back(*it);
  }
  return out;
}

int RunRender(const RenderArgs& a) {
  CheckArgs(a);
  NamedInputs inputs = {{"--dem", a.input.dem},
                        {"--mesh", a.input.mesh},
                        {"--enhanced", a.enhanced},
                        {"--channel", a.channel},
                        {"--views", ViewSpecPath(a.views)}};
  for (const auto& i : RecordedInputs("--channel", a.channel)) inputs.push_back(i);
  GuardOutput(a.out, inputs);
  const auto bg = ParseNumbers(a.background, 3, "--background");
  RenderOptions ro;
  for (size_t k = 0; k < 3; ++k) {
    if (bg[k] < 0 || bg[k] > 255) throw InputError("--background: expected R,G,B in 0..255");
    ro.background[k] = static_cast<uint8_t>(bg[k]);
  }
  ro.headlight = a.headlight;
  std::vector<std::string> notes;
  if (!a.eye.empty())
    ParseVec(a.eye, "--eye"), ParseVec(a.target, "--target");  // fail before loading
  if (!a.size.empty()) ParseSize(a.size);
  std::unique_ptr<Model> m = LoadModel(a, notes);
  std::vector<double> sphere_values;
  if (!a.view_sphere.empty()) {
    const BoundingSphere s = SmallestEnclosingSphere(m->input.mesh());
    m->scene.markers = ViewSphereMarkers(fs::path(a.channel) / "viewpoints.csv", a.view_sphere,
                                         m->input.mesh().frame, 0.025 * s.radius, sphere_values);
  }
  const std::vector<Camera> cams = Cameras(a, *m, m->scene.markers);
  OutputDir out(a.out);
  json renders = json::array();
  std::set<std::string> taken;  // "sub/a.JPG" and "sub_a.JPG" must not share a file
  for (const Camera& cam : cams) {
    RenderResult r = RenderView(m->scene, cam, ro);
    if (a.legend) DrawLegend(r.image, a.colormap == "thermal" || !a.view_sphere.empty());
    std::string file = "render_" + SafeName(cam.name) + ".png";
    for (int k = 2; !taken.insert(file).second; ++k)
      file = "render_" + SafeName(cam.name) + "-" + std::to_string(k) + ".png";
    WritePng(out.File(file).string(), r.image);
    for (const std::string& n : r.notes) notes.push_back(n);
    renders.push_back({{"file", file},
                       {"view", cam.name},
                       {"width", cam.width},
                       {"height", cam.height},
                       {"seconds", r.seconds},
                       {"gl_renderer", r.gl_renderer}});
    if (!a.quiet)
      std::fprintf(stderr, "terrainfo: %s (%dx%d, %.2f s)\n", file.c_str(), cam.width, cam.height,
                   r.seconds);
  }
  for (const std::string& n : notes) std::fprintf(stderr, "terrainfo: warning: %s\n", n.c_str());
  json summary = {{"terrainfo_version", TERRAINFO_VERSION},
                  {"command", "render"},
                  {"terrain", m->input.path},
                  {"measure", a.measure.empty() ? json() : json(a.measure)},
                  {"view_sphere", a.view_sphere.empty() ? json() : json(a.view_sphere)},
                  {"renders", renders},
                  {"notes", notes}};
  WriteTextFile(out.File("summary.json").string(),
                summary.dump(2, ' ', false, json::error_handler_t::replace) + "\n");
  out.Commit();
  return kExitOk;
}

}  // namespace

void AddRenderCommand(CLI::App& app, Action& action) {
  auto a = std::make_shared<RenderArgs>();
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
  cmd->add_option("--power", a->power, "Grey exponent p of g = (1 - s)^p (SPEC.md 6)")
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
  cmd->callback([a, &action] { action = [a] { return RunRender(*a); }; });
}

}  // namespace terrainfo::cli
