// PLY 1.0, ascii and binary (little and big endian), our own reader: VTK's vtkPLYReader drops
// texture coordinates under some names and every per-face property (docs/terrain.md, "PLY").
//
// Read: element vertex (x, y, z; colours red/green/blue, r/g/b or diffuse_red/...; texture
// coordinates s/t, u/v, texture_u/texture_v or texture_s/texture_t), element face (a list
// vertex_indices or vertex_index of any length, counted by any integer type; optional list
// texcoord of 2 floats per corner and int texnumber, as MeshLab writes them with
// "comment TextureFile NAME"). Other elements and properties are read past. Comments "origin X Y
// Z" and "crs NAME" (as terrainfo writes them) restore the frame.
#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "src/core/error.h"
#include "src/core/text.h"
#include "terrain/mesh_import_internal.h"

namespace terrainfo::mesh_import {

namespace {

namespace fs = std::filesystem;

enum class Type { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };

std::optional<Type> ParseType(std::string_view s) {
  if (s == "char" || s == "int8") return Type::kInt8;
  if (s == "uchar" || s == "uint8") return Type::kUint8;
  if (s == "short" || s == "int16") return Type::kInt16;
  if (s == "ushort" || s == "uint16") return Type::kUint16;
  if (s == "int" || s == "int32") return Type::kInt32;
  if (s == "uint" || s == "uint32") return Type::kUint32;
  if (s == "float" || s == "float32") return Type::kFloat32;
  if (s == "double" || s == "float64") return Type::kFloat64;
  return std::nullopt;
}

size_t Size(Type t) {
  switch (t) {
    case Type::kInt8:
    case Type::kUint8: return 1;
    case Type::kInt16:
    case Type::kUint16: return 2;
    case Type::kInt32:
    case Type::kUint32:
    case Type::kFloat32: return 4;
    case Type::kFloat64: return 8;
  }
  return 0;
}

bool IsFloat(Type t) { return t == Type::kFloat32 || t == Type::kFloat64; }

struct Property {
  std::string name;
  Type type = Type::kFloat32;  // the item type for a list
  bool list = false;
  Type count_type = Type::kUint8;
};

struct Element {
  std::string name;
  uint64_t count = 0;
  std::vector<Property> properties;
  int Find(std::initializer_list<const char*> names) const {
    for (const char* n : names) {
      for (size_t k = 0; k < properties.size(); ++k) {
        if (properties[k].name == n) return static_cast<int>(k);
      }
    }
    return -1;
  }
  // Bytes of one binary instance, or 0 when it holds a list (variable size).
  size_t FixedSize() const {
    size_t s = 0;
    for (const Property& p : properties) {
      if (p.list) return 0;
      s += Size(p.type);
    }
    return s;
  }
};

enum class Encoding { kAscii, kLittle, kBig };

struct Header {
  Encoding encoding = Encoding::kAscii;
  std::vector<Element> elements;
  std::vector<std::string> texture_files;  // "comment TextureFile NAME", in order
  std::optional<Vec3d> origin;             // "comment origin X Y Z"
  std::string crs_name, crs_wkt;
  size_t body = 0;  // byte offset of the body
};

// ---- Header ---------------------------------------------------------------------------------

Header ParseHeader(RawMesh& raw, const std::string& bytes) {
  const std::string& path = raw.path;
  if (bytes.compare(0, 3, "ply") != 0 ||
      (bytes.size() > 3 && bytes[3] != '\n' && bytes[3] != '\r')) {
    ThrowInput(path, "is not a PLY file (it does not start with the line 'ply')");
  }
  Header h;
  size_t pos = 0, line_no = 0;
  bool format_seen = false, ended = false;
  while (pos < bytes.size() && !ended) {
    size_t end = bytes.find('\n', pos);
    if (end == std::string::npos) end = bytes.size();
    const std::string_view line = Trim(std::string_view(bytes.data() + pos, end - pos));
    pos = end + 1;
    ++line_no;
    const std::string where = path + ":" + std::to_string(line_no);
    const std::vector<std::string_view> f = Fields(line);
    if (line_no == 1 || f.empty()) continue;
    const std::string_view key = f[0];
    if (key == "end_header") {
      ended = true;
    } else if (key == "format") {
      if (f.size() != 3 || f[2] != "1.0")
        ThrowInput(where, "expected 'format ENCODING 1.0', got " + Quote(line));
      if (f[1] == "ascii")
        h.encoding = Encoding::kAscii;
      else if (f[1] == "binary_little_endian")
        h.encoding = Encoding::kLittle;
      else if (f[1] == "binary_big_endian")
        h.encoding = Encoding::kBig;
      else
        ThrowInput(where, "unknown PLY format " + Quote(f[1]) +
                              "; expected ascii, "
                              "binary_little_endian or binary_big_endian");
      format_seen = true;
      raw.format_detail = "ply " + std::string(f[1]);
    } else if (key == "comment" || key == "obj_info") {
      const std::string_view text = Trim(line.substr(key.size()));
      const std::vector<std::string_view> c = Fields(text);
      if (!c.empty() && c[0] == "TextureFile" && c.size() > 1) {
        h.texture_files.emplace_back(Trim(text.substr(c[1].data() - text.data())));
      } else if (c.size() == 4 && c[0] == "origin") {
        const auto x = ParseDouble(c[1]), y = ParseDouble(c[2]), z = ParseDouble(c[3]);
        if (x && y && z) h.origin = Vec3d{*x, *y, *z};
      } else if (c.size() == 2 && c[0] == "crs" && c[1] != "none") {
        h.crs_name = std::string(c[1]);
      } else if (c.size() >= 2 && c[0] == "crs_wkt") {
        h.crs_wkt = std::string(Trim(text.substr(c[1].data() - text.data())));
      }
    } else if (key == "element") {
      if (f.size() != 3) ThrowInput(where, "expected 'element NAME COUNT', got " + Quote(line));
      const auto n = ParseInt(f[2]);
      if (!n || *n < 0) ThrowInput(where, "element count " + Quote(f[2]) + " is not a count");
      h.elements.push_back({std::string(f[1]), static_cast<uint64_t>(*n), {}});
    } else if (key == "property") {
      if (h.elements.empty()) ThrowInput(where, "property before any element");
      Property p;
      bool ok = false;
      if (f.size() == 5 && f[1] == "list") {
        const auto c = ParseType(f[2]), t = ParseType(f[3]);
        ok = c && t && !IsFloat(*c);
        if (ok) p.count_type = *c, p.type = *t, p.list = true, p.name = std::string(f[4]);
      } else if (f.size() == 3) {
        const auto t = ParseType(f[1]);
        ok = t.has_value();
        if (ok) p.type = *t, p.name = std::string(f[2]);
      }
      if (!ok) {
        ThrowInput(where,
                   "cannot read the property " + Quote(line) +
                       "; expected 'property TYPE "
                       "NAME' or 'property list COUNT-TYPE TYPE NAME' with the PLY types char, "
                       "uchar, short, ushort, int, uint, float, double (or int8 ... float64)");
      }
      h.elements.back().properties.push_back(p);
    } else {
      raw.Warning(where + ": header line " + Quote(line) +
                  " is not PLY; skipped (read as a comment)");
    }
  }
  if (!ended) ThrowInput(path, "has no end_header line (truncated or not a PLY file)");
  if (!format_seen) ThrowInput(path, "has no format line in its header");
  h.body = pos;
  return h;
}

// ---- Body -----------------------------------------------------------------------------------

// Values of the body one by one, whatever the encoding; errors name the element instance.
class Body {
 public:
  Body(const std::string& path, const std::string& bytes, size_t start, Encoding e)
      : path_(path), bytes_(bytes), pos_(start), encoding_(e) {
    line_ = 1 + static_cast<size_t>(std::count(bytes.begin(), bytes.begin() + start, '\n'));
  }

