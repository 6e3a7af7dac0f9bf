// End-to-end tests of `terrainfo channel` and `terrainfo demo` through the real binary
// ($TERRAINFO_CLI): every output is read back with an independent reader (GDAL, OpenImageIO, a
// hand-written PLY and CSV parser) and checked against the definitions of docs/method.md §3–6 and
// the contracts of docs/cli.md, never against a snapshot of our own output. Bad input, usage errors
// and help/version are in cli_errors_test.cpp.
#include <OpenImageIO/imageio.h>
#include <gdal_priv.h>
#include <gtest/gtest.h>
#include <ogr_spatialref.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "tests/cli/cli_output_readers.h"
#include "tests/test_util.h"

namespace terrainfo {
namespace {

namespace fs = std::filesystem;
using test::ReadFile;
using json = nlohmann::json;

using namespace cli_test_util;

#define EXPECT_REL(a, b, tol)                                                            \
  EXPECT_LE(Rel((a), (b)), (tol)) << #a " = " << static_cast<double>(a) << ", " #b " = " \
                                  << static_cast<double>(b)

// polygonal.csv: format, empty fields where undefined, Σp = 1, Σ p·Ik = I(V;Z), H(Z) and the
// Tsallis identities.
void CheckPolygonalCsv(const Csv& csv, const json& summary, bool check_digits) {
  EXPECT_EQ(csv.header, "triangle,seen,p,i1,i2,i3,i1_tsallis,i2_tsallis");
  ASSERT_EQ(csv.rows.size(), summary.at("triangles").get<size_t>());
  const double alpha = summary.at("tsallis_alpha").get<double>();
  Sum sum_p, s1, s2, s3, hz, mi_a, me_a;
  size_t seen = 0;
  for (size_t z = 0; z < csv.rows.size(); ++z) {
    const auto& row = csv.rows[z];
    ASSERT_EQ(row[0], std::to_string(z));
    ASSERT_TRUE(row[1] == "0" || row[1] == "1") << row[1];
    std::array<double, 6> v{};
    for (size_t k = 0; k < 6; ++k) {
      v[k] = ParseNumber(row[2 + k]);
      if (check_digits) {
        EXPECT_TRUE(Is17Digits(row[2 + k], v[k])) << "'" << row[2 + k] << "'";
      }
    }
    if (row[1] == "0") {  // an unseen triangle: every measure field empty
      for (size_t k = 0; k < 6; ++k) EXPECT_EQ(row[2 + k], "") << "unseen triangle " << z;
      continue;
    }
    ++seen;
    for (double x : v) ASSERT_TRUE(std::isfinite(x)) << "seen triangle " << z;
    const double p = v[0];
    EXPECT_GT(p, 0.0);
    sum_p += p;
    s1 += p * v[1];
    s2 += p * v[2];
    s3 += p * v[3];
    hz -= p * std::log2(p);
    mi_a += p * v[4];
    me_a += std::pow(p, alpha) * v[5];
  }
  EXPECT_EQ(seen, summary.at("seen_triangles").get<size_t>());
  EXPECT_GT(seen, 0u);
  const double mi = summary.at("mutual_information_bits").get<double>();
  EXPECT_GT(mi, 0.0);
  EXPECT_REL(sum_p, 1.0, 1e-12);
  EXPECT_REL(s1, mi, 1e-9);
  EXPECT_REL(s2, mi, 1e-9);
  EXPECT_REL(s3, mi, 1e-9);
  EXPECT_REL(hz, summary.at("entropy_triangles_bits").get<double>(), 1e-9);
  EXPECT_REL(mi_a, summary.at("tsallis_mutual_information_nats").get<double>(), 1e-9);
  EXPECT_REL(me_a, summary.at("tsallis_mutual_entropy_nats").get<double>(), 1e-9);
  EXPECT_LE(mi, summary.at("entropy_views_bits").get<double>() + 1e-12);
  EXPECT_LE(mi, summary.at("entropy_triangles_bits").get<double>() + 1e-12);
}

// viewpoints.csv: format, Σ p(v)·{vmi, i2, i3} = I(V;Z), H(V); camera centres in world
// coordinates at d·R from the bounding sphere's centre (also in world coordinates).
void CheckViewpointsCsv(const Csv& csv, const json& summary, bool hemisphere) {
  EXPECT_EQ(csv.header, "view,name,x,y,z,p,vmi,i2,i3,vq1,vq2,vq3");
  ASSERT_EQ(csv.rows.size(), summary.at("views_in_set").get<size_t>());
  const json& sphere = summary.at("view_set").at("bounding_sphere");
  const std::array<double, 3> c = {sphere.at("center")[0].get<double>(),
                                   sphere.at("center")[1].get<double>(),
                                   sphere.at("center")[2].get<double>()};
  const double radius = sphere.at("radius").get<double>();
  const double d = summary.at("view_set").at("distance_factor").get<double>();
  Sum sum_p, s_vmi, s_i2, s_i3, hv;
  size_t used = 0;
  for (size_t v = 0; v < csv.rows.size(); ++v) {
    const auto& row = csv.rows[v];
    ASSERT_EQ(row[0], std::to_string(v));
    EXPECT_FALSE(row[1].empty());
    ASSERT_EQ(row.size(), 12u);
    std::array<double, 10> x{};  // x, y, z, p, vmi, i2, i3, vq1, vq2, vq3
    for (size_t k = 0; k < x.size(); ++k) {
      x[k] = ParseNumber(row[k + 2]);
      EXPECT_TRUE(Is17Digits(row[k + 2], x[k])) << "'" << row[k + 2] << "'";
    }
    const double dist = std::hypot(x[0] - c[0], x[1] - c[1], x[2] - c[2]);
    EXPECT_REL(dist, d * radius, 1e-9);
    if (hemisphere) {
      EXPECT_GE(x[2], c[2] - 1e-6 * radius) << "hemisphere view below the centre";
    }
    const double p = x[3];
    if (std::isnan(p)) {  // a view that saw nothing: all its measure fields are empty
      for (size_t k = 3; k < x.size(); ++k) EXPECT_EQ(row[k + 2], "");
      continue;
    }
    for (size_t k = 4; k < x.size(); ++k) EXPECT_TRUE(std::isfinite(x[k]));
    ++used;
    sum_p += p;
    s_vmi += p * x[4];
    s_i2 += p * x[5];
    s_i3 += p * x[6];
    hv -= p * std::log2(p);
  }
  EXPECT_EQ(used, summary.at("views").get<size_t>());
  EXPECT_EQ(summary.at("views_dropped").get<size_t>(), csv.rows.size() - used);
  const double mi = summary.at("mutual_information_bits").get<double>();
  EXPECT_REL(sum_p, 1.0, 1e-12);
  EXPECT_REL(s_vmi, mi, 1e-9);
  EXPECT_REL(s_i2, mi, 1e-9);
  EXPECT_REL(s_i3, mi, 1e-9);
  EXPECT_REL(hv, summary.at("entropy_views_bits").get<double>(), 1e-9);
}

void CheckSummaryKeys(const json& s, const fs::path& dem, size_t valid_cells, int resolution,
                      const std::string& area_mode = "analytic") {
  for (const char* key : {"views", "triangles", "seen_triangles", "mutual_information_bits",
                          "entropy_views_bits", "entropy_triangles_bits", "resolution", "seconds",
                          "area_mode", "pixels_per_visible_triangle", "input", "frame"}) {
    EXPECT_TRUE(s.contains(key)) << "summary.json lacks " << key;
  }
  EXPECT_EQ(s.at("triangles").get<size_t>(), 2 * valid_cells);
  EXPECT_EQ(s.at("input").at("valid_cells").get<size_t>(), valid_cells);
  EXPECT_EQ(s.at("input").at("dem").get<std::string>(), fs::absolute(dem).string());
  EXPECT_EQ(s.at("resolution").get<int>(), resolution);
  EXPECT_EQ(s.at("area_mode").get<std::string>(),
            area_mode);  // default analytic (docs/convergence.md)
  EXPECT_GE(s.at("seconds").get<double>(), 0.0);
  EXPECT_GT(s.at("pixels_per_visible_triangle").get<double>(), 0.0);
  EXPECT_GT(s.at("views").get<size_t>(), 0u);
  EXPECT_LE(s.at("seen_triangles").get<size_t>(), s.at("triangles").get<size_t>());
}

struct CellCounts {
  size_t both_unseen = 0, one_unseen = 0;  // valid cells with two / one unseen triangles
};

// i1/i2/i3.tif: the input's grid and georeferencing; per cell the mean of its two triangles
// (unseen ones ignored); nodata where the input is nodata/NaN or both triangles are unseen.
CellCounts CheckGeoTiffs(const fs::path& out, const fs::path& dem_path, const Dem& dem,
                         const Csv& csv) {
  const Raster input = ReadRaster(dem_path);
  CellCounts counts;
  for (const char* name : {"i1", "i2", "i3"}) {
    SCOPED_TRACE(name);
    counts = {};
    const Raster r = ReadRaster(out / (std::string(name) + ".tif"));
    EXPECT_EQ(r.width, dem.width);
    EXPECT_EQ(r.height, dem.height);
    if (r.values.size() != dem.z.size()) return counts;
    EXPECT_EQ(r.gt, dem.gt);
    EXPECT_EQ(r.gt, input.gt);
    EXPECT_FALSE(r.wkt.empty());
    EXPECT_TRUE(SameCrs(r.wkt, input.wkt)) << r.wkt << "\nvs\n" << input.wkt;
    EXPECT_TRUE(r.has_nodata);
    EXPECT_EQ(r.nodata, kOutputNodata);
    const std::vector<double> tri = csv.Numbers(name);
    size_t n = 0, nodata_cells = 0;
    for (size_t k = 0; k < dem.z.size(); ++k) {
      const float got = r.values[k];
      if (!dem.Valid(k)) {
        EXPECT_EQ(got, static_cast<float>(kOutputNodata)) << "input nodata cell " << k;
        ++nodata_cells;
        continue;
      }
      const double a = tri.at(2 * n), b = tri.at(2 * n + 1);
      ++n;
      if (std::isnan(a) && std::isnan(b)) {
        EXPECT_EQ(got, static_cast<float>(kOutputNodata)) << "cell " << k << " unseen";
        ++counts.both_unseen;
        continue;
      }
      counts.one_unseen += std::isnan(a) || std::isnan(b);
      const double want = std::isnan(a) ? b : std::isnan(b) ? a : 0.5 * (a + b);
      EXPECT_NE(got, static_cast<float>(kOutputNodata)) << "cell " << k;
      EXPECT_LE(std::abs(got - want), 2e-7 * std::max(1.0, std::abs(want)))
          << "cell " << k << ": " << got << " vs mean of triangles " << a << ", " << b;
    }
    EXPECT_EQ(n, dem.ValidCells());
    EXPECT_GT(nodata_cells, 0u);
  }
  return counts;
}

// polygonal.ply: header, frame comments, geometry on the DEM's cell corners (world coordinates =
// origin + vertex), triangles 2n/2n+1 on the n-th valid cell, face fields = the CSV as float.
void CheckPly(const fs::path& out, const Dem& dem, const Csv& csv, const json& summary,
              bool projected) {
  const Ply ply = ReadPly(out / "polygonal.ply");
  EXPECT_EQ(ply.faces, summary.at("triangles").get<size_t>());
  // CloudCompare's naming (scalar_*), and MeshLab's vertex quality = the vertex I2.
  EXPECT_EQ(ply.face_properties, (std::vector<std::string>{"scalar_i1", "scalar_i2", "scalar_i3"}));
  EXPECT_EQ(ply.vertex_properties, (std::vector<std::string>{"x", "y", "z", "scalar_i1",
                                                             "scalar_i2", "scalar_i3", "quality"}));
  const std::string origin_text = ply.Comment("origin");
  std::stringstream os(origin_text);
  std::array<std::string, 3> o_txt;
  os >> o_txt[0] >> o_txt[1] >> o_txt[2];
  std::array<double, 3> origin{};
  for (int i = 0; i < 3; ++i) {
    origin[i] = ParseNumber(o_txt[i]);
    EXPECT_EQ(origin[i], summary.at("frame").at("origin")[i].get<double>());
  }
  const std::string crs = ply.Comment("crs");
  EXPECT_EQ(crs, "EPSG:" + std::to_string(dem.epsg));
  EXPECT_FALSE(ply.Comment("crs_wkt").empty());
  EXPECT_FALSE(ply.Comment("frame").empty());
  if (ply.tris.size() != ply.faces) return;
  for (const auto& t : ply.tris) {
    for (uint32_t i : t) ASSERT_LT(i, ply.vertices);
  }
  for (const char* name : {"i1", "i2", "i3"}) {
    const std::vector<double> want = csv.Numbers(name);
    const std::vector<float>& got = ply.fields.at(std::string("scalar_") + name);
    ASSERT_EQ(got.size(), want.size());
    for (size_t z = 0; z < want.size(); ++z) {
      if (std::isnan(want[z])) {
        EXPECT_TRUE(std::isnan(got[z])) << name << " face " << z;
      } else {
        EXPECT_EQ(got[z], static_cast<float>(want[z])) << name << " face " << z;
      }
    }
  }
  // Per-vertex fields, when written (smooth display, docs/method.md §6): the area-weighted mean of
  // the finite values of the incident faces, NaN where there is none.
  for (const auto& [name, got] : ply.vertex_fields) {
    SCOPED_TRACE("vertex field " + name);
    if (name == "quality") {
      const std::vector<float>& i2 = ply.vertex_fields.at("scalar_i2");
      ASSERT_EQ(got.size(), i2.size());
      for (size_t v = 0; v < got.size(); ++v) {
        EXPECT_TRUE(got[v] == i2[v] || (std::isnan(got[v]) && std::isnan(i2[v]))) << v;
      }
      continue;
    }
    const auto face = ply.fields.find(name);
    ASSERT_NE(face, ply.fields.end()) << "vertex field without a face field";
    std::vector<double> sum(ply.vertices, 0.0), weight(ply.vertices, 0.0);
    for (size_t t = 0; t < ply.tris.size(); ++t) {
      const float value = face->second[t];
      if (!std::isfinite(value)) continue;
      const auto& a = ply.xyz[ply.tris[t][0]];
      const auto& b = ply.xyz[ply.tris[t][1]];
      const auto& c = ply.xyz[ply.tris[t][2]];
      const std::array<double, 3> u = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
      const std::array<double, 3> w = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
      const double area = 0.5 * std::hypot(u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2],
                                           u[0] * w[1] - u[1] * w[0]);
      for (uint32_t v : ply.tris[t]) {
        sum[v] += area * value;
        weight[v] += area;
      }
    }
    for (size_t v = 0; v < ply.vertices; ++v) {
      if (weight[v] == 0) {
        EXPECT_TRUE(std::isnan(got[v])) << "vertex " << v;
        continue;
      }
      const double want = sum[v] / weight[v];
      EXPECT_LE(std::abs(got[v] - want), 1e-5 * std::max(1.0, std::abs(want))) << "vertex " << v;
    }
  }
  if (!projected) return;
  // Projected frame: origin + vertex = CRS coordinates of the cell corners, to the millimetre.
  EXPECT_EQ(origin[2], static_cast<double>(dem.MinValid()));
  size_t n = 0;
  for (int r = 0; r < dem.height; ++r) {
    for (int c = 0; c < dem.width; ++c) {
      if (!dem.Valid(static_cast<size_t>(r) * dem.width + c)) continue;
      auto corner = [&](int cc, int rr) {
        return std::array<double, 2>{dem.gt[0] + cc * dem.gt[1], dem.gt[3] + rr * dem.gt[5]};
      };
      // first = (NW, SW, SE), second = (NW, SE, NE) (terrain/dem.h)
      const std::array<std::array<std::array<double, 2>, 3>, 2> want = {
          {{corner(c, r), corner(c, r + 1), corner(c + 1, r + 1)},
           {corner(c, r), corner(c + 1, r + 1), corner(c + 1, r)}}};
      for (int k = 0; k < 2; ++k) {
        const auto& t = ply.tris.at(2 * n + k);
        for (int j = 0; j < 3; ++j) {
          const auto& v = ply.xyz.at(t[j]);
          EXPECT_NEAR(origin[0] + v[0], want[k][j][0], 1e-3) << "cell " << c << "," << r;
          EXPECT_NEAR(origin[1] + v[1], want[k][j][1], 1e-3) << "cell " << c << "," << r;
        }
      }
      ++n;
    }
  }
}

// Type-7 quantile of sorted values.
double Quantile(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) return kNaN;
  const double h = p * static_cast<double>(sorted.size() - 1);
  const size_t k = static_cast<size_t>(h);
  if (k + 1 >= sorted.size()) return sorted[sorted.size() - 1];
  return sorted[k] + (h - static_cast<double>(k)) * (sorted[k + 1] - sorted[k]);
}

