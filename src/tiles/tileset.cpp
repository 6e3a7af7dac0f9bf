// The tileset builder (tiles/tileset.h): the hierarchy built depth first, each tile simplified
// from its children's meshes and written at once, then tileset.json. The root's children are
// built in parallel (TilesetOptions::threads), each subtree on one thread with its own scratch:
// the subtrees share only read-only arrays, the tiles they write are disjoint, and the root
// merges their meshes in child order, so the tileset is the same for any thread count.
#include "src/tiles/tileset.h"

#include <meshoptimizer.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <unordered_map>

#include "src/core/error.h"
#include "src/core/memory_budget.h"
#include "src/core/parallel_for.h"
#include "src/core/progress.h"
#include "src/core/tasks.h"
#include "src/tiles/placement.h"
#include "texture/image_io.h"

namespace terrainfo::tiles {

namespace fs = std::filesystem;
using json = nlohmann::json;
using Tri = std::array<uint32_t, 3>;

namespace {

constexpr uint32_t kNone = TileSource::kNone;

struct Box {
  Vec3d lo{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
           std::numeric_limits<double>::infinity()};
  Vec3d hi{-std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
           -std::numeric_limits<double>::infinity()};
  void Add(const Vec3d& p) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  Vec3d Centre() const { return (lo + hi) * 0.5; }
  double Diagonal() const { return std::sqrt((hi - lo).Dot(hi - lo)); }
};

// A render vertex: a mesh vertex with one UV and one material (split where the atlas or the
// material changes: meshoptimizer sees such vertices as seams and keeps them together).
struct RenderVertex {
  uint32_t vertex, uv, material;
};

// 3D Tiles "box": centre and three half-axes, none thinner than 1 cm (a flat tile).
json BoxJson(const Box& b) {
  const Vec3d c = b.Centre();
  const double hx = std::max((b.hi.x - b.lo.x) * 0.5, 0.01);
  const double hy = std::max((b.hi.y - b.lo.y) * 0.5, 0.01);
  const double hz = std::max((b.hi.z - b.lo.z) * 0.5, 0.01);
  return json::array({c.x, c.y, c.z, hx, 0, 0, 0, hy, 0, 0, 0, hz});
}

// An image whose alpha is 255 everywhere loses its alpha channel (then JPEG can carry it).
void DropOpaqueAlpha(Image8& img) {
  if (!img.HasAlpha()) return;
  const size_t n = img.NumPixels(), ch = static_cast<size_t>(img.channels);
  for (size_t i = 0; i < n; ++i)
    if (img.pixels[i * ch + ch - 1] != 255) return;
  for (size_t i = 0; i < n; ++i)
    for (size_t k = 0; k + 1 < ch; ++k) img.pixels[i * (ch - 1) + k] = img.pixels[i * ch + k];
  img.channels -= 1;
  img.pixels.resize(n * (ch - 1));
  img.pixels.shrink_to_fit();
}

std::vector<uint8_t> ReadBytes(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return std::vector<uint8_t>(std::istreambuf_iterator<char>(f), {});
}

class Builder {
 public:
  Builder(const TileSource& s, const TilesetOptions& o, const fs::path& dir)
      : src_(s), opt_(o), dir_(dir) {}

  TilesetStats Run(const std::string& extras);

 private:
  // A thread's scratch: render vertex -> tile-local index (kNone between uses).
  struct Scratch {
    std::vector<uint32_t> local;
  };
  Scratch NewScratch() const { return {std::vector<uint32_t>(rvs_.size(), kNone)}; }
  void Prepare();
  json Build(size_t b, size_t e, Box cell, const std::string& id, size_t depth,
             std::vector<Tri>& out, double& error, Scratch& s);
  std::vector<Tri> Simplify(const std::vector<Tri>& in, size_t target, double& abs_error,
                            Scratch& s);
  // Writes tiles/ID.glb; returns the texture error (world size of a texel lost by downsampling).
  double WriteTile(const std::string& id, const std::vector<Tri>& tris, Scratch& s);
  Vec3d Centroid(uint32_t z) const {
    const Tri& t = tris_[z];
    return (enu_[rvs_[t[0]].vertex] + enu_[rvs_[t[1]].vertex] + enu_[rvs_[t[2]].vertex]) *
           (1.0 / 3.0);
  }

