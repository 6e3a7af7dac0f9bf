#pragma once
// Independent readers of the channel's outputs for the end-to-end CLI tests (cli_test.cpp): CSV,
// GeoTIFF (GDAL), PLY (hand-written parser), file stamps, and the hilly test DEMs they run on.
#include <OpenImageIO/imageio.h>
#include <gdal_priv.h>
#include <gtest/gtest.h>
#include <ogr_spatialref.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "tests/test_util.h"

namespace terrainfo::cli_test_util {

namespace fs = std::filesystem;
using json = nlohmann::json;
using test::ReadFile;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr float kInputNodata = -9999.0f;
constexpr double kOutputNodata = -9999.0;

const std::vector<std::string> kOutputs = {"cameras.json",  "frame.json",    "i1.qml",
                                           "i1.tif",        "i2.qml",        "i2.tif",
                                           "i2_grey.pgw",   "i2_grey.png",   "i2_grey.png.aux.xml",
                                           "i3.qml",        "i3.tif",        "polygonal.csv",
                                           "polygonal.ply", "polygonal.vtp", "summary.json",
                                           "viewpoints.csv"};

// ---- Small readers ----------------------------------------------------------------------------

// Whole-field parse in the C locale (from_chars knows "nan" and "inf"); the empty field, an
// undefined value of the CSV outputs, is NaN.
double ParseNumber(const std::string& s) {
  if (s.empty()) return kNaN;
  double v = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size()) {
    ADD_FAILURE() << "not a number: '" << s << "'";
    return kNaN;
  }
  return v;
}

// True when `s` is exactly what "%.17g" (C locale) prints for its value, i.e. 17 significant
// digits without trailing zeros; the empty field for NaN.
bool Is17Digits(const std::string& s, double v) {
  if (std::isnan(v)) return s.empty();
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return s == buf;
}

struct Csv {
  std::string header;
  std::vector<std::vector<std::string>> rows;
  size_t Column(const std::string& name) const {
    std::vector<std::string> names;
    std::stringstream ss(header);
    for (std::string f; std::getline(ss, f, ',');) names.push_back(f);
    const auto it = std::find(names.begin(), names.end(), name);
    EXPECT_NE(it, names.end()) << "no column " << name;
    return static_cast<size_t>(it - names.begin());
  }
  std::vector<double> Numbers(const std::string& name) const {
    const size_t c = Column(name);
    std::vector<double> out;
    out.reserve(rows.size());
    for (const auto& r : rows) out.push_back(ParseNumber(r.at(c)));
    return out;
  }
};

Csv ReadCsv(const fs::path& p) {
  const std::string text = ReadFile(p);
  Csv csv;
  EXPECT_FALSE(text.empty()) << p;
  EXPECT_EQ(text.back(), '\n') << p << ": last line is not terminated";
  size_t pos = text.find('\n');
  csv.header = text.substr(0, pos);
  size_t columns = std::count(csv.header.begin(), csv.header.end(), ',') + 1;
  while (pos != std::string::npos && pos + 1 < text.size()) {
    const size_t end = text.find('\n', pos + 1);
    const std::string line = text.substr(pos + 1, end - pos - 1);
    std::vector<std::string> fields;
    size_t b = 0;
    for (;;) {
      const size_t comma = line.find(',', b);
      fields.push_back(line.substr(b, comma - b));
      if (comma == std::string::npos) break;
      b = comma + 1;
    }
    EXPECT_EQ(fields.size(), columns) << p << " line " << csv.rows.size() + 2 << ": " << line;
    csv.rows.push_back(std::move(fields));
    pos = end;
  }
  return csv;
}

struct Raster {
  int width = 0, height = 0;
  std::array<double, 6> gt{};
  std::string wkt;
  bool has_nodata = false;
  double nodata = 0;
  std::vector<float> values;
};

