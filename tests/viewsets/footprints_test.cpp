// Footprints and frusta for GIS and 3-D viewers: the FeatureCollection written through OGR as
// GeoJSON and GeoPackage, read back by OGR with its CRS (an EPSG CRS, a WKT-only projected CRS,
// a local ENU frame's WGS 84), features and properties; frusta.ply read by VTK's PLY reader as
// polygons.
#include "viewsets/footprints.h"

#include <gdal_priv.h>
#include <gtest/gtest.h>
#include <ogr_spatialref.h>
#include <ogrsf_frmts.h>
#include <vtkCellArray.h>
#include <vtkNew.h>
#include <vtkPLYReader.h>
#include <vtkPolyData.h>

#include <chrono>
#include <filesystem>
#include <memory>
#include <thread>

#include "src/core/error.h"
#include "tests/test_util.h"

namespace terrainfo {
namespace {

using json = nlohmann::json;
using test::TempDir;

std::string Wkt(const OGRSpatialReference& srs) {
  char* wkt = nullptr;
  srs.exportToWkt(&wkt);
  std::string s(wkt);
  CPLFree(wkt);
  return s;
}

Frame EpsgFrame() {
  OGRSpatialReference srs;
  srs.importFromEPSG(32633);
  Frame f;
  f.crs_wkt = Wkt(srs);
  f.crs_name = "EPSG:32633";
  return f;
}

// A transverse Mercator on GRS 80 with no EPSG code (a local mine grid, say).
Frame WktOnlyFrame() {
  OGRSpatialReference srs;
  srs.importFromProj4(
      "+proj=tmerc +lat_0=0 +lon_0=12.5 +k=0.9996 +x_0=400000 +y_0=-5000000 +ellps=GRS80 "
      "+units=m +no_defs");
  srs.SetProjCS("local mine grid");
  Frame f;
  f.crs_wkt = Wkt(srs);
  f.crs_name = "local mine grid";
  return f;
}

// Three features as the views and bestviews jobs build them: a footprint polygon, a camera
// position (3-D point) and a view whose footprint misses the terrain (null geometry).
json Collection(const Frame& frame) {
  json fc = FeatureCollection("footprints", frame);
  const json ring =
      json::array({json::array({500000.0, 5200000.0}), json::array({500100.0, 5200000.0}),
                   json::array({500100.0, 5200050.5}), json::array({500000.0, 5200000.0})});
  fc["features"].push_back(
      {{"type", "Feature"},
       {"properties", {{"rank", 1}, {"name", "a.jpg"}, {"gain", 0.25}, {"coverage", 0.5}}},
       {"geometry", {{"type", "Polygon"}, {"coordinates", json::array({ring})}}}});
  fc["features"].push_back(
      {{"type", "Feature"},
       {"properties", {{"rank", 2}, {"name", "b.jpg"}, {"gain", 1}, {"kind", "position"}}},
       {"geometry", {{"type", "Point"}, {"coordinates", {500050.0, 5200020.0, 310.5}}}}});
  fc["features"].push_back({{"type", "Feature"},
                            {"properties",
                             {{"rank", 3},
                              {"name", "c.jpg"},
                              {"gain", 0.0},
                              {"note", "no image ray meets the terrain"}}},
                            {"geometry", nullptr}});
  return fc;
}

void ExpectReadsBack(const std::string& path, const std::string& crs_wkt) {
  GDALAllRegister();
  GDALDatasetUniquePtr ds(GDALDataset::Open(path.c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY));
  ASSERT_TRUE(ds) << path;
  ASSERT_EQ(ds->GetLayerCount(), 1) << path;
  OGRLayer* layer = ds->GetLayer(0);
  const OGRSpatialReference* srs = layer->GetSpatialRef();
  ASSERT_TRUE(srs) << path << ": no CRS";
  OGRSpatialReference want;
  ASSERT_EQ(want.importFromWkt(crs_wkt.c_str()), OGRERR_NONE);
  want.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  EXPECT_TRUE(srs->IsSame(&want)) << path << " reads back as " << Wkt(*srs);
  ASSERT_EQ(layer->GetFeatureCount(), 3) << path;
  OGRFeatureDefn* defn = layer->GetLayerDefn();
  ASSERT_GE(defn->GetFieldIndex("gain"), 0) << path;
  EXPECT_EQ(defn->GetFieldDefn(defn->GetFieldIndex("gain"))->GetType(), OFTReal) << path;
  EXPECT_EQ(defn->GetFieldDefn(defn->GetFieldIndex("name"))->GetType(), OFTString) << path;
  const OGRFieldType rank = defn->GetFieldDefn(defn->GetFieldIndex("rank"))->GetType();
  EXPECT_TRUE(rank == OFTInteger || rank == OFTInteger64) << path;
  layer->ResetReading();
  std::vector<std::unique_ptr<OGRFeature>> features;
  while (OGRFeature* f = layer->GetNextFeature()) features.emplace_back(f);
  ASSERT_EQ(features.size(), 3u);
  EXPECT_STREQ(features[0]->GetFieldAsString("name"), "a.jpg");
  EXPECT_EQ(features[0]->GetFieldAsInteger64("rank"), 1);
  EXPECT_DOUBLE_EQ(features[0]->GetFieldAsDouble("gain"), 0.25);
  EXPECT_DOUBLE_EQ(features[0]->GetFieldAsDouble("coverage"), 0.5);
  EXPECT_FALSE(features[0]->IsFieldSetAndNotNull(defn->GetFieldIndex("kind")));
  ASSERT_TRUE(features[0]->GetGeometryRef());
  EXPECT_EQ(wkbFlatten(features[0]->GetGeometryRef()->getGeometryType()), wkbPolygon);
  const OGRPolygon* poly = features[0]->GetGeometryRef()->toPolygon();
  EXPECT_EQ(poly->getExteriorRing()->getNumPoints(), 4);
  EXPECT_DOUBLE_EQ(poly->getExteriorRing()->getY(2), 5200050.5);
  EXPECT_STREQ(features[1]->GetFieldAsString("kind"), "position");
  EXPECT_DOUBLE_EQ(features[1]->GetFieldAsDouble("gain"), 1.0);
  ASSERT_TRUE(features[1]->GetGeometryRef());
  const OGRPoint* p = features[1]->GetGeometryRef()->toPoint();
  EXPECT_DOUBLE_EQ(p->getX(), 500050.0);
  EXPECT_DOUBLE_EQ(p->getZ(), 310.5);
  EXPECT_FALSE(features[2]->GetGeometryRef());
  EXPECT_STREQ(features[2]->GetFieldAsString("note"), "no image ray meets the terrain");
}

TEST(FeatureFiles, EpsgCrsGoesOutAsGdalNamesIt) {
  TempDir dir;
  const Frame frame = EpsgFrame();
  WriteFeatureFiles(Collection(frame), frame, dir.File("footprints.geojson"),
                    dir.File("footprints.gpkg"));
  ExpectReadsBack(dir.File("footprints.geojson"), frame.crs_wkt);
  ExpectReadsBack(dir.File("footprints.gpkg"), frame.crs_wkt);
  const json fc = json::parse(test::ReadFile(dir.File("footprints.geojson")));
  EXPECT_EQ(fc.at("crs").at("properties").at("name"), "urn:ogc:def:crs:EPSG::32633");
  EXPECT_EQ(fc.at("name"), "footprints");
  EXPECT_EQ(fc.at("features").size(), 3u);
  EXPECT_EQ(test::ListFiles(dir.path()),
            (std::vector<std::string>{"footprints.geojson", "footprints.gpkg"}));
}

TEST(FeatureFiles, TheSameFeaturesGiveTheSameBytes) {
  TempDir dir;
  const Frame frame = EpsgFrame();
  std::filesystem::create_directories(dir.path() / "a");
  std::filesystem::create_directories(dir.path() / "b");
  WriteFeatureFiles(Collection(frame), frame, dir.File("a/f.geojson"), dir.File("a/f.gpkg"));
  std::this_thread::sleep_for(std::chrono::milliseconds(20));  // past GeoPackage's time stamp
  WriteFeatureFiles(Collection(frame), frame, dir.File("b/f.geojson"), dir.File("b/f.gpkg"));
  EXPECT_EQ(test::ReadFile(dir.File("a/f.geojson")), test::ReadFile(dir.File("b/f.geojson")));
  const std::string a = test::ReadFile(dir.File("a/f.gpkg"));
  ASSERT_FALSE(a.empty());
  EXPECT_TRUE(a == test::ReadFile(dir.File("b/f.gpkg")));
}

TEST(FeatureFiles, WktOnlyCrsIsKeptInBothFiles) {
  TempDir dir;
  const Frame frame = WktOnlyFrame();
  EXPECT_TRUE(GeoJsonCrs(frame).is_null());  // no EPSG code to name
  WriteFeatureFiles(Collection(frame), frame, dir.File("candidates.geojson"),
                    dir.File("candidates.gpkg"));
  ExpectReadsBack(dir.File("candidates.geojson"), frame.crs_wkt);
  ExpectReadsBack(dir.File("candidates.gpkg"), frame.crs_wkt);
  const json fc = json::parse(test::ReadFile(dir.File("candidates.geojson")));
  const std::string name = fc.at("crs").at("properties").at("name");
  EXPECT_NE(name.find("local mine grid"), std::string::npos) << name;
}

TEST(FeatureFiles, LocalEnuFrameWritesWgs84LongitudeLatitude) {
  TempDir dir;
  Frame frame;
  frame.local_enu = true;
  frame.crs_wkt = WktOnlyFrame().crs_wkt;  // the input's CRS: not what MeshToGis writes
  OGRSpatialReference wgs84;
  wgs84.SetWellKnownGeogCS("WGS84");
  wgs84.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);  // x = longitude; IsSame checks it
  OGRSpatialReference gis(GisCrsWkt(frame).c_str());
  gis.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  EXPECT_TRUE(gis.IsSame(&wgs84));
  json fc = FeatureCollection("footprints", frame);
  fc["features"].push_back({{"type", "Feature"},
                            {"properties", {{"name", "a"}}},
                            {"geometry", {{"type", "Point"}, {"coordinates", {12.5, 47.25}}}}});
  WriteFeatureFiles(fc, frame, dir.File("f.geojson"), dir.File("f.gpkg"));
  for (const char* name : {"f.geojson", "f.gpkg"}) {
    GDALDatasetUniquePtr ds(GDALDataset::Open(dir.File(name).c_str(), GDAL_OF_VECTOR));
    ASSERT_TRUE(ds);
    OGRLayer* layer = ds->GetLayer(0);
    ASSERT_TRUE(layer->GetSpatialRef());
    EXPECT_TRUE(layer->GetSpatialRef()->IsSame(&wgs84)) << name;
    std::unique_ptr<OGRFeature> f(layer->GetNextFeature());
    ASSERT_TRUE(f && f->GetGeometryRef());
    EXPECT_DOUBLE_EQ(f->GetGeometryRef()->toPoint()->getX(), 12.5) << name;  // longitude first
  }
}

TEST(FeatureFiles, UnwritablePathThrowsIoErrorNamingIt) {
  TempDir dir;
  const Frame frame = EpsgFrame();
  const std::string path = dir.File("missing/footprints.geojson");
  try {
    WriteFeatureFiles(Collection(frame), frame, path, dir.File("missing/footprints.gpkg"));
    FAIL() << "no error";
  } catch (const IoError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(path + ": ", 0), 0u) << e.what();
  }
}

