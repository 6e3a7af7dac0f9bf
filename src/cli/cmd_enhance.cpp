// terrainfo enhance: polygonal information (or obscurances) blended into the model's own
// textures, baked into its atlas, and exported for the users' tools (docs/enhance.md).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "cli/commands.h"
#include "cli/enhance.h"
#include "cli/outputs.h"
#include "core/error.h"
#include "core/output_dir.h"
#include "core/progress.h"
#include "core/text.h"
#include "terrain/export.h"
#include "terrain/export_textured.h"
#include "terrain/orthophoto.h"
#include "texture/atlas_bake.h"
#include "texture/blend.h"
#include "texture/image_io.h"
#include "texture/obscurance.h"
#include "texture/shading.h"
#include "viewsets/raycast.h"

namespace terrainfo::cli {

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

constexpr const char* kMeasures[] = {"i1", "i2", "i3", "i1_tsallis", "i2_tsallis", "obscurance"};

struct EnhanceArgs {
  ChannelArgs channel;  // direct inputs (--dem/--mesh, --views, ...) and --out, --threads, -q
  std::string channel_dir;
  std::string texture;  // --texture ORTHO for a DEM
  std::string measure = "i2";
  double power = 4.0;
  double weight = 1.0;
  double opacity = 1.0;
  std::string mode = "grey";
  std::string interpolation = "vertex";
  double clip = 0.001;
  int obscurance_rays = 64;
  double obscurance_distance = 0.25;
  int texture_size = 8192;
};

double Since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

struct Checked {
  BlendMode mode;
  bool smooth;
};

Checked CheckOptions(const EnhanceArgs& a) {
  const auto mode = ParseBlendMode(a.mode);
  if (!mode) {
    ThrowInput("--mode " + a.mode,
               "expected grey, thermal, multiply, overlay, softlight, luminosity or equalize");
  }
  if (std::find(std::begin(kMeasures), std::end(kMeasures), a.measure) == std::end(kMeasures)) {
    ThrowInput("--measure " + a.measure,
               "expected i1, i2, i3, i1_tsallis, i2_tsallis or obscurance");
  }
  if (a.interpolation != "vertex" && a.interpolation != "face") {
    ThrowInput("--interpolation " + a.interpolation, "expected vertex or face");
  }
  if (!(a.power > 0.0) || !std::isfinite(a.power)) {
    ThrowInput("--power " + FormatDouble(a.power), "expected a positive exponent, e.g. 1, 2 or 4");
  }
  if (!(a.clip >= 0.0 && a.clip < 1.0)) {
    ThrowInput("--clip " + FormatDouble(a.clip), "expected a clip fraction 0 <= c < 1, e.g. 0.001");
  }
  BlendOptions b;
  b.weight = a.weight;
  b.opacity = a.opacity;
  b.Check();
  ObscuranceOptions o;
  o.rays = a.obscurance_rays;
  o.max_distance_fraction = a.obscurance_distance;
  o.threads = a.channel.threads;
  o.Check();
  OrthoOptions t;
  t.max_texture_side = a.texture_size;
  t.Check();
  if (a.channel.out.empty()) throw InputError("--out: an output folder is required");
  return {*mode, a.interpolation == "vertex"};
}

}  // namespace

