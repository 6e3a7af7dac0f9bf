// The report job's images and viewer data (app/report_steps.h): the model's own colours, the DEM
// rasters, the copied renders and the viewer's textures.
#include <algorithm>
#include <cmath>
#include <map>

#include "src/app/report_steps.h"
#include "src/core/error.h"
#include "terrain/export.h"
#include "terrain/mesh_import.h"
#include "terrain/orthophoto.h"
#include "texture/hillshade.h"
#include "texture/image_io.h"
#include "texture/shading.h"

namespace terrainfo::app::report_job {

namespace fs = std::filesystem;
using json = nlohmann::json;

std::vector<float> VertexScale(const Mesh& mesh, const std::vector<double>& per_triangle) {
  const std::vector<double> s = ScaleToUnit(VertexValues(mesh, per_triangle));
  std::vector<float> out(s.size());
  for (size_t k = 0; k < s.size(); ++k)
    out[k] = std::isfinite(s[k]) ? static_cast<float>(s[k]) : 1.0f;
  return out;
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

json WriteDemImages(OutputDir& out, const DemResult& dem, const PolygonalTable& t) {
  fs::create_directories(out.File("img/hillshade.png").parent_path());
  std::vector<uint8_t> valid;
  const std::vector<double> shade = Hillshade(dem.mesh, dem.grid, valid);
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

std::optional<BaseColours> ReadBaseColours(const ReportOptions& a, const json& channel,
                                           const json& enhance, const std::optional<DemResult>& dem,
                                           const Mesh& mesh, const JobProgress& progress) {
  const json& input = channel.contains("input") ? channel["input"] : json::object();
  if (input.contains("mesh") && input["mesh"].is_string()) {
    const std::string path = input["mesh"].get<std::string>();
    if (!fs::exists(path)) {
      progress.Print("terrainfo report: warning: %s: model no longer there; no texture",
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
      progress.Print("terrainfo report: warning: %s: orthophoto no longer there; no texture",
                     ortho.c_str());
      return std::nullopt;
    }
    throw FieldError("texture", ortho, "no such file");
  }
  OrthoOptions oo;
  oo.max_texture_side = 4096;  // per-triangle means need no more than the DEM's own resolution
  oo.quiet = progress.quiet();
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

namespace {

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

}  // namespace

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

}  // namespace terrainfo::app::report_job
