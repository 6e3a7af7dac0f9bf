// Wavefront OBJ and its MTL material libraries (docs/terrain.md, "OBJ").
//
// Read: v (x y z, optionally w or r g b colours in [0, 1]), vt (u [v [w]]), f (v, v/vt, v//vn,
// v/vt/vn; 1-based or negative = relative indices, checked against what is defined so far),
// usemtl, mtllib. Other statements of the OBJ format (vn, g, o, s, l, p, free-form geometry, ...)
// are skipped; anything else is a corrupt line. MTL: newmtl, Kd, map_Kd with its options; the rest
// of the MTL vocabulary is skipped. Texture and MTL paths: backslashes read as '/', relative paths
// resolved against the MTL's (or OBJ's) folder; a path outside the OBJ's folder is refused unless
// allowed (and then warned about), a missing one is refused unless allowed (and then warned about).
#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "src/core/error.h"
#include "src/core/text.h"
#include "terrain/mesh_import_internal.h"

namespace terrainfo::mesh_import {

namespace {

namespace fs = std::filesystem;

// Statements of the OBJ format that carry nothing a triangle mesh needs.
const std::set<std::string_view> kSkippedObj = {
    "vn",         "vp",        "g",        "o",        "s",    "l",      "p",
    "cstype",     "deg",       "bmat",     "step",     "curv", "curv2",  "surf",
    "parm",       "trim",      "hole",     "scrv",     "sp",   "end",    "con",
    "mg",         "bevel",     "c_interp", "d_interp", "lod",  "usemap", "maplib",
    "shadow_obj", "trace_obj", "ctech",    "stech",    "call", "csh"};

// Options of map_Kd and how many values each takes at most (-o, -s, -t take 1 to 3 numbers).
const std::map<std::string_view, int> kMapOptions = {
    {"-blendu", 1}, {"-blendv", 1},  {"-bm", 1},  {"-boost", 1}, {"-cc", 1},
    {"-clamp", 1},  {"-imfchan", 1}, {"-mm", 2},  {"-o", 3},     {"-s", 3},
    {"-t", 3},      {"-texres", 1},  {"-type", 1}};

std::string Where(const std::string& file, size_t line) {
  return file + ":" + std::to_string(line);
}

bool IsNumber(std::string_view s) { return ParseDouble(s).has_value(); }

double Number(std::string_view field, const std::string& where, const char* what) {
  const auto v = ParseDouble(field);
  if (!v) ThrowInput(where, std::string(what) + " " + Quote(field) + " is not a number");
  if (!std::isfinite(*v))
    ThrowInput(where, std::string(what) + " " + Quote(field) + " is not finite");
  return *v;
}

uint8_t ColorByte(double c) {
  return static_cast<uint8_t>(std::lround(std::clamp(c, 0.0, 1.0) * 255.0));
}

class ObjReader {
 public:
  ObjReader(RawMesh& raw, const MeshImportOptions& options)
      : raw_(raw), options_(options), model_dir_(fs::absolute(fs::path(raw.path)).parent_path()) {}

  void Read() {
    const std::string text = ReadWholeFile(raw_.path, 6.0);
    CheckEncoding(text);
    size_t line_no = 0, pos = 0;
    std::string joined;
    while (pos < text.size()) {
      size_t end = text.find('\n', pos);
      if (end == std::string::npos) end = text.size();
      std::string_view line(text.data() + pos, end - pos);
      pos = end + 1;
      ++line_no;
      const size_t first_line = line_no;
      // A trailing backslash continues the statement on the next line.
      std::string_view stmt = Trim(line);
      if (!stmt.empty() && stmt.back() == '\\') {
        joined.assign(stmt.substr(0, stmt.size() - 1));
        while (pos < text.size()) {
          end = text.find('\n', pos);
          if (end == std::string::npos) end = text.size();
          std::string_view next = Trim(std::string_view(text.data() + pos, end - pos));
          pos = end + 1;
          ++line_no;
          const bool more = !next.empty() && next.back() == '\\';
          joined += ' ';
          joined.append(more ? next.substr(0, next.size() - 1) : next);
          if (!more) break;
        }
        stmt = joined;
      }
      Statement(stmt, Where(raw_.path, first_line));
    }
    CheckMaterials();
    raw_.format_detail = "obj";
  }