  double Read(Type t, const std::string& what) {
    return encoding_ == Encoding::kAscii ? ReadText(t, what) : ReadBinary(t, what);
  }
  size_t remaining() const { return bytes_.size() - pos_; }
  bool ascii() const { return encoding_ == Encoding::kAscii; }
  std::string Where(const std::string& what) const {
    return ascii() ? path_ + ":" + std::to_string(line_) + ": " + what : path_ + ": " + what;
  }

 private:
  double ReadText(Type t, const std::string& what) {
    while (pos_ < bytes_.size() && std::isspace(static_cast<unsigned char>(bytes_[pos_]))) {
      line_ += bytes_[pos_] == '\n';
      ++pos_;
    }
    const size_t b = pos_;
    while (pos_ < bytes_.size() && !std::isspace(static_cast<unsigned char>(bytes_[pos_]))) ++pos_;
    if (b == pos_) ThrowInput(path_, what + ": the file ends early (truncated?)");
    const std::string_view token(bytes_.data() + b, pos_ - b);
    const auto v = ParseDouble(token);
    if (!v) ThrowInput(Where(what), Quote(token) + " is not a number");
    if (!IsFloat(t) && *v != std::floor(*v)) {
      ThrowInput(Where(what), Quote(token) + " is not an integer, as its type requires");
    }
    return *v;
  }

