// Cloud-Optimized GeoTIFFs through GDAL's COG driver (terrain/cog.h).
#include "terrain/cog.h"

#include <cpl_string.h>
#include <cpl_vsi.h>

#include "src/core/error.h"

namespace terrainfo {

void WriteCog(GDALDataset& src, const std::string& path, gdal::ErrorScope& errors) {
  gdal::EnsureRegistered();
  GDALDriver* driver = GetGDALDriverManager()->GetDriverByName("COG");
  if (!driver) throw IoError(path + ": GDAL has no COG driver");
  CPLStringList options;
  options.SetNameValue("COMPRESS", "DEFLATE");
  options.SetNameValue("PREDICTOR", "YES");  // floating point for Float32, horizontal otherwise
  options.SetNameValue("BLOCKSIZE", "256");
  options.SetNameValue("OVERVIEWS", "AUTO");
  options.SetNameValue("RESAMPLING", "AVERAGE");
  options.SetNameValue("BIGTIFF", "IF_SAFER");
  options.SetNameValue("NUM_THREADS", "1");  // the caller's jobs already run in parallel
  GDALDatasetUniquePtr out(
      driver->CreateCopy(path.c_str(), &src, FALSE, options.List(), nullptr, nullptr));
  const bool created = out != nullptr;
  out.reset();  // flushes and closes; GDAL reports write failures through the handler
  if (!created || errors.HadFailure()) {
    VSIUnlink(path.c_str());  // never leave a half-written raster behind
    throw IoError(path + ": cannot write Cloud-Optimized GeoTIFF" + errors.Suffix());
  }
}

GDALDatasetUniquePtr MemRaster(int w, int h, int bands, GDALDataType type, const double* gt,
                               const std::string& crs_wkt, gdal::ErrorScope& errors) {
  gdal::EnsureRegistered();
  GDALDriver* mem = GetGDALDriverManager()->GetDriverByName("MEM");
  if (!mem) throw Error("GDAL has no MEM driver");
  GDALDatasetUniquePtr ds(mem->Create("", w, h, bands, type, nullptr));
  if (!ds) {
    throw Error("cannot allocate a " + std::to_string(w) + " x " + std::to_string(h) +
                " raster in memory" + errors.Suffix());
  }
  ds->SetGeoTransform(const_cast<double*>(gt));
  if (!crs_wkt.empty() && ds->SetProjection(crs_wkt.c_str()) != CE_None)
    throw Error("cannot set the CRS" + errors.Suffix());
  return ds;
}

}  // namespace terrainfo
