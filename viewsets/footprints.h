#pragma once
// A view set drawn for GIS and 3-D viewers: the cameras' footprints on the terrain as GeoJSON
// and GeoPackage (polygons in the terrain's CRS, written through OGR) and their frusta as a PLY of
// thin faces and edges (docs/cli.md, terrainfo views and bestviews).
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "src/core/camera.h"
#include "src/core/mesh.h"
#include "viewsets/raycast.h"

namespace terrainfo {

// The "crs" member QGIS reads from a GeoJSON file: "EPSG:32617" -> the OGC URN
// urn:ogc:def:crs:EPSG::32617; null for a local ENU frame or a CRS without an EPSG name.
nlohmann::json GeoJsonCrs(const Frame& frame);

// An empty FeatureCollection called `name`, with the frame's "crs" when it has one.
nlohmann::json FeatureCollection(const std::string& name, const Frame& frame);

// The camera's footprint on the terrain (Footprint, viewsets/load_views.h, 16 samples an image
// edge) as a GeoJSON Polygon in GIS coordinates, counter-clockwise and closed; null when no image
// ray meets the terrain.
nlohmann::json FootprintGeometry(const Camera& camera, const RayCaster& caster, const Frame& frame);

// A Feature {"name": camera's name} with its FootprintGeometry; a null geometry carries the note
// "no image ray meets the terrain".
nlohmann::json FootprintFeature(const Camera& camera, const RayCaster& caster, const Frame& frame);

// The WKT of the CRS that MeshToGis coordinates are in: WGS 84 (longitude, latitude) for a local
// ENU frame, else the frame's CRS ("" when it has none).
std::string GisCrsWkt(const Frame& frame);

// Writes the FeatureCollection `fc` (as built by FeatureCollection and the features above:
// Point/Polygon geometries or null, flat properties) through GDAL/OGR, the same features twice:
// GeoJSON at `geojson_path` (layer named fc's "name") and GeoPackage at `gpkg_path` (layer named
// after the file), both in GisCrsWkt(frame). Property types follow the values (integer, real,
// string, boolean). The GeoJSON carries the CRS as GDAL writes it ("crs" name
// urn:ogc:def:crs:EPSG::CODE); a CRS without an EPSG code goes into that "crs" name as WKT2,
// which GDAL and QGIS read. Throws IoError on failure.
void WriteFeatureFiles(const nlohmann::json& fc, const Frame& frame,
                       const std::string& geojson_path, const std::string& gpkg_path);

// The depth at which a frustum is drawn: where the optical axis meets the terrain (caster may be
// null: no terrain), else `fallback`.
double FrustumDepth(const Camera& camera, const RayCaster* caster, double fallback);

// frusta.ply (ASCII): per camera its centre and the four image corners at depth[i] along the
// optical axis, in world coordinates (`origin` added back); six triangle faces (the four sides
// from the centre, the image rectangle as two triangles), so that mesh viewers (CloudCompare,
// ParaView, MeshLab) draw them, then the eight edges between the five points; `frame_text` goes
// into a comment.
std::string FrustaPly(const std::vector<Camera>& cameras, const std::vector<double>& depth,
                      const Vec3d& origin, const std::string& frame_text);

}  // namespace terrainfo
