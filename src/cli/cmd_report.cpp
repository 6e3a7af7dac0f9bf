// terrainfo report: an offline HTML report with a WebGL viewer (docs/report.md).
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <memory>
#include <optional>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "cli/commands.h"
#include "cli/outputs.h"
#include "core/error.h"
#include "core/output_dir.h"
#include "core/progress.h"
#include "core/text.h"
#include "report/base_colours.h"
#include "report/decimate.h"
#include "report/report_files.h"
#include "terrain/dem.h"
#include "terrain/export.h"
#include "terrain/mesh_import.h"
#include "terrain/orthophoto.h"
#include "texture/image_io.h"
#include "texture/obscurance.h"
#include "texture/shading.h"
#include "viewsets/raycast.h"

namespace terrainfo::cli {

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

json ReadSummary(const std::string& dir, const char* option, const std::string& command) {
  const fs::path path = fs::path(dir) / "summary.json";
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw InputError(std::string(option) + " " + dir +
                     ": no summary.json (expected a folder written by terrainfo " + command + ")");
  json j;
  try {
    j = json::parse(in);
  } catch (const json::exception& e) {
    throw InputError(path.string() + ": not valid JSON (" + e.what() + ")");
  }
  // "bestviews --compare" is a bestviews folder too (compare.csv instead of bestviews.csv).
  const bool ok = j.is_object() && j.contains("command") && j["command"].is_string() &&
                  (j["command"] == command || j["command"] == command + " --compare");
  if (!ok) {
    throw InputError(path.string() + ": field command: expected \"" + command + "\" (" + option +
                     " takes a folder written by terrainfo " + command + ")");
  }
  return j;
}

// A CSV file as rows of fields (no quoted commas in the files read here: names are plain).
std::vector<std::vector<std::string>> ReadCsv(const fs::path& path, const std::string& header) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot open");
  std::string line;
  if (!std::getline(in, line) || line != header) {
    throw InputError(path.string() + ":1: expected the header '" + header + "'");
  }
  const size_t columns = std::count(header.begin(), header.end(), ',') + 1;
  std::vector<std::vector<std::string>> rows;
  for (size_t n = 2; std::getline(in, line); ++n) {
    if (line.empty()) continue;
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string s; std::getline(ss, s, ',');) f.push_back(s);
    if (f.size() != columns) {
      throw InputError(path.string() + ":" + std::to_string(n) + ": expected " +
                       std::to_string(columns) + " fields");
    }
    rows.push_back(std::move(f));
  }
  return rows;
}

double Field(const std::vector<std::string>& row, size_t k, const fs::path& path) {
  if (const auto v = ParseDouble(row[k])) return *v;
  if (row[k] == "nan" || row[k] == "NaN") return std::numeric_limits<double>::quiet_NaN();
  throw InputError(path.string() + ": field '" + row[k] + "' is not a number");
}

json Histogram(const std::vector<double>& v, int bins) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double x : v) {
    if (std::isfinite(x)) lo = std::min(lo, x), hi = std::max(hi, x);
  }
  std::vector<uint64_t> counts(bins, 0);
  if (!(lo <= hi)) return {{"lo", nullptr}, {"hi", nullptr}, {"counts", counts}};
  const double w = hi > lo ? (hi - lo) / bins : 1.0;
  for (double x : v) {
    if (std::isfinite(x)) counts[std::min(bins - 1, static_cast<int>((x - lo) / w))]++;
  }
  return {{"lo", lo}, {"hi", hi}, {"counts", counts}};
}

// viewpoints.csv: camera centres (world) and the viewpoint measures.
json ReadViewpoints(const fs::path& path, const Vec3d& origin, std::vector<float>& centres) {
  const auto rows = ReadCsv(path, "view,name,x,y,z,p,vmi,i2,i3,vq1,vq2,vq3");
  static const char* kMeasures[] = {"p", "vmi", "i2", "i3", "vq1", "vq2", "vq3"};
  json measures = json::object(), names = json::array();
  for (const char* m : kMeasures) measures[m] = json::array();
  for (const auto& r : rows) {
    names.push_back(r[1]);
    const double o[3] = {origin.x, origin.y, origin.z};
    for (int c = 0; c < 3; ++c) centres.push_back(static_cast<float>(Field(r, 2 + c, path) - o[c]));
    for (int m = 0; m < 7; ++m) {
      const double v = Field(r, 5 + m, path);
      measures[kMeasures[m]].push_back(std::isfinite(v) ? json(v) : json(nullptr));
    }
  }
  return {{"names", names}, {"measures", measures}};
}

