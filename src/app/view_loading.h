#pragma once
// The views a job computes with: a generated set or camera poses read from a file, at the
// resolution the job asks for (docs/viewsets.md). Shared by channel, converge, views and render.
#include <string>
#include <vector>

#include "src/core/camera.h"
#include "src/core/mesh.h"
#include "viewsets/load_views.h"
#include "viewsets/viewsets.h"

namespace terrainfo::app {

constexpr int kDefaultGeneratedSide = 640;  // square side of generated views
constexpr int kDefaultPhotoSide = 1024;     // long side of photo views
constexpr long kMinResolution = 16, kMaxResolution = 16384;

// Which views and at what size. resolution_px: -1 = the default (640 generated, 1024 photos),
// 0 = each photo's own size ("full", photo sets only), else the side in pixels.
struct ViewLoadOptions {
  std::string views;  // sphere:N, hemisphere:N, cap:..., or [FORMAT:]FILE
  int resolution_px = -1;
  double distance_factor = 3.0;  // generated sets: camera distance in bounding-sphere radii
  std::string image_size;        // Bundler: WIDTHxHEIGHT when the images cannot be read
};

// resolution_px -1 replaced by the default for the kind of set.
int DefaultedResolution(const std::string& views, int resolution_px);
// The reader and generator options, checked (InputError naming the field).
ViewSourceOptions MakeViewSourceOptions(const ViewLoadOptions& o);
// The views in the mesh frame; photo cameras that cannot see the terrain are dropped, and the
// dropped cameras and the readers' notes become warnings.
ViewSet LoadJobViews(const ViewLoadOptions& o, const Mesh& mesh, const ViewSourceOptions& source);
// Warnings for a loaded set's notes and dropped cameras.
void WarnLoaded(const LoadedViews& v);
// The longest image side among the cameras (for "full").
int LongestSide(const std::vector<Camera>& cameras);

}  // namespace terrainfo::app