  template <typename T>
  T Raw() {
    unsigned char b[sizeof(T)];
    std::memcpy(b, bytes_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    const bool little_host = [] {
      const uint16_t one = 1;
      unsigned char c;
      std::memcpy(&c, &one, 1);
      return c == 1;
    }();
    if ((encoding_ == Encoding::kLittle) != little_host) std::reverse(b, b + sizeof(T));
    T v;
    std::memcpy(&v, b, sizeof(T));
    return v;
  }

  double ReadBinary(Type t, const std::string& what) {
    if (remaining() < Size(t)) ThrowInput(path_, what + ": the file ends early (truncated?)");
    switch (t) {
      case Type::kInt8: return Raw<int8_t>();
      case Type::kUint8: return Raw<uint8_t>();
      case Type::kInt16: return Raw<int16_t>();
      case Type::kUint16: return Raw<uint16_t>();
      case Type::kInt32: return Raw<int32_t>();
      case Type::kUint32: return Raw<uint32_t>();
      case Type::kFloat32: return Raw<float>();
      case Type::kFloat64: return Raw<double>();
    }
    return 0;
  }

  const std::string& path_;
  const std::string& bytes_;
  size_t pos_, line_ = 1;
  Encoding encoding_;
};

// Refuses counts the rest of the file cannot hold (at least 1 byte per binary value, 2 per ascii
// value), before anything is reserved for them.
void CheckCount(const RawMesh& raw, const Element& e, const Body& body) {
  const size_t fixed = e.FixedSize();
  const double per = body.ascii() ? 2.0 * static_cast<double>(e.properties.size())
                                  : static_cast<double>(fixed ? fixed : e.properties.size());
  if (static_cast<double>(e.count) * per > static_cast<double>(body.remaining())) {
    ThrowInput(raw.path, "header says " + std::to_string(e.count) + " " + e.name +
                             " elements, more than the " + std::to_string(body.remaining()) +
                             " bytes after it can hold (truncated or corrupt file?)");
  }
}

uint8_t ColorByte(double v, Type t) {
  if (IsFloat(t)) return static_cast<uint8_t>(std::lround(std::clamp(v, 0.0, 1.0) * 255.0));
  if (t == Type::kUint16) v /= 257.0;
  return static_cast<uint8_t>(std::lround(std::clamp(v, 0.0, 255.0)));
}

class PlyReader {
 public:
  PlyReader(RawMesh& raw, const MeshImportOptions& options) : raw_(raw), options_(options) {}

  void Read() {
    const std::string bytes = ReadWholeFile(raw_.path, 8.0);
    header_ = ParseHeader(raw_, bytes);
    Body body(raw_.path, bytes, header_.body, header_.encoding);
    Materials();
    bool vertices_seen = false;
    for (const Element& e : header_.elements) {
      CheckCount(raw_, e, body);
      if (e.name == "vertex") {
        if (vertices_seen) ThrowInput(raw_.path, "has two vertex elements");
        vertices_seen = true;
        Vertices(e, body);
      } else if (e.name == "face") {
        Faces(e, body);
      } else {
        Skip(e, body);
      }
    }
    if (!vertices_seen) ThrowInput(raw_.path, "has no vertex element");
    CheckIndices();
    if (header_.origin) {
      for (Vec3d& p : raw_.positions) p = p + *header_.origin;
    }
    raw_.crs_name = header_.crs_name;
    raw_.crs_wkt = header_.crs_wkt;
  }

