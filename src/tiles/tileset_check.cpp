// The tileset reader and its checks (tiles/tileset_check.h).
#include "src/tiles/tileset_check.h"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

namespace terrainfo::tiles {

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

struct OrientedBox {
  Vec3d c, a[3];
  bool Contains(const Vec3d& p, double tol) const {
    const Vec3d d = p - c;
    for (const Vec3d& x : a) {
      const double len = std::sqrt(x.Dot(x));
      if (len <= 0) return false;
      if (std::abs(d.Dot(x)) / len > len + tol) return false;
    }
    return true;
  }
  std::array<Vec3d, 8> Corners() const {
    std::array<Vec3d, 8> r;
    for (int i = 0; i < 8; ++i)
      r[i] = c + a[0] * (i & 1 ? 1.0 : -1.0) + a[1] * (i & 2 ? 1.0 : -1.0) +
             a[2] * (i & 4 ? 1.0 : -1.0);
    return r;
  }
};

bool ReadBox(const json& tile, OrientedBox& box) {
  if (!tile.contains("boundingVolume") || !tile["boundingVolume"].contains("box")) return false;
  const json& b = tile["boundingVolume"]["box"];
  if (!b.is_array() || b.size() != 12) return false;
  for (const json& x : b)
    if (!x.is_number()) return false;
  box.c = {b[0], b[1], b[2]};
  for (int i = 0; i < 3; ++i) box.a[i] = {b[3 + 3 * i], b[4 + 3 * i], b[5 + 3 * i]};
  return true;
}

// A .glb's JSON and BIN chunks; "" on success, else what is wrong.
std::string ReadGlb(const fs::path& p, json& j, std::vector<uint8_t>& bin) {
  std::ifstream f(p, std::ios::binary);
  if (!f) return "cannot be read";
  std::vector<uint8_t> d((std::istreambuf_iterator<char>(f)), {});
  auto u32 = [&d](size_t o) {
    uint32_t x;
    std::memcpy(&x, d.data() + o, 4);
    return x;
  };
  if (d.size() < 20 || u32(0) != 0x46546C67) return "is not a glTF binary (magic)";
  if (u32(4) != 2) return "is not glTF 2.0";
  if (u32(8) != d.size()) return "length field differs from the file size";
  const uint32_t jl = u32(12);
  if (u32(16) != 0x4E4F534A || 20 + static_cast<size_t>(jl) > d.size()) return "has no JSON chunk";
  j = json::parse(d.begin() + 20, d.begin() + 20 + jl, nullptr, false);
  if (j.is_discarded()) return "JSON chunk is not JSON";
  const size_t bo = 20 + jl;
  if (bo + 8 <= d.size()) {
    const uint32_t bl = u32(bo);
    if (u32(bo + 4) != 0x004E4942 || bo + 8 + bl > d.size()) return "bad BIN chunk";
    bin.assign(d.begin() + bo + 8, d.begin() + bo + 8 + bl);
  }
  return "";
}

// Accessor `a` as floats (or uint32 for indices): nullptr-free copy; "" on success.
std::string ReadAccessor(const json& j, const std::vector<uint8_t>& bin, size_t a,
                         std::vector<double>& out, size_t& comps) {
  if (!j.contains("accessors") || a >= j["accessors"].size()) return "accessor missing";
  const json& acc = j["accessors"][a];
  const std::string type = acc.value("type", "");
  comps = type == "SCALAR" ? 1 : type == "VEC2" ? 2 : type == "VEC3" ? 3 : type == "VEC4" ? 4 : 0;
  if (!comps) return "accessor type " + type;
  const int ct = acc.value("componentType", 0);
  const size_t cs = ct == 5126 || ct == 5125 ? 4 : ct == 5123 ? 2 : ct == 5121 ? 1 : 0;
  if (!cs) return "component type " + std::to_string(ct);
  const size_t count = acc.value("count", size_t{0});
  const json& v = j["bufferViews"][acc.value("bufferView", size_t{0})];
  const size_t off = v.value("byteOffset", size_t{0}) + acc.value("byteOffset", size_t{0});
  const size_t stride = v.value("byteStride", comps * cs);
  if (count && off + (count - 1) * stride + comps * cs > bin.size())
    return "accessor " + std::to_string(a) + " reaches beyond the buffer";
  if (v.value("byteOffset", size_t{0}) + v.value("byteLength", size_t{0}) > bin.size())
    return "buffer view reaches beyond the buffer";
  out.resize(count * comps);
  for (size_t i = 0; i < count; ++i)
    for (size_t k = 0; k < comps; ++k) {
      const uint8_t* p = bin.data() + off + i * stride + k * cs;
      double x = 0;
      if (ct == 5126) {
        float f;
        std::memcpy(&f, p, 4);
        x = f;
      } else if (ct == 5125) {
        uint32_t u;
        std::memcpy(&u, p, 4);
        x = u;
      } else if (ct == 5123) {
        uint16_t u;
        std::memcpy(&u, p, 2);
        x = u;
      } else {
        x = *p;
      }
      out[i * comps + k] = x;
    }
  return "";
}

// An edge between two welded vertices, the smaller id first.
using Key = uint32_t;
using Edge = std::pair<Key, Key>;
// Edges used by exactly one of the triangles (or of the edges given, counted with repetition).
std::set<Edge> OddEdges(const std::vector<Edge>& edges) {
  std::map<Edge, int> count;
  for (const Edge& e : edges) ++count[e];
  std::set<Edge> out;
  for (const auto& [e, n] : count)
    if (n == 1) out.insert(e);
  return out;
}
Edge MakeEdge(Key a, Key b) { return a < b ? Edge{a, b} : Edge{b, a}; }

}  // namespace

