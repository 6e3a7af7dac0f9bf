// ImportMesh: hand-made OBJ/MTL, PLY (ascii, binary little and big endian) and VTP files read
// back with exact counts, UVs, colours and materials; triangulation, degenerate triangles, the
// origin shift, orientation check and repair, every bad-input path; and real models from Debian's
// assimp-testmodels package (docs/terrain.md, "Mesh import").
#include "terrain/mesh_import.h"

#include <gtest/gtest.h>
#include <vtkCellArray.h>
#include <vtkFloatArray.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkUnsignedCharArray.h>
#include <vtkXMLPolyDataWriter.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "src/core/error.h"
#include "tests/test_util.h"

namespace terrainfo {
namespace {

namespace fs = std::filesystem;
using test::TempDir;
using test::WriteText;

Vec3d World(const ImportedMesh& m, uint32_t v) {
  return m.mesh.frame.origin + m.mesh.vertices[v].ToDouble();
}

Vec3d Normal(const ImportedMesh& m, size_t z) {
  const auto& t = m.mesh.triangles[z];
  const Vec3d a = m.mesh.vertices[t[0]].ToDouble(), b = m.mesh.vertices[t[1]].ToDouble(),
              c = m.mesh.vertices[t[2]].ToDouble();
  return (b - a).Cross(c - a);
}

// Expects ImportMesh to throw InputError whose single-line message holds every phrase.
std::string ExpectInputError(const std::string& path, const std::vector<std::string>& phrases,
                             const MeshImportOptions& options = {}) {
  try {
    ImportMesh(path, options);
    ADD_FAILURE() << "no InputError for " << path;
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    for (const auto& p : phrases) EXPECT_NE(msg.find(p), std::string::npos) << p << " in: " << msg;
    return msg;
  }
  return "";
}

// ---- OBJ --------------------------------------------------------------------------------------

// Two materials in an MTL (textures in a subfolder, one written with backslashes), a quad and a
// triangle, texture coordinates, negative (relative) indices.
class TexturedObj : public ::testing::Test {
 protected:
  void SetUp() override {
    WriteText(dir_.path() / "tex" / "rock.png", "png");
    WriteText(dir_.path() / "tex" / "moss.jpg", "jpg");
    WriteText(
        dir_.path() / "model.mtl",
        "# two materials\n"
        "newmtl rock\nKa 0.1 0.1 0.1\nKd 0.5 0.25 0.125\nmap_Kd -s 1 1 1 -clamp on tex/rock.png\n"
        "\nnewmtl moss\nKd 0.1 0.9 0.2\nillum 2\nmap_Kd tex\\moss.jpg\n");
    WriteText(dir_.path() / "model.obj",
              "# quad and triangle\nmtllib model.mtl\no outcrop\n"
              "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0.5\n"
              "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvt 0.5 0.5\n"
              "vn 0 0 1\n"
              "usemtl rock\ns off\nf 1/1/1 2/2/1 3/3/1 4/4/1\n"
              "usemtl moss\nf -4/-4 5/5 -3/-3\n");
  }
  std::string Path() const { return (dir_.path() / "model.obj").string(); }
  TempDir dir_;
};

TEST_F(TexturedObj, CountsUvsAndMaterials) {
  const ImportedMesh m = ImportMesh(Path());
  EXPECT_EQ(m.format, MeshFormat::kObj);
  EXPECT_EQ(m.polygons, 2u);
  ASSERT_EQ(m.mesh.NumTriangles(), 3u);  // the quad fanned into 2
  EXPECT_EQ(m.mesh.NumVertices(), 5u);
  EXPECT_EQ(m.degenerate_dropped, 0u);
  EXPECT_EQ(m.unused_vertices, 0u);
  EXPECT_EQ(m.duplicate_vertices, 0u);
  // Fan from the first corner, winding kept.
  using T = std::array<uint32_t, 3>;
  EXPECT_EQ(m.mesh.triangles[0], (T{0, 1, 2}));
  EXPECT_EQ(m.mesh.triangles[1], (T{0, 2, 3}));
  EXPECT_EQ(m.mesh.triangles[2], (T{1, 4, 2}));  // -4 = vertex 2, -3 = vertex 3 (1-based)
  ASSERT_EQ(m.triangle_uvs.size(), 3u);
  const auto uv = [&](size_t z, int k) { return m.uvs[m.triangle_uvs[z][k]]; };
  EXPECT_EQ(uv(1, 2), (std::array<float, 2>{0, 1}));
  EXPECT_EQ(uv(2, 0), (std::array<float, 2>{1, 0}));
  EXPECT_EQ(uv(2, 1), (std::array<float, 2>{0.5f, 0.5f}));
  EXPECT_EQ(uv(2, 2), (std::array<float, 2>{1, 1}));
  ASSERT_EQ(m.materials.size(), 2u);
  EXPECT_EQ(m.triangle_material, (std::vector<uint32_t>{0, 0, 1}));
  const MeshMaterial& rock = m.materials[0];
  EXPECT_EQ(rock.name, "rock");
  EXPECT_EQ(rock.diffuse, (std::array<double, 3>{0.5, 0.25, 0.125}));
  EXPECT_EQ(rock.texture, "tex/rock.png");
  EXPECT_TRUE(rock.texture_found);
  EXPECT_FALSE(rock.texture_outside);
  EXPECT_TRUE(fs::equivalent(rock.texture_path, dir_.path() / "tex" / "rock.png"));
  EXPECT_EQ(m.materials[1].texture, "tex\\moss.jpg");
  EXPECT_TRUE(fs::equivalent(m.materials[1].texture_path, dir_.path() / "tex" / "moss.jpg"));
  EXPECT_TRUE(m.vertex_colors.empty());
  EXPECT_TRUE(m.orientation.consistent());
  EXPECT_EQ(m.orientation.shared_edges, 2u);
  EXPECT_EQ(m.orientation.components, 1u);
  EXPECT_TRUE(m.warnings.empty());
  EXPECT_EQ(m.mesh.frame.origin.x, 0.0);  // small coordinates: no shift
}

TEST_F(TexturedObj, MissingTextureIsAnErrorUnlessAllowed) {
  fs::remove(dir_.path() / "tex" / "moss.jpg");
  ExpectInputError(Path(),
                   {"model.mtl:10", "map_Kd", "moss.jpg", "not found", "allow_missing_textures"});
  MeshImportOptions allow;
  allow.allow_missing_textures = true;
  const ImportedMesh m = ImportMesh(Path(), allow);
  EXPECT_FALSE(m.materials[1].texture_found);
  EXPECT_TRUE(m.materials[0].texture_found);
  ASSERT_EQ(m.warnings.size(), 1u);
  EXPECT_NE(m.warnings[0].find("moss.jpg"), std::string::npos);
}

TEST_F(TexturedObj, MissingMtlIsAnErrorUnlessAllowed) {
  fs::remove(dir_.path() / "model.mtl");
  ExpectInputError(Path(),
                   {"model.obj:2", "mtllib 'model.mtl'", "not found", "allow_missing_textures"});
  MeshImportOptions allow;
  allow.allow_missing_textures = true;
  const ImportedMesh m = ImportMesh(Path(), allow);
  ASSERT_EQ(m.materials.size(), 2u);  // named by usemtl, defined nowhere
  EXPECT_FALSE(m.materials[0].defined);
  EXPECT_EQ(m.materials[0].name, "rock");
  EXPECT_GE(m.warnings.size(), 3u);  // the MTL, then each undefined material
}

TEST_F(TexturedObj, TextureOutsideTheModelFolderIsRefusedUnlessAllowed) {
  WriteText(dir_.path().parent_path() / (dir_.path().filename().string() + "-secret.png"), "x");
  const std::string outside = "../" + dir_.path().filename().string() + "-secret.png";
  WriteText(dir_.path() / "model.mtl", "newmtl rock\nmap_Kd " + outside + "\nnewmtl moss\n");
  const std::string msg = ExpectInputError(Path(), {"model.mtl:2", "outside the model's folder",
                                                    "-secret.png", "allow_outside_textures"});
  MeshImportOptions allow;
  allow.allow_outside_textures = true;
  const ImportedMesh m = ImportMesh(Path(), allow);
  EXPECT_TRUE(m.materials[0].texture_outside);
  EXPECT_TRUE(m.materials[0].texture_found);
  ASSERT_FALSE(m.warnings.empty());
  EXPECT_NE(m.warnings[0].find("outside the model's folder"), std::string::npos);
  fs::remove(dir_.path().parent_path() / (dir_.path().filename().string() + "-secret.png"));
}

TEST_F(TexturedObj, NonAsciiPathsWork) {
  const fs::path dir = dir_.path() / "Höhle-Ø";
  fs::create_directories(dir / "Texturen");
  WriteText(dir / "Texturen" / "Wand_ä.png", "png");
  WriteText(dir / "modèle.mtl", "newmtl Fels\nmap_Kd Texturen/Wand_ä.png\n");
  WriteText(dir / "modèle.obj",
            "mtllib modèle.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl Fels\nf 1 2 3\n");
  const ImportedMesh m = ImportMesh((dir / "modèle.obj").string());
  EXPECT_TRUE(m.materials.at(0).texture_found);
  fs::remove(dir / "Texturen" / "Wand_ä.png");
  ExpectInputError((dir / "modèle.obj").string(), {"modèle.mtl:2", "Wand_ä.png", "not found"});
}

TEST(ObjImport, VertexColorsAndQuadTriangulation) {
  TempDir dir;
  WriteText(dir.path() / "c.obj",
            "v 0 0 0 1 0 0\nv 2 0 0 0 1 0\nv 2 2 0 0 0 1\nv 0 2 0 0.5 0.5 0.5\nf 1 2 3 4\n");
  const ImportedMesh m = ImportMesh(dir.File("c.obj"));
  ASSERT_EQ(m.vertex_colors.size(), 4u);
  EXPECT_EQ(m.vertex_colors[0], (std::array<uint8_t, 3>{255, 0, 0}));
  EXPECT_EQ(m.vertex_colors[3], (std::array<uint8_t, 3>{128, 128, 128}));
  EXPECT_EQ(m.polygons, 1u);
  EXPECT_EQ(m.mesh.NumTriangles(), 2u);
  for (size_t z = 0; z < 2; ++z) EXPECT_GT(Normal(m, z).z, 0);  // CCW quad, CCW triangles
  EXPECT_TRUE(m.triangle_uvs.empty());
  EXPECT_TRUE(m.materials.empty());
}

TEST(ObjImport, DegenerateTrianglesAreDroppedAndCounted) {
  TempDir dir;
  // Triangle 1 is fine; 2 repeats a vertex; 3 is collinear; 4 uses a duplicate position.
  // Vertex 6 is unused; vertex 7 duplicates vertex 1.
  WriteText(dir.path() / "d.obj",
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 2 0 0\nv 3 0 0\nv 9 9 9\nv 0 0 0\n"
            "f 1 2 3\nf 1 1 2\nf 1 2 4\nf 1 7 3\nf 7 2 3\n");
  const ImportedMesh m = ImportMesh(dir.File("d.obj"));
  EXPECT_EQ(m.polygons, 5u);
  EXPECT_EQ(m.mesh.NumTriangles(), 2u);
  EXPECT_EQ(m.degenerate_dropped, 3u);
  EXPECT_EQ(m.vertices_read, 7u);
  EXPECT_EQ(m.unused_vertices, 3u);  // 4, 5 (used only by dropped triangles) and 6
  EXPECT_EQ(m.mesh.NumVertices(), 4u);
  EXPECT_EQ(m.duplicate_vertices, 1u);
  ASSERT_FALSE(m.warnings.empty());
  EXPECT_NE(m.warnings[0].find("dropped 3 of 5 triangles"), std::string::npos);
  // Welded by position, the two kept triangles are the same face: the shared edges are counted.
  EXPECT_EQ(m.orientation.non_manifold_edges, 0u);
}

TEST(ObjImport, UtmCoordinatesKeepMillimetres) {
  TempDir dir;
  const double x[] = {500000.123, 500010.987, 500003.5},
               y[] = {4649776.456, 4649777.001, 4649790.999};
  const double z[] = {1234.567, 1240.001, 1229.999};
  std::string text;
  char line[160];
  for (int k = 0; k < 3; ++k) {
    std::snprintf(line, sizeof line, "v %.3f %.3f %.3f\n", x[k], y[k], z[k]);
    text += line;
  }
  WriteText(dir.path() / "utm.obj", text + "f 1 2 3\n");
  const ImportedMesh m = ImportMesh(dir.File("utm.obj"));
  const Vec3d o = m.mesh.frame.origin;
  EXPECT_EQ(o.x, std::round(o.x));  // whole metres
  EXPECT_NEAR(o.x, 500005, 1);
  EXPECT_NEAR(o.y, 4649784, 1);
  for (uint32_t v = 0; v < 3; ++v) {
    const Vec3d w = World(m, v);
    EXPECT_NEAR(w.x, x[v], 1e-3);
    EXPECT_NEAR(w.y, y[v], 1e-3);
    EXPECT_NEAR(w.z, z[v], 1e-3);
    EXPECT_LT(std::abs(w.x - x[v]) + std::abs(w.y - y[v]) + std::abs(w.z - z[v]), 1e-3);
  }
}

TEST(ObjImport, CorruptLinesNameFileLineAndField) {
  TempDir dir;
  struct Case {
    std::string text;
    std::vector<std::string> phrases;
  };
  const std::vector<Case> cases = {
      {"v 0 0 0\nv 1 abc 0\n", {"bad.obj:2", "vertex y", "'abc'", "not a number"}},
      {"v 0 0 0\nv 1 0\n", {"bad.obj:2", "2 values"}},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n",
       {"bad.obj:4", "vertex index '4'", "corner 3", "out of range", "3 vertices"}},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -4\n", {"bad.obj:4", "'-4'", "out of range"}},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 0\n", {"bad.obj:4", "'0'", "out of range"}},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/2 3/1\n",
       {"bad.obj:5", "texture coordinate index '2'", "out of range"}},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n", {"bad.obj:4", "'x'", "not an integer"}},
      {"v 0 0 0\nv 1 0 0\nf 1 2\n", {"bad.obj:3", "at least 3 corners"}},
      {"v 0 0 0\n\x01\x02garbage\n", {"bad.obj:2", "unknown statement"}},
      {"v 0 0 nan\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", {"bad.obj:1", "vertex z", "not finite"}},
  };
  for (const Case& c : cases) {
    WriteText(dir.path() / "bad.obj", c.text);
    SCOPED_TRACE(c.text);
    ExpectInputError(dir.File("bad.obj"), c.phrases);
  }
}