// i2_grey.png: grey + alpha, DEM size; alpha 0 exactly on nodata cells; grey = cell mean of
// (1 − s)^4, s = I2 scaled between its 0.05 % and 99.95 % quantiles, unseen triangles black.
void CheckGreyPng(const fs::path& out, const Dem& dem, const Csv& csv) {
  const std::string path = (out / "i2_grey.png").string();
  const std::string bytes = ReadFile(path);
  ASSERT_GE(bytes.size(), 24u);
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(bytes.substr(12, 4), "IHDR");
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  auto in = OIIO::ImageInput::open(path, &config);
  ASSERT_TRUE(in) << OIIO::geterror();
  const OIIO::ImageSpec& spec = in->spec();
  ASSERT_EQ(spec.width, dem.width);
  ASSERT_EQ(spec.height, dem.height);
  ASSERT_EQ(spec.nchannels, 2);
  std::vector<uint8_t> px(static_cast<size_t>(dem.width) * dem.height * 2);
  ASSERT_TRUE(in->read_image(0, 0, 0, 2, OIIO::TypeDesc::UINT8, px.data()));
  in->close();

  const std::vector<double> i2 = csv.Numbers("i2");
  std::vector<double> seen;
  for (double v : i2) {
    if (std::isfinite(v)) seen.push_back(v);
  }
  std::sort(seen.begin(), seen.end());
  const double lo = Quantile(seen, 0.0005), hi = Quantile(seen, 0.9995);
  auto grey = [&](double v) {
    if (std::isnan(v)) return 0.0;
    const double s = hi > lo ? std::clamp((v - lo) / (hi - lo), 0.0, 1.0) : 0.0;
    return std::pow(1.0 - s, 4.0);
  };
  size_t n = 0, distinct = 0;
  int last = -1;
  for (size_t k = 0; k < dem.z.size(); ++k) {
    const int g = px[2 * k], a = px[2 * k + 1];
    if (!dem.Valid(k)) {
      EXPECT_EQ(a, 0) << "nodata cell " << k << " not transparent";
      continue;
    }
    EXPECT_EQ(a, 255) << "cell " << k;
    const double want = 255.0 * 0.5 * (grey(i2.at(2 * n)) + grey(i2.at(2 * n + 1)));
    ++n;
    EXPECT_LE(std::abs(g - want), 0.5 + 1e-6) << "cell " << k;
    distinct += g != last;
    last = g;
  }
  EXPECT_GT(distinct, 10u) << "grey image is nearly constant";
}