TEST(FrustaPly, MeshViewersSeeTrianglesAndTheEdges) {
  TempDir dir;
  std::vector<Camera> cams;
  cams.push_back(LookAtCamera("a", {0, 0, 100}, {0, 0, 0}, {0, 1, 0}, 40, 400, 300));
  cams.push_back(LookAtCamera("b", {50, 0, 80}, {0, 0, 0}, {0, 0, 1}, 30, 640, 480));
  const std::string text = FrustaPly(cams, {100, 94.3}, {500000, 5200000, 0}, "EPSG:32633");
  EXPECT_NE(text.find("element edge 16\n"), std::string::npos);
  test::WriteText(dir.path() / "frusta.ply", text);
  vtkNew<vtkPLYReader> reader;
  reader->SetFileName(dir.File("frusta.ply").c_str());
  reader->Update();
  vtkPolyData* poly = reader->GetOutput();
  ASSERT_EQ(poly->GetNumberOfPoints(), 10);
  ASSERT_EQ(poly->GetNumberOfPolys(), 12);  // six triangles a frustum
  double p[3];
  poly->GetPoint(0, p);  // camera a's centre, world coordinates
  EXPECT_NEAR(p[0], 500000.0, 1e-6);
  EXPECT_NEAR(p[2], 100.0, 1e-9);
  vtkCellArray* polys = poly->GetPolys();
  polys->InitTraversal();
  vtkIdType n = 0;
  const vtkIdType* ids = nullptr;
  size_t apex_faces = 0;
  while (polys->GetNextCell(n, ids)) {
    ASSERT_EQ(n, 3);
    for (vtkIdType k = 0; k < n; ++k) EXPECT_LT(ids[k], 10);
    apex_faces += (ids[0] == 0 || ids[0] == 5);
  }
  EXPECT_EQ(apex_faces, 8u);  // four sides a frustum from its centre
  // The image rectangle of camera a: its corners at depth 100 lie in the plane z = 0.
  for (vtkIdType k = 1; k <= 4; ++k) {
    poly->GetPoint(k, p);
    EXPECT_NEAR(p[2], 0.0, 1e-9);
  }
}

}  // namespace
}  // namespace terrainfo
