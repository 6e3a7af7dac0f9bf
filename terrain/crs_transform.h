#pragma once
// CRS transformations with GDAL/PROJ for camera poses given in another CRS than the terrain's
// (viewsets/georef.h injects this as its CrsMapFactory).
#include <functional>
#include <string>

#include "src/core/geometry.h"

namespace terrainfo {

// The map from CRS `from` to CRS `to` ("EPSG:n", WKT, or anything OGR's SetFromUserInput takes),
// both in traditional GIS axis order (longitude/easting first). Throws InputError naming the CRS
// that is unknown or when no transformation exists; the map throws InputError for a point it
// cannot transform.
std::function<Vec3d(const Vec3d&)> MakeCrsTransform(const std::string& from, const std::string& to);

}  // namespace terrainfo