// Everything a successful channel run must leave: exactly the eight outputs, no staging folder.
void CheckFolder(const fs::path& parent, const fs::path& out, const std::string& dem_name) {
  EXPECT_EQ(test::ListFiles(out), kOutputs);
  std::vector<std::string> parent_entries = test::ListFiles(parent);
  std::vector<std::string> top;
  for (const auto& e : parent_entries) {
    if (e.find('/') == std::string::npos) top.push_back(e);
  }
  std::vector<std::string> want = {dem_name, out.filename().string()};
  std::sort(want.begin(), want.end());
  EXPECT_EQ(top, want) << "leftovers beside the output folder";
}

json ReadSummary(const fs::path& out) { return json::parse(ReadFile(out / "summary.json")); }

std::vector<std::string> ChannelArgs(const std::string& dem, const std::string& out,
                                     const std::string& views = "hemisphere:42") {
  return {"channel", "--dem", dem, "--out", out, "--views", views, "--resolution", "128"};
}

// ---- Tests ------------------------------------------------------------------------------------

TEST(CliChannel, ProjectedDemWritesConsistentOutputs) {
  test::TempDir tmp;
  const Dem dem = ProjectedDem();
  const fs::path dem_path = tmp.File("utm.tif"), out = tmp.path() / "result";
  Write(dem, dem_path);
  const FileStamp before = Stamp(dem_path);
  auto args = ChannelArgs(dem_path, out);
  args.push_back("--quiet");
  const test::CliResult r = test::RunCli(args);
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  // --quiet keeps stderr free of progress; at 128 px (below the convergence study's 160 px) the
  // estimated-agreement warning is expected, and nothing else.
  std::istringstream lines(r.stderr_text);
  for (std::string line; std::getline(lines, line);) {
    EXPECT_EQ(line.rfind("warning: analytic at 128 px", 0), 0u) << line;
  }
  const json warned = ReadSummary(out).at("warnings");
  EXPECT_EQ(warned.size(), r.stderr_text.empty() ? 0u : 1u);
  EXPECT_TRUE(Stamp(dem_path) == before) << "input DEM modified";
  CheckFolder(tmp.path(), out, "utm.tif");

  const json s = ReadSummary(out);
  CheckSummaryKeys(s, dem_path, dem.ValidCells(), 128);
  EXPECT_FALSE(s.at("input").at("geographic").get<bool>());
  EXPECT_FALSE(s.at("frame").at("local_enu").get<bool>());
  EXPECT_EQ(s.at("input").at("crs_name").get<std::string>(), "EPSG:32633");
  EXPECT_EQ(s.at("views_in_set").get<size_t>(), 26u);  // hemisphere:42
  // Origin = grid centre at the minimum elevation, in CRS metres.
  EXPECT_DOUBLE_EQ(s.at("frame").at("origin")[0].get<double>(), dem.gt[0] + 15 * dem.gt[1]);
  EXPECT_DOUBLE_EQ(s.at("frame").at("origin")[1].get<double>(), dem.gt[3] + 12.5 * dem.gt[5]);

  const Csv poly = ReadCsv(out / "polygonal.csv");
  CheckPolygonalCsv(poly, s, true);
  const Csv views = ReadCsv(out / "viewpoints.csv");
  CheckViewpointsCsv(views, s, true);
  // Camera centres in UTM metres: within a few bounding radii of the DEM, above its lowest cell.
  const double radius = s.at("view_set").at("bounding_sphere").at("radius").get<double>();
  const std::vector<double> x = views.Numbers("x"), y = views.Numbers("y"), z = views.Numbers("z");
  for (size_t v = 0; v < x.size(); ++v) {
    EXPECT_GT(x[v], dem.gt[0] - 3.5 * radius);
    EXPECT_LT(x[v], dem.gt[0] + 300 + 3.5 * radius);
    EXPECT_GT(y[v], dem.gt[3] - 250 - 3.5 * radius);
    EXPECT_LT(y[v], dem.gt[3] + 3.5 * radius);
    EXPECT_GE(z[v], dem.MinValid());
  }
  CheckGeoTiffs(out, dem_path, dem, poly);
  CheckPly(out, dem, poly, s, true);
  CheckGreyPng(out, dem, poly);
}

