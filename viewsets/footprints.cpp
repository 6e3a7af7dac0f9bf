#include "viewsets/footprints.h"

#include <cpl_conv.h>
#include <cpl_error.h>
#include <cpl_vsi.h>
#include <gdal_priv.h>
#include <ogr_api.h>
#include <ogr_geometry.h>
#include <ogr_spatialref.h>
#include <ogrsf_frmts.h>

#include <algorithm>
#include <array>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>

#include "src/core/error.h"
#include "src/core/text.h"
#include "viewsets/georef.h"
#include "viewsets/load_views.h"

namespace terrainfo {

using json = nlohmann::json;

namespace {
constexpr int kFootprintSamples = 16;  // samples an image edge
}  // namespace

json GeoJsonCrs(const Frame& f) {
  if (f.local_enu || f.crs_name.rfind("EPSG:", 0) != 0) return nullptr;
  return {{"type", "name"},
          {"properties", {{"name", "urn:ogc:def:crs:EPSG::" + f.crs_name.substr(5)}}}};
}

json FeatureCollection(const std::string& name, const Frame& frame) {
  json fc = {{"type", "FeatureCollection"}, {"name", name}, {"features", json::array()}};
  if (const json crs = GeoJsonCrs(frame); !crs.is_null()) fc["crs"] = crs;
  return fc;
}

json FootprintGeometry(const Camera& c, const RayCaster& caster, const Frame& frame) {
  std::vector<Vec3d> ring;
  for (const Vec3d& p : Footprint(c, caster, kFootprintSamples))
    ring.push_back(MeshToGis(frame, p));
  if (ring.size() < 3) return nullptr;
  double area2 = 0;  // shoelace: positive = counter-clockwise, as RFC 7946 wants exteriors
  for (size_t k = 0; k < ring.size(); ++k) {
    const Vec3d &a = ring[k], &b = ring[(k + 1) % ring.size()];
    area2 += a.x * b.y - b.x * a.y;
  }
  if (area2 < 0) std::reverse(ring.begin(), ring.end());
  ring.push_back(ring.front());
  json coords = json::array();
  for (const Vec3d& p : ring) coords.push_back(json::array({p.x, p.y}));
  return {{"type", "Polygon"}, {"coordinates", json::array({coords})}};
}

json FootprintFeature(const Camera& c, const RayCaster& caster, const Frame& frame) {
  json feature = {{"type", "Feature"},
                  {"properties", {{"name", c.name}}},
                  {"geometry", FootprintGeometry(c, caster, frame)}};
  if (feature["geometry"].is_null())
    feature["properties"]["note"] = "no image ray meets the terrain";
  return feature;
}

// ---- GeoJSON and GeoPackage through OGR ------------------------------------------------------

namespace {

// GDAL's messages go to the thrown error, not to stderr, while alive.
class QuietGdal {
 public:
  QuietGdal() {
    static std::once_flag once;
    std::call_once(once, [] { GDALAllRegister(); });
    CPLPushErrorHandler(CPLQuietErrorHandler);
    CPLErrorReset();
  }
  ~QuietGdal() { CPLPopErrorHandler(); }
  QuietGdal(const QuietGdal&) = delete;
  QuietGdal& operator=(const QuietGdal&) = delete;
  static std::string Suffix() {
    const char* m = CPLGetLastErrorMsg();
    return m && *m ? std::string(" (GDAL: ") + m + ")" : std::string();
  }
};

[[noreturn]] void ThrowOgr(const std::string& path, const std::string& what) {
  throw IoError(path + ": " + what + QuietGdal::Suffix());
}

struct FieldSpec {
  std::string name;
  OGRFieldType type = OFTString;
  OGRFieldSubType subtype = OFSTNone;
};

// One field a property name, in the order they first appear; integers and reals together make a
// real field, any other mix a string field.
std::vector<FieldSpec> Fields(const json& features) {
  std::vector<FieldSpec> fields;
  std::map<std::string, size_t> index;
  for (const json& f : features) {
    if (!f.contains("properties") || !f["properties"].is_object()) continue;
    for (const auto& [key, v] : f["properties"].items()) {
      if (v.is_null()) continue;
      FieldSpec spec{key};
      if (v.is_boolean()) {
        spec.type = OFTInteger, spec.subtype = OFSTBoolean;
      } else if (v.is_number_integer()) {
        spec.type = OFTInteger64;
      } else if (v.is_number()) {
        spec.type = OFTReal;
      } else if (!v.is_string()) {
        spec.subtype = OFSTJSON;
      }
      const auto it = index.find(key);
      if (it == index.end()) {
        index[key] = fields.size();
        fields.push_back(spec);
        continue;
      }
      FieldSpec& have = fields[it->second];
      if (have.type == spec.type && have.subtype == spec.subtype) continue;
      const bool numbers = (have.type == OFTInteger64 || have.type == OFTReal) &&
                           (spec.type == OFTInteger64 || spec.type == OFTReal);
      have.type = numbers ? OFTReal : OFTString;
      have.subtype = OFSTNone;
    }
  }
  return fields;
}

struct OgrGeometryDeleter {
  void operator()(OGRGeometry* g) const { OGRGeometryFactory::destroyGeometry(g); }
};
using GeometryPtr = std::unique_ptr<OGRGeometry, OgrGeometryDeleter>;

std::vector<GeometryPtr> Geometries(const json& features, const std::string& path) {
  std::vector<GeometryPtr> out;
  for (const json& f : features) {
    if (!f.contains("geometry") || f["geometry"].is_null()) {
      out.emplace_back();
      continue;
    }
    OGRGeometryH g = OGR_G_CreateGeometryFromJson(f["geometry"].dump().c_str());
    if (!g) ThrowOgr(path, "cannot convert a feature's geometry");
    out.emplace_back(OGRGeometry::FromHandle(g));
  }
  return out;
}

// The layer's geometry type: the features' one type, or any (wkbUnknown) when they mix.
OGRwkbGeometryType LayerType(const std::vector<GeometryPtr>& geometries) {
  bool any = false;
  OGRwkbGeometryType type = wkbUnknown;
  for (const GeometryPtr& g : geometries) {
    if (!g) continue;
    if (!any) {
      type = g->getGeometryType(), any = true;
    } else if (g->getGeometryType() != type) {
      return wkbUnknown;
    }
  }
  return type;
}

void WriteLayer(const char* driver_name, const std::string& path, const std::string& layer_name,
                const OGRSpatialReference* srs, const std::vector<FieldSpec>& fields,
                const json& features, const std::vector<GeometryPtr>& geometries) {
  GDALDriver* driver = GetGDALDriverManager()->GetDriverByName(driver_name);
  if (!driver) ThrowOgr(path, std::string("GDAL has no ") + driver_name + " driver");
  VSIUnlink(path.c_str());
  // GeoPackage stamps gpkg_contents.last_change with the time; a fixed stamp keeps the file the
  // same from run to run (tests/app/same_outputs.sh compares outputs byte for byte).
  const std::string old_date = CPLGetThreadLocalConfigOption("OGR_CURRENT_DATE", "");
  CPLSetThreadLocalConfigOption("OGR_CURRENT_DATE", "2000-01-01T00:00:00.000Z");
  struct RestoreDate {
    std::string value;
    ~RestoreDate() {
      CPLSetThreadLocalConfigOption("OGR_CURRENT_DATE", value.empty() ? nullptr : value.c_str());
    }
  } restore{old_date};
  GDALDatasetUniquePtr ds(driver->Create(path.c_str(), 0, 0, 0, GDT_Unknown, nullptr));
  if (!ds) ThrowOgr(path, "cannot create");
  OGRLayer* layer = ds->CreateLayer(layer_name.c_str(), const_cast<OGRSpatialReference*>(srs),
                                    LayerType(geometries), nullptr);
  if (!layer) ThrowOgr(path, "cannot create layer " + layer_name);
  for (const FieldSpec& spec : fields) {
    OGRFieldDefn defn(spec.name.c_str(), spec.type);
    defn.SetSubType(spec.subtype);
    if (layer->CreateField(&defn) != OGRERR_NONE) ThrowOgr(path, "cannot add field " + spec.name);
  }
  const bool transaction = ds->StartTransaction() == OGRERR_NONE;
  for (size_t k = 0; k < features.size(); ++k) {
    OGRFeature feature(layer->GetLayerDefn());
    const json& props = features[k].value("properties", json::object());
    for (size_t i = 0; i < fields.size(); ++i) {
      const auto it = props.find(fields[i].name);
      if (it == props.end() || it->is_null()) continue;
      const int field = static_cast<int>(i);
      if (it->is_boolean()) {
        feature.SetField(field, it->get<bool>() ? 1 : 0);
      } else if (fields[i].type == OFTInteger64 && it->is_number_integer()) {
        feature.SetField(field, static_cast<GIntBig>(it->get<int64_t>()));
      } else if (fields[i].type == OFTReal && it->is_number()) {
        feature.SetField(field, it->get<double>());
      } else {
        feature.SetField(field,
                         it->is_string() ? it->get<std::string>().c_str() : it->dump().c_str());
      }
    }
    if (geometries[k]) feature.SetGeometry(geometries[k].get());
    if (layer->CreateFeature(&feature) != OGRERR_NONE) {
      ThrowOgr(path, "cannot write feature " + std::to_string(k + 1));
    }
  }
  if (transaction && ds->CommitTransaction() != OGRERR_NONE) ThrowOgr(path, "cannot commit");
  ds.reset();
  if (CPLGetLastErrorType() == CE_Failure || CPLGetLastErrorType() == CE_Fatal) {
    ThrowOgr(path, "cannot write");
  }
}

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  if (!in) throw IoError(path + ": cannot read back");
  return s.str();
}

// GDAL's GeoJSON writer names a CRS only by its EPSG code; other CRSs go in as WKT2 on one line,
// the "crs" name GDAL's reader (and so QGIS) accepts.
void AddWktCrs(const std::string& path, const OGRSpatialReference& srs) {
  std::string text = ReadAll(path);
  if (text.find("\n\"crs\":") != std::string::npos) return;
  char* wkt = nullptr;
  const char* options[] = {"FORMAT=WKT2_2019", "MULTILINE=NO", nullptr};
  if (srs.exportToWkt(&wkt, options) != OGRERR_NONE || !wkt) {
    CPLFree(wkt);
    ThrowOgr(path, "cannot express the CRS as WKT");
  }
  const std::string crs =
      "{\"type\": \"name\", \"properties\": {\"name\": " + json(std::string(wkt)).dump() + "}}";
  CPLFree(wkt);
  const size_t at = text.find("\n\"features\": [");
  if (at == std::string::npos) throw IoError(path + ": unexpected GeoJSON layout from GDAL");
  text.insert(at + 1, "\"crs\": " + crs + ",\n");
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  out.close();
  if (!out) throw IoError(path + ": cannot write");
}

}  // namespace

