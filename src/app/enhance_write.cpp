// The enhance job's files (app/enhance_steps.h): the bakes planned, the textures and the
// orthophoto enhanced, the models exported and summary.json.
#include <filesystem>
#include <set>
#include <utility>

#include "src/app/enhance_steps.h"
#include "src/app/outputs.h"
#include "src/core/error.h"
#include "src/core/stop.h"
#include "terrain/export.h"
#include "texture/atlas_bake.h"
#include "texture/image_io.h"

namespace terrainfo::app::enhance {

namespace fs = std::filesystem;
using json = nlohmann::json;

Model PlanModel(const JobInput& input, const std::string& texture,
                std::optional<DrapedTexture>& drape) {
  const Mesh& mesh = input.mesh();
  Model m;
  TexturedMesh& tm = m.exported;
  tm.mesh = &mesh;
  if (input.meshed) {
    const ImportedMesh& im = *input.meshed;
    tm.uvs = im.uvs;
    tm.triangle_uvs = im.triangle_uvs;
    tm.triangle_material = im.triangle_material;
    m.given_colours = im.vertex_colors;
    std::vector<std::string> textures;
    for (const MeshMaterial& mat : im.materials)
      textures.push_back(mat.texture_found ? mat.texture_path : std::string());
    BakePlan plan = PlanTextureBakes(textures, tm.triangle_material, tm.triangle_uvs);
    for (size_t k = 0; k < im.materials.size(); ++k) {
      const MeshMaterial& mat = im.materials[k];
      tm.materials.push_back({mat.name, mat.diffuse, plan.material_outputs[k]});
    }
    for (TextureBake& b : plan.bakes) m.bakes.push_back({std::move(b), std::nullopt});
  } else if (drape) {
    DemUvs(input.dem->grid, mesh.NumTriangles(), tm.uvs, tm.triangle_uvs);
    tm.materials.push_back({"orthophoto", {1, 1, 1}, "texture_enhanced.png"});
    tm.triangle_material.assign(mesh.NumTriangles(), 0);
    Bake b{{texture, "texture_enhanced.png", {}}, std::move(drape->image)};
    b.plan.triangles.resize(mesh.NumTriangles());
    for (size_t z = 0; z < mesh.NumTriangles(); ++z) b.plan.triangles[z] = static_cast<uint32_t>(z);
    m.bakes.push_back(std::move(b));
  }
  for (const Bake& b : m.bakes) m.textured = m.textured || !b.plan.triangles.empty();
  return m;
}

json WriteTextures(OutputDir& out, Model& model, const GreyField& field, const BlendOptions& blend,
                   int threads, const JobProgress& progress) {
  const TexturedMesh& tm = model.exported;  // its materials' texture_alpha set below
  json textures = json::array();
  for (Bake& b : model.bakes) {
    if (b.plan.triangles.empty()) continue;
    CheckStop();  // between textures (core/stop.h)
    const Stopwatch clock;
    Image8 result;
    json entry = {{"source", b.plan.source},
                  {"output", b.plan.output},
                  {"width", b.image->width},
                  {"height", b.image->height},
                  {"triangles", b.plan.triangles.size()}};
    if (blend.mode == BlendMode::kEqualize) {
      result = EqualizeImage(*b.image, blend.opacity);
    } else {
      BakeOptions bo;
      bo.blend = blend;
      bo.threads = threads;
      BakeResult r = BakeAtlas(
          *b.image, AtlasTriangles(*tm.mesh, field, tm.uvs, tm.triangle_uvs, b.plan.triangles), bo);
      entry["covered_texels"] = r.covered_texels;
      entry["padded_texels"] = r.padded_texels;
      result = std::move(r.image);
    }
    bool alpha = false;
    if (result.channels == 4 || result.channels == 2) {
      const size_t n = result.NumPixels(), c = static_cast<size_t>(result.channels);
      for (size_t k = 0; k < n && !alpha; ++k) alpha = result.pixels[k * c + c - 1] < 255;
    }
    for (ExportMaterial& mat : model.exported.materials) {
      if (mat.texture_file == b.plan.output) mat.texture_alpha = alpha;
    }
    WritePng(out.File(b.plan.output).string(), result);
    entry["seconds"] = clock.Seconds();
    textures.push_back(entry);
    progress.Print("enhance: %s -> %s (%d x %d) in %.1f s", b.plan.source.c_str(),
                   b.plan.output.c_str(), b.image->width, b.image->height, clock.Seconds());
    b.image.reset();
  }
  return textures;
}

json WriteOrthophoto(OutputDir& out, const std::string& texture, const JobInput& input,
                     const GreyField& field, const BlendOptions& blend, int threads,
                     const JobProgress& progress) {
  const Mesh& mesh = input.mesh();
  const DemGrid& grid = input.dem->grid;
  std::vector<double> grey;
  if (field.smooth) {
    std::vector<std::array<float, 2>> uvs;
    std::vector<std::array<uint32_t, 3>> triangle_uvs;
    DemUvs(grid, mesh.NumTriangles(), uvs, triangle_uvs);
    grey = UvPointGreys(mesh, field, triangle_uvs, uvs.size());
  } else {
    grey = CellValues(grid, field.face);
  }
  const EnhancedOrtho r = WriteEnhancedOrthophoto(
      texture, grid, grey, field.smooth,
      [&](Image8& image, const std::vector<float>& g) {
        if (blend.mode == BlendMode::kEqualize) {
          image = EqualizeImage(image, blend.opacity);
        } else {
          image = BlendImage(image, g, blend, threads);
        }
      },
      out.File("orthophoto_enhanced.tif").string(), progress.quiet());
  return {{"source", fs::absolute(texture).string()},
          {"output", "orthophoto_enhanced.tif"},
          {"pixels", r.pixels},
          {"enhanced_pixels", r.enhanced_pixels},
          {"outside_pixels", r.outside_pixels}};
}

void WriteExports(OutputDir& out, const TexturedMesh& exported, const std::string& measure,
                  const std::vector<double>& values, const GreyField& field, bool textured,
                  MeshAxes obj_axes) {
  TexturedMesh tm = exported;
  // A textured model carries its enhancement in the texture: vertex colours as well would enhance
  // it twice in viewers that multiply both (MeshLab).
  if (textured) tm.vertex_colors.clear();
  tm.face_fields = {{measure, values}, {"grey", field.face}};
  tm.vertex_fields = {{"grey", field.vertex}};
  tm.quality = "grey";
  WriteColoredPly(out.File("enhanced.ply").string(), tm);
  TexturedMesh plain = std::move(tm);
  plain.face_fields.clear();
  plain.vertex_fields.clear();
  plain.quality.clear();
  WriteObj(out.File("enhanced.obj").string(), out.File("enhanced.mtl").string(), plain, obj_axes);
  WriteGlb(out.File("enhanced.glb").string(), plain, out.staging().string());
  WriteFrameJson(out.File("frame.json").string(), exported.mesh->frame,
                 {{"enhanced.obj", obj_axes},
                  {"enhanced.ply", MeshAxes::kZUp},
                  {"enhanced.glb", MeshAxes::kYUp}});
}

void WriteEnhanceSummary(OutputDir& out, json& summary, bool channel_folder) {
  if (!channel_folder) {
    summary = WriteSummary(out, std::move(summary));
    return;
  }
  // As WriteSummary, with the channel job's folder listed as one entry, last.
  std::vector<std::string> outputs = {"summary.json"};
  for (const std::string& f : out.Files()) {
    if (f != "summary.json" && f != "channel") outputs.push_back(f);
  }
  outputs.push_back("channel/");
  summary["outputs"] = outputs;
  WriteTextFile(out.File("summary.json").string(),
                summary.dump(2, ' ', false, json::error_handler_t::replace) + "\n");
  const std::vector<std::string> staged = out.StagedFiles();
  const std::set<std::string> listed(outputs.begin(), outputs.end());
  for (const std::string& f : staged) {
    if (!listed.count(f) && f.rfind("channel/", 0) != 0)
      throw IoError(out.destination().string() + ": " + f + " written but not listed");
  }
  const std::set<std::string> present(staged.begin(), staged.end());
  for (const std::string& f : outputs) {
    if (f != "channel/" && !present.count(f))
      throw IoError(out.destination().string() + ": " + f + " listed but not written");
  }
}

}  // namespace terrainfo::app::enhance
