// Per-vertex values of per-triangle fields.
#include "src/core/mesh.h"

#include <gtest/gtest.h>

#include <cmath>

namespace terrainfo {
namespace {

TEST(VertexValues, AreaWeightedMeanOfFiniteIncidentTriangles) {
  Mesh m;
  // Two triangles sharing the edge 0–1; triangle 1 has twice the area of triangle 0.
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -2, 0}, {5, 5, 5}};
  m.triangles = {{0, 1, 2}, {0, 3, 1}};
  const std::vector<double> v = VertexValues(m, {3.0, 6.0});
  EXPECT_NEAR(v[0], (0.5 * 3 + 1.0 * 6) / 1.5, 1e-12);
  EXPECT_NEAR(v[1], (0.5 * 3 + 1.0 * 6) / 1.5, 1e-12);
  EXPECT_DOUBLE_EQ(v[2], 3.0);
  EXPECT_DOUBLE_EQ(v[3], 6.0);
  EXPECT_TRUE(std::isnan(v[4])) << "a vertex of no triangle has no value";
  const std::vector<double> w = VertexValues(m, {NAN, 6.0});
  EXPECT_DOUBLE_EQ(w[0], 6.0) << "unseen (NaN) triangles are ignored";
  EXPECT_TRUE(std::isnan(w[2]));
  EXPECT_THROW(VertexValues(m, {1.0}), std::invalid_argument);
}

}  // namespace
}  // namespace terrainfo
