#include "src/app/render_scene.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <optional>
#include <sstream>

#include "src/app/channel_folder.h"
#include "src/app/outputs.h"
#include "src/core/error.h"
#include "src/core/text.h"
#include "src/render/scene_style.h"
#include "texture/image_io.h"
#include "texture/shading.h"
#include "viewsets/load_views.h"
#include "viewsets/raycast.h"
#include "viewsets/viewsets.h"

namespace terrainfo::app {

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

json ReadSummary(const fs::path& dir, const std::string& what) {
  const fs::path sj = dir / "summary.json";
  if (!fs::is_directory(dir)) ThrowInput(dir.string(), what + " folder not found");
  if (!fs::exists(sj))
    ThrowInput(sj.string(), "not found; expected the output folder of terrainfo " + what);
  json s = json::parse(ReadFileBytes(sj.string()), nullptr, false);
  if (s.is_discarded() || !s.is_object()) ThrowInput(sj.string(), "is not valid JSON");
  return s;
}

void AttachMaterials(RenderModel& m, std::vector<std::string>& notes) {
  if (!m.input.meshed) return;
  const ImportedMesh& im = *m.input.meshed;
  m.scene.uvs = im.uvs;
  m.scene.triangle_uvs = im.triangle_uvs;
  m.scene.triangle_material = im.triangle_material;
  m.scene.vertex_colors = im.vertex_colors;
  m.textures.reserve(im.materials.size());
  for (const MeshMaterial& mat : im.materials) {
    m.scene.material_colors.push_back(SrgbColour({mat.diffuse[0], mat.diffuse[1], mat.diffuse[2]}));
    m.textures.push_back(mat.texture_found ? ReadImage(mat.texture_path) : Image8{});
    if (!mat.texture.empty() && !mat.texture_found)
      notes.push_back(mat.texture + ": texture not found, drawn in its colour");
  }
  for (const Image8& t : m.textures)
    m.scene.material_textures.push_back(t.pixels.empty() ? nullptr : &t);
}

void AttachMeasure(RenderModel& m, const RenderJobOptions& o, const fs::path& dir) {
  const std::vector<double> values =
      ReadMeasureColumn(dir / "polygonal.csv", o.measure, m.input.mesh().NumTriangles());
  std::vector<double> g = GreyShading(values, o.power);
  if (o.colormap == "thermal") {
    m.scene.triangle_colors = ThermalColours(g);
  } else {
    m.scene.triangle_grey = std::move(g);
  }
}

}  // namespace

std::unique_ptr<RenderModel> LoadRenderModel(const RenderJobOptions& o,
                                             std::vector<std::string>& notes) {
  auto m = std::make_unique<RenderModel>();
  if (!o.enhanced.empty()) {
    const json enhance_summary = ReadSummary(o.enhanced, "enhance");
    const fs::path obj = fs::path(o.enhanced) / "enhanced.obj";
    if (!fs::exists(obj))
      ThrowInput(obj.string(), "not found; expected the enhanced.obj of terrainfo enhance");
    InputOptions in;
    in.mesh = obj.string();
    m->input = LoadInput(in);
    // An OBJ written y-up (enhance --obj-up y) holds (x, z, -y): turned back to z-up.
    if (enhance_summary.value("obj_up", "z") == "y") {
      Mesh& mesh = m->input.meshed->mesh;
      for (Vec3f& v : mesh.vertices) v = {v.x, -v.z, v.y};
      const auto o3 = mesh.frame.origin;
      mesh.frame.origin = {o3.x, -o3.z, o3.y};
    }
  } else if (!o.channel.empty()) {
    m->summary = ReadSummary(o.channel, "channel");
    m->input = LoadInput(o.input.dem.empty() && o.input.mesh.empty()
                             ? InputOfChannelFolder(o.channel, m->summary)
                             : o.input);
  } else {
    m->input = LoadInput(o.input);
  }
  m->scene.mesh = &m->input.mesh();
  if (!o.measure.empty()) {
    AttachMeasure(*m, o, o.channel);
  } else {
    AttachMaterials(*m, notes);
  }
  return m;
}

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
      const auto v = ParseCsvNumber(field);  // empty (or an earlier version's nan): undefined
      if (!v)
        ThrowInput(csv.string() + ":" + std::to_string(no), "'" + field + "' is not a number");
      f[static_cast<size_t>(9 - k)] = *v;
      end = comma;
    }
    pos.push_back(Vec3d{f[0], f[1], f[2]} - frame.origin);
    values.push_back(f[col]);
  }
  return ColouredMarkers(pos, values, radius_m);
}

