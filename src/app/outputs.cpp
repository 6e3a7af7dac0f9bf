#include "src/app/outputs.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <memory>
#include <string_view>

#include "src/core/error.h"
#include "src/core/text.h"

namespace terrainfo::app {

namespace {

// Buffered writer that flushes large chunks: 20M-row tables must not be written value by value.
class ChunkedFile {
 public:
  explicit ChunkedFile(const std::string& path)
      : path_(path), file_(std::fopen(path.c_str(), "wb")) {
    if (!file_) throw IoError(path + ": cannot open for writing");
    buffer_.reserve(kChunk + 4096);
  }
  ~ChunkedFile() {
    if (file_) std::fclose(file_);
  }
  std::string& buffer() { return buffer_; }
  void MaybeFlush() {
    if (buffer_.size() >= kChunk) Flush();
  }
  void Close() {
    Flush();
    const int rc = std::fclose(file_);
    file_ = nullptr;
    if (rc != 0) throw IoError(path_ + ": write failed (disk full?)");
  }

 private:
  static constexpr size_t kChunk = 1 << 20;
  void Flush() {
    if (!buffer_.empty() &&
        std::fwrite(buffer_.data(), 1, buffer_.size(), file_) != buffer_.size()) {
      throw IoError(path_ + ": write failed (disk full?)");
    }
    buffer_.clear();
  }
  std::string path_;
  std::FILE* file_;
  std::string buffer_;
};

void AppendFields(std::string& out, std::initializer_list<double> values) {
  for (double v : values) {
    out += ',';
    AppendCsvNumber(out, v);
  }
  out += '\n';
}

}  // namespace

void AppendCsvText(std::string& out, const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) {
    out += text;
    return;
  }
  out += '"';  // RFC 4180: quoted, inner quotes doubled
  for (char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  out += '"';
}

void WritePolygonalCsv(const std::string& path, const PolygonalMeasures& m) {
  ChunkedFile f(path);
  std::string& b = f.buffer();
  b += "triangle,seen,p,i1,i2,i3,i1_tsallis,i2_tsallis\n";
  for (size_t z = 0; z < m.p.size(); ++z) {
    b += std::to_string(z);
    b += m.seen[z] ? ",1" : ",0";
    AppendFields(b, {m.p[z], m.i1[z], m.i2[z], m.i3[z], m.i1_tsallis[z], m.i2_tsallis[z]});
    f.MaybeFlush();
  }
  f.Close();
}

void WriteViewpointsCsv(const std::string& path, const std::vector<Camera>& cameras,
                        const Frame& frame, const ViewpointMeasures& v) {
  ChunkedFile f(path);
  std::string& b = f.buffer();
  b += "view,name,x,y,z,p,vmi,i2,i3,vq1,vq2,vq3\n";
  for (size_t k = 0; k < cameras.size(); ++k) {
    const Vec3d c = cameras[k].center + frame.origin;
    b += std::to_string(k);
    b += ',';
    AppendCsvText(b, cameras[k].name);  // photo names may hold commas or quotes
    AppendFields(b,
                 {c.x, c.y, c.z, v.p[k], v.vmi[k], v.i2[k], v.i3[k], v.vq1[k], v.vq2[k], v.vq3[k]});
    f.MaybeFlush();
  }
  f.Close();
}

PolygonalTable ReadPolygonalCsv(const std::string& path, size_t expected_triangles) {
  static constexpr const char* kHeader = "triangle,seen,p,i1,i2,i3,i1_tsallis,i2_tsallis";
  static constexpr const char* kFields[8] = {"triangle", "seen", "p",          "i1",
                                             "i2",       "i3",   "i1_tsallis", "i2_tsallis"};
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open (expected a terrainfo channel output folder)");
  std::string line;
  if (!std::getline(in, line) || line != kHeader) {
    throw InputError(path + ":1: expected the header '" + std::string(kHeader) + "'");
  }
  PolygonalTable t;
  for (auto* v : {&t.p, &t.i1, &t.i2, &t.i3, &t.i1_tsallis, &t.i2_tsallis})
    v->reserve(expected_triangles);
  t.seen.reserve(expected_triangles);
  size_t line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    const size_t row = line_no - 2;
    if (row >= expected_triangles) {
      throw InputError(path + ":" + std::to_string(line_no) + ": more rows than the mesh's " +
                       std::to_string(expected_triangles) + " triangles (another mesh?)");
    }
    std::string_view rest(line);
    double values[8];
    for (int k = 0; k < 8; ++k) {
      const size_t comma = k < 7 ? rest.find(',') : rest.size();
      const std::string_view field = rest.substr(0, comma);
      const auto bad = [&](const std::string& what) {
        return InputError(path + ":" + std::to_string(line_no) + ": field " + kFields[k] + " '" +
                          std::string(field) + "': expected " + what);
      };
      if (comma == std::string_view::npos) throw bad("8 comma-separated fields");
      if (k == 0) {
        const auto id = ParseInt(field);
        if (!id || *id != static_cast<long long>(row)) throw bad(std::to_string(row));
      } else if (k == 1) {
        if (field != "0" && field != "1") throw bad("0 or 1");
        values[k] = field == "1";
      } else {
        const auto x = ParseCsvNumber(field);  // empty (or an earlier version's nan): undefined
        if (!x) throw bad("a number or the empty field");
        values[k] = *x;
      }
      rest.remove_prefix(std::min(rest.size(), comma + 1));
    }
    t.seen.push_back(values[1] != 0);
    t.p.push_back(values[2]);
    t.i1.push_back(values[3]);
    t.i2.push_back(values[4]);
    t.i3.push_back(values[5]);
    t.i1_tsallis.push_back(values[6]);
    t.i2_tsallis.push_back(values[7]);
  }
  if (t.p.size() != expected_triangles) {
    throw InputError(path + ": " + std::to_string(t.p.size()) +
                     " rows; expected one per triangle (" + std::to_string(expected_triangles) +
                     "): another mesh?");
  }
  return t;
}

void WriteTextFile(const std::string& path, const std::string& text) {
  ChunkedFile f(path);
  f.buffer() = text;
  f.Close();
}

void WriteCamerasJson(const std::string& path, const std::vector<Camera>& cameras,
                      const Vec3d& origin) {
  using json = nlohmann::json;
  std::string text = "[\n";  // one camera per line
  for (size_t i = 0; i < cameras.size(); ++i) {
    const Camera& c = cameras[i];
    const Vec3d centre = c.center + origin;
    json r = json::array();
    for (double x : c.cam_from_world) r.push_back(x);
    const json j = {{"name", c.name},
                    {"center", {centre.x, centre.y, centre.z}},
                    {"R", r},
                    {"fx", c.fx},
                    {"fy", c.fy},
                    {"cx", c.cx},
                    {"cy", c.cy},
                    {"width", c.width},
                    {"height", c.height},
                    {"k1", c.distortion.k1},
                    {"k2", c.distortion.k2},
                    {"k3", c.distortion.k3},
                    {"p1", c.distortion.p1},
                    {"p2", c.distortion.p2}};
    // Names from pose files need not be UTF-8: invalid bytes become U+FFFD.
    text += " " + j.dump(-1, ' ', false, json::error_handler_t::replace) +
            (i + 1 < cameras.size() ? ",\n" : "\n");
  }
  WriteTextFile(path, text + "]\n");
}

std::string ReadFileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path + ": cannot open");
  std::stringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw IoError(path + ": read failed");
  return ss.str();
}

}  // namespace terrainfo::app