std::string GisCrsWkt(const Frame& frame) {
  if (!frame.local_enu) return frame.crs_wkt;
  OGRSpatialReference wgs84;
  wgs84.SetWellKnownGeogCS("WGS84");
  char* wkt = nullptr;
  wgs84.exportToWkt(&wkt);
  std::string s = wkt ? wkt : "";
  CPLFree(wkt);
  return s;
}

void WriteFeatureFiles(const json& fc, const Frame& frame, const std::string& geojson_path,
                       const std::string& gpkg_path) {
  QuietGdal quiet;
  const json& features = fc.at("features");
  std::unique_ptr<OGRSpatialReference> srs;
  const std::string wkt = GisCrsWkt(frame);
  if (!wkt.empty()) {
    srs = std::make_unique<OGRSpatialReference>();
    srs->SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);  // x east, y north, as written
    if (srs->importFromWkt(wkt.c_str()) != OGRERR_NONE) ThrowOgr(geojson_path, "CRS is not WKT");
  }
  const std::vector<FieldSpec> fields = Fields(features);
  const std::vector<GeometryPtr> geometries = Geometries(features, geojson_path);
  WriteLayer("GeoJSON", geojson_path, fc.value("name", "features"), srs.get(), fields, features,
             geometries);
  if (srs) {
    const char* authority = srs->GetAuthorityName(nullptr);
    if (!authority || !EQUAL(authority, "EPSG")) AddWktCrs(geojson_path, *srs);
  }
  WriteLayer("GPKG", gpkg_path, std::filesystem::path(gpkg_path).stem().string(), srs.get(), fields,
             features, geometries);
}

