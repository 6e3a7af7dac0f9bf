// VTK XML PolyData export (VTK's IOXML module only: no rendering modules, see the brief) for
// ParaView users: Debian's vtkPLYReader ignores custom PLY properties, VTP carries them.
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkStringArray.h>
#include <vtkErrorCode.h>
#include <vtkXMLPolyDataWriter.h>

#include <cstdio>

#include "src/core/error.h"
#include "terrain/export.h"

namespace terrainfo {

namespace {

vtkSmartPointer<vtkFloatArray> ToArray(const FaceField& field) {
  auto a = vtkSmartPointer<vtkFloatArray>::New();
  a->SetName(field.name.c_str());
  a->SetNumberOfValues(static_cast<vtkIdType>(field.values.size()));
  for (size_t k = 0; k < field.values.size(); ++k) {
    a->SetValue(static_cast<vtkIdType>(k), static_cast<float>(field.values[k]));
  }
  return a;
}

void AddFrame(vtkPolyData* poly, const Frame& frame) {
  auto origin = vtkSmartPointer<vtkDoubleArray>::New();
  origin->SetName("origin");
  origin->SetNumberOfComponents(3);
  origin->InsertNextTuple3(frame.origin.x, frame.origin.y, frame.origin.z);
  poly->GetFieldData()->AddArray(origin);
  auto crs = vtkSmartPointer<vtkStringArray>::New();
  crs->SetName("crs");
  crs->InsertNextValue(frame.crs_name.empty() ? "none" : frame.crs_name);
  crs->InsertNextValue(frame.crs_wkt);
  crs->InsertNextValue(frame.Describe());
  poly->GetFieldData()->AddArray(crs);
}

}  // namespace

void WriteVtp(const std::string& path, const Mesh& mesh, const std::vector<FaceField>& fields,
              const std::vector<FaceField>& vertex_fields) {
  for (const FaceField& f : fields) {
    if (f.values.size() != mesh.NumTriangles()) throw Error("WriteVtp: field " + f.name + " size");
  }
  for (const FaceField& f : vertex_fields) {
    if (f.values.size() != mesh.NumVertices()) throw Error("WriteVtp: field " + f.name + " size");
  }
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataTypeToFloat();
  points->SetNumberOfPoints(static_cast<vtkIdType>(mesh.NumVertices()));
  for (size_t k = 0; k < mesh.NumVertices(); ++k) {
    const Vec3f& v = mesh.vertices[k];
    points->SetPoint(static_cast<vtkIdType>(k), v.x, v.y, v.z);
  }
  auto cells = vtkSmartPointer<vtkCellArray>::New();
  // 32-bit offsets and connectivity (VTK's default is 64-bit): half the bytes, and every reader
  // takes either. Meshes beyond 2^31 vertices or indices keep 64 bits.
  if (3 * mesh.NumTriangles() < (size_t{1} << 31) && mesh.NumVertices() < (size_t{1} << 31)) {
    cells->Use32BitStorage();
  }
  cells->AllocateExact(static_cast<vtkIdType>(mesh.NumTriangles()),
                       static_cast<vtkIdType>(3 * mesh.NumTriangles()));
  for (const auto& t : mesh.triangles) {
    const vtkIdType ids[3] = {t[0], t[1], t[2]};
    cells->InsertNextCell(3, ids);
  }
  auto poly = vtkSmartPointer<vtkPolyData>::New();
  poly->SetPoints(points);
  poly->SetPolys(cells);
  for (const FaceField& f : fields) poly->GetCellData()->AddArray(ToArray(f));
  for (const FaceField& f : vertex_fields) poly->GetPointData()->AddArray(ToArray(f));
  AddFrame(poly, mesh.frame);
  auto writer = vtkSmartPointer<vtkXMLPolyDataWriter>::New();
  writer->SetFileName(path.c_str());
  writer->SetInputData(poly);
  writer->SetDataModeToAppended();
  // Raw (not base64) appended data, uncompressed: at 4M triangles zlib even at level 1 took
  // 3.0 s of the 3.1 s this file took (LZ4 saved only 5 % of the bytes on these float arrays),
  // and every VTK reader takes uncompressed data.
  writer->SetCompressorTypeToNone();
  writer->EncodeAppendedDataOff();
  // VTK reports failures on the console and through its error code: keep the console quiet and
  // turn the code into our one-line error.
  const int display = vtkObject::GetGlobalWarningDisplay();
  vtkObject::GlobalWarningDisplayOff();
  const int ok = writer->Write();
  vtkObject::SetGlobalWarningDisplay(display);
  if (ok != 1 || writer->GetErrorCode() != vtkErrorCode::NoError) {
    std::remove(path.c_str());
    throw IoError(path + ": cannot write VTK PolyData file (" +
                  vtkErrorCode::GetStringFromErrorCode(writer->GetErrorCode()) + ")");
  }
}

}  // namespace terrainfo