// bestviews.csv (or compare.csv's two sets): rank order, gains and coverage.
json ReadBestViews(const std::string& dir, const json& summary) {
  json out = {{"summary", summary}, {"sets", json::array()}};
  const fs::path compare = fs::path(dir) / "compare.csv";
  if (fs::exists(compare) && !fs::exists(fs::path(dir) / "bestviews.csv")) {
    const auto rows = ReadCsv(compare, "set,rank,view,name,gain,cumulative_gain,coverage");
    for (const char* set : {"A", "B"}) {
      json s = {{"label", set}, {"views", json::array()}};
      for (const auto& r : rows) {
        if (r[0] != set) continue;
        s["views"].push_back({{"rank", Field(r, 1, compare)},
                              {"view", Field(r, 2, compare)},
                              {"name", r[3]},
                              {"gain", Field(r, 4, compare)},
                              {"coverage", Field(r, 6, compare)}});
      }
      out["sets"].push_back(s);
    }
    out["compare"] = true;
    return out;
  }
  const fs::path path = fs::path(dir) / "bestviews.csv";
  const auto rows = ReadCsv(path, "rank,view,name,gain,cumulative_gain,coverage");
  json s = {{"label", summary.value("views", std::string("views"))}, {"views", json::array()}};
  for (const auto& r : rows) {
    s["views"].push_back({{"rank", Field(r, 0, path)},
                          {"view", Field(r, 1, path)},
                          {"name", r[2]},
                          {"gain", Field(r, 3, path)},
                          {"coverage", Field(r, 5, path)}});
  }
  out["sets"].push_back(s);
  out["compare"] = false;
  return out;
}

// The best views must come from this channel: same triangle count, views within viewpoints.csv.
void CheckSameChannel(const std::string& dir, const json& summary, const json& best,
                      const json& channel, const json& viewpoints) {
  if (summary.contains("triangles") && channel.contains("triangles") &&
      summary["triangles"] != channel["triangles"]) {
    throw InputError("--bestviews " + dir + ": summary.json field triangles: " +
                     summary["triangles"].dump() + ", the channel has " +
                     channel["triangles"].dump() + " (a different channel's best views?)");
  }
  const size_t n = viewpoints["names"].size();
  for (const auto& v : best["sets"][0]["views"]) {
    const double k = v["view"].get<double>();
    if (k < 0 || k >= static_cast<double>(n) ||
        viewpoints["names"][static_cast<size_t>(k)] != v["name"]) {
      throw InputError("--bestviews " + dir + ": bestviews.csv view " + v["view"].dump() + " (" +
                       v["name"].get<std::string>() +
                       ") is not that view of --channel's viewpoints.csv (" + std::to_string(n) +
                       " views; best views of another channel?)");
    }
  }
}

// Per-vertex display scale s in [0, 1] of a per-triangle field (SPEC.md §6: grey = (1 - s)^power);
// vertices no seen triangle touches get s = 1 (darkest).
std::vector<float> VertexScale(const Mesh& mesh, const std::vector<double>& per_triangle) {
  const std::vector<double> s = ScaleToUnit(VertexValues(mesh, per_triangle));
  std::vector<float> out(s.size());
  for (size_t k = 0; k < s.size(); ++k)
    out[k] = std::isfinite(s[k]) ? static_cast<float>(s[k]) : 1.0f;
  return out;
}

// Hillshade (sun from the north-west, 45° up) of a DEM mesh, per cell from its first triangle.
std::vector<double> Hillshade(const DemResult& dem, std::vector<uint8_t>& valid) {
  const size_t n = dem.grid.first_triangle.size();
  std::vector<double> shade(n, 0.0);
  valid.assign(n, 0);
  const double lx = -0.5, ly = 0.5, lz = std::sqrt(0.5);
  for (size_t k = 0; k < n; ++k) {
    const uint32_t z = dem.grid.first_triangle[k];
    if (z == DemGrid::kNoCell) continue;
    const auto& t = dem.mesh.triangles[z];
    const Vec3d a = dem.mesh.vertices[t[0]].ToDouble(), b = dem.mesh.vertices[t[1]].ToDouble(),
                c = dem.mesh.vertices[t[2]].ToDouble();
    const double ux = b.x - a.x, uy = b.y - a.y, uz = b.z - a.z, vx = c.x - a.x, vy = c.y - a.y,
                 vz = c.z - a.z;
    double nx = uy * vz - uz * vy, ny = uz * vx - ux * vz, nz = ux * vy - uy * vx;
    const double len = std::sqrt(nx * nx + ny * ny + nz * nz);
    if (len <= 0) continue;
    if (nz < 0) nx = -nx, ny = -ny, nz = -nz;
    shade[k] = std::clamp((nx * lx + ny * ly + nz * lz) / len, 0.0, 1.0);
    valid[k] = 1;
  }
  return shade;
}