TEST(MeshImport, RefusesFilesItCannotUse) {
  TempDir dir;
  ExpectInputError(dir.File("none.obj"), {"none.obj", "file not found"});
  WriteText(dir.path() / "m.stl", "solid x\n");
  ExpectInputError(dir.File("m.stl"), {"m.stl", "unknown mesh format", ".obj"});
  fs::create_directory(dir.path() / "folder.ply");
  ExpectInputError(dir.File("folder.ply"), {"folder.ply", "is a folder"});
  // Every triangle of zero area.
  WriteText(dir.path() / "flat.obj", "v 0 0 0\nv 1 1 1\nv 2 2 2\nv 3 3 3\nf 1 2 3\nf 2 3 4\n");
  ExpectInputError(dir.File("flat.obj"), {"flat.obj", "all 2 triangles are degenerate"});
  WriteText(dir.path() / "points.obj", "v 0 0 0\nv 1 1 1\n");
  ExpectInputError(dir.File("points.obj"), {"points.obj", "has no faces"});
  WriteText(dir.path() / "empty.obj", "# nothing\n");
  ExpectInputError(dir.File("empty.obj"), {"empty.obj", "has no vertices"});
  MeshImportOptions tiny;
  tiny.max_triangles = 1;
  WriteText(dir.path() / "two.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n");
  ExpectInputError(dir.File("two.obj"), {"two.obj", "more than 1 triangles"}, tiny);
  MeshImportOptions bad;
  bad.max_triangles = 0;
  ExpectInputError(dir.File("two.obj"), {"MeshImportOptions.max_triangles"}, bad);
}

