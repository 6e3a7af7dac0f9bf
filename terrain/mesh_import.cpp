// Mesh import: dispatch by extension to the format readers (mesh_import_obj.cpp, _ply.cpp,
// _vtp.cpp), then the steps every format shares: degenerate triangles, unused vertices, the
// origin shift, the float mesh and the orientation check or repair. Contract: terrain/mesh_import.h
// and docs/terrain.md ("Mesh import").
#include "terrain/mesh_import.h"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>

#include "src/core/error.h"
#include "src/core/progress.h"
#include "src/core/text.h"
#include "terrain/mesh_import_internal.h"

namespace terrainfo {

void MeshImportOptions::Check() const {
  if (max_triangles == 0) ThrowInput("MeshImportOptions.max_triangles", "must be > 0");
  if (max_triangles > 0xFFFFFFFEull) {
    ThrowInput(
        "MeshImportOptions.max_triangles",
        "must be at most 4294967294 (32-bit triangle ids), got " + std::to_string(max_triangles));
  }
}

const char* MeshFormatName(MeshFormat format) {
  switch (format) {
    case MeshFormat::kObj: return "obj";
    case MeshFormat::kPly: return "ply";
    case MeshFormat::kVtp: return "vtp";
  }
  return "?";
}

std::string OrientationReport::Status() const {
  if (inconsistent_edges > 0) return "inconsistent";
  return repaired ? "repaired" : "consistent";
}

namespace mesh_import {

namespace fs = std::filesystem;

constexpr double kMaxRamFraction = 0.8;
// No origin shift while every coordinate is within this of 0: float keeps 0.5 mm there.
constexpr double kNoShiftLimit_m = 10'000.0;
// Twice a triangle's area at most this times its longest edge squared: zero area (a sliver whose
// smallest angle is below about 1e-12 rad, i.e. collinear corners up to rounding).
constexpr double kDegenerateRatio = 1e-12;

void RawMesh::AddPolygon(const uint32_t* v, const uint32_t* uv, size_t n, uint32_t material,
                         const std::string& where) {
  if (n < 3) {
    ThrowInput(where, "a face needs at least 3 corners, this one has " + std::to_string(n));
  }
  ++polygons;
  if (triangles.size() + (n - 2) > max_triangles_) {
    ThrowInput(path, "has more than " + std::to_string(max_triangles_) +
                         " triangles, more than terrainfo handles (32-bit triangle ids)");
  }
  // UV and material arrays exist from the first face that has them; earlier triangles get kNone.
  const bool uvs = uv || !triangle_uvs.empty();
  const bool materials = material != kNone || !triangle_material.empty();
  if (uvs) triangle_uvs.resize(triangles.size(), {kNone, kNone, kNone});
  if (materials) triangle_material.resize(triangles.size(), kNone);
  for (size_t k = 1; k + 1 < n; ++k) {
    triangles.push_back({v[0], v[k], v[k + 1]});
    if (uv)
      triangle_uvs.push_back({uv[0], uv[k], uv[k + 1]});
    else if (uvs)
      triangle_uvs.push_back({kNone, kNone, kNone});
    if (materials) triangle_material.push_back(material);
  }
}

void RawMesh::Warning(const std::string& message) {
  if (print_warnings_) Warn(message);
  warnings.push_back(message);
}

void CheckMemory(const std::string& path, double need_bytes, const std::string& what) {
  const long pages = sysconf(_SC_PHYS_PAGES), page_size = sysconf(_SC_PAGE_SIZE);
  if (pages <= 0 || page_size <= 0) return;
  const double ram = static_cast<double>(pages) * static_cast<double>(page_size);
  if (need_bytes <= kMaxRamFraction * ram) return;
  constexpr double kGiB = 1024.0 * 1024.0 * 1024.0;
  ThrowInput(path, what + " needs about " + FormatDouble(std::round(need_bytes / kGiB * 10) / 10) +
                       " GiB to import, more than 80% of this machine's " +
                       FormatDouble(std::round(ram / kGiB * 10) / 10) + " GiB of RAM");
}

std::string ReadWholeFile(const std::string& path, double bytes_per_byte) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) ThrowInput(path, "file not found");
  if (fs::is_directory(st)) ThrowInput(path, "is a folder, expected a mesh file");
  const uintmax_t size = fs::file_size(path, ec);
  if (ec) ThrowInput(path, "cannot read its size (" + ec.message() + ")");
  CheckMemory(path, static_cast<double>(size) * bytes_per_byte,
              "a file of " + std::to_string(size) + " bytes");
  std::ifstream in(path, std::ios::binary);
  if (!in) ThrowInput(path, "cannot be opened for reading");
  std::string bytes(static_cast<size_t>(size), '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(size));
  if (static_cast<uintmax_t>(in.gcount()) != size) ThrowInput(path, "cannot be read to its end");
  return bytes;
}

std::string_view Trim(std::string_view s) {
  const size_t b = s.find_first_not_of(" \t\r\n\f\v");
  if (b == std::string_view::npos) return {};
  const size_t e = s.find_last_not_of(" \t\r\n\f\v");
  return s.substr(b, e - b + 1);
}

std::vector<std::string_view> Fields(std::string_view s) {
  std::vector<std::string_view> out;
  size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t' || s[i] == '\r')) ++i;
    const size_t b = i;
    while (i < s.size() && s[i] != ' ' && s[i] != '\t' && s[i] != '\r') ++i;
    if (i > b) out.push_back(s.substr(b, i - b));
  }
  return out;
}

