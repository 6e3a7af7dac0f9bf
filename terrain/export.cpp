// Per-triangle field exports: GeoTIFF on the DEM's own grid (GDAL) and binary PLY (written by
// hand, in large in-memory chunks). Contracts in terrain/export.h and docs/terrain.md.
#include "terrain/export.h"

#include <cpl_conv.h>
#include <cpl_string.h>
#include <cpl_vsi.h>
#include <gdal_priv.h>

#include <array>
#include <bit>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <type_traits>

#include "src/core/error.h"
#include "src/core/text.h"
#include "terrain/gdal_scope.h"

namespace terrainfo {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

[[noreturn]] void ThrowIo(const std::string& path, const std::string& what) {
  throw IoError(path + ": " + what);
}

}  // namespace

// ---- CellValues -----------------------------------------------------------------------------

std::vector<double> CellValues(const DemGrid& grid, const std::vector<double>& per_triangle) {
  const size_t cells = static_cast<size_t>(grid.width) * static_cast<size_t>(grid.height);
  if (grid.first_triangle.size() != cells) {
    throw Error("CellValues: grid index has " + std::to_string(grid.first_triangle.size()) +
                " entries for " + std::to_string(cells) + " cells");
  }
  std::vector<double> out(cells, kNaN);
  for (size_t k = 0; k < cells; ++k) {
    const uint32_t t = grid.first_triangle[k];
    if (t == DemGrid::kNoCell) continue;
    if (static_cast<size_t>(t) + 1 >= per_triangle.size()) {
      throw Error("CellValues: field has " + std::to_string(per_triangle.size()) +
                  " values but cell " + std::to_string(k) + " owns triangle " +
                  std::to_string(t + 1));
    }
    const double a = per_triangle[t], b = per_triangle[t + 1];
    if (std::isnan(a)) {
      out[k] = b;  // NaN when both are
    } else {
      out[k] = std::isnan(b) ? a : 0.5 * (a + b);
    }
  }
  return out;
}

// ---- GeoTIFF --------------------------------------------------------------------------------

namespace {

GDALDatasetUniquePtr CreateGeoTiff(const std::string& path, const DemGrid& grid,
                                   gdal::ErrorScope& errors) {
  gdal::EnsureRegistered();
  GDALDriver* driver = GetGDALDriverManager()->GetDriverByName("GTiff");
  if (!driver) ThrowIo(path, "GDAL has no GTiff driver");
  CPLStringList create_options;
  create_options.SetNameValue("COMPRESS", "DEFLATE");
  create_options.SetNameValue("PREDICTOR", "3");  // floating-point predictor: better DEFLATE
  create_options.SetNameValue("BIGTIFF", "IF_SAFER");
  GDALDatasetUniquePtr ds(
      driver->Create(path.c_str(), grid.width, grid.height, 1, GDT_Float32, create_options.List()));
  if (!ds) ThrowIo(path, "cannot create GeoTIFF" + errors.Suffix());
  return ds;
}

void SetGeoreferencing(const std::string& path, GDALDataset& ds, const DemGrid& grid,
                       gdal::ErrorScope& errors) {
  std::array<double, 6> gt = grid.geotransform;
  if (ds.SetGeoTransform(gt.data()) != CE_None) {
    ThrowIo(path, "cannot set the geotransform" + errors.Suffix());
  }
  if (!grid.crs_wkt.empty() && ds.SetProjection(grid.crs_wkt.c_str()) != CE_None) {
    ThrowIo(path, "cannot set the CRS" + errors.Suffix());
  }
}

// Rows go out one at a time as float, NaN replaced by the nodata value.
void WriteRows(const std::string& path, GDALRasterBand& band, const DemGrid& grid,
               const std::vector<double>& cells, double nodata, gdal::ErrorScope& errors) {
  const size_t w = static_cast<size_t>(grid.width);
  std::vector<float> row(w);
  for (int r = 0; r < grid.height; ++r) {
    const double* src = cells.data() + static_cast<size_t>(r) * w;
    for (size_t c = 0; c < w; ++c) {
      row[c] = static_cast<float>(std::isnan(src[c]) ? nodata : src[c]);
    }
    if (band.RasterIO(GF_Write, 0, r, grid.width, 1, row.data(), grid.width, 1, GDT_Float32, 0, 0,
                      nullptr) != CE_None) {
      ThrowIo(path, "cannot write row " + std::to_string(r) + errors.Suffix());
    }
  }
}

}  // namespace

void WriteGeoTiff(const std::string& path, const DemGrid& grid, const std::vector<double>& cells,
                  double nodata, const std::string& description) {
  const size_t n = static_cast<size_t>(grid.width) * static_cast<size_t>(grid.height);
  if (n == 0 || cells.size() != n) {
    throw Error("WriteGeoTiff: " + std::to_string(cells.size()) + " values for a " +
                std::to_string(grid.width) + " x " + std::to_string(grid.height) + " grid");
  }
  gdal::ErrorScope errors;
  GDALDatasetUniquePtr ds = CreateGeoTiff(path, grid, errors);
  try {
    SetGeoreferencing(path, *ds, grid, errors);
    GDALRasterBand& band = *ds->GetRasterBand(1);
    band.SetNoDataValue(nodata);
    if (!description.empty()) band.SetDescription(description.c_str());
    WriteRows(path, band, grid, cells, nodata, errors);
    ds.reset();  // flushes and closes; GDAL reports write failures through the handler
    if (errors.HadFailure()) ThrowIo(path, "cannot write GeoTIFF" + errors.Suffix());
  } catch (...) {
    ds.reset();
    VSIUnlink(path.c_str());  // never leave a half-written raster behind
    throw;
  }
}