// ---- PLY --------------------------------------------------------------------------------------

// A quad and a triangle with colours and UVs, as ascii text or binary of either byte order.
struct PlyVertex {
  float x, y, z;
  uint8_t r, g, b;
  float s, t;
};
const std::vector<PlyVertex> kPlyVertices = {{0, 0, 0, 255, 0, 0, 0, 0},
                                             {1, 0, 0, 0, 255, 0, 1, 0},
                                             {1, 1, 0, 0, 0, 255, 1, 1},
                                             {0, 1, 0, 10, 20, 30, 0, 1},
                                             {2, 0, 0.5f, 40, 50, 60, 0.5f, 0.25f}};
const std::vector<std::vector<int32_t>> kPlyFaces = {{0, 1, 2, 3}, {1, 4, 2}};

std::string PlyHeader(const std::string& format) {
  return "ply\nformat " + format +
         " 1.0\ncomment made by hand\nelement vertex 5\n"
         "property float x\nproperty float y\nproperty float z\nproperty uchar red\n"
         "property uchar green\nproperty uchar blue\nproperty float s\nproperty float t\n"
         "element face 2\nproperty list uchar int vertex_indices\nproperty uchar flags\n"
         "end_header\n";
}

template <typename T>
void Put(std::string& out, T v, bool big) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  if (big) std::reverse(b, b + sizeof(T));
  out.append(b, sizeof(T));
}

