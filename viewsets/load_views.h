#pragma once
// One entry point for `--views SPEC`: a generated set (sphere:N, hemisphere:N, cap:...) or a
// flight-path set read from a pose file, in the mesh frame, sized for rendering, with the cameras
// that cannot see the terrain reported by name and dropped (issue 5, "robust geometry").
#include <optional>
#include <string>
#include <vector>

#include "src/core/camera.h"
#include "src/core/mesh.h"
#include "viewsets/georef.h"
#include "viewsets/poses.h"
#include "viewsets/raycast.h"
#include "viewsets/viewsets.h"

namespace terrainfo {

struct ViewSourceOptions {
  ViewSetOptions generated;       // distance factor and square side of generated sets
  int photo_long_side_px = 1024;  // photo views: long side in pixels (16..16384); 0 = photo size
  PoseReadOptions read;           // Bundler image size, anchor long side
  CrsMapFactory crs;              // CRS transformations (GDAL), for poses in another CRS
  void Check() const;             // throws FieldError naming the wrong field
};

struct DroppedView {
  std::string name;
  std::string reason;  // e.g. "inside or below the terrain"
};

struct LoadedViews {
  ViewSet set;                       // cameras in the mesh frame, ready to render
  bool photos = false;               // read from a pose file (else generated)
  std::string format = "generated";  // or the pose format
  PoseFrame pose_frame;              // the pose file's frame (photos only)
  std::vector<DroppedView> dropped;  // in file order
  std::vector<std::string> notes;    // reader and georeferencing notes (print as warnings)
};

// Throws InputError for a bad spec or file, duplicate names, or when every camera is dropped.
LoadedViews LoadViews(const std::string& spec, const Mesh& mesh, const RayCaster& caster,
                      const ViewSourceOptions& options);

// The camera rendered at long side `long_side_px` with the photo's aspect ratio: width and height
// rounded, fx, cx scaled by W'/W and fy, cy by H'/H, so the image corners keep their rays.
// long_side_px = 0 keeps the photo's size.
Camera ScaleToLongSide(const Camera& cam, int long_side_px);

// Why a camera cannot see the terrain — "inside or below the terrain", "looks away from the
// terrain", "invalid camera (...)" — or nullopt when it can.
std::optional<std::string> ScreenCamera(const Camera& cam, const RayCaster& caster);

// The photo's footprint on the terrain: the image border (samples_per_edge points per edge,
// clockwise from the upper-left corner) cast onto the mesh. A border ray that misses (sky, beyond
// the terrain) is replaced by the last terrain point towards the image centre, so the polygon
// outlines the terrain the photo shows. Empty when fewer than 3 points hit.
std::vector<Vec3d> Footprint(const Camera& cam, const RayCaster& caster, int samples_per_edge = 16);

}  // namespace terrainfo