 private:
  void CheckEncoding(const std::string& text) {
    const bool utf16 = text.size() >= 2 && ((static_cast<unsigned char>(text[0]) == 0xFE &&
                                             static_cast<unsigned char>(text[1]) == 0xFF) ||
                                            (static_cast<unsigned char>(text[0]) == 0xFF &&
                                             static_cast<unsigned char>(text[1]) == 0xFE));
    if (utf16) ThrowInput(raw_.path, "is UTF-16 text; expected an OBJ in ASCII or UTF-8");
  }

  void Statement(std::string_view stmt, const std::string& where) {
    if (stmt.size() >= 3 && static_cast<unsigned char>(stmt[0]) == 0xEF &&
        static_cast<unsigned char>(stmt[1]) == 0xBB &&
        static_cast<unsigned char>(stmt[2]) == 0xBF) {
      stmt = Trim(stmt.substr(3));  // UTF-8 byte-order mark
    }
    if (stmt.empty() || stmt[0] == '#') return;
    const size_t cut = stmt.find_first_of(" \t");
    const std::string_view key = stmt.substr(0, cut);
    const std::string_view rest =
        cut == std::string_view::npos ? std::string_view() : Trim(stmt.substr(cut));
    if (key == "v") return Vertex(rest, where);
    if (key == "vt") return TexCoord(rest, where);
    if (key == "f" || key == "fo") return Face(rest, where);
    if (key == "usemtl") return UseMaterial(rest, where);
    if (key == "mtllib") return MaterialLibrary(rest, where);
    if (kSkippedObj.count(key)) return;
    ThrowInput(where, "unknown statement " + Quote(key) +
                          " (corrupt line?); expected v, vt, vn, f, usemtl, mtllib, g, o, s, ...");
  }

  void Vertex(std::string_view rest, const std::string& where) {
    const std::vector<std::string_view> f = Fields(rest);
    if (f.size() != 3 && f.size() != 4 && f.size() != 6) {
      ThrowInput(where, "vertex with " + std::to_string(f.size()) +
                            " values; expected 'v x y z', 'v x y z w' or 'v x y z r g b'");
    }
    const char* names[] = {"x", "y", "z", f.size() == 4 ? "w" : "r", "g", "b"};
    double v[6] = {};
    for (size_t k = 0; k < f.size(); ++k) {
      v[k] = Number(f[k], where, (std::string("vertex ") + names[k]).c_str());
    }
    raw_.positions.push_back({v[0], v[1], v[2]});
    if (f.size() == 6) {
      raw_.colors.resize(raw_.positions.size() - 1, {255, 255, 255});
      raw_.colors.push_back({ColorByte(v[3]), ColorByte(v[4]), ColorByte(v[5])});
    } else if (!raw_.colors.empty()) {
      raw_.colors.push_back({255, 255, 255});
    }
  }

  void TexCoord(std::string_view rest, const std::string& where) {
    const std::vector<std::string_view> f = Fields(rest);
    if (f.empty() || f.size() > 3) {
      ThrowInput(where, "texture coordinate with " + std::to_string(f.size()) +
                            " values; expected 'vt u [v [w]]'");
    }
    const double u = Number(f[0], where, "texture u");
    const double v = f.size() > 1 ? Number(f[1], where, "texture v") : 0.0;
    if (f.size() > 2) Number(f[2], where, "texture w");
    raw_.uvs.push_back({static_cast<float>(u), static_cast<float>(v)});
  }

  // One index of a face corner: 1-based, or negative counting back from the last defined.
  uint32_t Index(std::string_view field, size_t defined, const std::string& where, const char* what,
                 const char* whats, size_t corner) {
    const auto i = ParseInt(field);
    const std::string name =
        std::string(what) + " index " + Quote(field) + " of corner " + std::to_string(corner + 1);
    if (!i) ThrowInput(where, name + " is not an integer");
    const long long n = static_cast<long long>(defined);
    const long long idx = *i > 0 ? *i - 1 : n + *i;
    if (*i == 0 || idx < 0 || idx >= n) {
      ThrowInput(where, name + " is out of range: " + std::to_string(defined) + " " +
                            (defined == 1 ? what : whats) + " defined so far (indices are 1 to " +
                            std::to_string(defined) + ", or -1 to -" + std::to_string(defined) +
                            " counting back)");
    }
    return static_cast<uint32_t>(idx);
  }