// For DEM inputs: the hillshade and the I1-I3 greys (power 4) as PNG rasters.
// The channel's DEM, re-read (nullopt for a mesh input, or when the DEM is gone: warned).
std::optional<DemResult> ReadChannelDem(const json& summary, size_t triangles, bool quiet) {
  if (!summary.contains("input") || !summary["input"].contains("dem")) return std::nullopt;
  const std::string path = summary["input"]["dem"].get<std::string>();
  if (!fs::exists(path)) {
    if (!quiet)
      std::fprintf(stderr, "terrainfo report: warning: %s: DEM no longer there; no rasters\n",
                   path.c_str());
    return std::nullopt;
  }
  DemResult dem = ImportDem(path);
  if (dem.mesh.NumTriangles() != triangles) {
    throw InputError(path + ": the DEM gives " + std::to_string(dem.mesh.NumTriangles()) +
                     " triangles, the channel " + std::to_string(triangles) + " (was it changed?)");
  }
  return dem;
}

json WriteDemImages(OutputDir& out, const DemResult& dem, const PolygonalTable& t) {
  fs::create_directories(out.File("img/hillshade.png").parent_path());
  std::vector<uint8_t> valid;
  const std::vector<double> shade = Hillshade(dem, valid);
  WriteGreyPng(out.File("img/hillshade.png").string(), dem.grid.width, dem.grid.height, shade,
               valid);
  json images = {
      {"hillshade", "img/hillshade.png"}, {"width", dem.grid.width}, {"height", dem.grid.height}};
  const std::pair<const char*, const std::vector<double>*> fields[] = {
      {"i1", &t.i1}, {"i2", &t.i2}, {"i3", &t.i3}};
  for (const auto& [name, values] : fields) {
    const std::vector<double> grey = CellValues(dem.grid, GreyShading(*values, 4.0));
    const std::string file = std::string("img/") + name + ".png";
    WriteGreyPng(out.File(file).string(), dem.grid.width, dem.grid.height, grey, valid);
    images[name] = file;
  }
  return images;
}

void CopyInto(OutputDir& out, const fs::path& src, const std::string& name) {
  const fs::path dst = out.File(name);
  fs::create_directories(dst.parent_path());
  std::error_code ec;
  fs::copy_file(src, dst, fs::copy_options::overwrite_existing, ec);
  if (ec) throw IoError(dst.string() + ": cannot copy " + src.string() + " (" + ec.message() + ")");
}

// The offscreen renders of terrainfo bestviews (summary.json "renders"), copied into img/ so the
// gallery stays inside the folder: {"RANK": "img/FILE"}.
json CopyRenders(OutputDir& out, const std::string& dir, const json& summary) {
  json renders = json::object();
  if (!summary.contains("renders") || !summary["renders"].is_array()) return renders;
  for (const auto& r : summary["renders"]) {
    if (!r.is_object() || !r.contains("file") || !r["file"].is_string() || !r.contains("rank"))
      continue;
    const fs::path file = fs::path(r["file"].get<std::string>()).filename();
    if (!fs::is_regular_file(fs::path(dir) / file)) continue;
    CopyInto(out, fs::path(dir) / file, "img/" + file.string());
    renders[r["rank"].dump()] = "img/" + file.string();
  }
  return renders;
}