// ---- PLY ------------------------------------------------------------------------------------

namespace {

// PLY property names are single tokens; anything else would corrupt the header.
void CheckFields(const std::vector<FaceField>& fields, size_t count, const char* element) {
  for (const FaceField& f : fields) {
    const bool token = !f.name.empty() && f.name.find_first_of(" \t\r\n") == std::string::npos;
    if (!token) throw Error("WritePly: field name '" + f.name + "' is not a single word");
    if (f.values.size() != count) {
      throw Error("WritePly: field " + f.name + " has " + std::to_string(f.values.size()) +
                  " values for " + std::to_string(count) + " " + element);
    }
  }
}

std::string PlyHeader(const Mesh& mesh, const std::vector<FaceField>& fields,
                      const std::vector<FaceField>& vertex_fields) {
  const Frame& f = mesh.frame;
  std::string h = "ply\nformat binary_little_endian 1.0\ncomment generated by terrainfo\n";
  h += "comment frame " + gdal::OneLine(f.Describe()) + "\n";
  h += "comment origin " + FormatDouble(f.origin.x) + " " + FormatDouble(f.origin.y) + " " +
       FormatDouble(f.origin.z) + "\n";
  h += "comment crs " + (f.crs_name.empty() ? std::string("none") : gdal::OneLine(f.crs_name)) +
       "\n";
  h += "comment crs_wkt " + gdal::OneLine(f.crs_wkt) + "\n";
  h += "element vertex " + std::to_string(mesh.NumVertices()) + "\n";
  h += "property float x\nproperty float y\nproperty float z\n";
  for (const FaceField& field : vertex_fields) h += "property float " + field.name + "\n";
  h += "element face " + std::to_string(mesh.NumTriangles()) + "\n";
  h += "property list uchar uint vertex_indices\n";
  for (const FaceField& field : fields) h += "property float " + field.name + "\n";
  h += "end_header\n";
  return h;
}

// Little-endian byte appenders; the buffer is preallocated, so these are plain copies.
template <typename T>
char* Put(char* p, T value) {
  static_assert(std::is_trivially_copyable_v<T>);
  if constexpr (std::endian::native == std::endian::big) {
    auto bytes = std::bit_cast<std::array<char, sizeof(T)>>(value);
    for (size_t i = 0; i < sizeof(T); ++i) p[i] = bytes[sizeof(T) - 1 - i];
  } else {
    std::memcpy(p, &value, sizeof(T));
  }
  return p + sizeof(T);
}

// Buffers records and hands them to the file in chunks of a few MiB.
class ChunkWriter {
 public:
  ChunkWriter(const std::string& path, std::FILE* file) : path_(path), file_(file) {
    buffer_.resize(kChunk);
  }
  // Space for one record of at most `bytes`; flushes first when the chunk is full.
  char* Reserve(size_t bytes) {
    if (used_ + bytes > buffer_.size()) Flush();
    return buffer_.data() + used_;
  }
  void Commit(char* end) { used_ = static_cast<size_t>(end - buffer_.data()); }
  void Write(const std::string& text) {
    Flush();
    WriteRaw(text.data(), text.size());
  }
  void Flush() {
    WriteRaw(buffer_.data(), used_);
    used_ = 0;
  }

 private:
  static constexpr size_t kChunk = size_t{8} << 20;
  void WriteRaw(const char* data, size_t n) {
    if (n && std::fwrite(data, 1, n, file_) != n) {
      ThrowIo(path_, std::string("cannot write PLY: ") + std::strerror(errno));
    }
  }
  const std::string& path_;
  std::FILE* file_;
  std::vector<char> buffer_;
  size_t used_ = 0;
};

void WritePlyBody(ChunkWriter& out, const Mesh& mesh, const std::vector<FaceField>& fields,
                  const std::vector<FaceField>& vertex_fields) {
  for (size_t k = 0; k < mesh.vertices.size(); ++k) {
    const Vec3f& v = mesh.vertices[k];
    char* p = out.Reserve(12 + 4 * vertex_fields.size());
    p = Put(p, v.x);
    p = Put(p, v.y);
    p = Put(p, v.z);
    for (const FaceField& f : vertex_fields) p = Put(p, static_cast<float>(f.values[k]));
    out.Commit(p);
  }
  const size_t face_bytes = 1 + 12 + 4 * fields.size();
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    char* p = out.Reserve(face_bytes);
    p = Put(p, uint8_t{3});
    for (uint32_t i : mesh.triangles[t]) p = Put(p, i);
    for (const FaceField& f : fields) p = Put(p, static_cast<float>(f.values[t]));
    out.Commit(p);
  }
  out.Flush();
}

}  // namespace

void WritePly(const std::string& path, const Mesh& mesh, const std::vector<FaceField>& fields,
              const std::vector<FaceField>& vertex_fields) {
  CheckFields(fields, mesh.NumTriangles(), "triangles");
  CheckFields(vertex_fields, mesh.NumVertices(), "vertices");
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "wb"),
                                                       &std::fclose);
  if (!file) ThrowIo(path, std::string("cannot create PLY: ") + std::strerror(errno));
  try {
    ChunkWriter out(path, file.get());
    out.Write(PlyHeader(mesh, fields, vertex_fields));
    WritePlyBody(out, mesh, fields, vertex_fields);
    if (std::fclose(file.release()) != 0) {
      ThrowIo(path, std::string("cannot write PLY: ") + std::strerror(errno));
    }
  } catch (...) {
    file.reset();
    std::remove(path.c_str());  // never leave a half-written mesh behind
    throw;
  }
}

}  // namespace terrainfo