  void Face(std::string_view rest, const std::string& where) {
    const std::vector<std::string_view> corners = Fields(rest);
    if (corners.size() < 3) {
      ThrowInput(where,
                 "a face needs at least 3 corners, this one has " + std::to_string(corners.size()));
    }
    vertex_.clear();
    uv_.clear();
    bool any_uv = false;
    for (size_t k = 0; k < corners.size(); ++k) {
      const std::string_view c = corners[k];
      const size_t s1 = c.find('/');
      vertex_.push_back(
          Index(c.substr(0, s1), raw_.positions.size(), where, "vertex", "vertices", k));
      uint32_t uv = kNone;
      if (s1 != std::string_view::npos) {
        const std::string_view after = c.substr(s1 + 1);
        const size_t s2 = after.find('/');
        const std::string_view t = after.substr(0, s2);
        if (s2 != std::string_view::npos && after.find('/', s2 + 1) != std::string_view::npos) {
          ThrowInput(where, "corner " + std::to_string(k + 1) + " " + Quote(c) +
                                " has too many '/'; expected v, v/vt, v//vn or v/vt/vn");
        }
        if (!t.empty())
          uv = Index(t, raw_.uvs.size(), where, "texture coordinate", "texture coordinates", k);
        const std::string_view n =
            s2 == std::string_view::npos ? std::string_view() : after.substr(s2 + 1);
        if (!n.empty() && !ParseInt(n)) {
          ThrowInput(where, "normal index " + Quote(n) + " of corner " + std::to_string(k + 1) +
                                " is not an integer");
        }
        if (s2 == std::string_view::npos && t.empty()) {
          ThrowInput(where, "corner " + std::to_string(k + 1) + " " + Quote(c) +
                                " has an empty texture index; expected v, v/vt, v//vn or v/vt/vn");
        }
      }
      any_uv |= uv != kNone;
      uv_.push_back(uv);
    }
    raw_.AddPolygon(vertex_.data(), any_uv ? uv_.data() : nullptr, vertex_.size(), material_,
                    where);
  }

  void UseMaterial(std::string_view rest, const std::string& where) {
    const std::string name(rest);  // may be "" (Blender writes unnamed materials so)
    auto it = index_.find(name);
    if (it == index_.end()) {
      MeshMaterial m;
      m.name = name;
      m.defined = false;
      it = index_.emplace(name, static_cast<uint32_t>(raw_.materials.size())).first;
      raw_.materials.push_back(m);
      sources_.push_back({});
      raw_.Warning(where + ": material " + Quote(name) + " is defined in no MTL" +
                   (libraries_ == 0 ? " (the OBJ has no mtllib)" : "") +
                   "; it gets a plain grey diffuse colour and no texture");
    }
    material_ = it->second;
    used_.insert(material_);
  }

  // "mtllib a.mtl b.mtl": several names; a single name with blanks is taken whole if it exists.
  void MaterialLibrary(std::string_view rest, const std::string& where) {
    if (rest.empty()) ThrowInput(where, "mtllib without a file name");
    const fs::path base = model_dir_;
    std::vector<std::string_view> names;
    if (ResolveReference(rest, base, model_dir_).found)
      names.push_back(rest);
    else
      names = Fields(rest);
    for (const std::string_view name : names) {
      ++libraries_;
      const FileRef r = ResolveReference(name, base, model_dir_);
      if (!AcceptReference(raw_, r, options_, where, "mtllib " + Quote(name), "material library",
                           model_dir_)) {
        continue;
      }
      ReadMtl(r.path);
    }
  }

  void ReadMtl(const fs::path& path) {
    const std::string file = path.string();
    const std::string text = ReadWholeFile(file, 1.0);
    const fs::path dir = path.parent_path();
    uint32_t current = kNone;
    size_t line_no = 0, pos = 0;
    while (pos < text.size()) {
      size_t end = text.find('\n', pos);
      if (end == std::string::npos) end = text.size();
      const std::string_view stmt = Trim(std::string_view(text.data() + pos, end - pos));
      pos = end + 1;
      ++line_no;
      if (stmt.empty() || stmt[0] == '#') continue;
      const std::string where = Where(file, line_no);
      const size_t cut = stmt.find_first_of(" \t");
      const std::string_view key = stmt.substr(0, cut);
      const std::string_view rest =
          cut == std::string_view::npos ? std::string_view() : Trim(stmt.substr(cut));
      if (key == "newmtl") {
        current = Define(rest, where);
      } else if (key == "Kd" || key == "map_Kd") {
        if (current == kNone) ThrowInput(where, std::string(key) + " before any newmtl");
        if (key == "Kd")
          Diffuse(rest, where, raw_.materials[current]);
        else
          Texture(rest, where, dir, current);
      }
    }
  }

