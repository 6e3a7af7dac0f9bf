// DEM import: one streaming pass over the raster, row by row, builds the corner mesh of
// terrain/dem.h; a second, in-memory pass places the vertices in the output frame once the minimum
// elevation (the origin's height) is known. The user-facing contract is docs/terrain.md.
#include "terrain/dem.h"

#include <GeographicLib/LocalCartesian.hpp>
#include <cpl_vsi.h>
#include <gdal_priv.h>
#include <ogr_spatialref.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <utility>
#include <vector>

#include "src/core/error.h"
#include "src/core/progress.h"
#include "src/core/text.h"
#include "terrain/gdal_scope.h"

namespace terrainfo {

void DemOptions::Check() const {
  if (band < 1) {
    throw FieldError("band", std::to_string(band),
                     "expected a band number >= 1 (bands count from 1)");
  }
  if (max_cells == 0) throw FieldError("max_cells", "0", "expected > 0");
  if (!std::isfinite(z_scale) || z_scale == 0) {
    throw FieldError("z_scale", FormatDouble(z_scale), "expected a finite, non-zero factor");
  }
  if (nodata && !std::isfinite(*nodata)) {
    throw FieldError("nodata", FormatDouble(*nodata),
                     "expected a finite number (NaN and infinite cells are holes anyway)");
  }
}

namespace {

constexpr int64_t kMaxSide = 1'000'000;
// Triangle ids are uint32 with 0xFFFFFFFF reserved (DemGrid::kNoCell): 2 per cell must fit.
constexpr int64_t kMaxIndexableCells = (int64_t{1} << 31) - 1;
// Rough peak memory of an import (grid index, corners, triangles, vertices, headroom).
constexpr double kBytesPerCell = 100.0;
constexpr double kMaxRamFraction = 0.8;
constexpr uint32_t kNoVertex = 0xFFFFFFFFu;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string Dims(int64_t w, int64_t h) { return std::to_string(w) + " x " + std::to_string(h); }

// ---- Opening and header checks --------------------------------------------------------------

GDALDatasetUniquePtr OpenRaster(const std::string& path, gdal::ErrorScope& errors) {
  VSIStatBufL st;
  if (VSIStatExL(path.c_str(), &st, VSI_STAT_EXISTS_FLAG | VSI_STAT_NATURE_FLAG) != 0) {
    ThrowInput(path, "file not found");
  }
  if (VSI_ISDIR(st.st_mode)) ThrowInput(path, "is a folder, expected a DEM raster file");
  GDALDatasetUniquePtr ds(
      GDALDataset::Open(path.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY | GDAL_OF_VERBOSE_ERROR));
  if (!ds) {
    ThrowInput(path,
               "is not a raster GDAL can read (expected a DEM such as GeoTIFF or ESRI ASCII"
               " grid)" +
                   errors.Suffix());
  }
  return ds;
}

// Refuses absurd sizes from the header alone, before anything proportional to the grid exists.
void CheckSize(const std::string& path, int64_t w, int64_t h, const DemOptions& options) {
  if (w < 1 || h < 1) ThrowInput(path, "raster has an empty grid (" + Dims(w, h) + " cells)");
  if (w > kMaxSide || h > kMaxSide) {
    ThrowInput(path, "grid of " + Dims(w, h) + " cells is too large (at most " +
                         std::to_string(kMaxSide) + " cells per side)");
  }
  const int64_t cells = w * h;
  if (static_cast<uint64_t>(cells) > options.max_cells) {
    ThrowInput(path, "grid of " + Dims(w, h) + " = " + std::to_string(cells) +
                         " cells exceeds max_cells = " + std::to_string(options.max_cells));
  }
  if (cells > kMaxIndexableCells) {
    ThrowInput(path, "grid of " + std::to_string(cells) + " cells exceeds " +
                         std::to_string(kMaxIndexableCells) +
                         ", the most 32-bit triangle ids hold");
  }
  const long pages = sysconf(_SC_PHYS_PAGES), page_size = sysconf(_SC_PAGE_SIZE);
  if (pages > 0 && page_size > 0) {
    const double ram = static_cast<double>(pages) * static_cast<double>(page_size);
    const double need = kBytesPerCell * static_cast<double>(cells);
    if (need > kMaxRamFraction * ram) {
      constexpr double kGiB = 1024.0 * 1024.0 * 1024.0;
      ThrowInput(path, "grid of " + Dims(w, h) + " cells needs about " +
                           FormatDouble(std::round(need / kGiB * 10) / 10) +
                           " GiB to mesh, more than 80% of this machine's " +
                           FormatDouble(std::round(ram / kGiB * 10) / 10) + " GiB of RAM");
    }
  }
}

std::array<double, 6> ReadGeotransform(const std::string& path, GDALDataset& ds) {
  std::array<double, 6> gt{};
  if (ds.GetGeoTransform(gt.data()) != CE_None) {
    std::string hint;
    if (ds.GetGCPCount() > 0) {
      hint = " (it has " + std::to_string(ds.GetGCPCount()) +
             " ground control points: warp it onto a grid first, e.g. with gdalwarp)";
    }
    ThrowInput(path, "has no georeferencing (geotransform); expected a georeferenced DEM" + hint);
  }
  const double det = gt[1] * gt[5] - gt[2] * gt[4];
  if (!std::all_of(gt.begin(), gt.end(), [](double v) { return std::isfinite(v); }) || det == 0) {
    ThrowInput(path, "has a degenerate geotransform (cells of zero area or non-finite terms)");
  }
  return gt;
}

// ---- Coordinate reference system ------------------------------------------------------------

struct CrsInfo {
  std::string wkt, name;
  bool geographic = false;
  double deg_per_unit = 1.0;  // geographic only: angular unit in degrees
};

// "AUTH:CODE" when the root carries an authority (or GDAL can identify one), else the CRS name.
std::string CrsName(const OGRSpatialReference& srs) {
  OGRSpatialReference probe(srs);
  if (!probe.GetAuthorityCode(nullptr)) probe.AutoIdentifyEPSG();
  const char* auth = probe.GetAuthorityName(nullptr);
  const char* code = probe.GetAuthorityCode(nullptr);
  if (auth && code) return std::string(auth) + ":" + code;
  const char* name = srs.GetName();
  return name ? gdal::OneLine(name) : std::string();
}

CrsInfo ReadCrs(const std::string& path, GDALDataset& ds) {
  CrsInfo info;
  const OGRSpatialReference* srs = ds.GetSpatialRef();
  if (!srs || srs->IsEmpty()) {
    Warn(path + ": has no CRS; its coordinates are taken as metres in a local frame");
    return info;
  }
  info.wkt = ds.GetProjectionRef();
  info.name = CrsName(*srs);
  if (srs->IsGeocentric())
    ThrowInput(path,
               "has a geocentric CRS (" + info.name + "); expected a projected or geographic DEM");
  if (srs->IsDerivedGeographic()) {
    ThrowInput(path, "has a derived (e.g. rotated-pole) geographic CRS (" + info.name +
                         "), which is not supported; reproject it first, e.g. with gdalwarp");
  }
  if (srs->IsGeographic()) {
    info.geographic = true;
    info.deg_per_unit = srs->GetAngularUnits(nullptr) * 180.0 / std::numbers::pi;
    if (std::abs(info.deg_per_unit - 1.0) < 1e-9) info.deg_per_unit = 1.0;
    return info;
  }
  const char* unit = nullptr;
  const double metres = srs->GetLinearUnits(&unit);
  if (std::abs(metres - 1.0) > 1e-9) {
    ThrowInput(path, "CRS " + info.name + " measures in '" + (unit ? unit : "?") + "' (" +
                         FormatDouble(metres) +
                         " m); terrainfo needs a metre-based CRS: "
                         "reproject it first, e.g. with gdalwarp -t_srs");
  }
  return info;
}

// ---- Cell validity --------------------------------------------------------------------------

// A cell is valid unless it is NaN/infinite or equals the band's nodata value. Float32 bands are
// compared in float, since nodata metadata is often a decimal that is not the float itself.
struct NodataRule {
  bool has = false;
  double value = 0;
  bool as_float = false;