std::string BinaryPly(bool big) {
  std::string s = PlyHeader(big ? "binary_big_endian" : "binary_little_endian");
  for (const PlyVertex& v : kPlyVertices) {
    Put(s, v.x, big), Put(s, v.y, big), Put(s, v.z, big);
    Put(s, v.r, big), Put(s, v.g, big), Put(s, v.b, big);
    Put(s, v.s, big), Put(s, v.t, big);
  }
  for (const auto& f : kPlyFaces) {
    Put(s, static_cast<uint8_t>(f.size()), big);
    for (const int32_t i : f) Put(s, i, big);
    Put(s, uint8_t{7}, big);
  }
  return s;
}

std::string AsciiPly() {
  std::string s = PlyHeader("ascii");
  for (const PlyVertex& v : kPlyVertices) {
    char line[160];
    std::snprintf(line, sizeof line, "%g %g %g %d %d %d %g %g\r\n", v.x, v.y, v.z, v.r, v.g, v.b,
                  v.s, v.t);
    s += line;
  }
  return s + "4 0 1 2 3 7\n3 1 4 2 7\n";
}

void ExpectHandMadePly(const ImportedMesh& m, const std::string& detail) {
  EXPECT_EQ(m.format, MeshFormat::kPly);
  EXPECT_EQ(m.format_detail, detail);
  EXPECT_EQ(m.polygons, 2u);
  ASSERT_EQ(m.mesh.NumTriangles(), 3u);
  ASSERT_EQ(m.mesh.NumVertices(), 5u);
  using T = std::array<uint32_t, 3>;
  EXPECT_EQ(m.mesh.triangles[0], (T{0, 1, 2}));
  EXPECT_EQ(m.mesh.triangles[1], (T{0, 2, 3}));
  EXPECT_EQ(m.mesh.triangles[2], (T{1, 4, 2}));
  ASSERT_EQ(m.vertex_colors.size(), 5u);
  ASSERT_EQ(m.triangle_uvs.size(), 3u);
  for (uint32_t v = 0; v < 5; ++v) {
    const PlyVertex& e = kPlyVertices[v];
    EXPECT_EQ(m.mesh.vertices[v].x, e.x);
    EXPECT_EQ(m.mesh.vertices[v].z, e.z);
    EXPECT_EQ(m.vertex_colors[v], (std::array<uint8_t, 3>{e.r, e.g, e.b}));
  }
  for (size_t z = 0; z < 3; ++z) {
    for (int k = 0; k < 3; ++k) {
      const PlyVertex& e = kPlyVertices[m.mesh.triangles[z][k]];
      EXPECT_EQ(m.uvs[m.triangle_uvs[z][k]], (std::array<float, 2>{e.s, e.t}));
    }
  }
  EXPECT_TRUE(m.orientation.consistent());
  EXPECT_TRUE(m.warnings.empty());
}

TEST(PlyImport, AsciiAndBothBinaryByteOrdersReadTheSame) {
  TempDir dir;
  WriteText(dir.path() / "a.ply", AsciiPly());
  WriteText(dir.path() / "le.ply", BinaryPly(false));
  WriteText(dir.path() / "be.ply", BinaryPly(true));
  ExpectHandMadePly(ImportMesh(dir.File("a.ply")), "ply ascii");
  ExpectHandMadePly(ImportMesh(dir.File("le.ply")), "ply binary_little_endian");
  ExpectHandMadePly(ImportMesh(dir.File("be.ply")), "ply binary_big_endian");
}