  uint32_t Define(std::string_view rest, const std::string& where) {
    const std::string name(rest);  // may be "" (Blender writes unnamed materials so)
    const auto it = index_.find(name);
    if (it != index_.end()) {
      MeshMaterial& m = raw_.materials[it->second];
      if (m.defined) {
        raw_.Warning(where + ": material " + Quote(name) + " defined again; the last one counts");
      }
      m = MeshMaterial{};
      m.name = name;
      sources_[it->second] = {};
      return it->second;
    }
    MeshMaterial m;
    m.name = name;
    raw_.materials.push_back(m);
    sources_.push_back({});
    return index_.emplace(name, static_cast<uint32_t>(raw_.materials.size() - 1)).first->second;
  }

  static void Diffuse(std::string_view rest, const std::string& where, MeshMaterial& m) {
    const std::vector<std::string_view> f = Fields(rest);
    if (!f.empty() && (f[0] == "spectral" || f[0] == "xyz")) return;  // not RGB: keep the default
    if (f.size() != 1 && f.size() != 3) {
      ThrowInput(where, "Kd with " + std::to_string(f.size()) + " values; expected 'Kd r g b'");
    }
    for (size_t k = 0; k < 3; ++k) {
      m.diffuse[k] = Number(f[f.size() == 1 ? 0 : k], where, "Kd value");
    }
  }

  // map_Kd [-option value...] file: the file name is what follows the options (it may hold blanks).
  void Texture(std::string_view rest, const std::string& where, const fs::path& dir,
               uint32_t material) {
    std::string_view name = rest;
    for (;;) {
      const std::vector<std::string_view> f = Fields(name);
      if (f.empty()) break;
      const auto opt = kMapOptions.find(f[0]);
      if (opt == kMapOptions.end()) break;
      size_t skip = 2;  // the option and its one value
      if (opt->second > 1) {
        skip = 1;
        while (skip < f.size() && skip <= static_cast<size_t>(opt->second) && IsNumber(f[skip])) {
          ++skip;
        }
      }
      if (skip >= f.size()) {
        name = {};
        break;
      }
      name = Trim(name.substr(static_cast<size_t>(f[skip].data() - name.data())));
    }
    if (name.empty()) ThrowInput(where, "map_Kd without a file name");
    MeshMaterial& m = raw_.materials[material];
    m.texture = std::string(name);
    const FileRef r = ResolveReference(name, dir, model_dir_);
    m.texture_path = r.path.string();
    m.texture_found = r.found;
    m.texture_outside = r.outside;
    sources_[material] = {where, std::string(name)};
  }

  // Textures of the materials faces use: outside or missing ones are refused unless allowed.
  void CheckMaterials() {
    for (const uint32_t k : used_) {
      MeshMaterial& m = raw_.materials[k];
      if (m.texture.empty()) continue;
      const FileRef r{m.texture_path, m.texture_found, m.texture_outside};
      if (!AcceptReference(raw_, r, options_, sources_[k].where,
                           "map_Kd " + Quote(sources_[k].text) + " of material " + Quote(m.name),
                           "texture", model_dir_)) {
        m.texture_found = false;
      }
    }
  }

  struct Source {
    std::string where, text;  // map_Kd's file:line and its file name as written
  };

  RawMesh& raw_;
  const MeshImportOptions& options_;
  fs::path model_dir_;
  std::map<std::string, uint32_t> index_;
  std::vector<Source> sources_;  // per material
  std::set<uint32_t> used_;
  uint32_t material_ = kNone;
  size_t libraries_ = 0;
  std::vector<uint32_t> vertex_, uv_;
};

}  // namespace

void ReadObj(RawMesh& raw, const MeshImportOptions& options) { ObjReader(raw, options).Read(); }

}  // namespace terrainfo::mesh_import