  bool Valid(double v) const {
    if (!std::isfinite(v)) return false;
    if (!has) return true;
    if (as_float) return static_cast<float>(v) != static_cast<float>(value);
    return v != value;
  }
};

NodataRule ReadNodata(GDALRasterBand& band, const std::optional<double>& given) {
  NodataRule rule;
  int has = 0;
  const GDALDataType type = band.GetRasterDataType();
  if (given) {
    rule.value = *given;
    has = 1;
  } else if (type == GDT_Int64) {
    rule.value = static_cast<double>(band.GetNoDataValueAsInt64(&has));
  } else if (type == GDT_UInt64) {
    rule.value = static_cast<double>(band.GetNoDataValueAsUInt64(&has));
  } else {
    rule.value = band.GetNoDataValue(&has);
  }
  rule.has = has != 0;
  rule.as_float = type == GDT_Float32;
  return rule;
}

// ---- Streaming mesher -----------------------------------------------------------------------

// A vertex before placement: its corner in raster (col, row) and its mean elevation (scaled).
struct Corner {
  uint32_t col, row;
  double z;
};

// Builds corners and triangles from cell rows fed top to bottom. Corner row r sits between cell
// rows r-1 and r, so it is complete once cell row r is known; triangles of cell row r-1 need
// corner rows r-1 and r, so they are emitted right after. Only two cell rows are ever held.
class CornerMesher {
 public:
  CornerMesher(int width, int height, bool flip)
      : w_(width),
        h_(height),
        flip_(flip),
        prev_(w_, kNaN),
        idx_prev_(w_ + 1, kNoVertex),
        idx_cur_(w_ + 1, kNoVertex) {
    const size_t cells = static_cast<size_t>(w_) * h_;
    first_triangle.assign(cells, DemGrid::kNoCell);
    triangles.reserve(2 * cells);
    corners.reserve(static_cast<size_t>(w_ + 1) * (h_ + 1));
  }

