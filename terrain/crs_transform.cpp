#include "terrain/crs_transform.h"

#include <ogr_spatialref.h>

#include <memory>

#include "src/core/error.h"
#include "src/core/text.h"

namespace terrainfo {
namespace {

std::string Short(const std::string& crs) {
  return crs.size() > 50 ? crs.substr(0, 50) + "..." : crs;
}

std::shared_ptr<OGRSpatialReference> Srs(const std::string& crs) {
  auto srs = std::make_shared<OGRSpatialReference>();
  if (crs.empty() || srs->SetFromUserInput(crs.c_str()) != OGRERR_NONE) {
    ThrowInput("CRS '" + Short(crs) + "'",
               "unknown coordinate reference system; expected "
               "EPSG:n or WKT");
  }
  srs->SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  return srs;
}

}  // namespace

std::function<Vec3d(const Vec3d&)> MakeCrsTransform(const std::string& from,
                                                    const std::string& to) {
  const auto src = Srs(from), dst = Srs(to);
  std::shared_ptr<OGRCoordinateTransformation> ct(
      OGRCreateCoordinateTransformation(src.get(), dst.get()));
  if (!ct) {
    ThrowInput("CRS '" + Short(from) + "'", "no transformation to '" + Short(to) + "' is known");
  }
  return [ct, src, dst, from](const Vec3d& p) {
    double x = p.x, y = p.y, z = p.z;
    if (!ct->Transform(1, &x, &y, &z)) {
      ThrowInput("CRS '" + Short(from) + "'", "cannot transform the point " + FormatDouble(p.x) +
                                                  " " + FormatDouble(p.y) + " " +
                                                  FormatDouble(p.z));
    }
    return Vec3d{x, y, z};
  };
}

}  // namespace terrainfo