// The input a channel folder records (docs/cli.md, summary.json "input"), with the mesh import
// options it was read with.
InputArgs InputOfChannelFolder(const fs::path& dir, const json& summary) {
  const fs::path where = dir / "summary.json";
  if (!summary.contains("input") || !summary["input"].is_object()) {
    ThrowInput(where.string(), "has no 'input' object; expected the summary of terrainfo channel");
  }
  const json& in = summary["input"];
  InputArgs a;
  if (in.contains("dem") && in["dem"].is_string()) {
    a.dem = in["dem"].get<std::string>();
  } else if (in.contains("mesh") && in["mesh"].is_string()) {
    a.mesh = in["mesh"].get<std::string>();
    a.repair = in.value("orientation", json::object()).value("repair", false);
    for (const json& m : in.value("materials", json::array())) {
      if (!m.value("texture", std::string()).empty() && !m.value("texture_found", true)) {
        a.allow_missing_textures = true;
      }
      if (m.value("texture_outside", false)) a.allow_outside_textures = true;
    }
    for (const json& w : summary.value("warnings", json::array())) {
      if (w.is_string() && w.get<std::string>().find("not found") != std::string::npos) {
        a.allow_missing_textures = true;
      }
    }
  } else {
    ThrowInput(where.string(), "input records neither a DEM nor a mesh");
  }
  const std::string path = a.dem.empty() ? a.mesh : a.dem;
  if (!fs::exists(path)) {
    ThrowInput(where.string(), "its input " + path + " no longer exists; re-run terrainfo channel");
  }
  return a;
}

// One column of polygonal.csv, NaN for unseen triangles.
std::vector<double> ReadMeasureColumn(const fs::path& csv, const std::string& column,
                                      size_t triangles) {
  std::ifstream in(csv, std::ios::binary);
  if (!in) ThrowInput(csv.string(), "not found; expected the polygonal.csv of terrainfo channel");
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  {
    std::stringstream ss(line);
    for (std::string h; std::getline(ss, h, ',');) header.push_back(h);
  }
  const auto it = std::find(header.begin(), header.end(), column);
  if (it == header.end()) ThrowInput(csv.string() + ":1", "has no column '" + column + "'");
  const size_t col = static_cast<size_t>(it - header.begin());
  std::vector<double> values;
  values.reserve(triangles);
  size_t line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty()) continue;
    size_t start = 0;
    for (size_t k = 0; k < col && start != std::string::npos; ++k) {
      start = line.find(',', start);
      if (start != std::string::npos) ++start;
    }
    if (start == std::string::npos)
      ThrowInput(csv.string() + ":" + std::to_string(line_no), "too few columns");
    const size_t end = line.find(',', start);
    const std::string_view field(line.data() + start,
                                 (end == std::string::npos ? line.size() : end) - start);
    const auto v = field == "nan" ? std::optional<double>(NAN) : ParseDouble(field);
    if (!v)
      ThrowInput(csv.string() + ":" + std::to_string(line_no),
                 "'" + std::string(field) + "' is not a number");
    values.push_back(*v);
  }
  if (values.size() != triangles) {
    ThrowInput(csv.string(),
               std::to_string(values.size()) + " rows for a model of " + std::to_string(triangles) +
                   " triangles: the folder does not match its input (re-run terrainfo channel)");
  }
  return values;
}

