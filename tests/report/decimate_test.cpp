// Decimation for the report's viewer (src/report/decimate.h): budget kept, values preserved on
// average, small meshes untouched, deterministic.
#include "src/report/decimate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "src/core/error.h"
#include "tests/test_util.h"

namespace terrainfo {
namespace {

double Area(const Mesh& m, size_t z) {
  const auto& t = m.triangles[z];
  const Vec3d a = m.vertices[t[0]].ToDouble(), b = m.vertices[t[1]].ToDouble(),
              c = m.vertices[t[2]].ToDouble();
  const double ux = b.x - a.x, uy = b.y - a.y, uz = b.z - a.z, vx = c.x - a.x, vy = c.y - a.y,
               vz = c.z - a.z;
  return 0.5 * std::hypot(uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx);
}

double AreaMean(const Mesh& m, const std::vector<double>& v) {
  double s = 0, w = 0;
  for (size_t z = 0; z < v.size(); ++z) {
    if (std::isfinite(v[z])) s += Area(m, z) * v[z], w += Area(m, z);
  }
  return s / w;
}

TEST(Decimate, SmallMeshUnchanged) {
  const Mesh m = test::SyntheticTerrain(10, 10);
  std::vector<double> f(m.NumTriangles(), 2.0);
  const DecimateResult r = DecimateForViewer(m, {f});
  EXPECT_FALSE(r.decimated);
  EXPECT_EQ(r.mesh.triangles, m.triangles);
  EXPECT_EQ(r.face_fields[0], f);
}

TEST(Decimate, LargeMeshKeepsBudgetAndMeans) {
  // 560 x 460 cells = 515,200 triangles: over the 500K budget.
  const Mesh m = test::SyntheticTerrain(560, 460, 1.0, 20.0);
  ASSERT_GT(m.NumTriangles(), 500'000u);
  std::vector<double> smooth(m.NumTriangles()), constant(m.NumTriangles(), 0.25);
  for (size_t z = 0; z < m.NumTriangles(); ++z) {
    const Vec3f& v = m.vertices[m.triangles[z][0]];
    smooth[z] = std::sin(v.x * 0.01) + 0.5 * std::cos(v.y * 0.013);
  }
  constant[7] = std::numeric_limits<double>::quiet_NaN();  // unseen triangles are skipped
  const DecimateResult r = DecimateForViewer(m, {smooth, constant});
  EXPECT_TRUE(r.decimated);
  EXPECT_LE(r.mesh.NumTriangles(), 500'000u);
  EXPECT_GT(r.mesh.NumTriangles(), 100'000u);  // not far below the budget
  EXPECT_GT(r.cell_size_m, 0);
  for (double v : r.face_fields[1]) {
    if (std::isfinite(v)) {  // NaN only where nothing finite merged in
      EXPECT_DOUBLE_EQ(v, 0.25);
    }
  }
  EXPECT_NEAR(AreaMean(r.mesh, r.face_fields[0]), AreaMean(m, smooth), 0.01);
  for (const auto& t : r.mesh.triangles) {
    for (uint32_t k : t) ASSERT_LT(k, r.mesh.NumVertices());
  }
  // Deterministic: the same input gives the same output.
  const DecimateResult again = DecimateForViewer(m, {smooth, constant});
  EXPECT_EQ(again.mesh.triangles, r.mesh.triangles);
}

TEST(Decimate, SmallBudget) {
  const Mesh m = test::SyntheticTerrain(60, 60);
  DecimateOptions o;
  o.max_triangles = 1000;
  const DecimateResult r = DecimateForViewer(m, {std::vector<double>(m.NumTriangles(), 1.0)}, o);
  EXPECT_LE(r.mesh.NumTriangles(), 1000u);
  EXPECT_GT(r.mesh.NumTriangles(), 200u);
}

TEST(Decimate, BadInputs) {
  const Mesh m = test::SyntheticTerrain(4, 4);
  DecimateOptions o;
  o.max_triangles = 0;
  EXPECT_THROW(DecimateForViewer(m, {}, o), InputError);
  EXPECT_THROW(DecimateForViewer(m, {std::vector<double>(3, 1.0)}), InputError);
}

}  // namespace
}  // namespace terrainfo
