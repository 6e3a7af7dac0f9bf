#pragma once
// Data-file writers of the channel job: CSV tables with 17 significant digits.
#include <string>
#include <vector>

#include "channel/channel.h"
#include "core/camera.h"
#include "core/mesh.h"

namespace terrainfo::cli {

// polygonal.csv: triangle,seen,p,i1,i2,i3,i1_tsallis,i2_tsallis (NaN for unseen triangles).
void WritePolygonalCsv(const std::string& path, const PolygonalMeasures& m);

// viewpoints.csv: view,name,x,y,z,p,vmi,i2,i3,vq1,vq2,vq3; camera centres in world coordinates
// (origin added back); NaN measures for views that saw nothing.
void WriteViewpointsCsv(const std::string& path, const std::vector<Camera>& cameras,
                        const Frame& frame, const ViewpointMeasures& v);

// Writes `text` to `path`, throwing IoError on failure.
void WriteTextFile(const std::string& path, const std::string& text);

}  // namespace terrainfo::cli