std::vector<double> ParseNumbers(const std::string& text, size_t n, const std::string& field) {
  std::vector<double> v;
  std::stringstream ss(text);
  for (std::string f; std::getline(ss, f, ',');) {
    const auto d = ParseDouble(f);
    if (!d || !std::isfinite(*d)) break;
    v.push_back(*d);
  }
  if (v.size() != n || std::count(text.begin(), text.end(), ',') != static_cast<long>(n - 1)) {
    throw FieldError(field, "'" + text + "'",
                     "expected " + std::to_string(n) + " comma-separated numbers");
  }
  return v;
}

Vec3d ParseVec(const std::string& text, const std::string& field) {
  const auto v = ParseNumbers(text, 3, field);
  return {v[0], v[1], v[2]};
}

std::array<int, 2> ParseSize(const std::string& text) {
  const size_t x = text.find('x');
  const auto w = x == std::string::npos ? std::nullopt : ParseDouble(text.substr(0, x));
  const auto h = x == std::string::npos ? std::nullopt : ParseDouble(text.substr(x + 1));
  if (!w || !h || *w < 1 || *h < 1 || *w > 16384 || *h > 16384 || *w != std::floor(*w) ||
      *h != std::floor(*h)) {
    throw FieldError("size", "'" + text + "'",
                     "expected WxH, 1 to 16384 pixels a side, e.g. 1024x768");
  }
  return {static_cast<int>(*w), static_cast<int>(*h)};
}

std::vector<Camera> RenderCameras(const RenderJobOptions& o, const Mesh& mesh,
                                  const std::vector<RenderMarker>& markers) {
  const std::optional<std::array<int, 2>> size =
      o.size.empty() ? std::nullopt : std::optional(ParseSize(o.size));
  const std::array<int, 2> free_size = size.value_or(std::array<int, 2>{1024, 768});
  if (!o.eye.empty()) {
    const Vec3d eye = ParseVec(o.eye, "eye") - mesh.frame.origin;
    const Vec3d target = ParseVec(o.target, "target") - mesh.frame.origin;
    const Vec3d up = ParseVec(o.up, "up");
    const Vec3d d = target - eye;
    if (!(d.Norm() > 0))
      throw InputError(OptionName("eye") + " and " + OptionName("target") + ": the same point");
    if (!(d.Normalized().Cross(up).Norm() > 1e-6))
      throw FieldError("up", "", "parallel to the viewing direction");
    return {LookAtCamera("free", eye, target, up, o.fov_deg, free_size[0], free_size[1])};
  }
  if (o.views.empty()) {
    const BoundingSphere s = SmallestEnclosingSphere(mesh);
    double reach = s.radius;
    for (const RenderMarker& k : markers)
      reach = std::max(reach, (k.center - s.center).Norm() + k.radius_m);
    return {OverviewCamera(s.center, reach, free_size[0], free_size[1], o.fov_deg)};
  }
  ViewSourceOptions vo;
  vo.generated.resolution_px = size ? std::max((*size)[0], (*size)[1]) : 1024;
  vo.photo_long_side_px = vo.generated.resolution_px;
  const RayCaster caster(mesh);
  const LoadedViews lv = LoadViews(o.views, mesh, caster, vo);
  std::vector<Camera> out;
  for (const std::string& name : o.view_names) {
    const auto it = std::find_if(lv.set.cameras.begin(), lv.set.cameras.end(),
                                 [&](const Camera& c) { return c.name == name; });
    if (it == lv.set.cameras.end()) {
      const bool dropped = std::any_of(lv.dropped.begin(), lv.dropped.end(),
                                       [&](const DroppedView& d) { return d.name == name; });
      throw FieldError(
          "view_names", name,
          (dropped ? "dropped (it cannot see the terrain)" : "no such view in " + o.views) +
              (lv.set.cameras.empty() ? "" : " (e.g. " + lv.set.cameras.front().name + ")"));
    }
    out.push_back(*it);
  }
  return out;
}

}  // namespace terrainfo::app