TEST(CliChannel, GeographicDemUsesLocalEnuAndKeepsGeoreferencing) {
  test::TempDir tmp;
  const Dem dem = GeographicDem();
  const fs::path dem_path = tmp.File("wgs84.tif"), out = tmp.path() / "geo";
  Write(dem, dem_path);
  const FileStamp before = Stamp(dem_path);
  // Eastern views only, from the nadir up to 35° (12 of sphere:42): the nadir view sees only back
  // faces (dropped), and slopes facing west stay unseen, so every NaN path is exercised.
  auto args = ChannelArgs(dem_path, out, "cap:42:-90:35:0:120");
  // Pixel counting at this resolution leaves triangles unseen (analytic areas see them all): the
  // unseen and half-seen cell rules are what this test checks.
  args.insert(args.end(), {"--area", "pixels"});
  args.push_back("-q");
  const test::CliResult r = test::RunCli(args);
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  EXPECT_EQ(r.stderr_text.find("error"), std::string::npos) << r.stderr_text;
  EXPECT_NE(r.stderr_text.find("warning: pixels at 128 px"), std::string::npos)
      << "pixel counting this coarse must warn with its estimated agreement";
  EXPECT_TRUE(Stamp(dem_path) == before) << "input DEM modified";
  CheckFolder(tmp.path(), out, "wgs84.tif");

  const json s = ReadSummary(out);
  CheckSummaryKeys(s, dem_path, dem.ValidCells(), 128, "pixels");
  EXPECT_TRUE(s.at("input").at("geographic").get<bool>());
  EXPECT_TRUE(s.at("frame").at("local_enu").get<bool>());
  EXPECT_EQ(s.at("input").at("crs_name").get<std::string>(), "EPSG:4326");
  EXPECT_NEAR(s.at("frame").at("enu_lat0_deg").get<double>(), 46.50 - 12.5 * 0.001, 1e-9);
  EXPECT_NEAR(s.at("frame").at("enu_lon0_deg").get<double>(), 11.30 + 15 * 0.001, 1e-9);
  EXPECT_EQ(s.at("views_in_set").get<size_t>(), 12u);
  EXPECT_LT(s.at("seen_triangles").get<size_t>(), s.at("triangles").get<size_t>());
  // The frame is metric: the DEM spans about 2.3 km × 2.8 km, so R is about 1.8 km, not degrees.
  const double radius = s.at("view_set").at("bounding_sphere").at("radius").get<double>();
  EXPECT_GT(radius, 1000.0);
  EXPECT_LT(radius, 3000.0);

  const Csv poly = ReadCsv(out / "polygonal.csv");
  CheckPolygonalCsv(poly, s, true);
  const Csv views = ReadCsv(out / "viewpoints.csv");
  CheckViewpointsCsv(views, s, false);
  // Views from below see only back faces (culled): those rows' measures are empty, and dropped.
  EXPECT_GT(s.at("views_dropped").get<size_t>(), 0u);
  const CellCounts cells = CheckGeoTiffs(out, dem_path, dem, poly);
  EXPECT_GT(cells.both_unseen, 0u);
  EXPECT_GT(cells.one_unseen, 0u);
  CheckPly(out, dem, poly, s, false);
  CheckGreyPng(out, dem, poly);
}

