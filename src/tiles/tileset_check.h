#pragma once
// A reader of terrainfo tilesets that checks their structure (docs/tiles.md, "Checks"): every
// tile's box contains its children's boxes and its content's vertices, geometric errors never
// increase down the tree and are 0 at the leaves, every content is a readable glTF 2.0 binary
// whose accessors lie in its buffer, no tile exceeds the triangle budget, and the measures the
// tileset lists are on every content's vertices. Used by the tests and by `terrainfo tiles
// --check`.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "src/core/geometry.h"

namespace terrainfo::tiles {

struct TilesetCheck {
  std::vector<std::string> problems;  // one line each; empty: the tileset passed
  size_t tiles = 0, leaves = 0, levels = 0;
  size_t root_triangles = 0, max_tile_triangles = 0, leaf_triangles = 0;
  bool georeferenced = false;  // the root has a transform
  std::array<double, 16> root_transform{};
  // With collect_leaves: every leaf triangle, its corners in the tileset's frame (z up, before
  // the root transform), in the order read.
  std::vector<std::array<Vec3d, 3>> leaf_corners;
};

// Identifies points closer than `tolerance` metres (vertices of one model written in different
// tiles differ by float rounding): the same id for each of them, ids counted from 0.
class PointWelder {
 public:
  explicit PointWelder(double tolerance = 2e-4) : tol_(tolerance) {}
  uint32_t Id(const Vec3d& p);
  // Id of an existing point within the tolerance, or -1.
  long long Find(const Vec3d& p) const;

 private:
  struct Cell {
    long long x, y, z;
    bool operator==(const Cell& o) const { return x == o.x && y == o.y && z == o.z; }
  };
  struct Hash {
    size_t operator()(const Cell& c) const {
      return static_cast<size_t>(c.x * 73856093LL ^ c.y * 19349663LL ^ c.z * 83492791LL);
    }
  };
  double tol_;
  std::vector<Vec3d> points_;
  std::unordered_map<Cell, std::vector<uint32_t>, Hash> cells_;
};

// Reads DIR/tileset.json and every content it names. `budget`: the largest triangle count a tile
// may have (0: not checked). `check_borders`: also that every tile's border (its edges used by one
// triangle) is exactly the border of the leaves below it, vertices compared at 1 mm, so that any
// refinement front of the tree meets without cracks (vertices welded within 0.2 mm; holds for
// manifold models; costs memory in proportion to the model).
TilesetCheck CheckTileset(const std::string& dir, size_t budget, bool collect_leaves = false,
                          bool check_borders = false);

}  // namespace terrainfo::tiles