namespace {

double TriangleArea(const Mesh& m, size_t z) {
  const auto& t = m.triangles[z];
  const Vec3d a = m.vertices[t[0]].ToDouble();
  return 0.5 * (m.vertices[t[1]].ToDouble() - a).Cross(m.vertices[t[2]].ToDouble() - a).Norm();
}

// Grey per triangle (SPEC.md §6): bright = open. Obscurance W is already "1 = open": it is
// scaled as 1 − W so that the same g = (1 − s)^p applies.
std::vector<double> TriangleGrey(const std::vector<double>& values, bool obscurance, double power,
                                 double clip) {
  if (!obscurance) return GreyShading(values, power, clip);
  std::vector<double> inv(values.size());
  for (size_t z = 0; z < values.size(); ++z) inv[z] = 1.0 - values[z];
  return GreyShading(inv, power, clip);
}

struct Field {
  std::vector<double> face;    // g per triangle
  std::vector<double> vertex;  // g per vertex (area-weighted mean of incident triangles)
  bool smooth = true;
  double mean = 0;  // L, area-weighted over the surface as displayed
  float Corner(const Mesh& m, size_t z, int k) const {
    return static_cast<float>(smooth ? vertex[m.triangles[z][static_cast<size_t>(k)]] : face[z]);
  }
};

Field MakeField(const Mesh& mesh, std::vector<double> g, bool smooth) {
  Field f;
  f.smooth = smooth;
  f.vertex = VertexValues(mesh, g);
  for (double& v : f.vertex) v = std::isfinite(v) ? v : 0.0;
  f.face = std::move(g);
  double sum = 0, area = 0;
  for (size_t z = 0; z < mesh.NumTriangles(); ++z) {
    const double a = TriangleArea(mesh, z);
    const auto& t = mesh.triangles[z];
    const double gz = smooth ? (f.vertex[t[0]] + f.vertex[t[1]] + f.vertex[t[2]]) / 3.0 : f.face[z];
    sum += a * gz;
    area += a;
  }
  f.mean = area > 0 ? sum / area : 0.0;
  return f;
}

std::vector<AtlasTriangle> AtlasTriangles(const Mesh& mesh, const Field& f,
                                          const std::vector<std::array<float, 2>>& uvs,
                                          const std::vector<std::array<uint32_t, 3>>& tri_uvs,
                                          const std::vector<uint32_t>& triangles) {
  std::vector<AtlasTriangle> out;
  out.reserve(triangles.size());
  for (const uint32_t z : triangles) {
    AtlasTriangle t;
    for (int k = 0; k < 3; ++k) {
      t.uv[static_cast<size_t>(k)] = uvs[tri_uvs[z][static_cast<size_t>(k)]];
      t.g[static_cast<size_t>(k)] = f.Corner(mesh, z, k);
    }
    out.push_back(t);
  }
  return out;
}

// Per-vertex colours: the vertex's own colour blended with its g; an uncoloured vertex takes the
// mean grey L as its colour (so grey mode with weight 1 shows g itself).
std::vector<std::array<uint8_t, 3>> VertexColours(const std::vector<std::array<uint8_t, 3>>& given,
                                                  const Field& f, const BlendOptions& blend) {
  const SrgbCodec codec;
  std::vector<std::array<uint8_t, 3>> out(f.vertex.size());
  if (blend.mode == BlendMode::kEqualize) {
    if (given.empty()) return {};
    Image8 strip{static_cast<int>(given.size()), 1, 3, {}};
    for (const auto& c : given) strip.pixels.insert(strip.pixels.end(), c.begin(), c.end());
    const Image8 eq = EqualizeImage(strip, blend.opacity);
    for (size_t v = 0; v < out.size(); ++v)
      out[v] = {eq.pixels[3 * v], eq.pixels[3 * v + 1], eq.pixels[3 * v + 2]};
    return out;
  }
  for (size_t v = 0; v < out.size(); ++v) {
    const Rgb t = given.empty() ? Rgb{blend.mean_grey, blend.mean_grey, blend.mean_grey}
                                : Rgb{codec.Decode(given[v][0]), codec.Decode(given[v][1]),
                                      codec.Decode(given[v][2])};
    const Rgb r = BlendColor(t, f.vertex[v], blend);
    out[v] = {codec.Encode(r[0]), codec.Encode(r[1]), codec.Encode(r[2])};
  }
  return out;
}

std::string UniqueName(const std::string& stem, std::set<std::string>& used) {
  std::string name = stem + "_enhanced.png";
  for (int k = 2; used.count(name); ++k) name = stem + "_" + std::to_string(k) + "_enhanced.png";
  used.insert(name);
  return name;
}

struct Source {
  JobInput input;
  std::vector<double> values;  // the measure per triangle
  std::string texture;         // orthophoto to drape ("" none)
  json channel;                // what we know about the channel run
};

}  // namespace

json CheckDrapedTexture(const std::string& texture, const JobInput& input) {
  if (!input.dem) {
    ThrowInput("--texture " + texture,
               "drapes an orthophoto on a DEM (--dem); a mesh brings its own textures (map_Kd)");
  }
  const DrapedTexture d = DrapeOrthophoto(texture, input.dem->grid);
  return {{"path", fs::absolute(texture).string()},
          {"width", d.ortho_width},
          {"height", d.ortho_height},
          {"bands", d.ortho_bands},
          {"crs_name", d.ortho_crs_name},
          {"reprojected", d.reprojected},
          {"coverage", d.coverage}};
}