// The model's own colours per triangle (docs/report.md, "Original texture"): a mesh input's
// textures, vertex colours or materials, or a DEM's orthophoto (--texture, else the one the channel
// or enhance run draped). `source` says which; nullopt when the model has none.
struct BaseColours {
  std::array<std::vector<double>, 3> rgb;
  json source;
  std::vector<std::unique_ptr<Image8>> images;  // the textures (stable addresses for `sources`)
  ColourSources sources;
  bool textured = false;  // some triangles have a texture image
};
std::optional<BaseColours> ReadBaseColours(const ReportArgs& a, const json& channel,
                                           const json& enhance, const std::optional<DemResult>& dem,
                                           const Mesh& mesh) {
  const json& input = channel.contains("input") ? channel["input"] : json::object();
  if (input.contains("mesh") && input["mesh"].is_string()) {
    const std::string path = input["mesh"].get<std::string>();
    if (!fs::exists(path)) {
      if (!a.quiet)
        std::fprintf(stderr, "terrainfo report: warning: %s: model no longer there; no texture\n",
                     path.c_str());
      return std::nullopt;
    }
    MeshImportOptions mo;
    mo.allow_missing_textures = true;  // the channel run accepted it; the report only shows it
    mo.allow_outside_textures = true;
    mo.print_warnings = false;  // the channel run printed them
    const ImportedMesh im = ImportMesh(path, mo);
    if (im.mesh.NumTriangles() != mesh.NumTriangles()) {
      throw InputError(path + ": the model gives " + std::to_string(im.mesh.NumTriangles()) +
                       " triangles, the channel " + std::to_string(mesh.NumTriangles()) +
                       " (was it changed?)");
    }
    BaseColours b;
    ColourSources& src = b.sources;
    src.uvs = im.uvs;
    src.triangle_uvs = im.triangle_uvs;
    src.triangle_material = im.triangle_material;
    src.vertex_colors = im.vertex_colors;
    json textures = json::array();
    std::map<std::string, const Image8*> read;  // the same file for several materials is read once
    for (const MeshMaterial& mat : im.materials) {
      const Image8* image = nullptr;
      if (mat.texture_found && !im.triangle_uvs.empty()) {
        auto [it, fresh] = read.try_emplace(mat.texture_path, nullptr);
        if (fresh) {
          b.images.push_back(std::make_unique<Image8>(ReadImage(mat.texture_path)));
          it->second = b.images.back().get();
          textures.push_back(mat.texture_path);
        }
        image = it->second;
      }
      src.material_images.push_back(image);
      src.material_kd.push_back(mat.diffuse);
      src.material_has_kd.push_back(mat.defined);
    }
    if (textures.empty() && im.vertex_colors.empty() && im.materials.empty()) return std::nullopt;
    const char* kind = !textures.empty()           ? "textures"
                       : !im.vertex_colors.empty() ? "vertex colours"
                                                   : "materials";
    b.rgb = TriangleColours(mesh, src);
    b.source = {{"kind", kind}, {"model", path}, {"textures", textures}};
    b.textured = !textures.empty();
    return b;
  }
  if (!dem) return std::nullopt;
  std::string ortho = a.texture;
  if (ortho.empty() && input.contains("texture") && input["texture"].contains("path")) {
    ortho = input["texture"]["path"].get<std::string>();
  }
  if (ortho.empty() && enhance.is_object() && enhance.contains("orthophoto") &&
      enhance["orthophoto"].contains("source")) {
    ortho = enhance["orthophoto"]["source"].get<std::string>();
  }
  if (ortho.empty()) return std::nullopt;
  if (!fs::exists(ortho)) {
    if (a.texture.empty()) {  // named by a run, not by the user: warn and show the tint
      if (!a.quiet)
        std::fprintf(stderr,
                     "terrainfo report: warning: %s: orthophoto no longer there; no texture\n",
                     ortho.c_str());
      return std::nullopt;
    }
    throw InputError("--texture " + ortho + ": no such file");
  }
  OrthoOptions oo;
  oo.max_texture_side = 4096;  // per-triangle means need no more than the DEM's own resolution
  oo.quiet = a.quiet;
  DrapedTexture d = DrapeOrthophoto(ortho, dem->grid, oo);
  BaseColours b;
  ColourSources& src = b.sources;
  DemUvs(dem->grid, mesh.NumTriangles(), src.uvs, src.triangle_uvs);
  src.triangle_material.assign(mesh.NumTriangles(), 0);
  b.images.push_back(std::make_unique<Image8>(std::move(d.image)));
  src.material_images.push_back(b.images.back().get());
  src.material_kd.push_back({1, 1, 1});
  src.material_has_kd.push_back(false);
  b.rgb = TriangleColours(mesh, src);
  b.source = {{"kind", "orthophoto"},
              {"orthophoto", fs::absolute(ortho).string()},
              {"coverage", d.coverage}};
  b.textured = true;
  return b;
}

// An image with alpha composited over mid-grey, without its alpha channel (WebGL would draw
// transparent texels black: the orthophoto's no-data at the edge of its coverage).
Image8 OverGrey(const Image8& in) {
  const int c = in.channels, out_c = c == 2 ? 1 : 3;
  Image8 out{in.width, in.height, out_c,
             std::vector<uint8_t>(in.NumPixels() * static_cast<size_t>(out_c))};
  for (size_t k = 0; k < in.NumPixels(); ++k) {
    const uint8_t* p = in.pixels.data() + k * static_cast<size_t>(c);
    const double a = p[c - 1] / 255.0;
    for (int q = 0; q < out_c; ++q) {
      out.pixels[k * static_cast<size_t>(out_c) + static_cast<size_t>(q)] =
          static_cast<uint8_t>(std::lround(a * p[q] + (1 - a) * 128));
    }
  }
  return out;
}