  // cur: elevations of cell row r (NaN = invalid); r == height closes the last corner row.
  void AddRow(int r, const std::vector<double>& cur) {
    MakeCornerRow(r, cur);
    if (r > 0) EmitCellRow(r - 1);
    if (r > 0 && r < h_) FindBlock(cur);
    prev_ = cur;
    std::swap(idx_prev_, idx_cur_);
  }

  std::vector<Corner> corners;
  std::vector<std::array<uint32_t, 3>> triangles;
  std::vector<uint32_t> first_triangle;
  bool has_2x2_block = false;

 private:
  void MakeCornerRow(int r, const std::vector<double>& cur) {
    for (int c = 0; c <= w_; ++c) {
      double sum = 0;
      int n = 0;
      auto take = [&](const std::vector<double>& row, int col) {
        if (col < 0 || col >= w_ || std::isnan(row[col])) return;
        sum += row[col];
        ++n;
      };
      take(prev_, c - 1);
      take(prev_, c);
      take(cur, c - 1);
      take(cur, c);
      idx_cur_[c] = n ? static_cast<uint32_t>(corners.size()) : kNoVertex;
      if (n) corners.push_back({static_cast<uint32_t>(c), static_cast<uint32_t>(r), sum / n});
    }
  }

  // Cell row `row` = prev_, its top corners idx_prev_ and bottom corners idx_cur_.
  void EmitCellRow(int row) {
    for (int c = 0; c < w_; ++c) {
      if (std::isnan(prev_[c])) continue;
      const uint32_t nw = idx_prev_[c], ne = idx_prev_[c + 1], sw = idx_cur_[c],
                     se = idx_cur_[c + 1];
      first_triangle[static_cast<size_t>(row) * w_ + c] = static_cast<uint32_t>(triangles.size());
      if (flip_) {  // raster handedness reversed (south-up or mirrored): keep CCW from above
        triangles.push_back({nw, se, sw});
        triangles.push_back({nw, ne, se});
      } else {
        triangles.push_back({nw, sw, se});
        triangles.push_back({nw, se, ne});
      }
    }
  }