namespace {

Source LoadFromChannelFolder(const EnhanceArgs& a) {
  const fs::path dir = a.channel_dir;
  const fs::path sj = dir / "summary.json";
  if (!fs::is_directory(dir)) ThrowInput(dir.string(), "channel folder not found");
  if (!fs::exists(sj))
    ThrowInput(sj.string(), "not found; expected the output folder of terrainfo channel");
  json summary = json::parse(ReadFileBytes(sj.string()), nullptr, false);
  if (summary.is_discarded() || !summary.is_object()) ThrowInput(sj.string(), "is not valid JSON");
  Source s;
  s.input = LoadInput(InputOfChannelFolder(dir, summary));
  s.texture = a.texture;
  if (s.texture.empty() && summary["input"].contains("texture")) {
    s.texture = summary["input"]["texture"].value("path", std::string());
  }
  if (a.measure != "obscurance") {
    s.values = ReadMeasureColumn(dir / "polygonal.csv", a.measure, s.input.mesh().NumTriangles());
  }
  s.channel = {{"folder", RecordedPath(dir).string()},
               {"view_set", summary.value("view_set", json::object()).value("spec", std::string())},
               {"resolution", summary.value("resolution", json())},
               {"area_mode", summary.value("area_mode", json())}};
  return s;
}

// Runs the channel job into `dir` (inside our staging folder), then reads it back.
Source LoadByRunningChannel(const EnhanceArgs& a, const fs::path& dir) {
  if (a.measure == "obscurance" && a.channel.views.empty()) {
    Source s;
    s.input = LoadInput(a.channel.input);
    s.texture = a.texture;
    s.channel = nullptr;
    return s;
  }
  if (a.channel.views.empty()) {
    throw InputError("--views: a view set is required to compute " + a.measure +
                     " (or give --channel DIR of an earlier terrainfo channel run)");
  }
  ChannelArgs c = a.channel;
  c.out = dir.string();
  c.texture = a.texture;
  const int rc = RunChannelJob(c);
  if (rc != kExitOk) throw Error("the channel job failed");
  EnhanceArgs again = a;
  again.channel_dir = dir.string();
  Source s = LoadFromChannelFolder(again);
  s.channel["folder"] = "channel";
  return s;
}

}  // namespace

