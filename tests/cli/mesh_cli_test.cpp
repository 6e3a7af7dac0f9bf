// End-to-end tests of `terrainfo channel --mesh` and `terrainfo converge --mesh` through the real
// binary ($TERRAINFO_CLI): a small textured OBJ whose outputs are read back (summary.json, CSV,
// PLY header and body size), --repair, usage errors of the input options, and bad mesh input
// (exit 3, one line, no output folder, inputs untouched).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "tests/test_util.h"

namespace terrainfo {
namespace {

namespace fs = std::filesystem;
using test::ReadFile;
using test::WriteText;
using json = nlohmann::json;

// A 6 x 5 grid of quads (hills, z up, counter-clockwise from above) at UTM coordinates, split
// into two materials with textures, and one degenerate face; `flip_first` reverses face 1.
void WriteHillObj(const fs::path& dir, bool flip_first = false) {
  WriteText(dir / "tex" / "a.png", "png");
  WriteText(dir / "tex" / "b.png", "png");
  WriteText(dir / "hill.mtl",
            "newmtl a\nKd 0.5 0.5 0.5\nmap_Kd tex\\a.png\nnewmtl b\nmap_Kd tex/b.png\n");
  std::string s = "mtllib hill.mtl\n";
  char line[128];
  const int w = 6, h = 5;
  for (int r = 0; r <= h; ++r) {
    for (int c = 0; c <= w; ++c) {
      const double z = 100 + 3.0 * ((c * 7 + r * 3) % 5) + (c == 3 && r == 2 ? 8 : 0);
      std::snprintf(line, sizeof line, "v %.3f %.3f %.3f\nvt %g %g\n", 512000.25 + 10 * c,
                    5123000.75 + 10 * r, z, c / 6.0, r / 5.0);
      s += line;
    }
  }
  for (int r = 0; r < h; ++r) {
    s += r < 2 ? "usemtl a\n" : "usemtl b\n";
    for (int c = 0; c < w; ++c) {
      const int v00 = r * (w + 1) + c + 1, v10 = v00 + 1, v01 = v00 + w + 1, v11 = v01 + 1;
      if (flip_first && r == 0 && c == 0) {
        std::snprintf(line, sizeof line, "f %d/%d %d/%d %d/%d %d/%d\n", v00, v00, v01, v01, v11,
                      v11, v10, v10);
      } else {
        std::snprintf(line, sizeof line, "f %d/%d %d/%d %d/%d %d/%d\n", v00, v00, v10, v10, v11,
                      v11, v01, v01);
      }
      s += line;
    }
  }
  s += "f 1 1 2\n";  // degenerate
  WriteText(dir / "hill.obj", s);
}

std::vector<std::string> ChannelMesh(const fs::path& mesh, const fs::path& out,
                                     std::vector<std::string> extra = {}) {
  std::vector<std::string> a = {"channel", "--mesh",        mesh.string(),  "--out", out.string(),
                                "--views", "hemisphere:42", "--resolution", "96",    "--quiet"};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

TEST(CliMesh, ChannelOnATexturedObjWritesTheMeshOutputs) {
  test::TempDir tmp;
  WriteHillObj(tmp.path());
  const fs::path out = tmp.path() / "out";
  const test::CliResult r = test::RunCli(ChannelMesh(tmp.path() / "hill.obj", out));
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  EXPECT_EQ(r.stdout_text, "");
  // No rasters for a mesh: they live on a DEM's grid.
  EXPECT_EQ(
      test::ListFiles(out),
      (std::vector<std::string>{"cameras.json", "frame.json", "polygonal.csv", "polygonal.ply",
                                "polygonal.vtp", "summary.json", "viewpoints.csv"}));
  const json s = json::parse(ReadFile(out / "summary.json"));
  const json& in = s.at("input");
  EXPECT_EQ(in.at("mesh").get<std::string>(), fs::absolute(tmp.path() / "hill.obj").string());
  EXPECT_EQ(in.at("format").get<std::string>(), "obj");
  EXPECT_EQ(in.at("polygons").get<int>(), 31);
  EXPECT_EQ(in.at("triangles").get<int>(), 60);
  EXPECT_EQ(in.at("degenerate_dropped").get<int>(), 1);
  EXPECT_EQ(in.at("vertices").get<int>(), 42);
  EXPECT_TRUE(in.at("has_uvs").get<bool>());
  ASSERT_EQ(in.at("materials").size(), 2u);
  EXPECT_EQ(in.at("materials")[0].at("name").get<std::string>(), "a");
  EXPECT_EQ(in.at("materials")[0].at("triangles").get<int>(), 24);
  EXPECT_EQ(in.at("materials")[1].at("triangles").get<int>(), 36);
  EXPECT_TRUE(in.at("materials")[1].at("texture_found").get<bool>());
  EXPECT_EQ(in.at("textures").size(), 2u);
  EXPECT_EQ(in.at("orientation").at("status").get<std::string>(), "consistent");
  EXPECT_FALSE(in.at("orientation").at("repair").get<bool>());
  EXPECT_EQ(s.at("triangles").get<int>(), 60);
  EXPECT_EQ(s.at("outputs").size(), 7u);
  // Frame: bounding-box centre rounded to whole metres.
  const json& o = s.at("frame").at("origin");
  EXPECT_EQ(o[0].get<double>(), 512030.0);
  EXPECT_EQ(o[1].get<double>(), 5123026.0);
  // The degenerate-triangle warning is recorded.
  bool dropped = false;
  for (const auto& w : s.at("warnings")) {
    dropped |= w.get<std::string>().find("dropped 1 of 61 triangles") != std::string::npos;
  }
  EXPECT_TRUE(dropped) << s.at("warnings").dump();
  // polygonal.csv: one row per triangle; polygonal.ply: 42 vertices, 60 faces, origin comment.
  const std::string csv = ReadFile(out / "polygonal.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 61);
  const std::string ply = ReadFile(out / "polygonal.ply");
  EXPECT_NE(ply.find("element vertex 42\n"), std::string::npos);
  EXPECT_NE(ply.find("element face 60\n"), std::string::npos);
  EXPECT_NE(ply.find("comment origin 512030 5123026 "), std::string::npos);
  EXPECT_GT(s.at("seen_triangles").get<int>(), 50);
}

TEST(CliMesh, RepairIsRecordedInTheSummary) {
  test::TempDir tmp;
  WriteHillObj(tmp.path(), true);
  const test::CliResult plain =
      test::RunCli(ChannelMesh(tmp.path() / "hill.obj", tmp.path() / "a"));
  ASSERT_EQ(plain.exit_code, 0) << plain.stderr_text;
  EXPECT_NE(plain.stderr_text.find("--cull none"), std::string::npos) << plain.stderr_text;
  const json a = json::parse(ReadFile(tmp.path() / "a" / "summary.json"));
  EXPECT_EQ(a.at("input").at("orientation").at("status").get<std::string>(), "inconsistent");
  EXPECT_GT(a.at("input").at("orientation").at("inconsistent_edges").get<int>(), 0);

  const test::CliResult fixed =
      test::RunCli(ChannelMesh(tmp.path() / "hill.obj", tmp.path() / "b", {"--repair"}));
  ASSERT_EQ(fixed.exit_code, 0) << fixed.stderr_text;
  const json b = json::parse(ReadFile(tmp.path() / "b" / "summary.json"));
  const json& ob = b.at("input").at("orientation");
  EXPECT_EQ(ob.at("status").get<std::string>(), "repaired");
  EXPECT_TRUE(ob.at("repaired").get<bool>());
  EXPECT_EQ(ob.at("flipped_triangles").get<int>(), 2);  // the reversed quad's two triangles
  EXPECT_EQ(ob.at("inconsistent_edges").get<int>(), 0);
}

TEST(CliMesh, ConvergeTakesAMesh) {
  test::TempDir tmp;
  WriteHillObj(tmp.path());
  const test::CliResult r = test::RunCli(
      {"converge", "--mesh", (tmp.path() / "hill.obj").string(), "--views", "hemisphere:12",
       "--resolutions", "32,64", "--area", "pixels", "--out", (tmp.path() / "c").string(), "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const json s = json::parse(ReadFile(tmp.path() / "c" / "summary.json"));
  EXPECT_EQ(s.at("input").at("format").get<std::string>(), "obj");
  EXPECT_EQ(s.at("input").at("triangles").get<int>(), 60);
  EXPECT_EQ(test::ListFiles(tmp.path() / "c"),
            (std::vector<std::string>{"converge.csv", "converge.svg", "summary.json"}));
}

// ---- Errors -----------------------------------------------------------------------------------

// Runs a failing command: exit `code`, one line on stderr with every phrase (warnings before it
// are allowed for exit 3), no output folder, no staging folder, the folder's files unchanged.
void ExpectFailure(const test::TempDir& tmp, const std::vector<std::string>& args, int code,
                   const std::vector<std::string>& phrases) {
  const std::vector<std::string> before = test::ListFiles(tmp.path());
  const test::CliResult r = test::RunCli(args);
  std::string joined;
  for (const auto& a : args) joined += " " + a;
  SCOPED_TRACE("terrainfo" + joined);
  EXPECT_EQ(r.exit_code, code) << r.stderr_text;
  EXPECT_EQ(r.stdout_text, "");
  std::istringstream lines(r.stderr_text);
  std::vector<std::string> errors;
  for (std::string l; std::getline(lines, l);) {
    if (l.rfind("warning: ", 0) != 0) errors.push_back(l);
  }
  ASSERT_EQ(errors.size(), 1u) << r.stderr_text;
  for (const auto& p : phrases) {
    EXPECT_NE(errors[0].find(p), std::string::npos) << p << " in " << errors[0];
  }
  if (code == 3) {
    EXPECT_EQ(errors[0].rfind("terrainfo: error: ", 0), 0u) << errors[0];
  }
  EXPECT_EQ(test::ListFiles(tmp.path()), before) << "a failed run changed the folder";
  EXPECT_FALSE(fs::exists(tmp.path() / "out"));
}

TEST(CliMesh, UsageErrorsOfTheInputOptions) {
  test::TempDir tmp;
  WriteHillObj(tmp.path());
  const std::string mesh = (tmp.path() / "hill.obj").string(), out = (tmp.path() / "out").string();
  ExpectFailure(tmp, {"channel", "--out", out, "--views", "hemisphere:12"}, 2,
                {"--dem or --mesh", "required"});
  ExpectFailure(
      tmp, {"channel", "--dem", mesh, "--mesh", mesh, "--out", out, "--views", "hemisphere:12"}, 2,
      {"excludes"});
  ExpectFailure(tmp,
                {"channel", "--dem", mesh, "--repair", "--out", out, "--views", "hemisphere:12"}, 2,
                {"--repair", "--mesh"});
  ExpectFailure(tmp, {"converge", "--views", "hemisphere:12", "--out", out}, 2,
                {"--dem or --mesh"});
}

TEST(CliMesh, BadMeshInputExitsThreeAndWritesNothing) {
  test::TempDir tmp;
  WriteHillObj(tmp.path());
  const fs::path dir = tmp.path();
  auto obj = [&](const std::string& name, const std::string& text) {
    WriteText(dir / name, text);
    return dir / name;
  };
  const fs::path out = dir / "out";
  // A corrupt line.
  ExpectFailure(tmp, ChannelMesh(obj("corrupt.obj", "v 0 0 0\nv 1 0 0\nv 0 1 x\nf 1 2 3\n"), out),
                3, {"corrupt.obj:3", "vertex z", "'x'"});
  // An index out of range.
  ExpectFailure(tmp, ChannelMesh(obj("range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n"), out), 3,
                {"range.obj:4", "vertex index '7'", "out of range"});
  // A missing MTL; a missing texture (and the flag that lets it go on).
  ExpectFailure(
      tmp,
      ChannelMesh(obj("nomtl.obj", "mtllib gone.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"), out),
      3, {"nomtl.obj:1", "gone.mtl", "not found", "--allow-missing-textures"});
  WriteText(dir / "notex.mtl", "newmtl m\nmap_Kd missing.png\n");
  const fs::path notex =
      obj("notex.obj", "mtllib notex.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl m\nf 1 2 3\n");
  ExpectFailure(tmp, ChannelMesh(notex, out), 3,
                {"notex.mtl:2", "missing.png", "not found", "--allow-missing-textures"});
  // A texture outside the model's folder.
  WriteText(dir / "sub" / "out.mtl", "newmtl m\nmap_Kd ../tex/a.png\n");
  const fs::path sub =
      obj("sub/in.obj", "mtllib out.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl m\nf 1 2 3\n");
  ExpectFailure(tmp, ChannelMesh(sub, out), 3,
                {"out.mtl:2", "outside the model's folder", "a.png", "--allow-outside-textures"});
  // A non-ASCII path that does not exist; a zero-area mesh; an unknown format.
  ExpectFailure(tmp, ChannelMesh(dir / "Gelände_ü.obj", out), 3, {"Gelände_ü.obj", "not found"});
  ExpectFailure(tmp, ChannelMesh(obj("flat.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n"), out), 3,
                {"flat.obj", "degenerate"});
  ExpectFailure(tmp, ChannelMesh(obj("m.stl", "solid\n"), out), 3, {"unknown mesh format"});
  // With the flag, the missing texture is a warning and the run succeeds.
  const test::CliResult ok = test::RunCli(ChannelMesh(notex, out, {"--allow-missing-textures"}));
  EXPECT_EQ(ok.exit_code, 0) << ok.stderr_text;
  EXPECT_NE(ok.stderr_text.find("warning: "), std::string::npos);
  const json s = json::parse(ReadFile(out / "summary.json"));
  EXPECT_FALSE(s.at("input").at("materials")[0].at("texture_found").get<bool>());
}

}  // namespace
}  // namespace terrainfo