TEST(PlyImport, MeshLabWedgeTexcoordsAndTextureFiles) {
  TempDir dir;
  WriteText(dir.path() / "a.png", "png");
  WriteText(dir.path() / "b.png", "png");
  WriteText(dir.path() / "w.ply",
            "ply\nformat ascii 1.0\ncomment TextureFile a.png\ncomment TextureFile b.png\n"
            "element vertex 4\nproperty double x\nproperty double y\nproperty double z\n"
            "element face 2\nproperty list uchar int vertex_indices\n"
            "property list uchar float texcoord\nproperty int texnumber\nend_header\n"
            "0 0 0\n1 0 0\n1 1 0\n0 1 0\n"
            "3 0 1 2 6 0 0 1 0 1 1 0\n3 0 2 3 6 0.1 0.1 0.9 0.9 0.1 0.9 1\n");
  const ImportedMesh m = ImportMesh(dir.File("w.ply"));
  ASSERT_EQ(m.materials.size(), 2u);
  EXPECT_EQ(m.materials[1].texture, "b.png");
  EXPECT_TRUE(m.materials[1].texture_found);
  EXPECT_EQ(m.triangle_material, (std::vector<uint32_t>{0, 1}));
  ASSERT_EQ(m.triangle_uvs.size(), 2u);
  EXPECT_EQ(m.uvs[m.triangle_uvs[1][1]], (std::array<float, 2>{0.9f, 0.9f}));
  EXPECT_EQ(m.uvs.size(), 6u);
}

TEST(PlyImport, FrameCommentsOfTerrainfoPlyRestoreWorldCoordinates) {
  TempDir dir;
  WriteText(dir.path() / "f.ply",
            "ply\nformat ascii 1.0\ncomment origin 500000 4649776 100\ncomment crs EPSG:32631\n"
            "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
            "element face 1\nproperty list uchar uint vertex_indices\nend_header\n"
            "0.123 0.456 0\n10 0 0\n0 10 1\n3 0 1 2\n");
  const ImportedMesh m = ImportMesh(dir.File("f.ply"));
  EXPECT_EQ(m.mesh.frame.crs_name, "EPSG:32631");
  EXPECT_NEAR(World(m, 0).x, 500000.123, 1e-3);
  EXPECT_NEAR(World(m, 0).y, 4649776.456, 1e-3);
  EXPECT_NEAR(World(m, 2).z, 101, 1e-6);
}

TEST(PlyImport, BadFilesNameWhatIsWrong) {
  TempDir dir;
  const std::string good = BinaryPly(false);
  WriteText(dir.path() / "cut.ply", good.substr(0, good.size() - 10));
  ExpectInputError(dir.File("cut.ply"), {"cut.ply", "ends early"});
  WriteText(dir.path() / "count.ply", PlyHeader("binary_little_endian") + "xx");
  ExpectInputError(dir.File("count.ply"), {"count.ply", "header says 5 vertex elements"});
  std::string ascii = AsciiPly();
  ascii.replace(ascii.find("3 1 4 2 7"), 9, "3 1 9 2 7");
  WriteText(dir.path() / "index.ply", ascii);
  ExpectInputError(dir.File("index.ply"),
                   {"index.ply", "face 1", "vertex index 9", "out of range", "5 vertices"});
  std::string word = AsciiPly();
  word.replace(word.find("0.5 0.25"), 8, "0.5 oops");
  WriteText(dir.path() / "word.ply", word);
  ExpectInputError(dir.File("word.ply"), {"word.ply:21", "vertex 4 property t", "'oops'"});
  WriteText(dir.path() / "fmt.ply", "ply\nformat binary_middle_endian 1.0\nend_header\n");
  ExpectInputError(dir.File("fmt.ply"), {"fmt.ply:2", "binary_middle_endian"});
  WriteText(dir.path() / "noend.ply", "ply\nformat ascii 1.0\nelement vertex 1\n");
  ExpectInputError(dir.File("noend.ply"), {"noend.ply", "end_header"});
  WriteText(dir.path() / "text.ply", "hello\n");
  ExpectInputError(dir.File("text.ply"), {"text.ply", "not a PLY file"});
}

// ---- VTP (written with VTK's own writer) ------------------------------------------------------