// Pass 1 consumes views in order and pass 2 reads the same rows, from the sparse store or by
// re-rendering: the data outputs must not depend on the thread count or on where pass 2 got them.
TEST(CliChannel, SameOutputForAnyThreadCountAndSecondPass) {
  test::TempDir tmp;
  const Dem dem = ProjectedDem();
  const fs::path dem_path = tmp.File("utm.tif");
  Write(dem, dem_path);
  struct Run {
    std::string name, threads, store_mb, second_pass;
  };
  const std::vector<Run> runs = {{"t1", "1", "-1", "sparse store"},
                                 {"t2", "2", "-1", "sparse store"},
                                 {"t2-render", "2", "0", "re-render"}};
  for (const Run& run : runs) {
    auto args = ChannelArgs(dem_path, tmp.File(run.name));
    args.insert(args.end(), {"--threads", run.threads, "--store-mb", run.store_mb, "--quiet"});
    const test::CliResult r = test::RunCli(args);
    ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
    const json s = ReadSummary(tmp.path() / run.name);
    EXPECT_EQ(s.at("threads").get<int>(), std::stoi(run.threads));
    EXPECT_EQ(s.at("second_pass").get<std::string>(), run.second_pass) << run.name;
  }
  for (const char* f : {"polygonal.csv", "viewpoints.csv", "polygonal.ply"}) {
    const std::string a = ReadFile(tmp.path() / "t1" / f);
    EXPECT_FALSE(a.empty()) << f;
    for (const char* other : {"t2", "t2-render"}) {
      EXPECT_TRUE(a == ReadFile(tmp.path() / other / f))
          << f << " differs between t1 and " << other;
    }
  }
}