uint32_t PointWelder::Id(const Vec3d& p) {
  const long long found = Find(p);
  if (found >= 0) return static_cast<uint32_t>(found);
  const uint32_t id = static_cast<uint32_t>(points_.size());
  points_.push_back(p);
  cells_[{static_cast<long long>(std::floor(p.x / tol_)),
          static_cast<long long>(std::floor(p.y / tol_)),
          static_cast<long long>(std::floor(p.z / tol_))}]
      .push_back(id);
  return id;
}

long long PointWelder::Find(const Vec3d& p) const {
  const long long cx = static_cast<long long>(std::floor(p.x / tol_)),
                  cy = static_cast<long long>(std::floor(p.y / tol_)),
                  cz = static_cast<long long>(std::floor(p.z / tol_));
  for (long long dx = -1; dx <= 1; ++dx)
    for (long long dy = -1; dy <= 1; ++dy)
      for (long long dz = -1; dz <= 1; ++dz) {
        const auto it = cells_.find({cx + dx, cy + dy, cz + dz});
        if (it == cells_.end()) continue;
        for (uint32_t id : it->second) {
          const Vec3d d = points_[id] - p;
          if (d.Dot(d) <= tol_ * tol_) return id;
        }
      }
  return -1;
}

TilesetCheck CheckTileset(const std::string& dir_text, size_t budget, bool collect,
                          bool check_borders) {
  TilesetCheck r;
  PointWelder welder;
  const fs::path dir = dir_text;
  auto problem = [&r](const std::string& s) {
    if (r.problems.size() < 50) r.problems.push_back(s);
  };
  std::ifstream f(dir / "tileset.json");
  if (!f) {
    problem("tileset.json: not found");
    return r;
  }
  const json ts = json::parse(f, nullptr, false);
  if (ts.is_discarded() || !ts.is_object() || !ts.contains("root")) {
    problem("tileset.json: not a tileset (no root)");
    return r;
  }
  if (ts["asset"].value("version", "") != "1.1") problem("tileset.json: asset.version is not 1.1");
  std::vector<std::string> measures;
  if (ts["asset"].contains("extras") && ts["asset"]["extras"].contains("measures"))
    for (const json& m : ts["asset"]["extras"]["measures"]) measures.push_back(m);
  const json& root = ts["root"];
  if (root.contains("transform")) {
    r.georeferenced = true;
    for (int i = 0; i < 16; ++i) r.root_transform[i] = root["transform"][i];
  }
  if (!root.contains("refine") || root["refine"] != "REPLACE")
    problem("root: refine is not REPLACE");
  const double tileset_error = ts.value("geometricError", -1.0);
  std::function<std::set<Edge>(const json&, const std::string&, double, const OrientedBox*, size_t)>
      visit = [&](const json& t, const std::string& where, double parent_error,
                  const OrientedBox* parent, size_t depth) -> std::set<Edge> {
    std::vector<Edge> own_edges;  // every edge of this tile's triangles (check_borders)
    ++r.tiles;
    r.levels = std::max(r.levels, depth + 1);
    OrientedBox box;
    if (!ReadBox(t, box)) {
      problem(where + ": no boundingVolume.box of 12 numbers");
      return {};
    }
    const double tol = 1e-3 + 1e-6 * std::sqrt(box.a[0].Dot(box.a[0]) + box.a[1].Dot(box.a[1]) +
                                               box.a[2].Dot(box.a[2]));
    if (parent) {
      for (const Vec3d& c : box.Corners())
        if (!parent->Contains(c, tol)) {
          problem(where + ": box is not inside its parent's box");
          break;
        }
    }
    const double e = t.value("geometricError", -1.0);
    if (!(e >= 0)) problem(where + ": geometricError missing or negative");
    if (e > parent_error) problem(where + ": geometricError above its parent's");
    const bool leaf = !t.contains("children") || t["children"].empty();
    if (leaf) {
      ++r.leaves;
      if (e != 0) problem(where + ": a leaf whose geometricError is not 0");
    }
    if (t.contains("content")) {
      const std::string uri = t["content"].value("uri", "");
      const fs::path p = dir / uri;
      json g;
      std::vector<uint8_t> bin;
      const std::string bad = ReadGlb(p, g, bin);
      if (!bad.empty()) {
        problem(uri + ": " + bad);
      } else {
        Vec3d tr{0, 0, 0};
        if (g.contains("nodes") && !g["nodes"].empty() && g["nodes"][0].contains("translation")) {
          const json& x = g["nodes"][0]["translation"];
          tr = {x[0], x[1], x[2]};
        }
        size_t triangles = 0;
        for (const json& m : g.value("meshes", json::array()))
          for (const json& pr : m["primitives"]) {
            std::vector<double> pos, idx;
            size_t pc = 0, ic = 0;
            std::string err =
                ReadAccessor(g, bin, pr["attributes"].value("POSITION", size_t{0}), pos, pc);
            if (err.empty() && pc != 3) err = "POSITION is not VEC3";
            if (err.empty()) err = ReadAccessor(g, bin, pr.value("indices", size_t{0}), idx, ic);
            if (!err.empty()) {
              problem(uri + ": " + err);
              continue;
            }
            const size_t nv = pos.size() / 3;
            for (const std::string& name : measures) {
              if (!pr["attributes"].contains(name)) {
                problem(uri + ": no vertex attribute " + name);
                continue;
              }
              std::vector<double> v;
              size_t c = 0;
              const std::string e2 = ReadAccessor(g, bin, pr["attributes"][name], v, c);
              if (!e2.empty() || c != 1 || v.size() != nv)
                problem(uri + ": attribute " + name + " is not one float per vertex");
            }
            // Vertices back in the tileset frame: y-up (x, y, z) -> z-up (x, -z, y).
            std::vector<Vec3d> corners(nv);
            bool outside = false;
            for (size_t i = 0; i < nv; ++i) {
              const Vec3d q{pos[3 * i] + tr.x, pos[3 * i + 1] + tr.y, pos[3 * i + 2] + tr.z};
              corners[i] = {q.x, -q.z, q.y};
              if (!box.Contains(corners[i], tol)) outside = true;
            }
            if (outside) problem(uri + ": a vertex lies outside the tile's box");
            triangles += idx.size() / 3;
            for (double x : idx)
              if (x >= nv) {
                problem(uri + ": an index beyond the vertices");
                break;
              }
            if (check_borders)
              for (size_t i = 0; i + 2 < idx.size(); i += 3) {
                const Key a = welder.Id(corners[static_cast<size_t>(idx[i])]),
                          b2 = welder.Id(corners[static_cast<size_t>(idx[i + 1])]),
                          c2 = welder.Id(corners[static_cast<size_t>(idx[i + 2])]);
                own_edges.push_back(MakeEdge(a, b2));
                own_edges.push_back(MakeEdge(b2, c2));
                own_edges.push_back(MakeEdge(c2, a));
              }
            if (leaf && collect)
              for (size_t i = 0; i + 2 < idx.size(); i += 3)
                r.leaf_corners.push_back({corners[static_cast<size_t>(idx[i])],
                                          corners[static_cast<size_t>(idx[i + 1])],
                                          corners[static_cast<size_t>(idx[i + 2])]});
          }
        if (budget && triangles > budget)
          problem(uri + ": " + std::to_string(triangles) + " triangles, above the budget " +
                  std::to_string(budget));
        if (depth == 0) r.root_triangles = triangles;
        r.max_tile_triangles = std::max(r.max_tile_triangles, triangles);
        if (leaf) r.leaf_triangles += triangles;
      }
    } else if (leaf) {
      problem(where + ": a leaf without content");
    }
    const std::set<Edge> own = check_borders ? OddEdges(own_edges) : std::set<Edge>();
    if (leaf) return own;
    std::vector<Edge> below;
    size_t i = 0;
    for (const json& c : t["children"]) {
      const std::set<Edge> b2 = visit(c, where + "/" + std::to_string(i++), e, &box, depth + 1);
      below.insert(below.end(), b2.begin(), b2.end());
    }
    if (!check_borders) return {};
    std::set<Edge> leaves_border = OddEdges(below);
    if (leaves_border != own) {
      problem(where + ": its border differs from the border of the leaves below it (" +
              std::to_string(own.size()) + " and " + std::to_string(leaves_border.size()) +
              " edges): a crack");
    }
    return leaves_border;
  };
  if (!(tileset_error >= root.value("geometricError", 0.0)))
    problem("tileset.json: geometricError below the root's");
  visit(root, "root", tileset_error, nullptr, 0);
  return r;
}

}  // namespace terrainfo::tiles