  const TileSource& src_;
  const TilesetOptions& opt_;
  fs::path dir_;
  bool octree_ = false;
  std::vector<Vec3d> enu_;         // per mesh vertex
  std::vector<RenderVertex> rvs_;  // render vertices
  std::vector<Tri> tris_;          // per triangle, render-vertex indices
  std::vector<uint32_t> order_;    // triangles, partitioned into the hierarchy
  std::vector<Image8> images_;     // per material (empty: untextured)
  std::unique_ptr<Progress> progress_;
  std::mutex stats_mutex_;  // the subtrees' threads add to stats_
  TilesetStats stats_;
  Placement placement_;
};

void Builder::Prepare() {
  const Mesh& m = *src_.mesh;
  placement_ = MakePlacement(m.frame);
  enu_.resize(m.NumVertices());
  for (size_t v = 0; v < m.NumVertices(); ++v)
    enu_[v] = placement_.to_enu(m.vertices[v].ToDouble());
  // Render vertices: the first (uv, material) of a vertex reuses it; other pairs get new ones.
  const bool has_uv = !src_.triangle_uvs.empty(), has_mat = !src_.triangle_material.empty();
  std::vector<uint32_t> first(m.NumVertices(), kNone);
  std::unordered_map<uint64_t, std::vector<uint32_t>> extra;  // vertex -> further render vertices
  tris_.resize(m.NumTriangles());
  rvs_.reserve(m.NumVertices() + m.NumVertices() / 8);
  for (size_t z = 0; z < m.NumTriangles(); ++z) {
    uint32_t mat = has_mat ? src_.triangle_material[z] : kNone;
    if (mat != kNone && mat >= src_.materials.size()) mat = kNone;
    bool uvs_ok = has_uv;
    for (int k = 0; k < 3 && uvs_ok; ++k)
      uvs_ok = src_.triangle_uvs[z][k] != kNone && src_.triangle_uvs[z][k] < src_.uvs.size();
    // A triangle of a textured material without UVs on every corner is drawn untextured.
    if (mat != kNone && !uvs_ok &&
        (!src_.materials[mat].texture.empty() || src_.materials[mat].image))
      mat = kNone;
    const bool textured = mat != kNone && mat < src_.materials.size() &&
                          (!src_.materials[mat].texture.empty() || src_.materials[mat].image) &&
                          uvs_ok;
    for (int k = 0; k < 3; ++k) {
      const uint32_t v = m.triangles[z][k];
      const uint32_t uv = textured ? src_.triangle_uvs[z][k] : kNone;
      uint32_t& f = first[v];
      uint32_t id = kNone;
      if (f == kNone) {
        f = id = static_cast<uint32_t>(rvs_.size());
        rvs_.push_back({v, uv, mat});
      } else if (rvs_[f].uv == uv && rvs_[f].material == mat) {
        id = f;
      } else {
        auto& list = extra[v];
        for (uint32_t r : list)
          if (rvs_[r].uv == uv && rvs_[r].material == mat) id = r;
        if (id == kNone) {
          id = static_cast<uint32_t>(rvs_.size());
          rvs_.push_back({v, uv, mat});
          list.push_back(id);
        }
      }
      tris_[z][k] = id;
    }
  }
  order_.resize(m.NumTriangles());
  for (size_t z = 0; z < order_.size(); ++z) order_[z] = static_cast<uint32_t>(z);
  // Textures, read once.
  images_.resize(src_.materials.size());
  for (size_t i = 0; i < src_.materials.size(); ++i) {
    if (src_.materials[i].image) {
      images_[i] = *src_.materials[i].image;
    } else if (!src_.materials[i].texture.empty()) {
      images_[i] = ReadImage(src_.materials[i].texture);
    }
    DropOpaqueAlpha(images_[i]);
  }
}

std::vector<Tri> Builder::Simplify(const std::vector<Tri>& in, size_t target, double& abs_error,
                                   Scratch& s) {
  std::vector<uint32_t>& local_ = s.local;
  std::vector<uint32_t> verts;  // local -> render vertex
  std::vector<uint32_t> idx;
  idx.reserve(in.size() * 3);
  for (const Tri& t : in) {
    for (uint32_t r : t) {
      if (local_[r] == kNone) {
        local_[r] = static_cast<uint32_t>(verts.size());
        verts.push_back(r);
      }
      idx.push_back(local_[r]);
    }
  }
  Box box;
  for (uint32_t r : verts) box.Add(enu_[rvs_[r].vertex]);
  const Vec3d c = box.Centre();
  std::vector<float> pos(verts.size() * 3);
  for (size_t i = 0; i < verts.size(); ++i) {
    const Vec3d p = enu_[rvs_[verts[i]].vertex] - c;
    pos[3 * i] = static_cast<float>(p.x);
    pos[3 * i + 1] = static_cast<float>(p.y);
    pos[3 * i + 2] = static_cast<float>(p.z);
  }
  std::vector<uint32_t> dst(idx.size());
  float err = 0;
  size_t n = meshopt_simplify(dst.data(), idx.data(), idx.size(), pos.data(), verts.size(), 12,
                              target * 3, 1.0f, meshopt_SimplifyLockBorder, &err);
  if (n / 3 > target) {  // the locked border alone exceeds the budget
    {
      const std::lock_guard<std::mutex> lock(stats_mutex_);
      ++stats_.unlocked_tiles;
    }
    n = meshopt_simplify(dst.data(), idx.data(), idx.size(), pos.data(), verts.size(), 12,
                         target * 3, 1.0f, 0, &err);
    if (n / 3 > target) {
      n = meshopt_simplifySloppy(dst.data(), idx.data(), idx.size(), pos.data(), verts.size(), 12,
                                 target * 3, 1.0f, &err);
    }
  }
  abs_error = static_cast<double>(err) * meshopt_simplifyScale(pos.data(), verts.size(), 12);
  std::vector<Tri> out(n / 3);
  for (size_t i = 0; i < out.size(); ++i)
    out[i] = {verts[dst[3 * i]], verts[dst[3 * i + 1]], verts[dst[3 * i + 2]]};
  for (uint32_t r : verts) local_[r] = kNone;
  return out;
}

json Builder::Build(size_t b, size_t e, Box cell, const std::string& id, size_t depth,
                    std::vector<Tri>& out, double& error, Scratch& s) {
  Box box;
  for (size_t i = b; i < e; ++i)
    for (uint32_t r : tris_[order_[i]]) box.Add(enu_[rvs_[r].vertex]);
  {
    const std::lock_guard<std::mutex> lock(stats_mutex_);
    stats_.levels = std::max(stats_.levels, depth + 1);
  }
  json node = {{"boundingVolume", {{"box", BoxJson(box)}}}};
  const size_t n = e - b;
  if (n <= opt_.leaf_triangles) {
    out.resize(n);
    for (size_t i = b; i < e; ++i) out[i - b] = tris_[order_[i]];
    error = 0;
    WriteTile(id, out, s);
    node["geometricError"] = 0.0;
    node["content"] = {{"uri", "tiles/" + id + ".glb"}};
    {
      const std::lock_guard<std::mutex> lock(stats_mutex_);
      ++stats_.leaves;
      stats_.leaf_triangles += n;
    }
    progress_->Add(n);
    return node;
  }
  // Children: the cell's quadrants (octants) by triangle centroid; a cell too small to separate
  // the triangles is split in two by order instead.
  std::vector<std::pair<size_t, size_t>> ranges;
  std::vector<Box> cells;
  const Vec3d mid = cell.Centre();
  if (depth < 48 && cell.Diagonal() > 1e-6) {
    const int parts = octree_ ? 8 : 4;
    std::vector<size_t> starts(parts + 1, b);
    // Stable bucket order: count, then scatter.
    std::vector<uint32_t> tmp(order_.begin() + b, order_.begin() + e);
    std::vector<uint8_t> which(n);
    std::vector<size_t> count(parts, 0);
    for (size_t i = 0; i < n; ++i) {
      const Vec3d c = Centroid(tmp[i]);
      const int q =
          (c.x >= mid.x ? 1 : 0) | (c.y >= mid.y ? 2 : 0) | (octree_ && c.z >= mid.z ? 4 : 0);
      which[i] = static_cast<uint8_t>(q);
      ++count[q];
    }
    for (int q = 0; q < parts; ++q) starts[q + 1] = starts[q] + count[q];
    std::vector<size_t> at(starts.begin(), starts.end() - 1);
    for (size_t i = 0; i < n; ++i) order_[at[which[i]]++] = tmp[i];
    for (int q = 0; q < parts; ++q) {
      if (count[q] == 0) continue;
      Box c = cell;
      (q & 1 ? c.lo.x : c.hi.x) = mid.x;
      (q & 2 ? c.lo.y : c.hi.y) = mid.y;
      if (octree_) (q & 4 ? c.lo.z : c.hi.z) = mid.z;
      ranges.push_back({starts[q], starts[q + 1]});
      cells.push_back(c);
    }
  } else {
    ranges = {{b, b + n / 2}, {b + n / 2, e}};
    cells = {cell, cell};
  }
  // The children: below the root one after the other; the root's in parallel, the largest
  // subtrees claimed first (each thread with its own scratch).
  const size_t k = ranges.size();
  std::vector<json> child_nodes(k);
  std::vector<std::vector<Tri>> parts(k);
  std::vector<double> errs(k, 0.0);
  const int threads = depth == 0 ? std::min<int>(ResolveThreads(opt_.threads), int(k)) : 1;
  if (threads > 1) {
    std::vector<size_t> by_size(k);
    for (size_t i = 0; i < k; ++i) by_size[i] = i;
    std::stable_sort(by_size.begin(), by_size.end(), [&](size_t x, size_t y) {
      return ranges[x].second - ranges[x].first > ranges[y].second - ranges[y].first;
    });
    ParallelFor(
        k, threads, [this] { return NewScratch(); },
        [&](size_t j, Scratch& own_scratch) {
          const size_t i = by_size[j];
          child_nodes[i] = Build(ranges[i].first, ranges[i].second, cells[i],
                                 id + std::to_string(i), depth + 1, parts[i], errs[i], own_scratch);
        });
  } else {
    for (size_t i = 0; i < k; ++i) {
      child_nodes[i] = Build(ranges[i].first, ranges[i].second, cells[i], id + std::to_string(i),
                             depth + 1, parts[i], errs[i], s);
    }
  }
  std::vector<Tri> merged;
  double child_error = 0;
  json children = json::array();
  for (size_t i = 0; i < k; ++i) {
    children.push_back(std::move(child_nodes[i]));
    child_error = std::max(child_error, errs[i]);
    merged.insert(merged.end(), parts[i].begin(), parts[i].end());
    parts[i] = {};
  }
  const size_t target = std::max<size_t>(1, std::min(opt_.leaf_triangles, merged.size() / 2));
  double own = 0;
  out = Simplify(merged, target, own, s);
  merged.clear();
  merged.shrink_to_fit();
  const double texture_error = WriteTile(id, out, s);
  error = std::max(child_error + own, texture_error);
  // Strictly above the children where the tile has fewer triangles: a viewer then refines it.
  if (!(error > child_error)) error = child_error + 1e-6 * std::max(box.Diagonal(), 1.0);
  node["geometricError"] = error;
  node["content"] = {{"uri", "tiles/" + id + ".glb"}};
  node["children"] = std::move(children);
  return node;
}

// ---- glTF writing ---------------------------------------------------------------------------

struct GlbBuffer {
  std::vector<uint8_t> bin;
  json views = json::array(), accessors = json::array();
  size_t View(const void* data, size_t bytes, int target) {
    while (bin.size() % 4) bin.push_back(0);
    const size_t off = bin.size();
    bin.resize(off + bytes);
    if (bytes) std::memcpy(bin.data() + off, data, bytes);
    json v = {{"buffer", 0}, {"byteOffset", off}, {"byteLength", bytes}};
    if (target) v["target"] = target;
    views.push_back(v);
    return views.size() - 1;
  }
  size_t Accessor(size_t view, int component, size_t count, const char* type) {
    accessors.push_back(
        {{"bufferView", view}, {"componentType", component}, {"count", count}, {"type", type}});
    return accessors.size() - 1;
  }
};

double Builder::WriteTile(const std::string& id, const std::vector<Tri>& tris, Scratch& s) {
  std::vector<uint32_t>& local_ = s.local;
  {
    const std::lock_guard<std::mutex> lock(stats_mutex_);
    stats_.tiles++;
    stats_.max_tile_triangles = std::max(stats_.max_tile_triangles, tris.size());
    stats_.written_triangles += tris.size();
    if (id == "r") stats_.root_triangles = tris.size();
  }
  std::vector<uint32_t> verts;
  for (const Tri& t : tris)
    for (uint32_t r : t)
      if (local_[r] == kNone) {
        local_[r] = static_cast<uint32_t>(verts.size());
        verts.push_back(r);
      }
  Box box;
  for (uint32_t r : verts) box.Add(enu_[rvs_[r].vertex]);
  const Vec3d c = box.Centre();
  const size_t nv = verts.size();
  // Materials of the tile, in order of first use; kNone last.
  std::vector<uint32_t> mats;
  for (const Tri& t : tris) {
    const uint32_t mt = rvs_[t[0]].material;
    if (std::find(mats.begin(), mats.end(), mt) == mats.end()) mats.push_back(mt);
  }
  GlbBuffer g;
  json j = {{"asset", {{"version", "2.0"}, {"generator", "terrainfo tiles"}}}};
  // POSITION, y-up: (x, z, -y) relative to the node's translation (the tile centre).
  std::vector<float> pos(nv * 3);
  float mn[3] = {std::numeric_limits<float>::max(), std::numeric_limits<float>::max(),
                 std::numeric_limits<float>::max()};
  float mx[3] = {-mn[0], -mn[1], -mn[2]};
  for (size_t i = 0; i < nv; ++i) {
    const Vec3d p = enu_[rvs_[verts[i]].vertex] - c;
    const float q[3] = {static_cast<float>(p.x), static_cast<float>(p.z), static_cast<float>(-p.y)};
    for (int k = 0; k < 3; ++k) {
      pos[3 * i + k] = q[k];
      mn[k] = std::min(mn[k], q[k]);
      mx[k] = std::max(mx[k], q[k]);
    }
  }
  json attributes;
  {
    const size_t a = g.Accessor(g.View(pos.data(), pos.size() * 4, 34962), 5126, nv, "VEC3");
    g.accessors[a]["min"] = {mn[0], mn[1], mn[2]};
    g.accessors[a]["max"] = {mx[0], mx[1], mx[2]};
    attributes["POSITION"] = a;
  }
  // Textures: each textured material's UV rectangle cut out of its image, at most texture_size.
  json images = json::array(), textures = json::array(), samplers = json::array(),
       materials = json::array();
  std::vector<float> uv(nv * 2, 0.0f);
  bool any_uv = false;
  double texture_error = 0;
  std::vector<int> material_index(mats.size(), -1);
  for (size_t mi = 0; mi < mats.size(); ++mi) {
    const uint32_t mt = mats[mi];
    const bool textured = mt != kNone && mt < images_.size() && images_[mt].width > 0;
    json mat = {{"pbrMetallicRoughness", {{"metallicFactor", 0.0}, {"roughnessFactor", 1.0}}}};
    if (mt != kNone && mt < src_.materials.size()) mat["name"] = src_.materials[mt].name;
    if (!textured) {
      std::array<double, 3> d{0.8, 0.8, 0.8};
      if (mt != kNone && mt < src_.materials.size()) d = src_.materials[mt].diffuse;
      mat["pbrMetallicRoughness"]["baseColorFactor"] = {d[0], d[1], d[2], 1.0};
      mat["doubleSided"] = true;
      material_index[mi] = static_cast<int>(materials.size());
      materials.push_back(mat);
      continue;
    }
    const Image8& img = images_[mt];
    double u0 = 1e30, u1 = -1e30, v0 = 1e30, v1 = -1e30, world = 0, uvarea = 0;
    for (const Tri& t : tris) {
      if (rvs_[t[0]].material != mt) continue;
      std::array<std::array<double, 2>, 3> q;
      for (int k = 0; k < 3; ++k) {
        const auto& w = src_.uvs[rvs_[t[k]].uv];
        q[k] = {w[0], w[1]};
        u0 = std::min(u0, q[k][0]);
        u1 = std::max(u1, q[k][0]);
        v0 = std::min(v0, q[k][1]);
        v1 = std::max(v1, q[k][1]);
      }
      const Vec3d a = enu_[rvs_[t[0]].vertex], b = enu_[rvs_[t[1]].vertex],
                  cc = enu_[rvs_[t[2]].vertex];
      const Vec3d n = (b - a).Cross(cc - a);
      world += 0.5 * std::sqrt(n.Dot(n));
      uvarea += 0.5 * std::abs((q[1][0] - q[0][0]) * (q[2][1] - q[0][1]) -
                               (q[2][0] - q[0][0]) * (q[1][1] - q[0][1]));
    }
    const double W = img.width, H = img.height;
    const bool inside = u0 >= -1e-4 && u1 <= 1 + 1e-4 && v0 >= -1e-4 && v1 <= 1 + 1e-4;
    int x0 = 0, y0 = 0, x1 = img.width, y1 = img.height;
    if (inside) {
      const int pad = 4;
      x0 = std::clamp(static_cast<int>(std::floor(u0 * W)) - pad, 0, img.width - 1);
      x1 = std::clamp(static_cast<int>(std::ceil(u1 * W)) + pad, x0 + 1, img.width);
      y0 = std::clamp(static_cast<int>(std::floor((1 - v1) * H)) - pad, 0, img.height - 1);
      y1 = std::clamp(static_cast<int>(std::ceil((1 - v0) * H)) + pad, y0 + 1, img.height);
    }
    Image8 crop;
    crop.width = x1 - x0;
    crop.height = y1 - y0;
    crop.channels = img.channels;
    crop.pixels.resize(crop.NumPixels() * static_cast<size_t>(crop.channels));
    for (int y = y0; y < y1; ++y)
      std::memcpy(crop.At(0, y - y0), img.At(x0, y),
                  static_cast<size_t>(crop.width) * static_cast<size_t>(crop.channels));
    Image8 tex = DownsampleToFit(crop, opt_.texture_size);
    const double scale = static_cast<double>(tex.width) / crop.width;
    if (scale < 1 && uvarea > 0) {
      const double texel = std::sqrt(world / (uvarea * W * H));  // metres per source texel
      texture_error = std::max(texture_error, texel / scale);
    }
    for (size_t i = 0; i < nv; ++i) {
      const RenderVertex& r = rvs_[verts[i]];
      if (r.material != mt || r.uv == kNone) continue;
      const auto& w = src_.uvs[r.uv];
      uv[2 * i] = static_cast<float>((w[0] * W - x0) / crop.width);
      uv[2 * i + 1] = static_cast<float>(((1.0 - w[1]) * H - y0) / crop.height);
    }
    any_uv = true;
    // The image, encoded through a file beside the tiles (then removed).
    const bool png = opt_.image_format == "png" || tex.HasAlpha();
    const fs::path tmp = dir_ / ("tiles/." + id + (png ? ".png" : ".jpg"));
    if (png) {
      WritePng(tmp.string(), tex);
    } else {
      WriteJpeg(tmp.string(), tex, opt_.jpeg_quality);  // grey or RGB (alpha went to PNG)
    }
    const std::vector<uint8_t> bytes = ReadBytes(tmp);
    fs::remove(tmp);
    const size_t view = g.View(bytes.data(), bytes.size(), 0);
    images.push_back({{"bufferView", view}, {"mimeType", png ? "image/png" : "image/jpeg"}});
    const int wrap = inside ? 33071 : 10497;  // clamp to edge, or repeat for tiling UVs
    samplers.push_back(
        {{"magFilter", 9729}, {"minFilter", 9987}, {"wrapS", wrap}, {"wrapT", wrap}});
    textures.push_back({{"source", images.size() - 1}, {"sampler", samplers.size() - 1}});
    mat["pbrMetallicRoughness"]["baseColorTexture"] = {{"index", textures.size() - 1}};
    mat["extensions"] = {{"KHR_materials_unlit", json::object()}};
    mat["doubleSided"] = true;
    material_index[mi] = static_cast<int>(materials.size());
    materials.push_back(mat);
  }
  if (any_uv) {
    attributes["TEXCOORD_0"] =
        g.Accessor(g.View(uv.data(), uv.size() * 4, 34962), 5126, nv, "VEC2");
  }
  for (const TileSource::Measure& m : src_.measures) {
    std::vector<float> v(nv);
    for (size_t i = 0; i < nv; ++i) {
      const float x = m.values[rvs_[verts[i]].vertex];
      v[i] = std::isfinite(x) ? x : -1.0f;
    }
    attributes["_" + m.name] =
        g.Accessor(g.View(v.data(), v.size() * 4, 34962), 5126, nv, "SCALAR");
  }
  json primitives = json::array();
  for (size_t mi = 0; mi < mats.size(); ++mi) {
    std::vector<uint32_t> idx;
    for (const Tri& t : tris)
      if (rvs_[t[0]].material == mats[mi])
        for (uint32_t r : t) idx.push_back(local_[r]);
    const size_t a =
        g.Accessor(g.View(idx.data(), idx.size() * 4, 34963), 5125, idx.size(), "SCALAR");
    primitives.push_back({{"attributes", attributes},
                          {"indices", a},
                          {"material", material_index[mi]},
                          {"mode", 4}});
  }
  for (uint32_t r : verts) local_[r] = kNone;
  const Vec3d t = {c.x, c.z, -c.y};
  j["scene"] = 0;
  j["scenes"] = json::array({{{"nodes", {0}}}});
  j["nodes"] = json::array({{{"mesh", 0}, {"translation", {t.x, t.y, t.z}}}});
  j["meshes"] = json::array({{{"primitives", primitives}}});
  j["materials"] = materials;
  if (!images.empty()) {
    j["images"] = images;
    j["textures"] = textures;
    j["samplers"] = samplers;
    j["extensionsUsed"] = {"KHR_materials_unlit"};
  }
  while (g.bin.size() % 4) g.bin.push_back(0);
  j["buffers"] = json::array({{{"byteLength", g.bin.size()}}});
  j["bufferViews"] = g.views;
  j["accessors"] = g.accessors;
  std::string text = j.dump();
  while (text.size() % 4) text.push_back(' ');
  const uint32_t total = static_cast<uint32_t>(12 + 8 + text.size() + 8 + g.bin.size());
  const fs::path path = dir_ / "tiles" / (id + ".glb");
  std::ofstream f(path, std::ios::binary);
  auto u32 = [&f](uint32_t x) { f.write(reinterpret_cast<const char*>(&x), 4); };
  u32(0x46546C67);  // "glTF"
  u32(2);
  u32(total);
  u32(static_cast<uint32_t>(text.size()));
  u32(0x4E4F534A);  // "JSON"
  f.write(text.data(), static_cast<std::streamsize>(text.size()));
  u32(static_cast<uint32_t>(g.bin.size()));
  u32(0x004E4942);  // "BIN\0"
  f.write(reinterpret_cast<const char*>(g.bin.data()), static_cast<std::streamsize>(g.bin.size()));
  f.close();
  if (!f) throw IoError(path.string() + ": cannot write");
  {
    const std::lock_guard<std::mutex> lock(stats_mutex_);
    stats_.bytes += total;
  }
  return texture_error;
}

TilesetStats Builder::Run(const std::string& extras) {
  const Mesh& m = *src_.mesh;
  // What Prepare holds, checked against the memory budget before it is allocated.
  const double need = m.NumVertices() * (sizeof(Vec3d) + 2.0 * sizeof(RenderVertex) + 8.0) +
                      m.NumTriangles() * (sizeof(Tri) + 4.0 + 16.0);
  if (need > static_cast<double>(MemoryBudgetBytes())) {
    ThrowInput("model", "tiling " + std::to_string(m.NumTriangles()) + " triangles needs about " +
                            FormatBytes(need) + ", more than " + MemoryBudgetText());
  }
  octree_ = opt_.split == "octree" || (opt_.split == "auto" && !src_.terrain);
  stats_.split = octree_ ? "octree" : "quadtree";
  fs::create_directories(dir_ / "tiles");
  Prepare();
  progress_ = std::make_unique<Progress>("tiles", m.NumTriangles(), opt_.quiet, "triangles");
  Box all;
  for (const Vec3d& p : enu_) all.Add(p);
  std::vector<Tri> root_mesh;
  double root_error = 0;
  Scratch scratch = NewScratch();
  json root = Build(0, order_.size(), all, "r", 0, root_mesh, root_error, scratch);
  progress_->Finish();
  stats_.georeferenced = placement_.georeferenced;
  stats_.root_geometric_error = root_error;
  stats_.tileset_geometric_error = std::max(2.0 * root_error, 0.05 * all.Diagonal());
  root["refine"] = "REPLACE";
  if (placement_.georeferenced) root["transform"] = placement_.enu_to_ecef;
  json asset = {{"version", "1.1"}, {"generator", "terrainfo tiles"}};
  json ex = extras.empty() ? json::object() : json::parse(extras);
  ex["frame"] = placement_.description;
  ex["georeferenced"] = placement_.georeferenced;
  if (placement_.georeferenced) {
    ex["enu_origin"] = {{"lat_deg", placement_.lat0_deg},
                        {"lon_deg", placement_.lon0_deg},
                        {"h_m", placement_.h0_m}};
  }
  ex["crs_name"] = m.frame.crs_name;
  ex["crs_origin"] = {m.frame.origin.x, m.frame.origin.y, m.frame.origin.z};
  ex["split"] = stats_.split;
  ex["leaf_triangles"] = opt_.leaf_triangles;
  ex["measures"] = json::array();
  for (const auto& me : src_.measures) ex["measures"].push_back("_" + me.name);
  asset["extras"] = ex;
  json ts = {{"asset", asset},
             {"geometricError", stats_.tileset_geometric_error},
             {"root", std::move(root)}};
  const fs::path p = dir_ / "tileset.json";
  std::ofstream f(p);
  f << ts.dump(1) << "\n";
  f.close();
  if (!f) throw IoError(p.string() + ": cannot write");
  return stats_;
}

}  // namespace

void TilesetOptions::Check() const {
  if (threads < 0 || threads > 1024)
    throw FieldError("threads", std::to_string(threads), "expected 0 (all cores) to 1024");
  if (leaf_triangles < 256 || leaf_triangles > 4'000'000)
    throw FieldError("leaf_triangles", std::to_string(leaf_triangles),
                     "expected a triangle budget from 256 to 4000000, e.g. 65536");
  if (split != "auto" && split != "quadtree" && split != "octree")
    throw FieldError("split", split, "expected auto, quadtree or octree");
  if (texture_size < 64 || texture_size > 16384)
    throw FieldError("tile_texture_size", std::to_string(texture_size),
                     "expected 64 to 16384 texels");
  if (image_format != "jpeg" && image_format != "png")
    throw FieldError("image_format", image_format, "expected jpeg or png");
  if (jpeg_quality < 1 || jpeg_quality > 100)
    throw FieldError("jpeg_quality", std::to_string(jpeg_quality), "expected 1 to 100");
}

TilesetStats WriteTileset(const TileSource& source, const TilesetOptions& options,
                          const std::string& dir, const std::string& extras) {
  options.Check();
  if (!source.mesh || source.mesh->NumTriangles() == 0) ThrowInput("model", "has no triangles");
  for (const auto& m : source.measures) {
    if (m.values.size() != source.mesh->NumVertices())
      ThrowInput("measure " + m.name, "expected one value per vertex");
  }
  Builder b(source, options, dir);
  return b.Run(extras);
}

}  // namespace terrainfo::tiles