// The viewer's textures: each image scaled to at most 4096 texels a side, written into img/ as
// JPEG (alpha composited over grey) and embedded in data.js as the file's bytes (a file:// page
// cannot hand its own image files to WebGL; a data: URL it can).
json WriteViewerTextures(OutputDir& out, const std::vector<const Image8*>& images,
                         std::vector<report::Buffer>& buffers) {
  json list = json::array();
  for (size_t k = 0; k < images.size(); ++k) {
    Image8 small = DownsampleToFit(*images[k], 4096);
    if (small.HasAlpha()) small = OverGrey(small);
    const std::string file = "img/texture_" + std::to_string(k) + ".jpg";
    fs::create_directories(out.File(file).parent_path());
    WriteJpeg(out.File(file).string(), small, 90);
    const std::string bytes = ReadFileBytes(out.File(file).string());
    const std::string name = "texture_" + std::to_string(k);
    buffers.push_back(report::Uint8Buffer(name, std::vector<uint8_t>(bytes.begin(), bytes.end())));
    list.push_back({{"buffer", name},
                    {"mime", "image/jpeg"},
                    {"file", file},
                    {"width", small.width},
                    {"height", small.height},
                    {"source_width", images[k]->width},
                    {"source_height", images[k]->height}});
  }
  return list;
}

// Obscurances W of every triangle (1 = open) by ray casting, with enhance's settings when its
// blend used obscurances (the viewer's blend then matches enhanced.* within the budget), else
// --obscurance-*.
struct Obscurances {
  std::vector<double> w;
  json info;
};
std::optional<Obscurances> ComputeReportObscurance(const ReportArgs& a, const json& enhance,
                                                   const Mesh& mesh) {
  ObscuranceOptions oo;
  oo.rays = a.obscurance_rays;
  oo.max_distance_fraction = a.obscurance_distance;
  oo.threads = a.threads;
  const bool from_enhance = enhance.is_object() &&
                            enhance.value("measure", std::string()) == "obscurance" &&
                            enhance.contains("obscurance");
  if (from_enhance) {
    oo.rays = enhance["obscurance"].value("rays_per_triangle", oo.rays);
    oo.max_distance_fraction =
        enhance["obscurance"].value("max_distance_fraction", oo.max_distance_fraction);
  }
  if (oo.rays == 0) return std::nullopt;
  oo.Check();
  const auto t0 = std::chrono::steady_clock::now();
  const RayCaster caster(mesh);
  ObscuranceResult r =
      ComputeObscurance(mesh, oo, [&caster](const Vec3d& o, const Vec3d& d, double t_max) {
        const auto hit = caster.Cast(o, d, 0.0);
        return hit && hit->t <= t_max ? std::optional<double>(hit->t) : std::nullopt;
      });
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!a.quiet) {
    std::fprintf(stderr,
                 "terrainfo report: obscurances of %zu triangles (%d rays each) in %.1f s\n",
                 mesh.NumTriangles(), oo.rays, seconds);
  }
  return Obscurances{std::move(r.obscurance),
                     {{"rays_per_triangle", oo.rays},
                      {"max_distance_fraction", oo.max_distance_fraction},
                      {"max_distance_m", r.max_distance_m},
                      {"settings_from", from_enhance ? "enhance" : "report"},
                      {"seconds", seconds}}};
}

// Per-vertex RGBA (sRGB 8-bit; alpha 0 where the model has no colour) of per-triangle colours.
std::vector<uint8_t> VertexRgba(const Mesh& mesh, const std::vector<double>& r,
                                const std::vector<double>& g, const std::vector<double>& b) {
  const std::vector<double> vr = VertexValues(mesh, r), vg = VertexValues(mesh, g),
                            vb = VertexValues(mesh, b);
  std::vector<uint8_t> out(mesh.NumVertices() * 4, 0);
  auto byte = [](double x) {
    return static_cast<uint8_t>(std::lround(std::clamp(x, 0.0, 1.0) * 255.0));
  };
  for (size_t k = 0; k < mesh.NumVertices(); ++k) {
    if (!std::isfinite(vr[k]) || !std::isfinite(vg[k]) || !std::isfinite(vb[k])) continue;
    out[4 * k] = byte(vr[k]), out[4 * k + 1] = byte(vg[k]), out[4 * k + 2] = byte(vb[k]),
            out[4 * k + 3] = 255;
  }
  return out;
}

