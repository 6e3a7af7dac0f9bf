// VTK XML PolyData (.vtp) through VTK's own vtkXMLPolyDataReader (docs/terrain.md, "VTP").
//
// Read: points (any precision, kept in double), polys (fanned) and triangle strips (split with
// alternating winding, so every triangle keeps the strip's orientation); point data: texture
// coordinates (the active TCoords, or an array named TCoords / TextureCoordinates / Texture
// Coordinates with 2 or 3 components) and colours (active scalars, or an array named RGB / RGBA /
// Colors, of 3 or 4 components: unsigned char as is, floating point in [0, 1]). Field data
// "origin" (3 numbers) and "crs" (strings: name, WKT), as terrainfo writes them, restore the
// frame. Verts and lines are ignored.
#include <vtkCallbackCommand.h>
#include <vtkCellArray.h>
#include <vtkCommand.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkStringArray.h>
#include <vtkUnsignedCharArray.h>
#include <vtkXMLPolyDataReader.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "src/core/error.h"
#include "terrain/mesh_import_internal.h"

namespace terrainfo::mesh_import {

namespace {

namespace fs = std::filesystem;

// Collects the reader's error messages (one line each) instead of letting VTK print them; the
// console stays quiet for the readers' helper objects too while it lives.
class VtkErrors {
 public:
  explicit VtkErrors(vtkObject* source) : display_(vtkObject::GetGlobalWarningDisplay()) {
    vtkObject::GlobalWarningDisplayOff();
    callback_->SetClientData(this);
    callback_->SetCallback(&VtkErrors::OnError);
    source->AddObserver(vtkCommand::ErrorEvent, callback_);
  }
  ~VtkErrors() { vtkObject::SetGlobalWarningDisplay(display_); }
  VtkErrors(const VtkErrors&) = delete;
  VtkErrors& operator=(const VtkErrors&) = delete;
  const std::string& last() const { return last_; }