int RunEnhance(const EnhanceArgs& a) {
  const auto t_start = std::chrono::steady_clock::now();
  NamedInputs inputs = {{"--channel", a.channel_dir},
                        {"--dem", a.channel.input.dem},
                        {"--mesh", a.channel.input.mesh},
                        {"--views", ViewSpecPath(a.channel.views)},
                        {"--texture", a.texture}};
  for (const auto& i : RecordedInputs("--channel", a.channel_dir)) inputs.push_back(i);
  GuardOutput(a.channel.out, inputs);
  const Checked checked = CheckOptions(a);
  const bool direct = a.channel_dir.empty();
  std::optional<OutputDir> out;
  Source src;
  if (direct) {
    out.emplace(a.channel.out);
    src = LoadByRunningChannel(a, out->File("channel"));
  } else {
    src = LoadFromChannelFolder(a);
  }
  const JobInput& input = src.input;
  const Mesh& mesh = input.mesh();
  const bool quiet = a.channel.quiet;
  if (!src.texture.empty() && !input.dem) {
    ThrowInput("--texture " + src.texture,
               "drapes an orthophoto on a DEM (--dem); a mesh brings its own textures (map_Kd)");
  }
  // Draping (and every texture check) before the staging folder exists.
  std::optional<DrapedTexture> drape;
  if (!src.texture.empty()) {
    OrthoOptions oo;
    oo.max_texture_side = a.texture_size;
    oo.quiet = a.channel.quiet;
    drape = DrapeOrthophoto(src.texture, input.dem->grid, oo);
  }
  json obscurance_json;
  if (a.measure == "obscurance") {
    const RayCaster caster(mesh);
    ObscuranceOptions oo;
    oo.rays = a.obscurance_rays;
    oo.max_distance_fraction = a.obscurance_distance;
    oo.threads = a.channel.threads;
    const auto t0 = std::chrono::steady_clock::now();
    const ObscuranceResult r =
        ComputeObscurance(mesh, oo, [&caster](const Vec3d& o, const Vec3d& d, double t_max) {
          const auto hit = caster.Cast(o, d, 0.0);
          return hit && hit->t <= t_max ? std::optional<double>(hit->t) : std::nullopt;
        });
    src.values = r.obscurance;
    obscurance_json = {{"rays_per_triangle", oo.rays},
                       {"max_distance_fraction", oo.max_distance_fraction},
                       {"max_distance_m", r.max_distance_m},
                       {"rays_cast", r.rays_cast},
                       {"seconds", Since(t0)}};
    if (!quiet)
      std::fprintf(stderr, "enhance: obscurances of %zu triangles (%d rays each) in %.1f s\n",
                   mesh.NumTriangles(), oo.rays, Since(t0));
  }
  const Field field = MakeField(
      mesh, TriangleGrey(src.values, a.measure == "obscurance", a.power, a.clip), checked.smooth);
  BlendOptions blend;
  blend.mode = checked.mode;
  blend.weight = a.weight;
  blend.opacity = a.opacity;
  blend.mean_grey = field.mean;
  if (blend.mode == BlendMode::kGrey) blend.Check();  // L > 0 matters to grey only
  if (!(blend.mean_grey > 0.0)) blend.mean_grey = 1.0;

  // What is exported: the input's UVs and materials (mesh) or the draped orthophoto (DEM).
  TexturedMesh tm;
  tm.mesh = &mesh;
  std::vector<std::array<uint8_t, 3>> given_colours;
  // Textures to bake: source image, output name, triangles.
  struct Bake {
    std::string source;
    std::string output;
    std::vector<uint32_t> triangles;
    std::optional<Image8> image;  // preloaded (drape)
  };
  std::vector<Bake> bakes;
  std::set<std::string> used_names;
  if (input.meshed) {
    const ImportedMesh& im = *input.meshed;
    tm.uvs = im.uvs;
    tm.triangle_uvs = im.triangle_uvs;
    tm.triangle_material = im.triangle_material;
    given_colours = im.vertex_colors;
    std::map<std::string, size_t> bake_of;
    for (const MeshMaterial& m : im.materials) {
      ExportMaterial e{m.name, m.diffuse, ""};
      if (m.texture_found && !tm.triangle_uvs.empty()) {
        auto [it, fresh] = bake_of.try_emplace(m.texture_path, bakes.size());
        if (fresh) {
          bakes.push_back({m.texture_path,
                           UniqueName(fs::path(m.texture_path).stem().string(), used_names),
                           {},
                           {}});
        }
        e.texture_file = bakes[it->second].output;
      }
      tm.materials.push_back(e);
    }
    for (size_t z = 0; z < mesh.NumTriangles(); ++z) {
      if (!tm.Textured(z)) continue;
      const std::string& file = tm.materials[tm.triangle_material[z]].texture_file;
      for (Bake& b : bakes) {
        if (b.output == file) b.triangles.push_back(static_cast<uint32_t>(z));
      }
    }
  } else if (drape) {
    DemUvs(input.dem->grid, mesh.NumTriangles(), tm.uvs, tm.triangle_uvs);
    tm.materials.push_back({"orthophoto", {1, 1, 1}, "texture_enhanced.png"});
    tm.triangle_material.assign(mesh.NumTriangles(), 0);
    Bake b{src.texture, "texture_enhanced.png", {}, std::move(drape->image)};
    b.triangles.resize(mesh.NumTriangles());
    for (size_t z = 0; z < mesh.NumTriangles(); ++z) b.triangles[z] = static_cast<uint32_t>(z);
    bakes.push_back(std::move(b));
  }
  bool textured = false;
  for (const Bake& b : bakes) textured = textured || !b.triangles.empty();
  if (blend.mode == BlendMode::kEqualize && !textured && given_colours.empty()) {
    ThrowInput(input.path,
               "--mode equalize equalises the texture alone, and this model has neither a "
               "texture nor vertex colours (use --texture ORTHO for a DEM)");
  }
  // Read every texture before writing anything.
  for (Bake& b : bakes) {
    if (!b.triangles.empty() && !b.image) b.image = ReadImage(b.source);
  }
  if (!out) out.emplace(a.channel.out);

  json textures = json::array();
  for (Bake& b : bakes) {
    if (b.triangles.empty()) continue;
    const auto t0 = std::chrono::steady_clock::now();
    Image8 result;
    json entry = {{"source", b.source},
                  {"output", b.output},
                  {"width", b.image->width},
                  {"height", b.image->height},
                  {"triangles", b.triangles.size()}};
    if (blend.mode == BlendMode::kEqualize) {
      result = EqualizeImage(*b.image, blend.opacity);
    } else {
      BakeOptions bo;
      bo.blend = blend;
      bo.threads = a.channel.threads;
      BakeResult r = BakeAtlas(
          *b.image, AtlasTriangles(mesh, field, tm.uvs, tm.triangle_uvs, b.triangles), bo);
      entry["covered_texels"] = r.covered_texels;
      entry["padded_texels"] = r.padded_texels;
      result = std::move(r.image);
    }
    WritePng(out->File(b.output).string(), result);
    entry["seconds"] = Since(t0);
    textures.push_back(entry);
    if (!quiet)
      std::fprintf(stderr, "enhance: %s -> %s (%d x %d) in %.1f s\n", b.source.c_str(),
                   b.output.c_str(), b.image->width, b.image->height, Since(t0));
    b.image.reset();
  }
  tm.vertex_colors = VertexColours(given_colours, field, blend);
  std::vector<std::string> outputs = {"summary.json", "enhanced.obj", "enhanced.mtl",
                                      "enhanced.ply", "enhanced.glb"};
  for (const json& t : textures) outputs.push_back(t["output"].get<std::string>());
  json ortho_json;
  if (!src.texture.empty()) {
    std::vector<double> grey;
    const DemGrid& grid = input.dem->grid;
    if (checked.smooth) {
      std::vector<std::array<float, 2>> uvs;
      std::vector<std::array<uint32_t, 3>> tri_uvs;
      DemUvs(grid, mesh.NumTriangles(), uvs, tri_uvs);
      grey.assign(uvs.size(), NAN);
      for (size_t z = 0; z < mesh.NumTriangles(); ++z) {
        for (int k = 0; k < 3; ++k)
          grey[tri_uvs[z][static_cast<size_t>(k)]] = field.Corner(mesh, z, k);
      }
    } else {
      grey = CellValues(grid, field.face);
    }
    const int threads = a.channel.threads;
    const EnhancedOrtho r = WriteEnhancedOrthophoto(
        src.texture, grid, grey, checked.smooth,
        [&](Image8& image, const std::vector<float>& g) {
          if (blend.mode == BlendMode::kEqualize) {
            image = EqualizeImage(image, blend.opacity);
          } else {
            image = BlendImage(image, g, blend, threads);
          }
        },
        out->File("orthophoto_enhanced.tif").string(), a.channel.quiet);
    ortho_json = {{"source", fs::absolute(src.texture).string()},
                  {"output", "orthophoto_enhanced.tif"},
                  {"pixels", r.pixels},
                  {"enhanced_pixels", r.enhanced_pixels},
                  {"outside_pixels", r.outside_pixels}};
    outputs.push_back("orthophoto_enhanced.tif");
  }
  // Exports. OBJ and glTF carry vertex colours only when nothing is textured (the colours would
  // tint the texture); the PLY always has them, for CloudCompare.
  tm.face_fields = {{a.measure, src.values}, {"grey", field.face}};
  tm.vertex_fields = {{"grey", field.vertex}};
  WriteColoredPly(out->File("enhanced.ply").string(), tm);
  TexturedMesh plain = tm;
  if (textured) plain.vertex_colors.clear();
  plain.face_fields.clear();
  plain.vertex_fields.clear();
  WriteObj(out->File("enhanced.obj").string(), out->File("enhanced.mtl").string(), plain);
  WriteGlb(out->File("enhanced.glb").string(), plain, out->File("").string());
  if (direct && !src.channel.is_null()) outputs.push_back("channel/");

  json j;
  j["terrainfo_version"] = TERRAINFO_VERSION;
  j["command"] = "enhance";
  j["input"] = input.Json();
  if (!src.texture.empty()) j["input"]["texture"] = fs::absolute(src.texture).string();
  j["channel"] = src.channel;
  j["measure"] = a.measure;
  j["mode"] = BlendModeName(blend.mode);
  j["power"] = a.power;
  j["weight"] = a.weight;
  j["opacity"] = a.opacity;
  j["interpolation"] = a.interpolation;
  j["clip_fraction"] = a.clip;
  j["mean_grey"] = field.mean;
  j["triangles"] = mesh.NumTriangles();
  j["textured"] = textured;
  j["textures"] = textures;
  if (!ortho_json.is_null()) j["orthophoto"] = ortho_json;
  if (drape)
    j["drape"] = {{"coverage", drape->coverage},
                  {"reprojected", drape->reprojected},
                  {"orthophoto_crs", drape->ortho_crs_name}};
  if (!obscurance_json.is_null()) j["obscurance"] = obscurance_json;
  j["warnings"] = input.Warnings();
  j["seconds"] = Since(t_start);
  j["outputs"] = outputs;
  WriteTextFile(out->File("summary.json").string(),
                j.dump(2, ' ', false, json::error_handler_t::replace) + "\n");
  out->Commit();
  if (!quiet) {
    std::fprintf(
        stderr, "terrainfo enhance: %s, %s mode, L = %.4f, %zu texture(s), %.1f s; outputs in %s\n",
        a.measure.c_str(), BlendModeName(blend.mode), field.mean, textures.size(), Since(t_start),
        a.channel.out.c_str());
  }
  return kExitOk;
}

