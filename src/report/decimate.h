#pragma once
// Decimation of large meshes for the report's WebGL viewer (docs/report.md, "Decimation").
//
// Contract.
//  - Meshes with at most Options::max_triangles triangles come back unchanged (same triangles, same
//    order, same values).
//  - Larger meshes are simplified by vertex clustering on a uniform 3-D grid: every vertex moves to
//    the mean position of the vertices in its cell, triangles whose three corners fall into fewer
//    than three cells disappear, and triangles joining the same three cells are merged into one.
//    The cell size starts at sqrt(surface area / (max_triangles / 2)) and grows by 10 % until the
//    result has at most max_triangles triangles, so the method is deterministic.
//  - A kept triangle carries each per-triangle field as the area-weighted mean of the finite values
//    of the original triangles merged into it (NaN when none is finite).
#include <cstddef>
#include <vector>

#include "src/core/mesh.h"

namespace terrainfo {

struct DecimateOptions {
  size_t max_triangles = 500'000;  // the viewer's triangle budget (> 0)
  void Check() const;              // throws InputError naming the wrong field
};

struct DecimateResult {
  Mesh mesh;                                     // the viewer's mesh (frame copied)
  std::vector<std::vector<double>> face_fields;  // per-triangle fields of `mesh`
  bool decimated = false;                        // false: the input was within the budget
  double cell_size_m = 0;                        // grid cell size used (0 when not decimated)
};

DecimateResult DecimateForViewer(const Mesh& mesh,
                                 const std::vector<std::vector<double>>& face_fields,
                                 const DecimateOptions& options = {});

}  // namespace terrainfo