std::string Quote(std::string_view s) {
  constexpr size_t kMax = 60;
  std::string out = "'";
  for (size_t i = 0; i < s.size() && i < kMax; ++i) {
    const unsigned char ch = static_cast<unsigned char>(s[i]);
    out += ch < 0x20 || ch == 0x7F ? '?' : static_cast<char>(ch);
  }
  if (s.size() > kMax) out += "...";
  return out + "'";
}

namespace {

std::string Lower(std::string s) {
  for (char& ch : s) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return s;
}

// A file in `p`'s folder whose name matches p's name ignoring case (models made on Windows);
// empty when there is none or the folder cannot be listed.
fs::path CaseInsensitiveMatch(const fs::path& p) {
  const std::string want = Lower(p.filename().string());
  std::error_code ec;
  for (fs::directory_iterator it(p.parent_path(), ec), end; !ec && it != end; it.increment(ec)) {
    if (Lower(it->path().filename().string()) == want && it->is_regular_file(ec)) return it->path();
  }
  return {};
}

bool Inside(const fs::path& file, const fs::path& folder) {
  std::error_code ec;
  const fs::path f = fs::weakly_canonical(file, ec);
  const fs::path d = fs::weakly_canonical(folder, ec);
  const fs::path rel = f.lexically_relative(d);
  return !rel.empty() && *rel.begin() != "..";
}

}  // namespace

FileRef ResolveReference(std::string_view text, const fs::path& base, const fs::path& model_dir) {
  std::string s(text);
  std::replace(s.begin(), s.end(), '\\', '/');  // MTLs written on Windows
  const fs::path p(s);
  FileRef r;
  r.path = (p.is_absolute() ? p : base / p).lexically_normal();
  std::error_code ec;
  r.found = fs::is_regular_file(r.path, ec);
  if (!r.found) {
    const fs::path alt = CaseInsensitiveMatch(r.path);
    if (!alt.empty()) r.path = alt, r.found = true;
  }
  r.outside = !Inside(r.path, model_dir);
  return r;
}

bool AcceptReference(RawMesh& raw, const FileRef& ref, const MeshImportOptions& options,
                     const std::string& where, const std::string& what, const char* kind,
                     const fs::path& model_dir) {
  if (ref.outside) {
    const std::string msg = where + ": " + what + " resolves to " + ref.path.string() +
                            ", outside the model's folder " + model_dir.string();
    if (!options.allow_outside_textures) {
      throw InputError(msg + "; copy it into that folder, or pass " +
                       OptionName("allow_outside_textures") + " to use it");
    }
    raw.Warning(msg + "; used because of " + OptionName("allow_outside_textures"));
  }
  if (!ref.found) {
    const std::string msg =
        where + ": " + what + ": " + kind + " " + ref.path.string() + " not found";
    if (!options.allow_missing_textures) {
      throw InputError(msg + "; pass " + OptionName("allow_missing_textures") +
                       " to go on without it");
    }
    raw.Warning(msg + "; going on without it (" + OptionName("allow_missing_textures") + ")");
    return false;
  }
  return true;
}

namespace {

MeshFormat FormatOf(const std::string& path) {
  const std::string ext = Lower(fs::path(path).extension().string());
  if (ext == ".obj") return MeshFormat::kObj;
  if (ext == ".ply") return MeshFormat::kPly;
  if (ext == ".vtp") return MeshFormat::kVtp;
  ThrowInput(path, "unknown mesh format " + Quote(ext) +
                       "; expected a .obj (with its .mtl), .ply or .vtp file");
}

bool Degenerate(const RawMesh& raw, const std::array<uint32_t, 3>& t) {
  if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) return true;
  const Vec3d &a = raw.positions[t[0]], &b = raw.positions[t[1]], &c = raw.positions[t[2]];
  const Vec3d ab = b - a, bc = c - b, ca = a - c;
  const double longest = std::max({ab.Dot(ab), bc.Dot(bc), ca.Dot(ca)});
  return !(ab.Cross(ca * -1.0).Norm() > kDegenerateRatio * longest);
}