double FrustumDepth(const Camera& c, const RayCaster* caster, double fallback) {
  if (caster) {
    if (const auto hit = caster->Cast(c.center, c.RayDirection(c.cx, c.cy))) return hit->t;
  }
  return fallback;
}

std::string FrustaPly(const std::vector<Camera>& cams, const std::vector<double>& depth,
                      const Vec3d& origin, const std::string& frame_text) {
  std::string s =
      "ply\nformat ascii 1.0\ncomment terrainfo views: camera frusta (centre and "
      "the four image corners at the depth where the optical axis meets the terrain)\n";
  s += "comment frame " + frame_text + "\n";
  s += "element vertex " + std::to_string(5 * cams.size()) +
       "\nproperty double x\nproperty double y\nproperty double z\n";
  s += "element face " + std::to_string(6 * cams.size()) +
       "\nproperty list uchar int vertex_indices\n";
  s += "element edge " + std::to_string(8 * cams.size()) +
       "\nproperty int vertex1\nproperty int vertex2\nend_header\n";
  const auto point = [&](const Vec3d& p) {
    const Vec3d w = p + origin;
    s += FormatDouble(w.x) + " " + FormatDouble(w.y) + " " + FormatDouble(w.z) + "\n";
  };
  for (size_t i = 0; i < cams.size(); ++i) {
    const Camera& c = cams[i];
    point(c.center);
    const double w = c.width, h = c.height;
    for (const auto& uv : {std::array<double, 2>{0, 0}, {w, 0}, {w, h}, {0, h}}) {
      const Vec3d d = c.RayDirection(uv[0], uv[1]);
      const double along = d.Dot(c.Forward());  // corner at the same depth as the axis point
      point(c.center + d * (depth[i] / along));
    }
  }
  for (size_t i = 0; i < cams.size(); ++i) {  // the four sides, the image rectangle
    const size_t b = 5 * i;
    const size_t f[6][3] = {{b, b + 1, b + 2}, {b, b + 2, b + 3},     {b, b + 3, b + 4},
                            {b, b + 4, b + 1}, {b + 1, b + 3, b + 2}, {b + 1, b + 4, b + 3}};
    for (const auto& face : f) {
      s += "3 " + std::to_string(face[0]) + " " + std::to_string(face[1]) + " " +
           std::to_string(face[2]) + "\n";
    }
  }
  for (size_t i = 0; i < cams.size(); ++i) {
    const size_t b = 5 * i;
    const size_t e[8][2] = {{b, b + 1},     {b, b + 2},     {b, b + 3},     {b, b + 4},
                            {b + 1, b + 2}, {b + 2, b + 3}, {b + 3, b + 4}, {b + 4, b + 1}};
    for (const auto& edge : e) s += std::to_string(edge[0]) + " " + std::to_string(edge[1]) + "\n";
  }
  return s;
}

}  // namespace terrainfo
