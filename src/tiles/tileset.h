#pragma once
// OGC 3D Tiles 1.1 tilesets of a (textured, measured) mesh (docs/tiles.md): a spatial hierarchy
// (quadtree or octree) whose leaves hold the model's own triangles, at most `leaf_triangles` each,
// and whose inner tiles are simplifications of their children (meshoptimizer, borders locked so
// that neighbouring tiles of any level meet without cracks), each a glTF 2.0 binary (.glb) with
// its own texture cut from the model's atlas and the measures as vertex attributes _I1, _I2, _I3.
// Only the path from the root to the tile being built is held in memory.
#include <array>
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "src/core/image.h"
#include "src/core/mesh.h"

namespace terrainfo::tiles {

// What is tiled. Layout of UVs and materials as terrain/export_textured.h TexturedMesh: corner k of
// triangle z uses uvs[triangle_uvs[z][k]] (OBJ convention: v up; kNone = none),
// triangle_material[z] indexes materials (kNone = none). Empty vectors mean absent.
struct TileSource {
  static constexpr uint32_t kNone = 0xFFFFFFFFu;
  const Mesh* mesh = nullptr;
  std::vector<std::array<float, 2>> uvs;
  std::vector<std::array<uint32_t, 3>> triangle_uvs;
  std::vector<uint32_t> triangle_material;
  struct Material {
    std::string name;
    std::string texture;            // image file (any format image_io reads); "" untextured
    const Image8* image = nullptr;  // or the image itself (kept by the caller), e.g. a drape
    std::array<double, 3> diffuse{0.8, 0.8, 0.8};
  };
  std::vector<Material> materials;
  // Per-vertex measures, written as vertex attributes "_" + name (e.g. "_I1"); NaN (unseen) is
  // written as -1.
  struct Measure {
    std::string name;
    std::vector<float> values;  // one per mesh vertex
  };
  std::vector<Measure> measures;
  bool terrain = false;  // 2.5-D (a DEM): split "auto" uses a quadtree
};

struct TilesetOptions {
  size_t leaf_triangles = 65536;  // the triangle budget of every tile, >= 256
  std::string split = "auto";     // auto (quadtree for terrain, octree otherwise), quadtree, octree
  int texture_size = 2048;        // largest side of a tile's texture, texels (64 to 16384)
  std::string image_format = "jpeg";  // jpeg or png (textures with alpha are always PNG)
  int jpeg_quality = 90;              // 1 to 100
  int threads = 0;                    // the root's subtrees built in parallel (0 = all cores)
  bool quiet = false;
  // FieldError naming the first wrong field.
  void Check() const;
};

struct TilesetStats {
  size_t tiles = 0, leaves = 0, levels = 0;
  size_t root_triangles = 0, max_tile_triangles = 0, leaf_triangles = 0;
  size_t written_triangles = 0;  // over every tile
  size_t unlocked_tiles = 0;     // simplified with the border free (the locked border exceeded the
                                 // budget): a crack is possible along that tile's border
  size_t bytes = 0;              // of the .glb files
  double root_geometric_error = 0, tileset_geometric_error = 0;
  bool georeferenced = false;
  std::string split;  // quadtree or octree
};

// Writes DIR/tileset.json and DIR/tiles/*.glb (DIR must exist). The mesh's frame places the
// tileset (tiles/placement.h): georeferenced, the root transform is the east-north-up frame at the
// frame origin on the WGS84 ellipsoid; without a CRS, a local frame (asset.extras.frame says so).
// `extras` (a JSON object text, "" none) is merged into asset.extras. Throws InputError for a
// texture that cannot be read, IoError when writing fails.
TilesetStats WriteTileset(const TileSource& source, const TilesetOptions& options,
                          const std::string& dir, const std::string& extras = "");

}  // namespace terrainfo::tiles
