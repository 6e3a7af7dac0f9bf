// Draping orthophotos on DEMs and enhanced orthophoto GeoTIFFs with GDAL's warper
// (terrain/orthophoto.h).
#include "terrain/orthophoto.h"

#include <gdal_alg.h>
#include <gdalwarper.h>
#include <ogr_spatialref.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "src/core/error.h"
#include "src/core/memory_budget.h"
#include "src/core/progress.h"
#include "terrain/cog.h"
#include "terrain/gdal_scope.h"

namespace terrainfo {
namespace {

constexpr double kNoData = -9999.0;

struct Ortho {
  GDALDatasetUniquePtr ds;
  int bands = 0;       // colour bands (1 or 3)
  int alpha_band = 0;  // 1-based, 0 = none
  std::array<double, 6> gt{};
  std::string wkt;
};

Ortho OpenOrtho(const std::string& path, gdal::ErrorScope& errors) {
  gdal::EnsureRegistered();
  VSIStatBufL st;
  if (VSIStatExL(path.c_str(), &st, VSI_STAT_EXISTS_FLAG) != 0)
    ThrowInput(path, "orthophoto not found");
  Ortho o;
  o.ds.reset(
      GDALDataset::Open(path.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY | GDAL_OF_VERBOSE_ERROR));
  if (!o.ds)
    ThrowInput(path,
               "is not a raster GDAL can read (expected a georeferenced image such as GeoTIFF)" +
                   errors.Suffix());
  const int n = o.ds->GetRasterCount();
  if (n < 1 || n > 4) {
    ThrowInput(path, "unsupported pixel format (" + std::to_string(n) +
                         " bands); expected 8-bit grey, grey+alpha, RGB or RGBA");
  }
  for (int b = 1; b <= n; ++b) {
    const GDALDataType t = o.ds->GetRasterBand(b)->GetRasterDataType();
    if (t != GDT_Byte) {
      ThrowInput(path, std::string("unsupported pixel format (") + GDALGetDataTypeName(t) + ", " +
                           std::to_string(n) +
                           " bands); expected 8-bit (Byte) grey, grey+alpha, RGB or RGBA");
    }
  }
  o.bands = n >= 3 ? 3 : 1;
  if (n == 2 || n == 4) o.alpha_band = n;
  if (o.ds->GetGeoTransform(o.gt.data()) != CE_None) {
    ThrowInput(path, "has no georeferencing (geotransform); expected a georeferenced orthophoto");
  }
  if (o.gt[2] != 0.0 || o.gt[4] != 0.0)
    ThrowInput(path, "rotated grids are not supported; expected a north-up orthophoto");
  if (const char* w = o.ds->GetProjectionRef()) o.wkt = w;
  return o;
}

void CheckCrs(const std::string& path, const Ortho& o, const DemGrid& grid) {
  if (o.wkt.empty() != grid.crs_wkt.empty()) {
    ThrowInput(path, o.wkt.empty()
                         ? "has no CRS but the DEM has one; expected a georeferenced orthophoto"
                         : "has a CRS but the DEM has none; cannot relate the two grids");
  }
  if (grid.geotransform[2] != 0.0 || grid.geotransform[4] != 0.0) {
    ThrowInput(path, "the DEM's grid is rotated; draping needs a north-up DEM");
  }
}

std::string CrsName(const std::string& wkt) {
  if (wkt.empty()) return "";
  OGRSpatialReference srs;
  if (srs.importFromWkt(wkt.c_str()) != OGRERR_NONE) return "";
  const char* auth = srs.GetAuthorityName(nullptr);
  const char* code = srs.GetAuthorityCode(nullptr);
  if (auth && code) return std::string(auth) + ":" + code;
  const char* name = srs.GetName();
  return name ? name : "";
}

bool SameCrs(const std::string& a, const std::string& b) {
  if (a.empty() && b.empty()) return true;
  OGRSpatialReference x, y;
  if (x.importFromWkt(a.c_str()) != OGRERR_NONE || y.importFromWkt(b.c_str()) != OGRERR_NONE)
    return false;
  return x.IsSame(&y);
}

GDALDatasetUniquePtr MemDataset(int w, int h, int bands, GDALDataType type,
                                const std::array<double, 6>& gt, const std::string& wkt) {
  GDALDriver* mem = GetGDALDriverManager()->GetDriverByName("MEM");
  GDALDatasetUniquePtr ds(mem->Create("", w, h, bands, type, nullptr));
  if (!ds)
    throw Error("GDAL MEM driver cannot create a " + std::to_string(w) + " x " + std::to_string(h) +
                " raster");
  std::array<double, 6> g = gt;
  ds->SetGeoTransform(g.data());
  if (!wkt.empty()) ds->SetProjection(wkt.c_str());
  return ds;
}

// GDAL's warp progress (0 to 1) as the project's progress lines (done, rate, ETA) on stderr.
int CPL_STDCALL WarpProgress(double complete, const char*, void* arg) {
  auto* p = static_cast<std::pair<Progress*, size_t>*>(arg);
  const size_t now = static_cast<size_t>(std::clamp(complete, 0.0, 1.0) * 100.0);
  if (now > p->second) {
    p->first->Add(now - p->second);
    p->second = now;
  }
  return TRUE;
}

// Warps bands `src_bands` of src into bands 1.. of dst (with dst_alpha, 0 = none).
void Warp(const std::string& path, GDALDataset& src, GDALDataset& dst,
          const std::vector<int>& src_bands, int src_alpha, int dst_alpha,
          const std::vector<double>& src_nodata, GDALResampleAlg alg, bool init_nodata,
          gdal::ErrorScope& errors, const std::string& label, bool quiet) {
  Progress progress(label, 100, quiet, "%");
  std::pair<Progress*, size_t> state{&progress, 0};
  GDALWarpOptions* wo = GDALCreateWarpOptions();
  wo->hSrcDS = GDALDataset::ToHandle(&src);
  wo->hDstDS = GDALDataset::ToHandle(&dst);
  wo->nBandCount = static_cast<int>(src_bands.size());
  wo->panSrcBands = static_cast<int*>(CPLMalloc(sizeof(int) * src_bands.size()));
  wo->panDstBands = static_cast<int*>(CPLMalloc(sizeof(int) * src_bands.size()));
  for (size_t k = 0; k < src_bands.size(); ++k) {
    wo->panSrcBands[k] = src_bands[k];
    wo->panDstBands[k] = static_cast<int>(k) + 1;
  }
  wo->nSrcAlphaBand = src_alpha;
  wo->nDstAlphaBand = dst_alpha;
  wo->eResampleAlg = alg;
  if (!src_nodata.empty()) {
    wo->padfSrcNoDataReal = static_cast<double*>(CPLMalloc(sizeof(double) * src_bands.size()));
    wo->padfDstNoDataReal = static_cast<double*>(CPLMalloc(sizeof(double) * src_bands.size()));
    for (size_t k = 0; k < src_bands.size(); ++k) {
      wo->padfSrcNoDataReal[k] = src_nodata[k];
      wo->padfDstNoDataReal[k] = src_nodata[k];
    }
  }
  wo->papszWarpOptions =
      CSLSetNameValue(wo->papszWarpOptions, "INIT_DEST", init_nodata ? "NO_DATA" : "0");
  wo->pTransformerArg = GDALCreateGenImgProjTransformer2(wo->hSrcDS, wo->hDstDS, nullptr);
  if (!wo->pTransformerArg) {
    GDALDestroyWarpOptions(wo);
    ThrowInput(path,
               "cannot transform between the orthophoto's and the DEM's CRS" + errors.Suffix());
  }
  wo->pfnTransformer = GDALGenImgProjTransform;
  wo->pfnProgress = WarpProgress;
  wo->pProgressArg = &state;
  GDALWarpOperation op;
  CPLErr err = op.Initialize(wo);
  if (err == CE_None) err = op.ChunkAndWarpImage(0, 0, dst.GetRasterXSize(), dst.GetRasterYSize());
  GDALDestroyGenImgProjTransformer(wo->pTransformerArg);
  GDALDestroyWarpOptions(wo);
  if (err != CE_None)
    ThrowInput(path, "GDAL cannot warp the orthophoto onto the DEM" + errors.Suffix());
  progress.Finish();
}

std::vector<double> SourceNodata(GDALDataset& ds, int bands) {
  int has = 0;
  const double v = ds.GetRasterBand(1)->GetNoDataValue(&has);
  if (!has) return {};
  return std::vector<double>(static_cast<size_t>(bands), v);
}

// The orthophoto's pixel size expressed in the DEM's CRS (from GDAL's suggested warp output).
double OrthoPixelInDemCrs(const std::string& path, GDALDataset& src, const std::string& dem_wkt,
                          gdal::ErrorScope& errors) {
  void* t =
      GDALCreateGenImgProjTransformer(GDALDataset::ToHandle(&src), nullptr, nullptr,
                                      dem_wkt.empty() ? nullptr : dem_wkt.c_str(), FALSE, 0, 1);
  if (!t)
    ThrowInput(path,
               "cannot transform between the orthophoto's and the DEM's CRS" + errors.Suffix());
  double gt[6];
  int w = 0, h = 0;
  const CPLErr e =
      GDALSuggestedWarpOutput(GDALDataset::ToHandle(&src), GDALGenImgProjTransform, t, gt, &w, &h);
  GDALDestroyGenImgProjTransformer(t);
  if (e != CE_None)
    ThrowInput(path, "cannot relate the orthophoto's grid to the DEM's CRS" + errors.Suffix());
  return std::abs(gt[1]);
}

// The enhanced orthophoto is written at the orthophoto's own resolution: its float grey, the
// image and the result, checked against the memory budget from the header alone (docs/cli.md,
// "Limits"), before any warp reads the pixels.
void CheckOrthoBudget(const std::string& path, GDALDataset& ds) {
  const double w = ds.GetRasterXSize(), h = ds.GetRasterYSize(), nb = ds.GetRasterCount();
  const double bytes = w * h * (4.0 + 2.0 * nb);
  if (bytes > double(MemoryBudgetBytes())) {
    ThrowInput(path, "the orthophoto is " + std::to_string(ds.GetRasterXSize()) + " x " +
                         std::to_string(ds.GetRasterYSize()) +
                         " pixels; enhancing it at that resolution needs " + FormatBytes(bytes) +
                         ", above " + MemoryBudgetText() +
                         " (resample it first, e.g. gdalwarp -tr)");
  }
}

}  // namespace

void OrthoOptions::Check() const {
  if (max_texture_side < 16 || max_texture_side > 32768) {
    throw FieldError("max_texture_side", std::to_string(max_texture_side),
                     "expected 16 to 32768 texels");
  }
}

DrapedTexture DrapeOrthophoto(const std::string& path, const DemGrid& grid,
                              const OrthoOptions& options) {
  options.Check();
  gdal::ErrorScope errors;
  Ortho o = OpenOrtho(path, errors);
  CheckCrs(path, o, grid);
  CheckOrthoBudget(path, *o.ds);
  DrapedTexture d;
  d.ortho_width = o.ds->GetRasterXSize();
  d.ortho_height = o.ds->GetRasterYSize();
  d.ortho_bands = o.ds->GetRasterCount();
  d.ortho_crs_name = CrsName(o.wkt);
  d.reprojected = !SameCrs(o.wkt, grid.crs_wkt);
  const auto& g = grid.geotransform;
  const double ext_x = std::abs(g[1]) * grid.width, ext_y = std::abs(g[5]) * grid.height;
  const double px = OrthoPixelInDemCrs(path, *o.ds, grid.crs_wkt, errors);
  const auto side = [&](double extent) {
    const double n = std::ceil(extent / std::max(px, 1e-12));
    return static_cast<int>(std::clamp(n, 16.0, static_cast<double>(options.max_texture_side)));
  };
  const int tw = side(ext_x), th = side(ext_y);
  const std::array<double, 6> tgt = {g[0], g[1] * grid.width / tw, 0.0, g[3],
                                     0.0,  g[5] * grid.height / th};
  GDALDatasetUniquePtr dst = MemDataset(tw, th, 4, GDT_Byte, tgt, grid.crs_wkt);
  std::vector<int> bands = o.bands == 3 ? std::vector<int>{1, 2, 3} : std::vector<int>{1};
  Warp(path, *o.ds, *dst, bands, o.alpha_band, 4, SourceNodata(*o.ds, o.bands), GRA_Bilinear, false,
       errors, "terrainfo: draping the orthophoto", options.quiet);
  d.image.width = tw;
  d.image.height = th;
  d.image.channels = 4;
  d.image.pixels.assign(d.image.NumPixels() * 4, 0);
  for (int b = 1; b <= 4; ++b) {
    const int from = o.bands == 1 && b <= 3 ? 1 : b;  // grey: replicate into R, G, B
    if (dst->GetRasterBand(from)->RasterIO(GF_Read, 0, 0, tw, th, d.image.pixels.data() + (b - 1),
                                           tw, th, GDT_Byte, 4, static_cast<GSpacing>(tw) * 4,
                                           nullptr) != CE_None) {
      throw Error(path + ": cannot read the warped orthophoto" + errors.Suffix());
    }
  }
  uint64_t with_data = 0;
  for (size_t k = 0; k < d.image.NumPixels(); ++k) with_data += d.image.pixels[4 * k + 3] > 0;
  d.coverage = static_cast<double>(with_data) / static_cast<double>(d.image.NumPixels());
  if (with_data == 0) {
    ThrowInput(path, "does not overlap the DEM (no orthophoto pixel falls on the DEM's extent" +
                         std::string(d.reprojected ? ", after reprojection to the DEM's CRS" : "") +
                         ")");
  }
  return d;
}

void FillWithoutData(Image8& image) {
  constexpr unsigned kGrey = 128;
  for (size_t k = 0; k < image.NumPixels(); ++k) {
    uint8_t* p = image.pixels.data() + 4 * k;
    const unsigned a = p[3];
    if (a == 255) continue;
    for (int c = 0; c < 3; ++c) {
      p[c] = static_cast<uint8_t>((p[c] * a + kGrey * (255 - a) + 127) / 255);
    }
    p[3] = 255;
  }
}

void DemUvs(const DemGrid& grid, size_t triangles, std::vector<std::array<float, 2>>& uvs,
            std::vector<std::array<uint32_t, 3>>& triangle_uvs) {
  const uint32_t W = static_cast<uint32_t>(grid.width), H = static_cast<uint32_t>(grid.height);
  uvs.resize(static_cast<size_t>(W + 1) * (H + 1));
  for (uint32_t r = 0; r <= H; ++r) {
    for (uint32_t c = 0; c <= W; ++c) {
      uvs[r * (W + 1) + c] = {static_cast<float>(double(c) / W),
                              static_cast<float>(1.0 - double(r) / H)};
    }
  }
  triangle_uvs.assign(triangles, {0, 0, 0});
  for (uint32_t r = 0; r < H; ++r) {
    for (uint32_t c = 0; c < W; ++c) {
      const uint32_t t = grid.first_triangle[static_cast<size_t>(r) * W + c];
      if (t == DemGrid::kNoCell || t + 1 >= triangles) continue;
      const uint32_t nw = r * (W + 1) + c, ne = nw + 1, sw = nw + W + 1, se = sw + 1;
      triangle_uvs[t] = {nw, sw, se};
      triangle_uvs[t + 1] = {nw, se, ne};
    }
  }
}

EnhancedOrtho WriteEnhancedOrthophoto(
    const std::string& ortho_path, const DemGrid& grid, const std::vector<double>& grey,
    bool smooth, const std::function<void(Image8&, const std::vector<float>&)>& blend,
    const std::string& out_path, bool quiet) {
  gdal::ErrorScope errors;
  Ortho o = OpenOrtho(ortho_path, errors);
  CheckCrs(ortho_path, o, grid);
  CheckOrthoBudget(ortho_path, *o.ds);
  const int gw = grid.width + (smooth ? 1 : 0), gh = grid.height + (smooth ? 1 : 0);
  if (grey.size() != static_cast<size_t>(gw) * static_cast<size_t>(gh))
    throw Error("WriteEnhancedOrthophoto: grey size");
  std::array<double, 6> ggt = grid.geotransform;
  if (smooth) ggt[0] -= 0.5 * ggt[1], ggt[3] -= 0.5 * ggt[5];  // corners as pixel centres
  GDALDatasetUniquePtr src = MemDataset(gw, gh, 1, GDT_Float32, ggt, grid.crs_wkt);
  std::vector<float> values(grey.size());
  for (size_t k = 0; k < grey.size(); ++k)
    values[k] = std::isfinite(grey[k]) ? static_cast<float>(grey[k]) : float(kNoData);
  GDALRasterBand* sb = src->GetRasterBand(1);
  sb->SetNoDataValue(kNoData);
  if (sb->RasterIO(GF_Write, 0, 0, gw, gh, values.data(), gw, gh, GDT_Float32, 0, 0, nullptr) !=
      CE_None) {
    throw Error("cannot fill the grey raster" + errors.Suffix());
  }
  const int ow = o.ds->GetRasterXSize(), oh = o.ds->GetRasterYSize(), nb = o.ds->GetRasterCount();
  GDALDatasetUniquePtr dst = MemDataset(ow, oh, 1, GDT_Float32, o.gt, o.wkt);
  dst->GetRasterBand(1)->SetNoDataValue(kNoData);
  Warp(ortho_path, *src, *dst, {1}, 0, 0, {kNoData}, smooth ? GRA_Bilinear : GRA_NearestNeighbour,
       true, errors, "terrainfo: the grey on the orthophoto's grid", quiet);
  std::vector<float> g(static_cast<size_t>(ow) * static_cast<size_t>(oh));
  if (dst->GetRasterBand(1)->RasterIO(GF_Read, 0, 0, ow, oh, g.data(), ow, oh, GDT_Float32, 0, 0,
                                      nullptr) != CE_None) {
    throw Error("cannot read the warped grey raster" + errors.Suffix());
  }
  Image8 image;
  image.width = ow, image.height = oh, image.channels = nb;
  image.pixels.resize(image.NumPixels() * static_cast<size_t>(nb));
  if (o.ds->RasterIO(GF_Read, 0, 0, ow, oh, image.pixels.data(), ow, oh, GDT_Byte, nb, nullptr, nb,
                     static_cast<GSpacing>(ow) * nb, 1, nullptr) != CE_None) {
    ThrowInput(ortho_path,
               "cannot read the orthophoto's pixels (corrupt or truncated?)" + errors.Suffix());
  }
  EnhancedOrtho r;
  r.pixels = image.NumPixels();
  int has_nodata = 0;
  const double nodata = o.ds->GetRasterBand(1)->GetNoDataValue(&has_nodata);
  for (size_t k = 0; k < g.size(); ++k) {
    const uint8_t* p = image.pixels.data() + k * static_cast<size_t>(nb);
    const bool no_pixel = (o.alpha_band && p[nb - 1] == 0) || (has_nodata && p[0] == nodata);
    if (g[k] == float(kNoData) || no_pixel) g[k] = std::numeric_limits<float>::quiet_NaN();
    if (std::isnan(g[k])) ++r.outside_pixels;
  }
  r.enhanced_pixels = r.pixels - r.outside_pixels;
  blend(image, g);
  // A MEM copy with the orthophoto's georeferencing, nodata and colour interpretations, then the
  // COG driver (tiles, DEFLATE, overviews; terrain/cog.h).
  GDALDatasetUniquePtr out;
  try {
    out = MemRaster(ow, oh, nb, GDT_Byte, o.gt.data(), o.wkt, errors);
  } catch (const Error& e) {
    throw IoError(out_path + ": " + e.what());
  }
  for (int b = 1; b <= nb; ++b) {
    GDALRasterBand* src_band = o.ds->GetRasterBand(b);
    GDALRasterBand* band = out->GetRasterBand(b);
    int has = 0;
    const double v = src_band->GetNoDataValue(&has);
    if (has) band->SetNoDataValue(v);
    band->SetColorInterpretation(src_band->GetColorInterpretation());
  }
  if (nb == 2 || nb == 4) out->GetRasterBand(nb)->SetColorInterpretation(GCI_AlphaBand);
  if (out->RasterIO(GF_Write, 0, 0, ow, oh, image.pixels.data(), ow, oh, GDT_Byte, nb, nullptr, nb,
                    static_cast<GSpacing>(ow) * nb, 1, nullptr) != CE_None) {
    throw IoError(out_path + ": cannot fill the enhanced orthophoto" + errors.Suffix());
  }
  std::vector<uint8_t>().swap(image.pixels);  // the MEM copy holds them now
  WriteCog(*out, out_path, errors);
  return r;
}

}  // namespace terrainfo