Raster ReadRaster(const fs::path& p) {
  GDALAllRegister();
  Raster r;
  GDALDatasetUniquePtr ds(GDALDataset::Open(p.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY));
  if (!ds) {
    ADD_FAILURE() << "GDAL cannot open " << p;
    return r;
  }
  r.width = ds->GetRasterXSize();
  r.height = ds->GetRasterYSize();
  EXPECT_EQ(ds->GetGeoTransform(r.gt.data()), CE_None) << p;
  if (const OGRSpatialReference* srs = ds->GetSpatialRef()) {
    char* wkt = nullptr;
    srs->exportToWkt(&wkt);
    r.wkt = wkt ? wkt : "";
    CPLFree(wkt);
  }
  GDALRasterBand* band = ds->GetRasterBand(1);
  int has = 0;
  r.nodata = band->GetNoDataValue(&has);
  r.has_nodata = has != 0;
  r.values.resize(static_cast<size_t>(r.width) * r.height);
  EXPECT_EQ(band->RasterIO(GF_Read, 0, 0, r.width, r.height, r.values.data(), r.width, r.height,
                           GDT_Float32, 0, 0, nullptr),
            CE_None);
  return r;
}

bool SameCrs(const std::string& a, const std::string& b) {
  OGRSpatialReference sa, sb;
  if (sa.importFromWkt(a.c_str()) != OGRERR_NONE || sb.importFromWkt(b.c_str()) != OGRERR_NONE) {
    return false;
  }
  return sa.IsSame(&sb) != 0;
}

struct Ply {
  std::vector<std::string> header_lines;
  size_t vertices = 0, faces = 0;
  std::vector<std::string> vertex_properties;  // after x, y, z
  std::vector<std::string> face_properties;    // after vertex_indices
  std::vector<std::array<float, 3>> xyz;
  std::vector<std::array<uint32_t, 3>> tris;
  std::map<std::string, std::vector<float>> fields;         // per face
  std::map<std::string, std::vector<float>> vertex_fields;  // per vertex
  std::string Comment(const std::string& key) const {
    for (const auto& l : header_lines) {
      if (l.rfind("comment " + key + " ", 0) == 0) return l.substr(9 + key.size());
    }
    return "";
  }
};

template <typename T>
T Get(const std::string& body, size_t& at) {
  T v;
  std::memcpy(&v, body.data() + at, sizeof(T));  // test machines are little-endian
  at += sizeof(T);
  return v;
}

Ply ReadPly(const fs::path& p) {
  Ply ply;
  const std::string text = ReadFile(p);
  const std::string end_marker = "end_header\n";
  const size_t end = text.find(end_marker);
  if (end == std::string::npos) {
    ADD_FAILURE() << p << ": no end_header";
    return ply;
  }
  std::stringstream hs(text.substr(0, end));
  std::string element;
  for (std::string line; std::getline(hs, line);) {
    ply.header_lines.push_back(line);
    std::stringstream ls(line);
    std::string word;
    ls >> word;
    if (word == "element") {
      size_t n = 0;
      ls >> element >> n;
      (element == "vertex" ? ply.vertices : ply.faces) = n;
    } else if (word == "property" && element == "vertex") {
      std::string type, name;
      ls >> type >> name;
      EXPECT_EQ(type, "float") << line;
      ply.vertex_properties.push_back(name);
    } else if (word == "property" && element == "face") {
      std::string type, name;
      ls >> type;
      if (type == "list") {
        std::string count_type, item_type;
        ls >> count_type >> item_type >> name;
        EXPECT_EQ(count_type, "uchar");
        EXPECT_EQ(item_type, "uint");
        EXPECT_EQ(name, "vertex_indices");
      } else {
        ls >> name;
        EXPECT_EQ(type, "float") << line;
        ply.face_properties.push_back(name);
      }
    }
  }
  EXPECT_EQ(ply.header_lines.at(0), "ply");
  EXPECT_EQ(ply.header_lines.at(1), "format binary_little_endian 1.0");
  const std::string body = text.substr(end + end_marker.size());
  EXPECT_GE(ply.vertex_properties.size(), 3u);
  if (ply.vertex_properties.size() < 3) return ply;
  EXPECT_EQ(ply.vertex_properties[0], "x");
  EXPECT_EQ(ply.vertex_properties[1], "y");
  EXPECT_EQ(ply.vertex_properties[2], "z");
  const size_t vertex_bytes = 4 * ply.vertex_properties.size();
  const size_t face_bytes = 1 + 12 + 4 * ply.face_properties.size();
  const size_t want_bytes = vertex_bytes * ply.vertices + face_bytes * ply.faces;
  EXPECT_EQ(body.size(), want_bytes) << p << ": body size";
  if (body.size() != want_bytes) return ply;
  size_t at = 0;
  for (size_t v = 0; v < ply.vertices; ++v) {
    const float x = Get<float>(body, at), y = Get<float>(body, at), z = Get<float>(body, at);
    ply.xyz.push_back({x, y, z});
    for (size_t k = 3; k < ply.vertex_properties.size(); ++k) {
      ply.vertex_fields[ply.vertex_properties[k]].push_back(Get<float>(body, at));
    }
  }
  for (size_t f = 0; f < ply.faces; ++f) {
    EXPECT_EQ(Get<uint8_t>(body, at), 3u);
    std::array<uint32_t, 3> t{};
    for (auto& i : t) i = Get<uint32_t>(body, at);
    ply.tris.push_back(t);
    for (const auto& name : ply.face_properties) ply.fields[name].push_back(Get<float>(body, at));
  }
  return ply;
}

