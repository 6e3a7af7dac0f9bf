// WriteVtp read back with VTK's own XML reader: geometry, cell and point arrays, frame.
#include <gtest/gtest.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkIdList.h>
#include <vtkPLYReader.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkStringArray.h>
#include <vtkXMLPolyDataReader.h>

#include <cmath>

#include "src/core/error.h"
#include "terrain/export.h"
#include "tests/test_util.h"

namespace terrainfo {
namespace {

// VTK's own PLY reader (ParaView's) takes our PLY with its scalar_* and quality properties: the
// geometry reads back exactly. Debian's VTK 9.1 reader keeps only the standard properties
// (colours, normals, texture coordinates), so ParaView users read the fields from the .vtp.
TEST(WritePly, VtkPlyReaderReadsTheGeometry) {
  test::TempDir dir;
  Mesh mesh = test::SyntheticTerrain(3, 2);
  std::vector<double> face(mesh.NumTriangles(), 0.5), vert(mesh.NumVertices(), 0.25);
  const std::string path = dir.File("m.ply");
  WritePly(path, mesh, {{"i1", face}, {"i2", face}}, {{"i1", vert}, {"i2", vert}}, "i2");
  auto reader = vtkSmartPointer<vtkPLYReader>::New();
  reader->SetFileName(path.c_str());
  reader->Update();
  vtkPolyData* poly = reader->GetOutput();
  ASSERT_EQ(poly->GetNumberOfPoints(), static_cast<vtkIdType>(mesh.NumVertices()));
  ASSERT_EQ(poly->GetNumberOfCells(), static_cast<vtkIdType>(mesh.NumTriangles()));
  for (size_t k = 0; k < mesh.NumVertices(); ++k) {
    double p[3];
    poly->GetPoint(static_cast<vtkIdType>(k), p);
    EXPECT_FLOAT_EQ(static_cast<float>(p[0]), mesh.vertices[k].x);
    EXPECT_FLOAT_EQ(static_cast<float>(p[1]), mesh.vertices[k].y);
    EXPECT_FLOAT_EQ(static_cast<float>(p[2]), mesh.vertices[k].z);
  }
  auto ids = vtkSmartPointer<vtkIdList>::New();
  poly->GetCellPoints(7, ids);
  ASSERT_EQ(ids->GetNumberOfIds(), 3);
  for (int k = 0; k < 3; ++k)
    EXPECT_EQ(ids->GetId(k), static_cast<vtkIdType>(mesh.triangles[7][k]));
}

TEST(WriteVtp, ReadsBackWithCellPointAndFieldData) {
  test::TempDir dir;
  Mesh mesh = test::SyntheticTerrain(3, 2);
  mesh.frame.origin = {512345.5, 5123456.25, 100};
  mesh.frame.crs_name = "EPSG:32633";
  std::vector<double> face(mesh.NumTriangles()), vert(mesh.NumVertices());
  for (size_t t = 0; t < face.size(); ++t) face[t] = t == 4 ? NAN : 0.25 * t;
  for (size_t v = 0; v < vert.size(); ++v) vert[v] = -1.0 * v;
  const std::string path = dir.File("m.vtp");
  WriteVtp(path, mesh, {{"i1", face}}, {{"i1", vert}});

  auto reader = vtkSmartPointer<vtkXMLPolyDataReader>::New();
  reader->SetFileName(path.c_str());
  reader->Update();
  vtkPolyData* poly = reader->GetOutput();
  ASSERT_EQ(poly->GetNumberOfPoints(), static_cast<vtkIdType>(mesh.NumVertices()));
  ASSERT_EQ(poly->GetNumberOfCells(), static_cast<vtkIdType>(mesh.NumTriangles()));
  auto ids = vtkSmartPointer<vtkIdList>::New();
  poly->GetCellPoints(5, ids);
  ASSERT_EQ(ids->GetNumberOfIds(), 3);
  for (int k = 0; k < 3; ++k)
    EXPECT_EQ(ids->GetId(k), static_cast<vtkIdType>(mesh.triangles[5][k]));
  double p[3];
  poly->GetPoint(7, p);
  EXPECT_FLOAT_EQ(static_cast<float>(p[0]), mesh.vertices[7].x);
  EXPECT_FLOAT_EQ(static_cast<float>(p[2]), mesh.vertices[7].z);
  vtkDataArray* cell = poly->GetCellData()->GetArray("i1");
  vtkDataArray* point = poly->GetPointData()->GetArray("i1");
  ASSERT_NE(cell, nullptr);
  ASSERT_NE(point, nullptr);
  EXPECT_DOUBLE_EQ(cell->GetTuple1(3), 0.75);
  EXPECT_TRUE(std::isnan(cell->GetTuple1(4)));
  EXPECT_DOUBLE_EQ(point->GetTuple1(6), -6.0);
  vtkDataArray* origin = poly->GetFieldData()->GetArray("origin");
  ASSERT_NE(origin, nullptr);
  EXPECT_DOUBLE_EQ(origin->GetComponent(0, 0), 512345.5);
  EXPECT_DOUBLE_EQ(origin->GetComponent(0, 1), 5123456.25);
  auto* crs = vtkStringArray::SafeDownCast(poly->GetFieldData()->GetAbstractArray("crs"));
  ASSERT_NE(crs, nullptr);
  EXPECT_EQ(crs->GetValue(0), "EPSG:32633");
}

TEST(WriteVtp, WrongFieldSizeThrowsAndUnwritablePathIsAnIoError) {
  test::TempDir dir;
  const Mesh mesh = test::SyntheticTerrain(2, 2);
  EXPECT_THROW(WriteVtp(dir.File("a.vtp"), mesh, {{"i1", {1.0}}}), Error);
  EXPECT_THROW(WriteVtp(dir.File("no/such/folder/m.vtp"), mesh, {}), IoError);
  EXPECT_TRUE(test::ListFiles(dir.path()).empty());
}

}  // namespace
}  // namespace terrainfo