// Drops degenerate triangles (with their UV and material entries); returns how many.
uint64_t DropDegenerate(RawMesh& raw) {
  size_t kept = 0;
  for (size_t z = 0; z < raw.triangles.size(); ++z) {
    if (Degenerate(raw, raw.triangles[z])) continue;
    raw.triangles[kept] = raw.triangles[z];
    if (!raw.triangle_uvs.empty()) raw.triangle_uvs[kept] = raw.triangle_uvs[z];
    if (!raw.triangle_material.empty()) raw.triangle_material[kept] = raw.triangle_material[z];
    ++kept;
  }
  const uint64_t dropped = raw.triangles.size() - kept;
  raw.triangles.resize(kept);
  if (!raw.triangle_uvs.empty()) raw.triangle_uvs.resize(kept);
  if (!raw.triangle_material.empty()) raw.triangle_material.resize(kept);
  return dropped;
}

// Renumbers `items` to those that `refs` uses (in their order); returns how many were dropped.
template <typename T, typename U = T>
uint64_t Compact(std::vector<T>& items, std::vector<std::array<uint32_t, 3>>& refs,
                 std::vector<U>* follower = nullptr) {
  std::vector<uint32_t> remap(items.size(), kNone);
  for (const auto& r : refs) {
    for (const uint32_t i : r) {
      if (i != kNone) remap[i] = 0;
    }
  }
  uint32_t next = 0;
  for (size_t i = 0; i < items.size(); ++i) {
    if (remap[i] == kNone) continue;
    remap[i] = next;
    items[next] = items[i];
    if (follower) (*follower)[next] = (*follower)[i];
    ++next;
  }
  const uint64_t dropped = items.size() - next;
  items.resize(next);
  if (follower) follower->resize(next);
  for (auto& r : refs) {
    for (uint32_t& i : r) {
      if (i != kNone) i = remap[i];
    }
  }
  return dropped;
}

// Bounding-box centre rounded to whole metres; zero when the box is within kNoShiftLimit_m of 0.
Vec3d ChooseOrigin(const std::vector<Vec3d>& p) {
  Vec3d lo{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
           std::numeric_limits<double>::infinity()};
  Vec3d hi = lo * -1.0;
  for (const Vec3d& v : p) {
    lo = {std::min(lo.x, v.x), std::min(lo.y, v.y), std::min(lo.z, v.z)};
    hi = {std::max(hi.x, v.x), std::max(hi.y, v.y), std::max(hi.z, v.z)};
  }
  const double reach = std::max({std::abs(lo.x), std::abs(lo.y), std::abs(lo.z), std::abs(hi.x),
                                 std::abs(hi.y), std::abs(hi.z)});
  if (reach <= kNoShiftLimit_m) return {};
  return {std::round(0.5 * (lo.x + hi.x)), std::round(0.5 * (lo.y + hi.y)),
          std::round(0.5 * (lo.z + hi.z))};
}

// Coordinates must be finite; the readers check the syntax, this checks the values once.
void CheckFinite(const RawMesh& raw) {
  for (size_t i = 0; i < raw.positions.size(); ++i) {
    const Vec3d& v = raw.positions[i];
    if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z)) {
      ThrowInput(raw.path,
                 "vertex " + std::to_string(i + 1) + " has a non-finite coordinate (nan or inf)");
    }
  }
}

