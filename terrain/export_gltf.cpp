// glTF 2.0 binary (.glb) export of an enhanced mesh (terrain/export_textured.h), written to the
// Khronos glTF 2.0 specification: a 12-byte header, a JSON chunk padded with spaces and a BIN chunk
// padded with zeros, both to 4 bytes; every bufferView offset 4-byte aligned.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "src/core/error.h"
#include "src/core/text.h"
#include "terrain/export_textured.h"

namespace terrainfo {
namespace {

using json = nlohmann::json;
constexpr int kFloat = 5126, kUint = 5125;
constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;

double SrgbToLinear(double s) {
  return s <= 0.04045 ? s / 12.92 : std::pow((s + 0.055) / 1.055, 2.4);
}

class Builder {
 public:
  json doc;
  std::string bin;

  Builder() {
    doc["asset"] = {{"version", "2.0"}, {"generator", "terrainfo enhance"}};
    doc["buffers"] = json::array();
    doc["bufferViews"] = json::array();
    doc["accessors"] = json::array();
  }
  // Appends bytes as a bufferView (4-byte aligned); returns its index.
  int View(const void* data, size_t n, int target) {
    while (bin.size() % 4) bin += '\0';
    json v = {{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", n}};
    if (target) v["target"] = target;
    bin.append(static_cast<const char*>(data), n);
    doc["bufferViews"].push_back(v);
    return static_cast<int>(doc["bufferViews"].size()) - 1;
  }
  int Accessor(const std::vector<float>& values, int comps, const char* type, bool minmax) {
    const int view = View(values.data(), values.size() * sizeof(float), kArrayBuffer);
    json a = {{"bufferView", view},
              {"componentType", kFloat},
              {"count", values.size() / static_cast<size_t>(comps)},
              {"type", type}};
    if (minmax) {
      std::vector<float> lo(static_cast<size_t>(comps), INFINITY),
          hi(static_cast<size_t>(comps), -INFINITY);
      for (size_t k = 0; k < values.size(); ++k) {
        lo[k % static_cast<size_t>(comps)] =
            std::min(lo[k % static_cast<size_t>(comps)], values[k]);
        hi[k % static_cast<size_t>(comps)] =
            std::max(hi[k % static_cast<size_t>(comps)], values[k]);
      }
      a["min"] = lo;
      a["max"] = hi;
    }
    doc["accessors"].push_back(a);
    return static_cast<int>(doc["accessors"].size()) - 1;
  }
  int Indices(const std::vector<uint32_t>& idx) {
    const int view = View(idx.data(), idx.size() * sizeof(uint32_t), kElementArrayBuffer);
    doc["accessors"].push_back({{"bufferView", view},
                                {"componentType", kUint},
                                {"count", idx.size()},
                                {"type", "SCALAR"}});
    return static_cast<int>(doc["accessors"].size()) - 1;
  }
};

std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path + ": cannot read the texture to embed");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// One primitive: the triangles of one material, vertices split per (vertex, uv) corner pair.
struct Primitive {
  std::vector<float> pos, uv, color;
  std::vector<uint32_t> idx;
  std::map<std::pair<uint32_t, uint32_t>, uint32_t> corner;  // (vertex, uv) -> primitive vertex
};

void AddCorner(Primitive& p, const TexturedMesh& m, uint32_t v, uint32_t uv, bool textured,
               bool coloured) {
  const auto key = std::make_pair(v, textured ? uv : 0u);
  auto [it, fresh] = p.corner.try_emplace(key, static_cast<uint32_t>(p.pos.size() / 3));
  if (fresh) {
    const Vec3f& x = m.mesh->vertices[v];
    p.pos.insert(p.pos.end(), {x.x, x.z, -x.y});  // z-up -> glTF y-up
    if (textured) p.uv.insert(p.uv.end(), {m.uvs[uv][0], 1.0f - m.uvs[uv][1]});  // glTF v down
    if (coloured) {
      for (int c = 0; c < 3; ++c) {
        p.color.push_back(
            static_cast<float>(SrgbToLinear(m.vertex_colors[v][static_cast<size_t>(c)] / 255.0)));
      }
    }
  }
  p.idx.push_back(it->second);
}

}  // namespace

void WriteGlb(const std::string& path, const TexturedMesh& m, const std::string& texture_dir) {
  const Mesh& mesh = *m.mesh;
  const bool coloured = !m.vertex_colors.empty() && m.vertex_colors.size() == mesh.NumVertices();
  // Group triangles: key = material (kNone for none) and whether textured.
  std::map<std::pair<uint32_t, bool>, Primitive> prims;
  for (size_t z = 0; z < mesh.NumTriangles(); ++z) {
    const bool textured = m.Textured(z);
    const uint32_t mat = m.triangle_material.empty() ? TexturedMesh::kNone : m.triangle_material[z];
    Primitive& p = prims[{mat, textured}];
    for (int k = 0; k < 3; ++k) {
      const uint32_t uv = textured ? m.triangle_uvs[z][static_cast<size_t>(k)] : 0;
      AddCorner(p, m, mesh.triangles[z][static_cast<size_t>(k)], uv, textured,
                coloured && !textured);
    }
  }
  Builder b;
  const Frame& f = mesh.frame;
  b.doc["asset"]["extras"] = {{"origin", {f.origin.x, f.origin.y, f.origin.z}},
                              {"crs", f.crs_name},
                              {"crs_wkt", f.crs_wkt},
                              {"frame", f.Describe()},
                              {"axes", "glTF (x, y, z) = terrainfo (x, z, -y) relative to origin"}};
  std::map<std::string, int> texture_of;  // file -> glTF texture index
  json materials = json::array(), primitives = json::array();
  for (auto& [key, p] : prims) {
    const auto [mat, textured] = key;
    json material = {{"doubleSided", true}};
    json pbr = {{"metallicFactor", 0.0}, {"roughnessFactor", 1.0}};
    if (mat != TexturedMesh::kNone) {
      material["name"] = m.materials[mat].name;
      const auto& d = m.materials[mat].diffuse;
      if (!textured && !coloured) pbr["baseColorFactor"] = {d[0], d[1], d[2], 1.0};
    }
    if (textured) {
      const std::string& file = m.materials[mat].texture_file;
      auto it = texture_of.find(file);
      if (it == texture_of.end()) {
        const std::string png = ReadBytes((std::filesystem::path(texture_dir) / file).string());
        const int view = b.View(png.data(), png.size(), 0);
        b.doc["images"].push_back(
            {{"bufferView", view}, {"mimeType", "image/png"}, {"name", file}});
        b.doc["textures"].push_back({{"sampler", 0}, {"source", b.doc["images"].size() - 1}});
        it = texture_of.emplace(file, static_cast<int>(b.doc["textures"].size()) - 1).first;
      }
      pbr["baseColorTexture"] = {{"index", it->second}};
    }
    // Consistent with the texture: blended only where some texel is (partly) transparent.
    material["alphaMode"] = textured && m.materials[mat].texture_alpha ? "BLEND" : "OPAQUE";
    material["pbrMetallicRoughness"] = pbr;
    materials.push_back(material);
    json attributes = {{"POSITION", b.Accessor(p.pos, 3, "VEC3", true)}};
    if (textured) attributes["TEXCOORD_0"] = b.Accessor(p.uv, 2, "VEC2", false);
    if (!p.color.empty()) attributes["COLOR_0"] = b.Accessor(p.color, 3, "VEC3", false);
    primitives.push_back({{"attributes", attributes},
                          {"indices", b.Indices(p.idx)},
                          {"material", materials.size() - 1},
                          {"mode", 4}});
  }
  if (!texture_of.empty()) {
    // Linear magnification, trilinear minification, repeat wrapping (the glTF defaults made
    // explicit).
    b.doc["samplers"] = json::array(
        {{{"magFilter", 9729}, {"minFilter", 9987}, {"wrapS", 10497}, {"wrapT", 10497}}});
  }
  b.doc["materials"] = materials;
  b.doc["meshes"] = json::array({{{"name", "terrain"}, {"primitives", primitives}}});
  b.doc["nodes"] = json::array({{{"mesh", 0}, {"name", "terrain"}}});
  b.doc["scenes"] = json::array({{{"nodes", {0}}}});
  b.doc["scene"] = 0;
  while (b.bin.size() % 4) b.bin += '\0';
  b.doc["buffers"].push_back({{"byteLength", b.bin.size()}});
  std::string text = b.doc.dump(-1, ' ', false, json::error_handler_t::replace);
  while (text.size() % 4) text += ' ';
  auto u32 = [](std::string& s, uint32_t v) { s.append(reinterpret_cast<const char*>(&v), 4); };
  std::string out;
  const size_t total = 12 + 8 + text.size() + 8 + b.bin.size();
  if (total > 0xFFFFFFFFull) throw Error(path + ": the model is too large for a .glb (4 GiB)");
  u32(out, 0x46546C67u);  // "glTF"
  u32(out, 2);
  u32(out, static_cast<uint32_t>(total));
  u32(out, static_cast<uint32_t>(text.size()));
  u32(out, 0x4E4F534Au);  // "JSON"
  out += text;
  u32(out, static_cast<uint32_t>(b.bin.size()));
  u32(out, 0x004E4942u);  // "BIN\0"
  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (!file) throw IoError(path + ": cannot open for writing");
  const bool ok = std::fwrite(out.data(), 1, out.size(), file) == out.size() &&
                  std::fwrite(b.bin.data(), 1, b.bin.size(), file) == b.bin.size();
  if (std::fclose(file) != 0 || !ok) throw IoError(path + ": write failed (disk full?)");
}

}  // namespace terrainfo