// The channel's cameras (cameras.json, in viewpoints.csv's order), centres relative to the frame
// origin like the viewer's positions: the best views' frusta and jumps use the real poses. Null
// for a channel folder written before cameras.json existed (the viewer then aims at the centre).
json ReadCameras(const fs::path& path, const Vec3d& origin, const json& viewpoints) {
  if (!fs::exists(path)) return nullptr;
  json cams;
  try {
    cams = json::parse(ReadFileBytes(path.string()));
  } catch (const json::exception& e) {
    throw InputError(path.string() + ": not valid JSON (" + e.what() + ")");
  }
  const size_t n = viewpoints["names"].size();
  if (!cams.is_array() || cams.size() != n) {
    throw InputError(path.string() + ": expected an array of " + std::to_string(n) +
                     " cameras (one per line of viewpoints.csv)");
  }
  json out = json::array();
  for (size_t k = 0; k < n; ++k) {
    const json& c = cams[k];
    for (const char* f : {"center", "R", "fx", "fy", "cx", "cy", "width", "height"}) {
      if (!c.contains(f))
        throw InputError(path.string() + ": camera " + std::to_string(k) + ": no field " + f);
    }
    const double o[3] = {origin.x, origin.y, origin.z};
    json centre = json::array();
    for (size_t i = 0; i < 3; ++i) centre.push_back(c["center"][i].get<double>() - o[i]);
    out.push_back({{"center", centre},
                   {"R", c["R"]},
                   {"fx", c["fx"]},
                   {"fy", c["fy"]},
                   {"cx", c["cx"]},
                   {"cy", c["cy"]},
                   {"width", c["width"]},
                   {"height", c["height"]}});
  }
  return out;
}

json FileLinks(const std::string& dir, const json& summary) {
  json links = json::array();
  if (!summary.contains("outputs")) return links;
  for (const auto& f : summary["outputs"]) {
    if (!f.is_string()) continue;
    const fs::path p = RecordedPath(fs::path(dir) / f.get<std::string>());
    links.push_back({{"name", f.get<std::string>()}, {"href", "file://" + p.string()}});
  }
  return links;
}

}  // namespace