struct FileStamp {
  uintmax_t size;
  fs::file_time_type mtime;
  std::string content;
  bool operator==(const FileStamp&) const = default;
};
FileStamp Stamp(const fs::path& p) {
  return {fs::file_size(p), fs::last_write_time(p), ReadFile(p)};
}

// ---- Test DEMs --------------------------------------------------------------------------------

struct Dem {
  int width = 30, height = 25;
  std::array<double, 6> gt{};
  int epsg = 0;
  std::vector<float> z;
  bool Valid(size_t k) const { return std::isfinite(z[k]) && z[k] != kInputNodata; }
  size_t ValidCells() const {
    size_t n = 0;
    for (size_t k = 0; k < z.size(); ++k) n += Valid(k);
    return n;
  }
  float MinValid() const {
    float m = std::numeric_limits<float>::infinity();
    for (size_t k = 0; k < z.size(); ++k) {
      if (Valid(k)) m = std::min(m, z[k]);
    }
    return m;
  }
};

// Hills and a valley that occlude one another, with a few nodata cells (corner, edge, an inner
// block) and one NaN cell.
Dem HillyDem(const std::array<double, 6>& gt, int epsg, double relief) {
  Dem d;
  d.gt = gt;
  d.epsg = epsg;
  for (int r = 0; r < d.height; ++r) {
    for (int c = 0; c < d.width; ++c) {
      const double z =
          400 +
          relief * (std::sin(0.35 * c) * std::cos(0.3 * r) + 0.02 * c +
                    0.6 * std::exp(-((c - 18.0) * (c - 18.0) + (r - 8.0) * (r - 8.0)) / 10.0));
      d.z.push_back(static_cast<float>(z));
    }
  }
  auto at = [&](int c, int r) -> float& { return d.z[static_cast<size_t>(r) * d.width + c]; };
  at(0, 0) = at(1, 0) = at(29, 24) = at(15, 0) = kInputNodata;
  for (int r = 20; r <= 21; ++r) {
    for (int c = 10; c <= 12; ++c) at(c, r) = kInputNodata;
  }
  at(5, 7) = std::numeric_limits<float>::quiet_NaN();
  return d;
}

Dem ProjectedDem() {  // UTM 33N, 10 m cells, coordinates of the order of 1e6 m
  return HillyDem({502340.0, 10.0, 0.0, 5203410.0, 0.0, -10.0}, 32633, 30.0);
}
Dem GeographicDem() {  // WGS 84, 0.001° cells (about 77 m × 111 m at 46° N)
  return HillyDem({11.30, 0.001, 0.0, 46.50, 0.0, -0.001}, 4326, 150.0);
}

void Write(const Dem& d, const std::string& path) {
  test::WriteRaster(path, d.width, d.height, d.z, d.gt, d.epsg, true, kInputNodata);
}

// ---- Checks -----------------------------------------------------------------------------------

double Rel(double a, double b) {
  return std::abs(a - b) / std::max({std::abs(a), std::abs(b), 1e-300});
}

// Neumaier-compensated sum: the identities are checked to 1e-9 over up to 10^5 terms, so the
// check's own rounding must stay far below that.
class Sum {
 public:
  void operator+=(double x) {
    const double t = s_ + x;
    c_ += std::abs(s_) >= std::abs(x) ? (s_ - t) + x : (x - t) + s_;
    s_ = t;
  }
  void operator-=(double x) { *this += -x; }
  operator double() const { return s_ + c_; }

 private:
  double s_ = 0, c_ = 0;
};

}  // namespace terrainfo::cli_test_util