// --polygonal-from: the information of run A, the viewpoint measures on view set B.
TEST(CliChannel, PolygonalFromKeepsEarlierInformation) {
  test::TempDir tmp;
  const Dem dem = ProjectedDem();
  const fs::path dem_path = tmp.File("utm.tif");
  Write(dem, dem_path);
  const auto run = [&](const std::string& name, const std::string& views,
                       const std::vector<std::string>& extra) {
    std::vector<std::string> args = {
        "channel",      "--dem", dem_path.string(), "--views", views,
        "--resolution", "96",    "--quiet",         "--out",   tmp.File(name)};
    args.insert(args.end(), extra.begin(), extra.end());
    return test::RunCli(args);
  };
  const std::string flight = "cap:42:20:45:0:120";
  ASSERT_EQ(run("a", "hemisphere:42", {}).exit_code, 0);
  ASSERT_EQ(run("b", flight, {}).exit_code, 0);
  const test::CliResult c = run("c", flight, {"--polygonal-from", tmp.File("a")});
  ASSERT_EQ(c.exit_code, 0) << c.stderr_text;
  // Kept from A: the information columns. This run's own: p and seen.
  const Csv pa = ReadCsv(tmp.path() / "a/polygonal.csv"),
            pb = ReadCsv(tmp.path() / "b/polygonal.csv"),
            pc = ReadCsv(tmp.path() / "c/polygonal.csv");
  ASSERT_EQ(pa.rows.size(), pc.rows.size());
  for (const char* col : {"i1", "i2", "i3", "i1_tsallis", "i2_tsallis"}) {
    const size_t k = pa.Column(col);
    for (size_t z = 0; z < pa.rows.size(); ++z) ASSERT_EQ(pa.rows[z][k], pc.rows[z][k]) << col << z;
  }
  for (const char* col : {"seen", "p"}) {
    const size_t k = pb.Column(col);
    for (size_t z = 0; z < pb.rows.size(); ++z) ASSERT_EQ(pb.rows[z][k], pc.rows[z][k]) << col << z;
  }
  // Measures of the flight channel alone (p, VMI, I2) are B's to the bit; those weighted by the
  // information (I3, VQ1-3) are not.
  const Csv vb = ReadCsv(tmp.path() / "b/viewpoints.csv"),
            vc = ReadCsv(tmp.path() / "c/viewpoints.csv");
  for (const char* col : {"p", "vmi", "i2"}) EXPECT_EQ(vb.Numbers(col), vc.Numbers(col)) << col;
  for (const char* col : {"i3", "vq1", "vq2", "vq3"})
    EXPECT_NE(vb.Numbers(col), vc.Numbers(col)) << col;
  EXPECT_EQ(ReadSummary(tmp.path() / "c").at("polygonal_from").get<std::string>(),
            fs::absolute(tmp.path() / "a").string());
  // Keeping a run's own information changes nothing.
  ASSERT_EQ(run("d", flight, {"--polygonal-from", tmp.File("b")}).exit_code, 0);
  EXPECT_TRUE(ReadFile(tmp.path() / "b/viewpoints.csv") ==
              ReadFile(tmp.path() / "d/viewpoints.csv"));

  // Refusals: exit 3, one line naming the file and field, nothing written.
  const auto refused = [&](const std::vector<std::string>& extra, const std::string& needle) {
    const test::CliResult r = run("bad", flight, extra);
    EXPECT_EQ(r.exit_code, 3) << r.stderr_text;
    EXPECT_NE(r.stderr_text.find(needle), std::string::npos) << r.stderr_text;
    EXPECT_FALSE(fs::exists(tmp.path() / "bad"));
  };
  refused({"--polygonal-from", tmp.File("nowhere")}, "no summary.json");
  refused({"--polygonal-from", tmp.File("a"), "--alpha", "2"}, "field tsallis_alpha");
  Dem other = ProjectedDem();
  other.z[3] = kInputNodata;  // one cell fewer: another mesh
  const fs::path other_path = tmp.File("other.tif");
  Write(other, other_path);
  {
    const test::CliResult r = test::RunCli(
        {"channel", "--dem", other_path.string(), "--views", flight, "--resolution", "96",
         "--quiet", "--polygonal-from", tmp.File("a"), "--out", tmp.File("bad")});
    EXPECT_EQ(r.exit_code, 3) << r.stderr_text;
    EXPECT_NE(r.stderr_text.find("field triangles"), std::string::npos) << r.stderr_text;
    EXPECT_FALSE(fs::exists(tmp.path() / "bad"));
  }
  std::string text = ReadFile(tmp.path() / "a/polygonal.csv");
  const size_t line3 = text.find('\n', text.find('\n') + 1) + 1;
  text.replace(text.find(',', text.find(',', line3) + 1) + 1, 1, "x");  // corrupt p on line 3
  fs::create_directories(tmp.path() / "corrupt");
  fs::copy_file(tmp.path() / "a/summary.json", tmp.path() / "corrupt/summary.json");
  {
    std::ofstream f(tmp.path() / "corrupt/polygonal.csv", std::ios::binary);
    f << text;
  }
  refused({"--polygonal-from", tmp.File("corrupt")}, "polygonal.csv:3: field p");
}

