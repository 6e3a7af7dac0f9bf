#include "src/app/keep_channel.h"

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "src/app/channel_job.h"
#include "src/channel/channel_file.h"

namespace terrainfo::app {

namespace {

using json = nlohmann::json;

json CameraJson(const Camera& c) {
  return {{"name", c.name},
          {"center", {c.center.x, c.center.y, c.center.z}},
          {"cam_from_world", c.cam_from_world},
          {"fx", c.fx},
          {"fy", c.fy},
          {"cx", c.cx},
          {"cy", c.cy},
          {"width", c.width},
          {"height", c.height}};
}

}  // namespace

std::string ChannelFileMetadata(const ChannelJobOptions& args, const JobInput& input,
                                const ViewSet& views, bool photos, const RasterOptions& raster) {
  namespace fs = std::filesystem;
  const Mesh& mesh = input.mesh();
  json in = {{"kind", input.dem ? "dem" : "mesh"},
             {"path", fs::absolute(input.path).lexically_normal().string()},
             {"repair", args.input.repair},
             {"allow_missing_textures", args.input.allow_missing_textures},
             {"allow_outside_textures", args.input.allow_outside_textures}};
  in.update(input.DemReadJson());
  json cams = json::array();
  for (const Camera& c : views.cameras) cams.push_back(CameraJson(c));
  const Frame& f = mesh.frame;
  json j = {
      {"format", "terrainfo channel"},
      {"terrainfo_version", TERRAINFO_VERSION},
      {"input", in},
      {"frame",
       {{"origin", {f.origin.x, f.origin.y, f.origin.z}},
        {"crs_name", f.crs_name},
        {"local_enu", f.local_enu},
        {"description", f.Describe()}}},
      {"views",
       {{"spec", views.spec},
        {"photos", photos},
        {"distance_factor", args.distance_factor},
        {"sphere_center", {views.sphere.center.x, views.sphere.center.y, views.sphere.center.z}},
        {"sphere_radius", views.sphere.radius}}},
      {"raster",
       {{"area", raster.area.Name()},
        {"cull", CullModeName(raster.cull)},
        {"near_m", raster.near_m},
        {"resolution", args.resolution_px}}},
      {"cameras", cams}};
  return j.dump(-1, ' ', false, json::error_handler_t::replace);
}

ChannelFileHeader ChannelFileHeaderOf(const Mesh& mesh, size_t num_views,
                                      const std::string& metadata_json) {
  ChannelFileHeader header;
  header.num_triangles = mesh.NumTriangles();
  header.num_views = num_views;
  header.mesh_fingerprint = MeshFingerprint(mesh);
  header.metadata_json = metadata_json;
  return header;
}

}  // namespace terrainfo::app
