#include "cli/outputs.h"

#include <cstdio>
#include <memory>

#include "core/error.h"
#include "core/text.h"

namespace terrainfo::cli {

namespace {

// Buffered writer that flushes large chunks: 20M-row tables must not be written value by value.
class ChunkedFile {
 public:
  explicit ChunkedFile(const std::string& path) : path_(path), file_(std::fopen(path.c_str(), "wb")) {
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
    if (!buffer_.empty() && std::fwrite(buffer_.data(), 1, buffer_.size(), file_) != buffer_.size()) {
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
    AppendDouble(out, v);
  }
  out += '\n';
}

}  // namespace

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
    b += cameras[k].name;  // generated names never contain commas or quotes
    AppendFields(b, {c.x, c.y, c.z, v.p[k], v.vmi[k], v.i2[k], v.i3[k], v.vq1[k], v.vq2[k],
                     v.vq3[k]});
    f.MaybeFlush();
  }
  f.Close();
}

void WriteTextFile(const std::string& path, const std::string& text) {
  ChunkedFile f(path);
  f.buffer() = text;
  f.Close();
}

}  // namespace terrainfo::cli