TEST(CliChannel, ProgressOnStderrUnlessQuiet) {
  test::TempDir tmp;
  const Dem dem = ProjectedDem();
  const fs::path dem_path = tmp.File("utm.tif");
  Write(dem, dem_path);
  const test::CliResult r = test::RunCli(ChannelArgs(dem_path, tmp.File("out")));
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  EXPECT_NE(r.stderr_text.find("pass 1/2"), std::string::npos) << r.stderr_text;
  EXPECT_NE(r.stderr_text.find("pass 2/2"), std::string::npos) << r.stderr_text;
  EXPECT_EQ(r.stderr_text.find("error"), std::string::npos) << r.stderr_text;
  EXPECT_EQ(r.stdout_text, "") << "channel prints nothing on stdout";
}

// --nodata, --z-scale, --band: a DEM in feet whose holes are 0 and declared nowhere (as many
// LiDAR exports are). The channel reads it as asked, records how in summary.json and channel.tfc,
// and the commands that read the folder again (enhance, bestviews) mesh it the same way.
TEST(CliChannel, DemOptionsAreRecordedAndReusedFromTheFolder) {
  test::TempDir tmp;
  Dem dem = ProjectedDem();
  size_t holes = 0;
  for (float& z : dem.z) {
    if (!std::isfinite(z) || z == kInputNodata) {
      z = 0;
      ++holes;
    } else {
      z = static_cast<float>(z / 0.3048);
    }
  }
  const fs::path dem_path = tmp.File("feet.tif");
  test::WriteRaster(dem_path.string(), dem.width, dem.height, dem.z, dem.gt, dem.epsg);
  const fs::path out = tmp.path() / "ch";
  test::CliResult r =
      test::RunCli({"channel", "--dem", dem_path.string(), "--nodata", "0", "--z-scale", "0.3048",
                    "--band", "1", "--views", "hemisphere:42", "--resolution", "96",
                    "--keep-channel", "--out", out.string(), "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const json in = ReadSummary(out).at("input");
  EXPECT_EQ(in.at("valid_cells").get<size_t>(), dem.z.size() - holes);
  EXPECT_EQ(in.at("band").get<int>(), 1);
  EXPECT_DOUBLE_EQ(in.at("z_scale").get<double>(), 0.3048);
  EXPECT_EQ(in.at("nodata").get<double>(), 0.0);
  EXPECT_TRUE(in.at("nodata_given").get<bool>());
  // Elevations in metres: the frame's origin at the metre DEM's lowest cell, not at 0 (a hole)
  // or in feet.
  const json frame = ReadSummary(out).at("frame");
  EXPECT_NEAR(frame.at("origin")[2].get<double>(), ProjectedDem().MinValid(), 0.01);
  r = test::RunCli(
      {"enhance", "--channel", out.string(), "--measure", "i2", "--out", tmp.File("enh"), "-q"});
  EXPECT_EQ(r.exit_code, 0) << r.stderr_text;
  r = test::RunCli({"bestviews", "--channel", (out / "channel.tfc").string(), "--n", "3", "--out",
                    tmp.File("bv"), "-q"});
  EXPECT_EQ(r.exit_code, 0) << r.stderr_text;
  // Without the options the file has no holes: another mesh, refused by name.
  r = test::RunCli({"bestviews", "--channel", (out / "channel.tfc").string(), "--dem",
                    dem_path.string(), "--n", "3", "--out", tmp.File("bv2"), "-q"});
  EXPECT_EQ(r.exit_code, 3) << r.stderr_text;
  EXPECT_FALSE(fs::exists(tmp.path() / "bv2"));
  // Bad values name the option; with --mesh the DEM options are refused.
  r = test::RunCli({"channel", "--dem", dem_path.string(), "--band", "0", "--views",
                    "hemisphere:42", "--out", tmp.File("bad"), "-q"});
  EXPECT_EQ(r.exit_code, 3) << r.stderr_text;
  EXPECT_NE(r.stderr_text.find("--band 0"), std::string::npos) << r.stderr_text;
  r = test::RunCli({"channel", "--dem", dem_path.string(), "--z-scale", "0", "--views",
                    "hemisphere:42", "--out", tmp.File("bad"), "-q"});
  EXPECT_EQ(r.exit_code, 3) << r.stderr_text;
  EXPECT_NE(r.stderr_text.find("--z-scale 0"), std::string::npos) << r.stderr_text;
  r = test::RunCli({"channel", "--mesh", tmp.File("none.obj"), "--nodata", "0", "--views",
                    "hemisphere:42", "--out", tmp.File("bad"), "-q"});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.stderr_text.find("--dem"), std::string::npos) << r.stderr_text;
  EXPECT_FALSE(fs::exists(tmp.path() / "bad"));
}

TEST(CliDemo, BundledSampleRunsAndPrintsItsOutputFolder) {
  test::TempDir tmp;
  const fs::path out = tmp.path() / "demo-out";
  const test::CliResult r = test::RunCli({"demo", "--out", out.string(), "--views", "hemisphere:42",
                                          "--resolution", "160", "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  // --quiet silences progress; what remains are warnings (here: the estimated agreement at this
  // low resolution), one "warning: " line each.
  std::istringstream lines(r.stderr_text);
  for (std::string line; std::getline(lines, line);)
    EXPECT_EQ(line.rfind("warning: ", 0), 0u) << line;
  const std::string first_line = r.stdout_text.substr(0, r.stdout_text.find('\n'));
  EXPECT_NE(first_line.find(out.string()), std::string::npos) << r.stdout_text;
  for (const auto& f : kOutputs) {
    EXPECT_NE(r.stdout_text.find((out / f).string()), std::string::npos) << f;
  }
  // Then the enhanced model in out/enhanced (the sample orthophoto draped and blended with I2,
  // docs/enhance.md), and last the HTML report in out/report (docs/report.md) with its index.html.
  std::vector<std::string> channel_files;
  for (const auto& f : test::ListFiles(out)) {
    if (f.rfind("report", 0) != 0 && f.rfind("enhanced", 0) != 0) channel_files.push_back(f);
  }
  EXPECT_EQ(channel_files, kOutputs);
  for (const char* f : {"enhanced.obj", "enhanced.mtl", "enhanced.glb", "enhanced.ply",
                        "orthophoto_enhanced.tif", "texture_enhanced.png", "summary.json"}) {
    EXPECT_TRUE(fs::is_regular_file(out / "enhanced" / f)) << f;
    EXPECT_NE(r.stdout_text.find("terrainfo demo: enhanced model written to " +
                                 (out / "enhanced").string()),
              std::string::npos)
        << r.stdout_text;
  }
  EXPECT_EQ(
      fs::path(ReadSummary(out).at("input").at("texture").at("path").get<std::string>()).filename(),
      "jacksboro_orthophoto_utm.tif");
  EXPECT_TRUE(fs::is_regular_file(out / "report" / "index.html"));
  EXPECT_TRUE(fs::is_regular_file(out / "report" / "data.js"));
  EXPECT_NE(r.stdout_text.find("terrainfo report: " + (out / "report" / "index.html").string()),
            std::string::npos)
      << r.stdout_text;
  EXPECT_EQ(test::ListFiles(tmp.path()).size(), test::ListFiles(out).size() + 1)
      << "leftovers beside it";

  const json s = ReadSummary(out);
  const std::string dem = s.at("input").at("dem").get<std::string>();
  EXPECT_EQ(fs::path(dem).filename(), "jacksboro_fault_dem.tif");
  EXPECT_EQ(s.at("resolution").get<int>(), 160);
  EXPECT_EQ(s.at("view_set").at("spec").get<std::string>(), "hemisphere:42");
  EXPECT_EQ(s.at("triangles").get<size_t>(), 2 * s.at("input").at("valid_cells").get<size_t>());
  CheckPolygonalCsv(ReadCsv(out / "polygonal.csv"), s, false);
  CheckViewpointsCsv(ReadCsv(out / "viewpoints.csv"), s, true);
  const Raster sample = ReadRaster(dem), i2 = ReadRaster(out / "i2.tif");
  EXPECT_EQ(sample.width, 403);
  EXPECT_EQ(sample.height, 344);
  EXPECT_EQ(i2.width, sample.width);
  EXPECT_EQ(i2.height, sample.height);
  EXPECT_EQ(i2.gt, sample.gt);
  EXPECT_TRUE(SameCrs(i2.wkt, sample.wkt));
}

}  // namespace
}  // namespace terrainfo