 private:
  // "comment TextureFile NAME" (MeshLab): one material per texture, faces pick one by texnumber.
  void Materials() {
    const fs::path dir = fs::absolute(fs::path(raw_.path)).parent_path();
    for (const std::string& t : header_.texture_files) {
      MeshMaterial m;
      m.name = fs::path(t).stem().string();
      m.diffuse = {1, 1, 1};
      m.texture = t;
      const FileRef r = ResolveReference(t, dir, dir);
      m.texture_path = r.path.string();
      m.texture_outside = r.outside;
      m.texture_found = AcceptReference(raw_, r, options_, raw_.path,
                                        "comment TextureFile " + Quote(t), "texture", dir) &&
                        r.found;
      raw_.materials.push_back(m);
    }
  }

  static std::string Instance(const Element& e, uint64_t i, const Property& p) {
    return e.name + " " + std::to_string(i) + " property " + p.name;
  }

  void Vertices(const Element& e, Body& body) {
    const int x = e.Find({"x"}), y = e.Find({"y"}), z = e.Find({"z"});
    if (x < 0 || y < 0 || z < 0) ThrowInput(raw_.path, "vertex element lacks x, y or z");
    const int r = e.Find({"red", "r", "diffuse_red"}), g = e.Find({"green", "g", "diffuse_green"}),
              b = e.Find({"blue", "b", "diffuse_blue"});
    const int u = e.Find({"s", "u", "texture_u", "texture_s"}),
              v = e.Find({"t", "v", "texture_v", "texture_t"});
    const bool colors = r >= 0 && g >= 0 && b >= 0, uvs = u >= 0 && v >= 0;
    if (e.count >= kNone) {
      ThrowInput(raw_.path, "has " + std::to_string(e.count) +
                                " vertices, more than 32-bit "
                                "indices hold");
    }
    raw_.positions.reserve(e.count);
    if (colors) raw_.colors.reserve(e.count);
    if (uvs) raw_.uvs.reserve(e.count);
    std::vector<double> values(e.properties.size());
    for (uint64_t i = 0; i < e.count; ++i) {
      for (size_t k = 0; k < e.properties.size(); ++k) {
        const Property& p = e.properties[k];
        if (p.list) {
          SkipList(p, body, Instance(e, i, p));
          continue;
        }
        values[k] = body.Read(p.type, Instance(e, i, p));
      }
      raw_.positions.push_back({values[x], values[y], values[z]});
      if (colors) {
        raw_.colors.push_back({ColorByte(values[r], e.properties[r].type),
                               ColorByte(values[g], e.properties[g].type),
                               ColorByte(values[b], e.properties[b].type)});
      }
      if (uvs) raw_.uvs.push_back({static_cast<float>(values[u]), static_cast<float>(values[v])});
    }
    vertex_uvs_ = uvs;
  }