int RunReport(const ReportArgs& a) {
  const auto t0 = std::chrono::steady_clock::now();
  if (a.channel.empty())
    throw InputError("--channel: required (a folder written by terrainfo channel)");
  if (a.out.empty()) throw InputError("--out: required");
  NamedInputs inputs = {{"--channel", a.channel},
                        {"--enhance", a.enhance},
                        {"--bestviews", a.bestviews},
                        {"--texture", a.texture}};
  for (const auto& i : RecordedInputs("--channel", a.channel)) inputs.push_back(i);
  GuardOutput(a.out, inputs);
  const json channel = ReadSummary(a.channel, "--channel", "channel");
  const json enhance = a.enhance.empty() ? json() : ReadSummary(a.enhance, "--enhance", "enhance");
  const json bestviews =
      a.bestviews.empty() ? json() : ReadSummary(a.bestviews, "--bestviews", "bestviews");
  DecimateOptions dopt;
  dopt.max_triangles = a.max_triangles;
  dopt.Check();

  const std::string ply = (fs::path(a.channel) / "polygonal.ply").string();
  if (!fs::exists(ply))
    throw InputError("--channel " + a.channel +
                     ": no polygonal.ply (expected a terrainfo channel output folder)");
  MeshImportOptions quiet_import;
  quiet_import.print_warnings = false;  // the channel run printed them
  const Mesh mesh = ImportMesh(ply, quiet_import).mesh;
  const PolygonalTable table =
      ReadPolygonalCsv((fs::path(a.channel) / "polygonal.csv").string(), mesh.NumTriangles());
  std::vector<float> centres;
  const json viewpoints =
      ReadViewpoints(fs::path(a.channel) / "viewpoints.csv", mesh.frame.origin, centres);
  const json best = bestviews.is_null() ? json() : ReadBestViews(a.bestviews, bestviews);
  if (!best.is_null() && !best["compare"].get<bool>())
    CheckSameChannel(a.bestviews, bestviews, best, channel, viewpoints);
  const report::WebAssets web = report::FindWebAssets();

  const std::optional<DemResult> dem = ReadChannelDem(channel, mesh.NumTriangles(), a.quiet);
  const std::optional<BaseColours> colours = ReadBaseColours(a, channel, enhance, dem, mesh);
  // Fields carried through decimation: I1-I3, then r, g, b.
  std::vector<std::vector<double>> fields = {table.i1, table.i2, table.i3};
  const size_t colour_field = fields.size();
  if (colours) fields.insert(fields.end(), colours->rgb.begin(), colours->rgb.end());
  const DecimateResult d = DecimateForViewer(mesh, fields, dopt);
  // Obscurances of the geometry the viewer draws (the model itself within the budget), so that
  // their cost is bounded by --max-triangles.
  const std::optional<Obscurances> obscurance = ComputeReportObscurance(a, enhance, d.mesh);
  // Within the budget a textured model keeps its UVs and shows its real textures; decimated, it
  // shows each triangle's mean colour per vertex (docs/report.md, "Original texture").
  std::optional<TexturedViewerMesh> split;
  if (colours && colours->textured && !d.decimated) {
    std::vector<bool> coloured(mesh.NumTriangles());
    for (size_t z = 0; z < coloured.size(); ++z) coloured[z] = std::isfinite(colours->rgb[0][z]);
    split = SplitForTextures(mesh, colours->sources, coloured);
  }
  // Per viewer vertex: the d.mesh vertex it shows.
  auto per_vertex = [&split](auto values, size_t width) {
    if (!split) return values;
    decltype(values) out;
    out.reserve(split->source_vertex.size() * width);
    for (uint32_t v : split->source_vertex) {
      for (size_t c = 0; c < width; ++c) out.push_back(values[v * width + c]);
    }
    return out;
  };
  std::vector<float> positions;
  positions.reserve(d.mesh.NumVertices() * 3);
  for (const Vec3f& v : d.mesh.vertices) positions.insert(positions.end(), {v.x, v.y, v.z});
  positions = per_vertex(positions, 3);
  std::vector<uint32_t> indices;
  indices.reserve(d.mesh.NumTriangles() * 3);
  for (const auto& t : split ? split->triangles : d.mesh.triangles)
    indices.insert(indices.end(), t.begin(), t.end());

  OutputDir out(a.out);
  json meta;
  meta["terrainfo_version"] = TERRAINFO_VERSION;
  meta["channel"] = channel;
  meta["channel_folder"] = RecordedPath(a.channel).string();
  meta["channel_files"] = FileLinks(a.channel, channel);
  meta["enhance"] = enhance;
  if (!enhance.is_null()) meta["enhance_files"] = FileLinks(a.enhance, enhance);
  meta["bestviews"] = best;
  if (!bestviews.is_null()) {
    meta["bestviews_files"] = FileLinks(a.bestviews, bestviews);
    meta["bestviews"]["renders"] = CopyRenders(out, a.bestviews, bestviews);
  }
  meta["viewpoints"] = viewpoints;
  meta["cameras"] =
      ReadCameras(fs::path(a.channel) / "cameras.json", mesh.frame.origin, viewpoints);
  meta["mesh"] = {{"triangles", mesh.NumTriangles()},
                  {"vertices", mesh.NumVertices()},
                  {"viewer_triangles", d.mesh.NumTriangles()},
                  {"viewer_vertices", d.mesh.NumVertices()},
                  {"decimated", d.decimated},
                  {"decimation", d.decimated ? "vertex clustering" : "none"},
                  {"cell_size_m", d.cell_size_m},
                  {"max_triangles", a.max_triangles}};
  meta["histograms"] = {{"i1", Histogram(table.i1, 40)},
                        {"i2", Histogram(table.i2, 40)},
                        {"i3", Histogram(table.i3, 40)},
                        {"p", Histogram(table.p, 40)}};
  meta["dem_images"] = dem ? WriteDemImages(out, *dem, table) : json();
  meta["base_colours"] = colours ? colours->source : json();
  meta["obscurance"] = obscurance ? obscurance->info : json();
  meta["libraries"] = web.libraries_found;
  std::vector<report::Buffer> buffers = {
      report::Float32Buffer("positions", positions),
      report::Uint32Buffer("indices", indices),
      report::Float32Buffer("s_i1", per_vertex(VertexScale(d.mesh, d.face_fields[0]), 1)),
      report::Float32Buffer("s_i2", per_vertex(VertexScale(d.mesh, d.face_fields[1]), 1)),
      report::Float32Buffer("s_i3", per_vertex(VertexScale(d.mesh, d.face_fields[2]), 1)),
      report::Float32Buffer("viewpoints", centres)};
  if (obscurance) {
    std::vector<double> inv(
        obscurance->w.size());  // 1 − W, scaled like the measures: bright = open
    for (size_t z = 0; z < inv.size(); ++z) inv[z] = 1.0 - obscurance->w[z];
    buffers.push_back(
        report::Float32Buffer("s_obscurance", per_vertex(VertexScale(d.mesh, inv), 1)));
  }
  if (colours && split) {
    // Colours averaged over each viewer vertex's own triangles, so that a vertex split between a
    // textured and a plain material takes the plain one's colour only.
    Mesh vm;
    for (uint32_t v : split->source_vertex) vm.vertices.push_back(d.mesh.vertices[v]);
    vm.triangles = split->triangles;
    std::array<std::vector<double>, 3> rgb;
    for (size_t c = 0; c < 3; ++c) {
      for (uint32_t z : split->source_triangle)
        rgb[c].push_back(d.face_fields[colour_field + c][z]);
    }
    buffers.push_back(report::Uint8Buffer("base_rgba", VertexRgba(vm, rgb[0], rgb[1], rgb[2])));
  } else if (colours) {
    buffers.push_back(report::Uint8Buffer(
        "base_rgba", VertexRgba(d.mesh, d.face_fields[colour_field],
                                d.face_fields[colour_field + 1], d.face_fields[colour_field + 2])));
  }
  if (split) {
    std::vector<float> uv;
    uv.reserve(split->uvs.size() * 2);
    for (const auto& t : split->uvs) uv.insert(uv.end(), {t[0], t[1]});
    buffers.push_back(report::Float32Buffer("uv", uv));
    buffers.push_back(report::Uint8Buffer("textured", split->textured));
    json groups = json::array();
    for (const auto& g : split->groups) groups.push_back({g.first_triangle, g.count, g.texture});
    meta["textured_mesh"] = {{"groups", groups},
                             {"textures", WriteViewerTextures(out, split->images, buffers)}};
  }
  const std::string meta_text = meta.dump(-1, ' ', false, json::error_handler_t::replace);
  WriteTextFile(out.File("data.js").string(), report::DataScript(meta_text, buffers));
  for (const char* f : {"index.html", "viewer.js", "report.css"}) CopyInto(out, web.dir / f, f);
  if (web.libraries_found) {
    for (const auto& [src, name] : web.library_files) CopyInto(out, src, name);
  } else {
    Warn("report: " + web.libraries_hint);  // not hidden by --quiet: the report lacks its viewer
  }
  json rj = {
      {"command", "report"},
      {"terrainfo_version", TERRAINFO_VERSION},
      {"channel", RecordedPath(a.channel).string()},
      {"mesh", meta["mesh"]},
      {"libraries", web.libraries_found},
      {"seconds", std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()}};
  if (!a.enhance.empty()) rj["enhance"] = RecordedPath(a.enhance).string();
  if (!a.bestviews.empty()) rj["bestviews"] = RecordedPath(a.bestviews).string();
  WriteTextFile(out.File("report.json").string(), rj.dump(2) + "\n");
  out.Commit();
  const fs::path index = RecordedPath(fs::path(a.out) / "index.html");
  if (a.print_path) std::printf("terrainfo report: %s\n", index.c_str());
  if (!a.quiet) {
    std::fprintf(stderr, "terrainfo report: %zu triangles in the viewer (of %zu%s)\n",
                 d.mesh.NumTriangles(), mesh.NumTriangles(),
                 d.decimated ? ", decimated by vertex clustering" : "");
  }
  return kExitOk;
}