TEST(VtpImport, PolysStripsTcoordsAndColours) {
  TempDir dir;
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataTypeToDouble();
  // A flat strip along x at UTM-sized coordinates, and a quad beside it.
  const double x0 = 500000.123, y0 = 4649776.456;
  // Strip points zig-zag (0,1) (0,0) (1,1) (1,0) (2,1): its first triangle is counter-clockwise.
  for (int k = 0; k < 5; ++k) points->InsertNextPoint(x0 + k / 2, y0 + (k % 2 ? 0 : 1), 10.0);
  for (const auto& [dx, dy] : {std::pair{0, 3}, {1, 3}, {1, 4}, {0, 4}}) {
    points->InsertNextPoint(x0 + dx, y0 + dy, 10.0);
  }
  auto strips = vtkSmartPointer<vtkCellArray>::New();
  const vtkIdType strip[5] = {0, 1, 2, 3, 4};
  strips->InsertNextCell(5, strip);
  auto polys = vtkSmartPointer<vtkCellArray>::New();
  const vtkIdType quad[4] = {5, 6, 7, 8};
  polys->InsertNextCell(4, quad);
  auto tc = vtkSmartPointer<vtkFloatArray>::New();
  tc->SetName("TCoords");
  tc->SetNumberOfComponents(2);
  auto rgb = vtkSmartPointer<vtkUnsignedCharArray>::New();
  rgb->SetName("RGB");
  rgb->SetNumberOfComponents(3);
  for (vtkIdType i = 0; i < points->GetNumberOfPoints(); ++i) {
    tc->InsertNextTuple2(0.1 * i, 0.2);
    rgb->InsertNextTuple3(static_cast<double>(i), 2.0 * i, 250);
  }
  auto poly = vtkSmartPointer<vtkPolyData>::New();
  poly->SetPoints(points);
  poly->SetStrips(strips);
  poly->SetPolys(polys);
  poly->GetPointData()->SetTCoords(tc);
  poly->GetPointData()->AddArray(rgb);
  auto writer = vtkSmartPointer<vtkXMLPolyDataWriter>::New();
  writer->SetFileName(dir.File("m.vtp").c_str());
  writer->SetInputData(poly);
  ASSERT_EQ(writer->Write(), 1);

  const ImportedMesh m = ImportMesh(dir.File("m.vtp"));
  EXPECT_EQ(m.format, MeshFormat::kVtp);
  EXPECT_EQ(m.polygons, 2u);  // one strip, one quad
  ASSERT_EQ(m.mesh.NumTriangles(), 5u);
  for (size_t z = 0; z < 5; ++z) EXPECT_GT(Normal(m, z).z, 0) << "triangle " << z;
  EXPECT_TRUE(m.orientation.consistent());
  ASSERT_EQ(m.vertex_colors.size(), 9u);
  EXPECT_EQ(m.vertex_colors[3], (std::array<uint8_t, 3>{3, 6, 250}));
  ASSERT_EQ(m.triangle_uvs.size(), 5u);
  // VTK's order: polys (the quad, triangles 0 and 1), then strips.
  EXPECT_FLOAT_EQ(m.uvs[m.triangle_uvs[1][2]][0], 0.8f);  // the quad's last fan corner: point 8
  EXPECT_NEAR(World(m, 0).x, x0, 1e-3);
  EXPECT_NEAR(World(m, 0).y, y0 + 1, 1e-3);
}

TEST(VtpImport, NotPolyDataIsRefused) {
  TempDir dir;
  WriteText(dir.path() / "x.vtp", "<VTKFile type=\"ImageData\"></VTKFile>\n");
  ExpectInputError(dir.File("x.vtp"), {"x.vtp", "not a VTK XML PolyData"});
  WriteText(dir.path() / "t.vtp", "<VTKFile type=\"PolyData\" version=\"0.1\"><PolyData><Piece ");
  ExpectInputError(dir.File("t.vtp"), {"t.vtp"});
}

// ---- Orientation ------------------------------------------------------------------------------

// A 2 x 1 strip of unit squares facing up, with one triangle reversed.
const char* kFlippedObj =
    "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 0 1 0\nv 1 1 0\nv 2 1 0\n"
    "f 1 2 5\nf 1 5 4\nf 2 6 3\nf 2 6 5\n";

TEST(Orientation, InconsistentIsDetectedAndRepaired) {
  TempDir dir;
  WriteText(dir.path() / "f.obj", kFlippedObj);  // triangle 3 (2 6 3) runs clockwise
  const ImportedMesh m = ImportMesh(dir.File("f.obj"));
  EXPECT_FALSE(m.orientation.consistent());
  EXPECT_EQ(m.orientation.inconsistent_edges, 1u);
  EXPECT_EQ(m.orientation.shared_edges, 3u);
  EXPECT_EQ(m.orientation.Status(), "inconsistent");
  ASSERT_FALSE(m.warnings.empty());
  EXPECT_NE(m.warnings.back().find("cull none"), std::string::npos);  // fields, not flags
  EXPECT_NE(m.warnings.back().find("use repair"), std::string::npos);

  MeshImportOptions repair;
  repair.repair = true;
  const ImportedMesh r = ImportMesh(dir.File("f.obj"), repair);
  EXPECT_TRUE(r.orientation.consistent());
  EXPECT_TRUE(r.orientation.repaired);
  EXPECT_EQ(r.orientation.flipped_triangles, 1u);
  EXPECT_EQ(r.orientation.inconsistent_before, 1u);
  EXPECT_EQ(r.orientation.Status(), "repaired");
  for (size_t z = 0; z < 4; ++z) EXPECT_GT(Normal(r, z).z, 0) << "triangle " << z;
  EXPECT_DOUBLE_EQ(r.orientation.up_area_fraction, 1.0);
}