void Orient(RawMesh& raw, const std::vector<Vec3d>& local, const MeshImportOptions& options,
            ImportedMesh& out) {
  const std::vector<uint32_t> weld = WeldByPosition(local);
  uint64_t duplicates = 0;
  for (size_t i = 0; i < weld.size(); ++i) duplicates += weld[i] != i;
  out.duplicate_vertices = duplicates;
  std::vector<std::array<uint32_t, 3>>& tris = out.mesh.triangles;
  OrientationReport report = CheckOrientation(local, weld, tris);
  report.repair_requested = options.repair;
  report.inconsistent_before = report.inconsistent_edges;
  if (options.repair) {
    const std::vector<uint8_t> flip = RepairOrientation(local, weld, tris);
    for (size_t z = 0; z < tris.size(); ++z) {
      if (!flip[z]) continue;
      std::swap(tris[z][1], tris[z][2]);
      if (!out.triangle_uvs.empty()) std::swap(out.triangle_uvs[z][1], out.triangle_uvs[z][2]);
      ++report.flipped_triangles;
    }
    OrientationReport after = CheckOrientation(local, weld, tris);
    after.repair_requested = true;
    after.inconsistent_before = report.inconsistent_before;
    after.flipped_triangles = report.flipped_triangles;
    after.repaired = report.flipped_triangles > 0;
    report = after;
  }
  out.orientation = report;
  if (report.inconsistent_edges > 0) {
    raw.Warning(
        raw.path + ": inconsistent face orientation: " + std::to_string(report.inconsistent_edges) +
        " of " + std::to_string(report.shared_edges) +
        " shared edges are used twice in the same direction" +
        (options.repair
             ? " even after " + OptionName("repair") + " (non-orientable or non-manifold parts)"
             : "; use " + OptionName("repair") + " to orient it, or " + OptionName("cull") +
                   " none to count both sides"));
  } else if (report.facing_away_fraction > 0.5 && !options.repair) {
    char share[32];
    std::snprintf(share, sizeof share, "%.1f%%", 100.0 * report.facing_away_fraction);
    raw.Warning(raw.path + ": " + share +
                " of the surface faces away (open parts facing down, closed parts inward); with " +
                OptionName("cull") + " back the views see its back side: use " +
                OptionName("repair") + " to turn it up (or outward), or " + OptionName("cull") +
                " none");
  }
}

ImportedMesh Finish(RawMesh& raw, MeshFormat format, const MeshImportOptions& options) {
  if (raw.positions.empty()) ThrowInput(raw.path, "has no vertices; nothing to mesh");
  if (raw.triangles.empty()) {
    ThrowInput(raw.path,
               "has no faces (" + std::to_string(raw.positions.size()) +
                   " vertices: a point cloud?); a mesh of triangles or polygons is needed");
  }
  CheckFinite(raw);
  ImportedMesh out;
  out.format = format;
  out.format_detail = raw.format_detail;
  out.polygons = raw.polygons;
  out.vertices_read = raw.positions.size();
  const uint64_t triangles_read = raw.triangles.size();
  out.degenerate_dropped = DropDegenerate(raw);
  if (raw.triangles.empty()) {
    ThrowInput(raw.path, "all " + std::to_string(triangles_read) +
                             " triangles are degenerate (zero area or a repeated vertex); "
                             "nothing to analyse");
  }
  out.unused_vertices =
      Compact(raw.positions, raw.triangles, raw.colors.empty() ? nullptr : &raw.colors);
  if (!raw.triangle_uvs.empty()) Compact(raw.uvs, raw.triangle_uvs);

  Mesh& mesh = out.mesh;
  mesh.frame.origin = ChooseOrigin(raw.positions);
  mesh.frame.crs_name = raw.crs_name;
  mesh.frame.crs_wkt = raw.crs_wkt;
  std::vector<Vec3d> local(raw.positions.size());
  mesh.vertices.resize(raw.positions.size());
  for (size_t i = 0; i < local.size(); ++i) {
    local[i] = raw.positions[i] - mesh.frame.origin;
    mesh.vertices[i] = {static_cast<float>(local[i].x), static_cast<float>(local[i].y),
                        static_cast<float>(local[i].z)};
  }
  std::vector<Vec3d>().swap(raw.positions);
  mesh.triangles = std::move(raw.triangles);
  out.uvs = std::move(raw.uvs);
  out.triangle_uvs = std::move(raw.triangle_uvs);
  out.materials = std::move(raw.materials);
  out.triangle_material = std::move(raw.triangle_material);
  out.vertex_colors = std::move(raw.colors);
  if (out.degenerate_dropped > 0) {
    raw.Warning(raw.path + ": dropped " + std::to_string(out.degenerate_dropped) + " of " +
                std::to_string(triangles_read) +
                " triangles as degenerate (zero area or a "
                "repeated vertex)");
  }
  Orient(raw, local, options, out);
  out.warnings = std::move(raw.warnings);
  return out;
}

}  // namespace

}  // namespace mesh_import

ImportedMesh ImportMesh(const std::string& path, const MeshImportOptions& options) {
  using namespace mesh_import;
  options.Check();
  const MeshFormat format = FormatOf(path);
  RawMesh raw(path, options.max_triangles, options.print_warnings);
  switch (format) {
    case MeshFormat::kObj: ReadObj(raw, options); break;
    case MeshFormat::kPly: ReadPly(raw, options); break;
    case MeshFormat::kVtp: ReadVtp(raw); break;
  }
  return Finish(raw, format, options);
}

}  // namespace terrainfo
