// Exports of enhanced meshes read back (terrain/export_textured.h): OBJ + MTL through our own
// importer, PLY colours, UVs and scalar fields through the importer and a small binary reader,
// GLB through its chunk layout, accessors and embedded image.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "terrain/export_textured.h"
#include "terrain/mesh_import.h"
#include "tests/test_util.h"

namespace terrainfo {
namespace {

namespace fs = std::filesystem;
using test::ReadFile;
using json = nlohmann::json;

// A 3 x 2 grid (12 triangles) with two materials (left half textured "a.png", right half "b.png"),
// one UV per vertex, a colour per vertex and two face fields.
struct Fixture {
  Mesh mesh = test::SyntheticTerrain(3, 2, 2.0, 0.5);
  TexturedMesh t;
  Fixture() {
    mesh.frame.origin = {500000.0, 4000000.0, 100.0};
    mesh.frame.crs_name = "EPSG:32616";
    t.mesh = &mesh;
    for (const Vec3f& v : mesh.vertices) t.uvs.push_back({v.x / 6.0f, v.y / 4.0f});
    for (size_t z = 0; z < mesh.NumTriangles(); ++z) {
      t.triangle_uvs.push_back(mesh.triangles[z]);
      t.triangle_material.push_back(z < 6 ? 0 : 1);
    }
    t.materials = {{"rock", {0.5, 0.4, 0.3}, "a.png"}, {"soil", {0.8, 0.8, 0.8}, "b.png"}};
    for (size_t v = 0; v < mesh.NumVertices(); ++v) {
      t.vertex_colors.push_back({uint8_t(10 * v), uint8_t(255 - 10 * v), 7});
    }
    std::vector<double> f1, f2;
    for (size_t z = 0; z < mesh.NumTriangles(); ++z)
      f1.push_back(0.25 * z), f2.push_back(1.0 - 0.05 * z);
    t.face_fields = {{"i2", f1}, {"grey", f2}};
    std::vector<double> vg(mesh.NumVertices(), 0.5);
    t.vertex_fields = {{"grey", vg}};
  }
};

void WritePngStub(const fs::path& p, size_t bytes) {
  std::ofstream out(p, std::ios::binary);
  out << std::string("\x89PNG\r\n\x1a\n", 8) << std::string(bytes, 'x');
}

TEST(ExportObj, ReadsBackWithUvsAndMaterials) {
  test::TempDir tmp;
  Fixture f;
  WritePngStub(tmp.path() / "a.png", 10);
  WritePngStub(tmp.path() / "b.png", 10);
  WriteObj(tmp.File("m.obj"), tmp.File("m.mtl"), f.t);
  const ImportedMesh m = ImportMesh(tmp.File("m.obj"));
  ASSERT_EQ(m.mesh.NumTriangles(), f.mesh.NumTriangles());
  ASSERT_EQ(m.mesh.NumVertices(), f.mesh.NumVertices());
  ASSERT_EQ(m.materials.size(), 2u);
  EXPECT_EQ(m.materials[0].texture, "a.png");
  EXPECT_TRUE(m.materials[1].texture_found);
  EXPECT_NEAR(m.materials[0].diffuse[1], 0.4, 1e-12);
  for (size_t z = 0; z < m.mesh.NumTriangles(); ++z) {
    EXPECT_EQ(m.triangle_material[z], z < 6 ? 0u : 1u);
    for (int k = 0; k < 3; ++k) {
      const auto uv = m.uvs[m.triangle_uvs[z][k]];
      const Vec3f v = f.mesh.vertices[f.mesh.triangles[z][k]];
      EXPECT_NEAR(uv[0], v.x / 6.0f, 1e-6);
      EXPECT_NEAR(uv[1], v.y / 4.0f, 1e-6);
    }
  }
  const std::string text = ReadFile(tmp.path() / "m.obj");
  EXPECT_NE(text.find("# origin 500000 4000000 100"), std::string::npos);
  EXPECT_NE(text.find("mtllib m.mtl"), std::string::npos);
  // Vertex colours as "v x y z r g b": vertex 1 is (10, 245, 7) / 255.
  EXPECT_NE(text.find(" 0.0392156863 0.960784314 0.0274509804\n"), std::string::npos);
}

// Minimal reader of the binary PLY layout WriteColoredPly documents.
struct PlyBack {
  std::vector<std::array<uint8_t, 3>> colours;
  std::vector<std::array<float, 6>> texcoords;
  std::vector<int32_t> texnumbers;
  std::vector<std::array<float, 2>> face_fields;
  std::string header;
};

PlyBack ReadPly(const fs::path& p, size_t nv, size_t nt) {
  const std::string s = ReadFile(p);
  PlyBack r;
  const size_t end = s.find("end_header\n") + 11;
  r.header = s.substr(0, end);
  const char* b = s.data() + end;
  auto get = [&b](auto& v) { std::memcpy(&v, b, sizeof v), b += sizeof v; };
  for (size_t k = 0; k < nv; ++k) {
    float x, y, z, g;
    get(x), get(y), get(z);
    std::array<uint8_t, 3> c;
    std::memcpy(c.data(), b, 3), b += 3;
    r.colours.push_back(c);
    get(g);
  }
  for (size_t z = 0; z < nt; ++z) {
    uint8_t n;
    uint32_t idx[3];
    get(n), get(idx);
    uint8_t m;
    get(m);
    std::array<float, 6> tc;
    get(tc);
    int32_t tn;
    get(tn);
    std::array<float, 2> ff;
    get(ff);
    r.texcoords.push_back(tc), r.texnumbers.push_back(tn), r.face_fields.push_back(ff);
  }
  EXPECT_EQ(static_cast<size_t>(b - s.data()), s.size());
  return r;
}

TEST(ExportPly, ColoursUvsAndScalarFieldsReadBack) {
  test::TempDir tmp;
  Fixture f;
  WritePngStub(tmp.path() / "a.png", 10);
  WritePngStub(tmp.path() / "b.png", 10);
  WriteColoredPly(tmp.File("m.ply"), f.t);
  const PlyBack p = ReadPly(tmp.path() / "m.ply", f.mesh.NumVertices(), f.mesh.NumTriangles());
  EXPECT_NE(p.header.find("comment TextureFile a.png\ncomment TextureFile b.png\n"),
            std::string::npos);
  EXPECT_NE(p.header.find("property float scalar_grey\nelement face"), std::string::npos);
  EXPECT_NE(p.header.find("property float scalar_i2\nproperty float scalar_grey\nend_header"),
            std::string::npos);
  EXPECT_EQ(p.header.find("property float quality"), std::string::npos);  // none asked
  for (size_t v = 0; v < f.mesh.NumVertices(); ++v) EXPECT_EQ(p.colours[v], f.t.vertex_colors[v]);
  for (size_t z = 0; z < f.mesh.NumTriangles(); ++z) {
    EXPECT_FLOAT_EQ(p.face_fields[z][0], float(0.25 * z));
    EXPECT_FLOAT_EQ(p.face_fields[z][1], float(1.0 - 0.05 * z));
    EXPECT_EQ(p.texnumbers[z], z < 6 ? 0 : 1);
    const Vec3f v = f.mesh.vertices[f.mesh.triangles[z][1]];
    EXPECT_FLOAT_EQ(p.texcoords[z][2], v.x / 6.0f);
  }
  // Our own importer (MeshLab's layout) reads the same UVs, materials and colours.
  const ImportedMesh m = ImportMesh(tmp.File("m.ply"));
  ASSERT_EQ(m.mesh.NumTriangles(), f.mesh.NumTriangles());
  ASSERT_EQ(m.materials.size(), 2u);
  EXPECT_EQ(m.triangle_material[7], 1u);
  ASSERT_EQ(m.vertex_colors.size(), f.mesh.NumVertices());
  EXPECT_EQ(m.vertex_colors[3], f.t.vertex_colors[3]);
  EXPECT_EQ(m.mesh.frame.origin.x, 500000.0);
}

struct Glb {
  json doc;
  std::string bin;
};

Glb ReadGlb(const fs::path& p) {
  const std::string s = ReadFile(p);
  uint32_t h[5];
  std::memcpy(h, s.data(), 20);
  EXPECT_EQ(h[0], 0x46546C67u);
  EXPECT_EQ(h[1], 2u);
  EXPECT_EQ(h[2], s.size());
  EXPECT_EQ(h[3] % 4, 0u);
  EXPECT_EQ(h[4], 0x4E4F534Au);
  Glb g;
  g.doc = json::parse(s.substr(20, h[3]));
  uint32_t b[2];
  std::memcpy(b, s.data() + 20 + h[3], 8);
  EXPECT_EQ(b[1], 0x004E4942u);
  EXPECT_EQ(b[0] % 4, 0u);
  g.bin = s.substr(28 + h[3], b[0]);
  EXPECT_EQ(28 + h[3] + b[0], s.size());
  return g;
}

template <typename T>
std::vector<T> AccessorData(const Glb& g, int index) {
  const json& a = g.doc["accessors"][index];
  const json& v = g.doc["bufferViews"][a["bufferView"].get<int>()];
  const size_t off = v["byteOffset"], len = v["byteLength"];
  EXPECT_EQ(off % 4, 0u);
  std::vector<T> out(len / sizeof(T));
  std::memcpy(out.data(), g.bin.data() + off, len);
  return out;
}

TEST(ExportGlb, ChunksAccessorsAndEmbeddedTexturesReadBack) {
  test::TempDir tmp;
  Fixture f;
  WritePngStub(tmp.path() / "a.png", 13);  // odd sizes: later views must still be aligned
  WritePngStub(tmp.path() / "b.png", 22);
  WriteGlb(tmp.File("m.glb"), f.t, tmp.path().string());
  const Glb g = ReadGlb(tmp.path() / "m.glb");
  EXPECT_EQ(g.doc["asset"]["version"], "2.0");
  EXPECT_EQ(g.doc["asset"]["extras"]["origin"][0], 500000.0);
  ASSERT_EQ(g.doc["images"].size(), 2u);
  const json& img = g.doc["images"][1];
  const json& view = g.doc["bufferViews"][img["bufferView"].get<int>()];
  EXPECT_EQ(g.bin.substr(view["byteOffset"], view["byteLength"]), ReadFile(tmp.path() / "b.png"));
  const json& prims = g.doc["meshes"][0]["primitives"];
  ASSERT_EQ(prims.size(), 2u);
  size_t triangles = 0;
  for (const json& p : prims) {
    const int pos = p["attributes"]["POSITION"];
    const json& acc = g.doc["accessors"][pos];
    ASSERT_TRUE(acc.contains("min") && acc.contains("max"));
    const std::vector<float> xyz = AccessorData<float>(g, pos);
    const std::vector<float> uv = AccessorData<float>(g, p["attributes"]["TEXCOORD_0"]);
    const std::vector<uint32_t> idx = AccessorData<uint32_t>(g, p["indices"]);
    EXPECT_EQ(acc["count"].get<size_t>() * 3, xyz.size());
    triangles += idx.size() / 3;
    for (size_t k = 0; k < xyz.size() / 3; ++k) {
      // glTF (x, y, z) = (x, z, −y); UV v flipped (glTF's origin is the top-left corner).
      EXPECT_NEAR(uv[2 * k], xyz[3 * k] / 6.0f, 1e-6);
      EXPECT_NEAR(uv[2 * k + 1], 1.0f + xyz[3 * k + 2] / 4.0f, 1e-6);
      EXPECT_LE(xyz[3 * k + 1], acc["max"][1].get<float>());
      EXPECT_GE(xyz[3 * k + 1], acc["min"][1].get<float>());
    }
  }
  EXPECT_EQ(triangles, f.mesh.NumTriangles());
}

// alphaMode follows the textures: OPAQUE unless the material's texture has transparent texels.
TEST(ExportGlb, AlphaModeFollowsTheTexture) {
  test::TempDir tmp;
  Fixture f;
  WritePngStub(tmp.path() / "a.png", 10);
  WritePngStub(tmp.path() / "b.png", 10);
  f.t.materials[1].texture_alpha = true;
  WriteGlb(tmp.File("m.glb"), f.t, tmp.path().string());
  const Glb g = ReadGlb(tmp.path() / "m.glb");
  std::map<std::string, std::string> mode;
  for (const json& m : g.doc["materials"]) mode[m["name"]] = m["alphaMode"];
  EXPECT_EQ(mode["rock"], "OPAQUE");
  EXPECT_EQ(mode["soil"], "BLEND");
}

// enhance --obj-up y: the OBJ's vertices are (x, z, -y) of the frame, as the .glb's; z-up keeps
// the frame's axes. A comment says which.
TEST(ExportObj, YUpWritesXZMinusY) {
  test::TempDir tmp;
  Fixture f;
  WritePngStub(tmp.path() / "a.png", 10);
  WritePngStub(tmp.path() / "b.png", 10);
  f.t.vertex_colors.clear();
  WriteObj(tmp.File("z.obj"), tmp.File("z.mtl"), f.t, MeshAxes::kZUp);
  WriteObj(tmp.File("y.obj"), tmp.File("y.mtl"), f.t, MeshAxes::kYUp);
  const ImportedMesh z = ImportMesh(tmp.File("z.obj"));
  const ImportedMesh y = ImportMesh(tmp.File("y.obj"));
  ASSERT_EQ(y.mesh.NumVertices(), f.mesh.NumVertices());
  for (size_t k = 0; k < f.mesh.NumVertices(); ++k) {
    const Vec3f& v = f.mesh.vertices[k];
    EXPECT_NEAR(z.mesh.vertices[k].z - z.mesh.vertices[0].z, v.z - f.mesh.vertices[0].z, 1e-4);
    EXPECT_NEAR(y.mesh.vertices[k].y - y.mesh.vertices[0].y, v.z - f.mesh.vertices[0].z, 1e-4);
    EXPECT_NEAR(y.mesh.vertices[k].z - y.mesh.vertices[0].z, -(v.y - f.mesh.vertices[0].y), 1e-4);
  }
  EXPECT_NE(ReadFile(tmp.path() / "y.obj").find("\n# axes y-up"), std::string::npos);
  EXPECT_NE(ReadFile(tmp.path() / "z.obj").find("\n# axes z-up"), std::string::npos);
}

TEST(ExportGlb, UntexturedMeshesGetLinearVertexColours) {
  test::TempDir tmp;
  Fixture f;
  f.t.triangle_uvs.clear();
  f.t.materials.clear();
  f.t.triangle_material.clear();
  WriteGlb(tmp.File("m.glb"), f.t, tmp.path().string());
  const Glb g = ReadGlb(tmp.path() / "m.glb");
  const json& p = g.doc["meshes"][0]["primitives"][0];
  const std::vector<float> c = AccessorData<float>(g, p["attributes"]["COLOR_0"]);
  ASSERT_EQ(c.size(), 3 * f.mesh.NumVertices());
  // Primitive vertex 0 is the first corner of triangle 0; sRGB (10v, 255 − 10v, 7) in linear RGB.
  const double v = f.mesh.triangles[0][0];
  auto lin = [](double s) { return s <= 0.04045 ? s / 12.92 : std::pow((s + 0.055) / 1.055, 2.4); };
  EXPECT_NEAR(c[0], lin(10 * v / 255), 1e-6);
  EXPECT_NEAR(c[1], lin((255 - 10 * v) / 255), 1e-6);
  EXPECT_NEAR(c[2], 0.00212, 1e-4);  // sRGB 7 -> linear 0.00212
  EXPECT_FALSE(g.doc.contains("images"));
}

}  // namespace
}  // namespace terrainfo