  void Faces(const Element& e, Body& body) {
    const int vi = e.Find({"vertex_indices", "vertex_index"});
    if (vi < 0 || !e.properties[vi].list) {
      ThrowInput(raw_.path, "face element lacks a list property vertex_indices (or vertex_index)");
    }
    const int tc = e.Find({"texcoord"}), tn = e.Find({"texnumber"});
    const bool wedge_uvs = tc >= 0 && e.properties[tc].list;
    std::vector<uint32_t> corners, uv;
    std::vector<double> wedge;
    for (uint64_t i = 0; i < e.count; ++i) {
      uint32_t material = kNone;
      corners.clear();
      wedge.clear();
      for (size_t k = 0; k < e.properties.size(); ++k) {
        const Property& p = e.properties[k];
        const std::string what = Instance(e, i, p);
        if (static_cast<int>(k) == vi) {
          ReadIndices(p, body, what, corners);
        } else if (static_cast<int>(k) == tc && wedge_uvs) {
          ReadList(p, body, what, wedge);
        } else if (p.list) {
          SkipList(p, body, what);
        } else {
          const double value = body.Read(p.type, what);
          if (static_cast<int>(k) == tn && !raw_.materials.empty()) {
            if (value < 0 || value >= static_cast<double>(raw_.materials.size())) {
              ThrowInput(body.Where(what),
                         "texnumber " + FormatDouble(value) + " is out of range: " +
                             std::to_string(raw_.materials.size()) + " TextureFile comments");
            }
            material = static_cast<uint32_t>(value);
          }
        }
      }
      const std::string where = body.Where(e.name + " " + std::to_string(i));
      const uint32_t* uv_ptr = nullptr;
      if (wedge_uvs && wedge.size() == 2 * corners.size() && !corners.empty()) {
        uv.clear();
        for (size_t c = 0; c < corners.size(); ++c) {
          uv.push_back(static_cast<uint32_t>(raw_.uvs.size()));
          raw_.uvs.push_back(
              {static_cast<float>(wedge[2 * c]), static_cast<float>(wedge[2 * c + 1])});
        }
        uv_ptr = uv.data();
        wedge_used_ = true;
      } else if (wedge_uvs && !wedge.empty()) {
        ThrowInput(where, "texcoord has " + std::to_string(wedge.size()) + " values for " +
                              std::to_string(corners.size()) + " corners; expected 2 per corner");
      } else if (vertex_uvs_) {
        uv_ptr = corners.data();
      }
      if (material == kNone && !raw_.materials.empty() && tn < 0) material = 0;
      raw_.AddPolygon(corners.data(), uv_ptr, corners.size(), material, where);
      face_where_.push_back(raw_.triangles.size());
    }
  }

  void ReadIndices(const Property& p, Body& body, const std::string& what,
                   std::vector<uint32_t>& out) {
    const double n = body.Read(p.count_type, what + " (count)");
    if (n < 0) ThrowInput(body.Where(what), "negative list length");
    if (!body.ascii() &&
        n * static_cast<double>(Size(p.type)) > static_cast<double>(body.remaining())) {
      ThrowInput(raw_.path, what + ": the file ends early (truncated?)");
    }
    for (double k = 0; k < n; ++k) {
      const double v = body.Read(p.type, what);
      if (v < 0 || v >= 4294967295.0 || v != std::floor(v)) {
        ThrowInput(body.Where(what), "vertex index " + FormatDouble(v) + " is out of range");
      }
      out.push_back(static_cast<uint32_t>(v));
    }
  }

  void ReadList(const Property& p, Body& body, const std::string& what, std::vector<double>& out) {
    const double n = body.Read(p.count_type, what + " (count)");
    if (n < 0) ThrowInput(body.Where(what), "negative list length");
    for (double k = 0; k < n; ++k) out.push_back(body.Read(p.type, what));
  }

  static void SkipList(const Property& p, Body& body, const std::string& what) {
    const double n = body.Read(p.count_type, what + " (count)");
    if (n < 0) ThrowInput(body.Where(what), "negative list length");
    for (double k = 0; k < n; ++k) body.Read(p.type, what);
  }

  static void Skip(const Element& e, Body& body) {
    for (uint64_t i = 0; i < e.count; ++i) {
      for (const Property& p : e.properties) {
        const std::string what = Instance(e, i, p);
        if (p.list)
          SkipList(p, body, what);
        else
          body.Read(p.type, what);
      }
    }
  }

  // Face corners may only name vertices of the vertex element (faces may come before it).
  void CheckIndices() const {
    const size_t n = raw_.positions.size();
    size_t face = 0;
    for (size_t t = 0; t < raw_.triangles.size(); ++t) {
      while (face < face_where_.size() && face_where_[face] <= t) ++face;
      for (const uint32_t v : raw_.triangles[t]) {
        if (v >= n) {
          ThrowInput(raw_.path, "face " + std::to_string(face) + ": vertex index " +
                                    std::to_string(v) + " is out of range (" + std::to_string(n) +
                                    " vertices: indices 0 to " + std::to_string(n ? n - 1 : 0) +
                                    ")");
        }
      }
    }
  }

  RawMesh& raw_;
  const MeshImportOptions& options_;
  Header header_;
  bool vertex_uvs_ = false, wedge_used_ = false;
  std::vector<size_t> face_where_;  // per face: triangles emitted up to and including it
};

}  // namespace

void ReadPly(RawMesh& raw, const MeshImportOptions& options) { PlyReader(raw, options).Read(); }

}  // namespace terrainfo::mesh_import