  void FindBlock(const std::vector<double>& cur) {
    for (int c = 0; c + 1 < w_ && !has_2x2_block; ++c) {
      has_2x2_block = !std::isnan(prev_[c]) && !std::isnan(prev_[c + 1]) && !std::isnan(cur[c]) &&
                      !std::isnan(cur[c + 1]);
    }
  }

  int w_, h_;
  bool flip_;
  std::vector<double> prev_;
  std::vector<uint32_t> idx_prev_, idx_cur_;
};

struct CellStats {
  uint64_t valid = 0;
  double z_min = std::numeric_limits<double>::infinity();
};

constexpr double kMaxPlausibleElevation = 1e5;  // metres, after --z-scale

// Reads cell row r as double and turns it into scaled elevations, NaN for invalid cells.
void ReadRow(const std::string& path, GDALRasterBand& band, int r, const NodataRule& rule,
             double z_scale, std::vector<double>& row, CellStats& stats, gdal::ErrorScope& errors) {
  const int w = static_cast<int>(row.size());
  if (band.RasterIO(GF_Read, 0, r, w, 1, row.data(), w, 1, GDT_Float64, 0, 0, nullptr) != CE_None) {
    ThrowInput(path, "cannot read row " + std::to_string(r) +
                         " of the raster (corrupt or truncated file?)" + errors.Suffix());
  }
  for (size_t c = 0; c < row.size(); ++c) {
    double& v = row[c];
    const double z = v * z_scale;
    if (!rule.Valid(v) || !std::isfinite(z)) {
      v = kNaN;
      continue;
    }
    // No terrain on Earth lies 100 km from sea level: such a value is an undeclared nodata marker
    // (3.4e38, -3.4e38, 1e30), which would otherwise become a spike that hides the whole terrain.
    if (std::abs(z) > kMaxPlausibleElevation) {
      ThrowInput(path, "cell (column " + std::to_string(c) + ", row " + std::to_string(r) +
                           ") holds " + FormatDouble(v) +
                           ", which is no elevation (more than 100 km from sea level): "
                           "an undeclared nodata value? Give it with " +
                           OptionName("nodata") +
                           ", or set the band's nodata (gdal_edit.py -a_nodata)");
    }
    v = z;
    ++stats.valid;
    stats.z_min = std::min(stats.z_min, z);
  }
}

// ---- Vertex placement -----------------------------------------------------------------------

// Projected (or no) CRS: CRS metres minus the origin (grid centre, minimum elevation). The
// offset from the centre is formed in (col, row) first, so UTM-sized coordinates keep their
// millimetres before the cast to float.
void PlaceProjected(const std::vector<Corner>& corners, const std::array<double, 6>& gt, int w,
                    int h, double z_min, Mesh& mesh) {
  const double cc = 0.5 * w, rc = 0.5 * h;
  mesh.frame.origin = {gt[0] + cc * gt[1] + rc * gt[2], gt[3] + cc * gt[4] + rc * gt[5], z_min};
  mesh.vertices.reserve(corners.size());
  for (const Corner& k : corners) {
    const double dc = k.col - cc, dr = k.row - rc;
    mesh.vertices.push_back({static_cast<float>(dc * gt[1] + dr * gt[2]),
                             static_cast<float>(dc * gt[4] + dr * gt[5]),
                             static_cast<float>(k.z - z_min)});
  }
}

// Geographic CRS: (lon, lat, elevation) to east-north-up metres on WGS84 around the grid centre
// at the minimum elevation. Elevations are used as heights above the ellipsoid: a constant geoid
// offset only moves the tangent plane, which is immaterial for a local frame.
void PlaceGeographic(const std::string& path, const std::vector<Corner>& corners,
                     const std::array<double, 6>& gt, int w, int h, double deg_per_unit,
                     double z_min, Mesh& mesh) {
  auto lon = [&](double c, double r) { return (gt[0] + c * gt[1] + r * gt[2]) * deg_per_unit; };
  auto lat = [&](double c, double r) { return (gt[3] + c * gt[4] + r * gt[5]) * deg_per_unit; };
  // The map is affine, so the extreme latitudes are at the grid's four corners.
  const std::array<std::pair<int, int>, 4> grid_corners{{{0, 0}, {w, 0}, {0, h}, {w, h}}};
  for (const auto& [c, r] : grid_corners) {
    if (std::abs(lat(c, r)) > 90.0) {
      ThrowInput(path, "geographic grid reaches latitude " + FormatDouble(lat(c, r)) +
                           ", beyond +-90 degrees (wrong axis order or CRS?)");
    }
  }
  const double lat0 = lat(0.5 * w, 0.5 * h), lon0 = lon(0.5 * w, 0.5 * h);
  const GeographicLib::LocalCartesian enu(lat0, lon0, z_min, GeographicLib::Geocentric::WGS84());
  Frame& f = mesh.frame;
  f.origin = {0, 0, 0};
  f.local_enu = true;
  f.enu_lat0_deg = lat0, f.enu_lon0_deg = lon0, f.enu_h0_m = z_min;
  mesh.vertices.reserve(corners.size());
  for (const Corner& k : corners) {
    double x = 0, y = 0, z = 0;
    enu.Forward(lat(k.col, k.row), lon(k.col, k.row), k.z, x, y, z);
    mesh.vertices.push_back({static_cast<float>(x), static_cast<float>(y), static_cast<float>(z)});
  }
}

void CheckValidCells(const std::string& path, int w, int h, const CellStats& stats,
                     bool has_2x2_block) {
  const std::string grid = Dims(w, h);
  if (stats.valid == 0) {
    ThrowInput(path, "all " + grid + " cells are nodata or NaN; nothing to mesh");
  }
  if (!has_2x2_block) {
    ThrowInput(path, "has no 2 x 2 block of valid cells (" + std::to_string(stats.valid) +
                         " valid of " + grid +
                         " cells); a DEM mesh needs at least 2 x 2"
                         " adjacent valid cells");
  }
}

}  // namespace

DemResult ImportDem(const std::string& path, const DemOptions& options) {
  options.Check();
  gdal::EnsureRegistered();
  gdal::ErrorScope errors;
  GDALDatasetUniquePtr ds = OpenRaster(path, errors);
  const int w = ds->GetRasterXSize(), h = ds->GetRasterYSize();
  CheckSize(path, w, h, options);
  if (options.band > ds->GetRasterCount()) {
    ThrowInput(path, "has " + std::to_string(ds->GetRasterCount()) + " band(s); band " +
                         std::to_string(options.band) + " does not exist");
  }
  GDALRasterBand& band = *ds->GetRasterBand(options.band);
  const std::array<double, 6> gt = ReadGeotransform(path, *ds);
  const CrsInfo crs = ReadCrs(path, *ds);
  const NodataRule nodata = ReadNodata(band, options.nodata);

  // det > 0: (col, row) -> world keeps the raster's left-handed (row-down) sense, so the
  // triangles that are CCW for a north-up grid would face down.
  const bool flip = gt[1] * gt[5] - gt[2] * gt[4] > 0;
  CornerMesher mesher(w, h, flip);
  CellStats stats;
  std::vector<double> row(static_cast<size_t>(w));
  for (int r = 0; r < h; ++r) {
    ReadRow(path, band, r, nodata, options.z_scale, row, stats, errors);
    mesher.AddRow(r, row);
  }
  std::fill(row.begin(), row.end(), kNaN);
  mesher.AddRow(h, row);
  ds.reset();
  CheckValidCells(path, w, h, stats, mesher.has_2x2_block);

  DemResult result;
  Mesh& mesh = result.mesh;
  mesh.frame.crs_wkt = crs.wkt;
  mesh.frame.crs_name = crs.name;
  if (crs.geographic) {
    PlaceGeographic(path, mesher.corners, gt, w, h, crs.deg_per_unit, stats.z_min, mesh);
  } else {
    PlaceProjected(mesher.corners, gt, w, h, stats.z_min, mesh);
  }
  mesh.triangles = std::move(mesher.triangles);
  result.grid = {w, h, gt, crs.wkt, std::move(mesher.first_triangle)};
  result.valid_cells = stats.valid;
  result.geographic = crs.geographic;
  result.nodata = nodata.value;
  result.has_nodata = nodata.has;
  return result;
}

}  // namespace terrainfo
