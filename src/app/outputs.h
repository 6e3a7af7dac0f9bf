#pragma once
// Data files of the jobs: the channel's CSV tables (17 significant digits), cameras.json, and
// whole-file reads and writes.
#include <string>
#include <vector>

#include "src/channel/channel.h"
#include "src/core/camera.h"
#include "src/core/mesh.h"

namespace terrainfo::app {

// Appends `text` as one CSV field: as is, or quoted (RFC 4180) when it holds a comma, a quote or
// a line break.
void AppendCsvText(std::string& out, const std::string& text);

// polygonal.csv: triangle,seen,p,i1,i2,i3,i1_tsallis,i2_tsallis (empty fields for unseen
// triangles: CsvNumber, src/core/text.h).
void WritePolygonalCsv(const std::string& path, const PolygonalMeasures& m);

// viewpoints.csv: view,name,x,y,z,p,vmi,i2,i3,vq1,vq2,vq3; camera centres in world coordinates
// (origin added back); empty measure fields for views that saw nothing.
void WriteViewpointsCsv(const std::string& path, const std::vector<Camera>& cameras,
                        const Frame& frame, const ViewpointMeasures& v);

// polygonal.csv read back (as WritePolygonalCsv writes it; an empty field, or the "nan" of earlier
// versions, is NaN), for `expected_triangles` triangles. Throws InputError naming the file, the
// line and the field on any mismatch.
struct PolygonalTable {
  std::vector<uint8_t> seen;
  std::vector<double> p, i1, i2, i3, i1_tsallis, i2_tsallis;
};
PolygonalTable ReadPolygonalCsv(const std::string& path, size_t expected_triangles);

// cameras.json (docs/cli.md, `terrainfo views`): one JSON object per camera and line, {name,
// center (world, the origin added back), R (row-major world->camera), fx, fy, cx, cy, width,
// height, k1, k2, k3, p1, p2}.
void WriteCamerasJson(const std::string& path, const std::vector<Camera>& cameras,
                      const Vec3d& origin);

// Writes `text` to `path`, throwing IoError on failure.
void WriteTextFile(const std::string& path, const std::string& text);
// The whole file's bytes; IoError when it cannot be opened or read.
std::string ReadFileBytes(const std::string& path);

}  // namespace terrainfo::app