void AddReportCommand(CLI::App& app, Action& action) {
  auto a = std::make_shared<ReportArgs>();
  CLI::App* cmd = app.add_subcommand(
      "report",
      "Write an offline HTML report (REPORT/index.html, opens from disk with no server): run "
      "summary,\n"
      "a WebGL viewer (texture, I1, I2, I3, obscurance, enhanced blend; viewpoints; best views as\n"
      "frusta), the best-view gallery and gain/coverage chart, histograms and, for DEMs, the "
      "measure\n"
      "rasters beside a hillshade. Meshes over --max-triangles are decimated for the viewer "
      "(docs/report.md).");
  cmd->add_option("--channel", a->channel, "Folder written by terrainfo channel")->required();
  cmd->add_option("--enhance", a->enhance, "Folder written by terrainfo enhance (optional)");
  cmd->add_option("--bestviews", a->bestviews, "Folder written by terrainfo bestviews (optional)");
  cmd->add_option("--max-triangles", a->max_triangles,
                  "Triangle budget of the viewer (100 to 100000000)")
      ->check(CLI::Range(size_t{100}, size_t{100'000'000}))
      ->capture_default_str();
  cmd->add_option(
      "--texture", a->texture,
      "DEM inputs: orthophoto shown as the original texture (default: the one the channel or "
      "enhance run draped)");
  cmd->add_option(
         "--obscurance-rays", a->obscurance_rays,
         "Obscurance in the viewer: rays per triangle (0 = none; enhance's settings when its "
         "measure was obscurance)")
      ->capture_default_str();
  cmd->add_option("--obscurance-distance", a->obscurance_distance,
                  "Obscurance: d_max as a fraction of the bounding radius")
      ->capture_default_str();
  cmd->add_option("--threads", a->threads, "Worker threads for the obscurances (0 = all cores)")
      ->capture_default_str();
  cmd->add_option("--out", a->out, "Report folder (created; written only on success)")->required();
  cmd->add_flag("-q,--quiet", a->quiet, "No progress on stderr");
  cmd->callback([a, &action] { action = [a] { return RunReport(*a); }; });
}

}  // namespace terrainfo::cli