// A steep open surface — a wall leaning 10° out over its foot, facing +x and a little down, as a
// scanned overhanging cliff faces its scanner — has no up to face: no warning, and repair keeps
// the side it has in the file (most of its area), turning only the triangle that disagrees.
TEST(Orientation, AnOverhangingWallKeepsItsSide) {
  TempDir dir;
  // Two quads of a wall in the plane x = 0.18·z (leaning out towards +x as it rises), wound so
  // that their normal points towards +x (and slightly down).
  const std::string wall =
      "v 0 0 0\nv 0 1 0\nv 0.18 1 1\nv 0.18 0 1\nv 0.36 1 2\nv 0.36 0 2\n"
      "f 1 2 3\nf 1 3 4\nf 4 3 5\nf 4 5 6\n";
  WriteText(dir.path() / "wall.obj", wall);
  const ImportedMesh w = ImportMesh(dir.File("wall.obj"));
  ASSERT_TRUE(w.orientation.consistent());
  for (size_t z = 0; z < 4; ++z) {
    EXPECT_GT(Normal(w, z).x, 0) << "triangle " << z;
    EXPECT_LT(Normal(w, z).z, 0) << "triangle " << z;  // overhanging
  }
  EXPECT_DOUBLE_EQ(w.orientation.facing_away_fraction, 0.0);
  EXPECT_TRUE(w.warnings.empty()) << w.warnings.front();
  MeshImportOptions repair;
  repair.repair = true;
  const ImportedMesh wr = ImportMesh(dir.File("wall.obj"), repair);
  EXPECT_FALSE(wr.orientation.repaired);
  for (size_t z = 0; z < 4; ++z) EXPECT_GT(Normal(wr, z).x, 0) << "triangle " << z;
  // One triangle wound the other way: repair turns that one, not the other three.
  WriteText(dir.path() / "wall1.obj",
            "v 0 0 0\nv 0 1 0\nv 0.18 1 1\nv 0.18 0 1\nv 0.36 1 2\nv 0.36 0 2\n"
            "f 1 2 3\nf 1 3 4\nf 4 3 5\nf 4 6 5\n");
  const ImportedMesh w1 = ImportMesh(dir.File("wall1.obj"), repair);
  EXPECT_TRUE(w1.orientation.consistent());
  EXPECT_EQ(w1.orientation.flipped_triangles, 1u);
  for (size_t z = 0; z < 4; ++z) EXPECT_GT(Normal(w1, z).x, 0) << "triangle " << z;
}