 private:
  static void OnError(vtkObject*, unsigned long, void* self, void* data) {
    if (!data) return;
    std::string m = static_cast<const char*>(data);
    for (char& ch : m) {
      if (ch == '\n' || ch == '\r') ch = ' ';
    }
    while (!m.empty() && m.back() == ' ') m.pop_back();
    static_cast<VtkErrors*>(self)->last_ = m;
  }
  int display_;
  vtkSmartPointer<vtkCallbackCommand> callback_ = vtkSmartPointer<vtkCallbackCommand>::New();
  std::string last_;
};

vtkDataArray* NamedArray(vtkPointData* pd, std::initializer_list<const char*> names, int min_c,
                         int max_c) {
  for (const char* n : names) {
    vtkDataArray* a = pd->GetArray(n);
    if (a && a->GetNumberOfComponents() >= min_c && a->GetNumberOfComponents() <= max_c) return a;
  }
  return nullptr;
}

vtkDataArray* ColorArray(vtkPointData* pd) {
  vtkDataArray* s = pd->GetScalars();
  if (s && vtkUnsignedCharArray::SafeDownCast(s) &&
      (s->GetNumberOfComponents() == 3 || s->GetNumberOfComponents() == 4)) {
    return s;
  }
  return NamedArray(pd, {"RGB", "RGBA", "Colors", "colors", "Colours"}, 3, 4);
}

uint8_t ColorByte(double v, bool bytes) {
  return static_cast<uint8_t>(
      std::lround(bytes ? std::clamp(v, 0.0, 255.0) : std::clamp(v, 0.0, 1.0) * 255.0));
}

void ReadFrame(vtkPolyData* poly, RawMesh& raw) {
  vtkFieldData* fd = poly->GetFieldData();
  if (!fd) return;
  if (vtkDataArray* o = fd->GetArray("origin");
      o && o->GetNumberOfTuples() == 1 && o->GetNumberOfComponents() == 3) {
    const Vec3d origin{o->GetComponent(0, 0), o->GetComponent(0, 1), o->GetComponent(0, 2)};
    for (Vec3d& p : raw.positions) p = p + origin;
  }
  if (auto* crs = vtkStringArray::SafeDownCast(fd->GetAbstractArray("crs"));
      crs && crs->GetNumberOfValues() >= 2) {
    const std::string name = crs->GetValue(0);
    if (name != "none") raw.crs_name = name;
    raw.crs_wkt = crs->GetValue(1);
  }
}

void ReadPointData(vtkPolyData* poly, RawMesh& raw) {
  vtkPointData* pd = poly->GetPointData();
  const vtkIdType n = poly->GetNumberOfPoints();
  vtkDataArray* tc = pd->GetTCoords();
  if (!tc || tc->GetNumberOfComponents() < 2) {
    tc = NamedArray(pd, {"TCoords", "TextureCoordinates", "Texture Coordinates", "tcoords"}, 2, 3);
  }
  if (tc) {
    raw.uvs.resize(static_cast<size_t>(n));
    for (vtkIdType i = 0; i < n; ++i) {
      raw.uvs[i] = {static_cast<float>(tc->GetComponent(i, 0)),
                    static_cast<float>(tc->GetComponent(i, 1))};
    }
  }
  if (vtkDataArray* c = ColorArray(pd)) {
    const bool bytes = vtkUnsignedCharArray::SafeDownCast(c) != nullptr;
    raw.colors.resize(static_cast<size_t>(n));
    for (vtkIdType i = 0; i < n; ++i) {
      raw.colors[i] = {ColorByte(c->GetComponent(i, 0), bytes),
                       ColorByte(c->GetComponent(i, 1), bytes),
                       ColorByte(c->GetComponent(i, 2), bytes)};
    }
  }
}

void ReadCells(vtkPolyData* poly, RawMesh& raw) {
  const bool uv = !raw.uvs.empty();
  std::vector<uint32_t> corners;
  vtkIdType cell = 0;
  auto ids = [&](vtkIdType npts, const vtkIdType* pts) { corners.assign(pts, pts + npts); };
  vtkCellArray* polys = poly->GetPolys();
  vtkIdType npts = 0;
  const vtkIdType* pts = nullptr;
  for (polys->InitTraversal(); polys->GetNextCell(npts, pts); ++cell) {
    ids(npts, pts);
    raw.AddPolygon(corners.data(), uv ? corners.data() : nullptr, corners.size(), kNone,
                   raw.path + ": polygon " + std::to_string(cell));
  }
  vtkCellArray* strips = poly->GetStrips();
  vtkIdType strip = 0;
  for (strips->InitTraversal(); strips->GetNextCell(npts, pts); ++strip) {
    if (npts < 3) {
      ThrowInput(raw.path, "triangle strip " + std::to_string(strip) + " has " +
                               std::to_string(npts) + " points; a strip needs at least 3");
    }
    ++raw.polygons;
    for (vtkIdType k = 0; k + 2 < npts; ++k) {
      // Odd triangles of a strip run the other way round: swap two corners to keep the winding.
      const uint32_t tri[3] = {static_cast<uint32_t>(pts[k % 2 ? k + 1 : k]),
                               static_cast<uint32_t>(pts[k % 2 ? k : k + 1]),
                               static_cast<uint32_t>(pts[k + 2])};
      raw.AddPolygon(tri, uv ? tri : nullptr, 3, kNone,
                     raw.path + ": triangle strip " + std::to_string(strip));
      --raw.polygons;  // AddPolygon counted each triangle; the strip is one polygon
    }
  }
}

}  // namespace

void ReadVtp(RawMesh& raw) {
  std::error_code ec;
  const fs::file_status st = fs::status(raw.path, ec);
  if (ec || !fs::exists(st)) ThrowInput(raw.path, "file not found");
  if (fs::is_directory(st)) ThrowInput(raw.path, "is a folder, expected a mesh file");
  // Compressed VTP expands several times; VTK holds it in its own arrays besides ours.
  CheckMemory(raw.path, 20.0 * static_cast<double>(fs::file_size(raw.path, ec)),
              "a file of " + std::to_string(fs::file_size(raw.path, ec)) + " bytes");
  auto reader = vtkSmartPointer<vtkXMLPolyDataReader>::New();
  VtkErrors errors(reader);
  if (!reader->CanReadFile(raw.path.c_str())) {
    ThrowInput(raw.path, "is not a VTK XML PolyData file (expected <VTKFile type=\"PolyData\">)");
  }
  reader->SetFileName(raw.path.c_str());
  reader->Update();
  vtkPolyData* poly = reader->GetOutput();
  if (reader->GetErrorCode() != 0 || !errors.last().empty() || !poly || !poly->GetPoints()) {
    ThrowInput(raw.path,
               "cannot be read as VTK XML PolyData (corrupt or truncated?)" +
                   (errors.last().empty() ? std::string() : " (VTK: " + errors.last() + ")"));
  }
  const vtkIdType n = poly->GetNumberOfPoints();
  raw.positions.resize(static_cast<size_t>(n));
  for (vtkIdType i = 0; i < n; ++i) {
    double p[3];
    poly->GetPoint(i, p);
    raw.positions[i] = {p[0], p[1], p[2]};
  }
  ReadPointData(poly, raw);
  ReadCells(poly, raw);
  for (const auto& t : raw.triangles) {
    for (const uint32_t v : t) {
      if (v >= raw.positions.size()) {
        ThrowInput(raw.path, "a cell refers to point " + std::to_string(v) + ", out of range (" +
                                 std::to_string(n) + " points)");
      }
    }
  }
  ReadFrame(poly, raw);
  raw.format_detail = "vtp";
}

}  // namespace terrainfo::mesh_import