void AddEnhanceCommand(CLI::App& app, Action& action) {
  auto args = std::make_shared<EnhanceArgs>();
  CLI::App* cmd = app.add_subcommand(
      "enhance",
      "Blend a polygonal measure (or obscurances) into the model's own textures (SPEC.md 6),\n"
      "bake it into its texture atlas and export enhanced.obj/.mtl, enhanced.ply, enhanced.glb,\n"
      "the new textures (PNG) and, for a DEM with --texture, orthophoto_enhanced.tif\n"
      "(docs/enhance.md). Reads a channel folder (--channel DIR) or runs the channel itself.");
  CLI::Option* channel =
      cmd->add_option("--channel", args->channel_dir,
                      "Output folder of an earlier terrainfo channel run (its summary.json "
                      "names the input; polygonal.csv holds the measures)");
  AddInputOptions(*cmd, args->channel.input);
  channel->excludes(cmd->get_option("--dem"))->excludes(cmd->get_option("--mesh"));
  args->channel.views.clear();
  AddChannelOptions(*cmd, args->channel);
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
  cmd->add_option("--out", args->channel.out,
                  "Output folder (created; files written only on success)")
      ->required();
  cmd->callback([args, &action, channel] {
    if (channel->count() == 0) RequireInput(args->channel.input);
    action = [args] { return RunEnhance(*args); };
  });
}

int RunEnhanceOfChannel(const std::string& channel_dir, const std::string& out, bool quiet) {
  EnhanceArgs a;
  a.channel_dir = channel_dir;
  a.channel.out = out;
  a.channel.quiet = quiet;
  return RunEnhance(a);
}

}  // namespace terrainfo::cli