TEST(Orientation, RepairTurnsADownwardSurfaceUpAndAClosedOneOutward) {
  TempDir dir;
  // Consistent but facing down (clockwise from above).
  WriteText(dir.path() / "down.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 3 2\nf 1 4 3\n");
  const ImportedMesh d = ImportMesh(dir.File("down.obj"));
  EXPECT_TRUE(d.orientation.consistent());
  EXPECT_DOUBLE_EQ(d.orientation.facing_away_fraction, 1.0);
  ASSERT_FALSE(d.warnings.empty());
  EXPECT_NE(d.warnings.back().find("faces away"), std::string::npos);
  // The advice names the options by field (repair, cull), not command-line flags.
  EXPECT_NE(d.warnings.back().find("use repair"), std::string::npos) << d.warnings.back();
  EXPECT_NE(d.warnings.back().find("cull none"), std::string::npos) << d.warnings.back();
  EXPECT_EQ(d.warnings.back().find("--"), std::string::npos) << d.warnings.back();
  MeshImportOptions repair;
  repair.repair = true;
  const ImportedMesh du = ImportMesh(dir.File("down.obj"), repair);
  EXPECT_EQ(du.orientation.flipped_triangles, 2u);
  EXPECT_TRUE(du.orientation.repaired);
  EXPECT_GT(Normal(du, 0).z, 0);
  // A tetrahedron with every face inward, and one face of it outward: repair makes all outward.
  WriteText(dir.path() / "tet.obj",
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 4 2\nf 2 4 3\nf 1 4 3\n");
  const ImportedMesh t = ImportMesh(dir.File("tet.obj"));
  EXPECT_FALSE(t.orientation.consistent());
  const ImportedMesh tr = ImportMesh(dir.File("tet.obj"), repair);
  EXPECT_TRUE(tr.orientation.consistent());
  EXPECT_EQ(tr.orientation.boundary_edges, 0u);
  double volume = 0;
  for (const auto& f : tr.mesh.triangles) {
    const Vec3d a = tr.mesh.vertices[f[0]].ToDouble(), b = tr.mesh.vertices[f[1]].ToDouble(),
                c = tr.mesh.vertices[f[2]].ToDouble();
    volume += a.Dot(b.Cross(c)) / 6.0;
  }
  EXPECT_NEAR(volume, 1.0 / 6.0, 1e-6);  // outward: positive volume
  EXPECT_DOUBLE_EQ(tr.orientation.facing_away_fraction, 0.0);
  // Repair leaves a consistent, outward mesh as it is.
  WriteText(dir.path() / "good.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  const ImportedMesh g = ImportMesh(dir.File("good.obj"), repair);
  EXPECT_FALSE(g.orientation.repaired);
  EXPECT_EQ(g.orientation.Status(), "consistent");
}

// ---- Real models (Debian package assimp-testmodels, BSD-3-clause; see docs/terrain.md) -------

const fs::path kAssimp = "/usr/share/assimp/models";

#define REQUIRE_ASSIMP_MODELS()                                                                  \
  if (!fs::exists(kAssimp / "OBJ" / "spider.obj")) {                                             \
    TERRAINFO_SKIP_MISSING_DEP(kAssimp                                                           \
                               << " is missing: install the Debian package "                     \
                                  "assimp-testmodels (bash setup.sh deps) to test the readers"); \
  }

TEST(RealModels, SpiderObjWithFiveTexturedMaterials) {
  REQUIRE_ASSIMP_MODELS();
  // Exported by MilkShape 3D; its MTL writes texture paths with backslashes
  // (".\wal67ar_small.jpg").
  const ImportedMesh m = ImportMesh((kAssimp / "OBJ" / "spider.obj").string());
  EXPECT_EQ(m.polygons, 1368u);
  // 56 faces have zero area (counted independently with a Python script, docs/terrain.md).
  EXPECT_EQ(m.degenerate_dropped, 56u);
  EXPECT_EQ(m.mesh.NumTriangles(), 1312u);
  EXPECT_EQ(m.vertices_read, 762u);
  ASSERT_EQ(m.materials.size(), 5u);
  const std::vector<std::string> names = {"Skin", "Brusttex", "HLeibTex", "BeinTex", "Augentex"};
  for (size_t k = 0; k < 5; ++k) {
    EXPECT_EQ(m.materials[k].name, names[k]);
    EXPECT_TRUE(m.materials[k].texture_found) << m.materials[k].texture_path;
    EXPECT_EQ(m.materials[k].texture.rfind(".\\", 0), 0u) << m.materials[k].texture;
    EXPECT_EQ(fs::path(m.materials[k].texture_path).parent_path(), kAssimp / "OBJ");
  }
  EXPECT_EQ(fs::path(m.materials[2].texture_path).filename(), "SpiderTex.jpg");
  EXPECT_EQ(m.triangle_material.size(), m.mesh.NumTriangles());
  EXPECT_EQ(m.triangle_uvs.size(), m.mesh.NumTriangles());
  EXPECT_FALSE(m.orientation.consistent());  // the model's faces are not consistently wound
  MeshImportOptions repair;
  repair.repair = true;
  const ImportedMesh r = ImportMesh((kAssimp / "OBJ" / "spider.obj").string(), repair);
  EXPECT_TRUE(r.orientation.consistent());
  EXPECT_GT(r.orientation.flipped_triangles, 0u);
}

TEST(RealModels, WusonObjAndPlyExportsAgree) {
  REQUIRE_ASSIMP_MODELS();
  // The same model exported by Blender as OBJ and (Blender 2.47, with a non-standard header line
  // "Created by ...") as ascii PLY with per-vertex s, t.
  const ImportedMesh obj = ImportMesh((kAssimp / "OBJ" / "WusonOBJ.obj").string());
  const ImportedMesh ply = ImportMesh((kAssimp / "PLY" / "Wuson.ply").string());
  EXPECT_EQ(obj.polygons, 3732u);
  EXPECT_EQ(ply.polygons, 3732u);
  EXPECT_EQ(ply.vertices_read, 11184u);
  EXPECT_EQ(obj.mesh.NumTriangles() + obj.degenerate_dropped, 3732u);
  EXPECT_EQ(ply.mesh.NumTriangles() + ply.degenerate_dropped, 3732u);
  EXPECT_EQ(ply.triangle_uvs.size(), ply.mesh.NumTriangles());
  ASSERT_EQ(ply.warnings.size(), 1u);
  EXPECT_NE(ply.warnings[0].find("Wuson.ply:3"), std::string::npos);
  // The PLY repeats vertices per corner; welded, it has the OBJ's distinct positions.
  EXPECT_GT(ply.duplicate_vertices, 0u);
}

TEST(RealModels, PlyVariants) {
  REQUIRE_ASSIMP_MODELS();
  const ImportedMesh bin = ImportMesh((kAssimp / "PLY" / "cube_binary.ply").string());  // VCGLIB
  EXPECT_EQ(bin.format_detail, "ply binary_little_endian");
  EXPECT_EQ(bin.mesh.NumTriangles(), 12u);
  EXPECT_EQ(bin.mesh.NumVertices(), 8u);
  EXPECT_TRUE(bin.orientation.consistent());
  EXPECT_EQ(bin.orientation.boundary_edges, 0u);
  const ImportedMesh quads = ImportMesh((kAssimp / "PLY" / "cube.ply").string());  // 6 quads
  EXPECT_EQ(quads.polygons, 6u);
  EXPECT_EQ(quads.mesh.NumTriangles(), 12u);
  const ImportedMesh color = ImportMesh((kAssimp / "PLY" / "float-color.ply").string());
  ASSERT_EQ(color.vertex_colors.size(), 3u);
  EXPECT_EQ(color.vertex_colors[0], (std::array<uint8_t, 3>{0, 0, 255}));          // float 0 0 1
  const ImportedMesh uv = ImportMesh((kAssimp / "PLY" / "cube_uv.ply").string());  // Blender 2.77
  ASSERT_EQ(uv.triangle_uvs.size(), 12u);
  EXPECT_EQ(uv.uvs[uv.triangle_uvs[0][1]], (std::array<float, 2>{1, 0}));
  // A truncated real file (70051 vertices of 31 bytes announced, 69 bytes short) is refused.
  ExpectInputError((kAssimp / "PLY" / "pond.0.ply").string(), {"70051 vertex elements"});
}

TEST(RealModels, MalformedObjFilesAreRefusedWithTheirLine) {
  REQUIRE_ASSIMP_MODELS();
  ExpectInputError((kAssimp / "invalid" / "malformed.obj").string(),
                   {"malformed.obj:23", "vertex index '12'", "out of range"});
  ExpectInputError((kAssimp / "OBJ" / "number_formats.obj").string(),
                   {"number_formats.obj:11", "'3.1+e2'", "not a number"});
  ExpectInputError((kAssimp / "OBJ" / "box_UTF16BE.obj").string(), {"UTF-16"});
}

}  // namespace
}  // namespace terrainfo
