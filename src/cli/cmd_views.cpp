// terrainfo views: a view set (generated or read from a pose file) exported for checking in GIS
// and 3-D viewers: cameras.json, frusta.ply, footprints.geojson (docs/cli.md). Also the view
// loading that channel shares (photo aspect ratios, dropped cameras reported by name).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <cerrno>
#include <cstdlib>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "cli/input.h"
#include "cli/outputs.h"
#include "core/error.h"
#include "core/output_dir.h"
#include "core/progress.h"
#include "core/text.h"
#include "terrain/crs_transform.h"
#include "viewsets/load_views.h"

namespace terrainfo::cli {

using json = nlohmann::json;

namespace {

constexpr int kDefaultGeneratedSide = 640;
constexpr long kMinResolution = 16, kMaxResolution = 16384;  // --resolution (docs/cli.md)
constexpr int kDefaultPhotoSide = 1024;
constexpr int kFootprintSamples = 16;

// --image-size WxH → (W, H); "" → (0, 0).
std::array<int, 2> ParseImageSize(const std::string& text) {
  if (text.empty()) return {0, 0};
  const size_t x = text.find_first_of("xX");
  const auto w = x == std::string::npos ? std::nullopt : ParseInt(text.substr(0, x));
  const auto h = x == std::string::npos ? std::nullopt : ParseInt(text.substr(x + 1));
  if (!w || !h || *w < 1 || *h < 1 || *w > (1 << 20) || *h > (1 << 20)) {
    ThrowInput("--image-size " + text, "expected WIDTHxHEIGHT in pixels, e.g. 6000x4000");
  }
  return {static_cast<int>(*w), static_cast<int>(*h)};
}

ViewSourceOptions SourceOptions(const std::string& views, int resolution_px, double distance,
                                const std::string& image_size) {
  ViewSourceOptions o;
  const bool photos = IsPoseSpec(views);
  o.generated.distance_factor = distance;
  if (!photos && resolution_px == 0) {
    ThrowInput("--resolution full",
               "applies to photo sets only; expected a side in pixels for " + views);
  }
  o.generated.resolution_px = resolution_px < 0 ? kDefaultGeneratedSide : resolution_px;
  o.photo_long_side_px = resolution_px < 0 ? kDefaultPhotoSide : resolution_px;
  if (photos) o.generated.resolution_px = kDefaultGeneratedSide;  // unused; keeps Check quiet
  const auto size = ParseImageSize(image_size);
  o.read.image_width_px = size[0];
  o.read.image_height_px = size[1];
  o.crs = [](const std::string& from, const std::string& to) { return MakeCrsTransform(from, to); };
  o.Check();
  return o;
}

void ReportLoaded(const LoadedViews& v) {
  for (const std::string& n : v.notes) Warn(n);
  for (const DroppedView& d : v.dropped) Warn("view '" + d.name + "' dropped: " + d.reason);
}

// ---- views command -------------------------------------------------------------------------

struct ViewsArgs {
  InputArgs input;
  std::string views;
  int resolution_px = -1;  // generated sets: square side (default 640); photos: their own size
  double distance_factor = 3.0;
  std::string image_size;
  bool quiet = false;
  std::string out;
};

json Vec(const Vec3d& v) { return json::array({v.x, v.y, v.z}); }

// Depth at which a frustum is drawn: where the optical axis meets the terrain, else a tenth of
// the extent of the set (camera centres and terrain).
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
  for (size_t i = 0; i < cams.size(); ++i) {
    const size_t b = 5 * i;
    const size_t e[8][2] = {{b, b + 1},     {b, b + 2},     {b, b + 3},     {b, b + 4},
                            {b + 1, b + 2}, {b + 2, b + 3}, {b + 3, b + 4}, {b + 4, b + 1}};
    for (const auto& edge : e) s += std::to_string(edge[0]) + " " + std::to_string(edge[1]) + "\n";
  }
  return s;
}

// "EPSG:32617" → the OGC URN QGIS reads from a GeoJSON "crs" member.
json GeoJsonCrs(const Frame& f) {
  if (f.local_enu || f.crs_name.rfind("EPSG:", 0) != 0) return nullptr;
  return {{"type", "name"},
          {"properties", {{"name", "urn:ogc:def:crs:EPSG::" + f.crs_name.substr(5)}}}};
}

json FootprintFeature(const Camera& c, const RayCaster& caster, const Frame& frame) {
  const std::vector<Vec3d> poly = Footprint(c, caster, kFootprintSamples);
  json feature = {{"type", "Feature"}, {"properties", {{"name", c.name}}}};
  if (poly.empty()) {
    feature["geometry"] = nullptr;
    feature["properties"]["note"] = "no image ray meets the terrain";
    return feature;
  }
  std::vector<Vec3d> ring;
  for (const Vec3d& p : poly) ring.push_back(MeshToGis(frame, p));
  double area2 = 0;  // shoelace: positive = counter-clockwise, as RFC 7946 wants exteriors
  for (size_t k = 0; k < ring.size(); ++k) {
    const Vec3d& a = ring[k];
    const Vec3d& b = ring[(k + 1) % ring.size()];
    area2 += a.x * b.y - b.x * a.y;
  }
  if (area2 < 0) std::reverse(ring.begin(), ring.end());
  ring.push_back(ring.front());
  json coords = json::array();
  for (const Vec3d& p : ring) coords.push_back(json::array({p.x, p.y}));
  feature["geometry"] = {{"type", "Polygon"}, {"coordinates", json::array({coords})}};
  return feature;
}

double Extent(const std::vector<Camera>& cams, const Mesh* mesh) {
  Vec3d lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  const auto grow = [&](const Vec3d& p) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  };
  for (const Camera& c : cams) grow(c.center);
  if (mesh) {
    for (const Vec3f& v : mesh->vertices) grow(v.ToDouble());
  }
  const double d = (hi - lo).Norm();
  return d > 0 ? d : 1.0;
}

int RunViews(const ViewsArgs& a) {
  GuardOutput(
      a.out,
      {{"--dem", a.input.dem}, {"--mesh", a.input.mesh}, {"--views", ViewSpecPath(a.views)}});
  const bool photos = IsPoseSpec(a.views);
  // Photos are exported at their own size; generated sets at --resolution.
  ViewSourceOptions options =
      SourceOptions(a.views, photos ? 0 : a.resolution_px, a.distance_factor, a.image_size);
  if (a.out.empty()) throw InputError("--out: an output folder is required");
  const bool has_terrain = !a.input.dem.empty() || !a.input.mesh.empty();
  std::optional<JobInput> input;
  std::unique_ptr<RayCaster> caster;
  LoadedViews loaded;
  Frame frame;
  if (has_terrain) {
    input = LoadInput(a.input);
    caster = std::make_unique<RayCaster>(input->mesh());
    loaded = LoadViews(a.views, input->mesh(), *caster, options);
    frame = input->mesh().frame;
  } else {
    // Without a terrain: the poses as read, in their own frame (nothing to screen against).
    const PoseSet poses = ReadPoses(a.views, options.read);
    loaded.photos = true;
    loaded.format = poses.format;
    loaded.pose_frame = poses.frame;
    loaded.notes = poses.notes;
    loaded.set.spec = a.views;
    loaded.set.cameras = poses.cameras;
  }
  ReportLoaded(loaded);
  const std::vector<Camera>& cams = loaded.set.cameras;
  const double fallback = 0.1 * Extent(cams, input ? &input->mesh() : nullptr);
  std::vector<double> depth;
  for (const Camera& c : cams) depth.push_back(FrustumDepth(c, caster.get(), fallback));

  const std::string frame_text =
      has_terrain ? frame.Describe() : "pose file frame: " + loaded.pose_frame.Describe();
  OutputDir out(a.out);
  WriteCamerasJson(out.File("cameras.json").string(), cams, frame.origin);
  WriteTextFile(out.File("frusta.ply").string(), FrustaPly(cams, depth, frame.origin, frame_text));
  std::vector<std::string> outputs = {"summary.json", "cameras.json", "frusta.ply"};
  if (caster) {
    json fc = {{"type", "FeatureCollection"}, {"name", "footprints"}};
    if (const json crs = GeoJsonCrs(frame); !crs.is_null()) fc["crs"] = crs;
    fc["features"] = json::array();
    Progress progress("footprints", cams.size(), a.quiet);
    for (const Camera& c : cams) {
      fc["features"].push_back(FootprintFeature(c, *caster, frame));
      progress.Add();
    }
    progress.Finish();
    WriteTextFile(out.File("footprints.geojson").string(), fc.dump() + "\n");
    outputs.push_back("footprints.geojson");
  }
  json dropped = json::array();
  for (const DroppedView& d : loaded.dropped)
    dropped.push_back({{"name", d.name}, {"reason", d.reason}});
  json summary = {{"terrainfo_version", TERRAINFO_VERSION},
                  {"command", "views"},
                  {"spec", a.views},
                  {"format", loaded.format},
                  {"pose_frame", loaded.photos ? loaded.pose_frame.Describe() : "generated"},
                  {"frame", frame_text},
                  {"origin", Vec(frame.origin)},
                  {"crs_name", has_terrain ? frame.crs_name : loaded.pose_frame.crs},
                  {"terrain", has_terrain ? input->path : ""},
                  {"views", cams.size()},
                  {"views_dropped", dropped},
                  {"notes", loaded.notes},
                  {"outputs", outputs}};
  WriteTextFile(out.File("summary.json").string(), summary.dump(2) + "\n");
  out.Commit();
  if (!a.quiet) {
    std::fprintf(stderr, "terrainfo views: %zu views (%s), %zu dropped, written to %s\n",
                 cams.size(), loaded.format.c_str(), loaded.dropped.size(), a.out.c_str());
  }
  return kExitOk;
}

}  // namespace

void AddResolutionOption(CLI::App& cmd, int& resolution_px, const std::string& what) {
  // "full" (the photos' own size, stored as 0) or a side from 16 to 32768 px; anything else, 0 and
  // negatives included, is a usage error naming the value.
  cmd.add_option("--resolution", resolution_px, what)
      ->transform(CLI::Validator(
          [](std::string& v) -> std::string {
            if (v == "full") {
              v = "0";
              return "";
            }
            char* end = nullptr;
            errno = 0;
            const long n = std::strtol(v.c_str(), &end, 10);
            if (v.empty() || *end != '\0' || errno != 0 || n < kMinResolution ||
                n > kMaxResolution) {
              return "expected a side in pixels from " + std::to_string(kMinResolution) + " to " +
                     std::to_string(kMaxResolution) + ", or full (got " + v + ")";
            }
            return "";
          },
          "PIXELS|full"));
}

ChannelArgs WithDefaultResolution(const ChannelArgs& given) {
  ChannelArgs a = given;
  if (a.resolution_px < 0) {
    a.resolution_px = IsPoseSpec(a.views) ? kDefaultPhotoSide : kDefaultGeneratedSide;
  }
  return a;
}

ViewSourceOptions MakeViewSourceOptions(const ChannelArgs& a) {
  return SourceOptions(a.views, a.resolution_px, a.distance_factor, a.image_size);
}

int LongestSide(const std::vector<Camera>& cameras) {
  int side = 0;
  for (const Camera& c : cameras) side = std::max({side, c.width, c.height});
  return side;
}

ViewSet LoadChannelViews(const ChannelArgs& a, const Mesh& mesh, const ViewSourceOptions& o) {
  // The ray caster (72 bytes per triangle, plus its tree) screens photo cameras only: a generated
  // set is built around the bounding sphere and needs none.
  if (!IsPoseSpec(a.views)) {
    o.Check();
    return MakeViewSet(a.views, mesh, o.generated);
  }
  const RayCaster caster(mesh);
  const LoadedViews loaded = LoadViews(a.views, mesh, caster, o);
  ReportLoaded(loaded);
  return loaded.set;
}

void AddViewsCommand(CLI::App& app, Action& action) {
  auto args = std::make_shared<ViewsArgs>();
  CLI::App* cmd = app.add_subcommand(
      "views",
      "Export a view set for checking: a generated set (sphere:N, hemisphere:N, cap:...) or\n"
      "camera poses read from a file (CSV, COLMAP text model, Metashape XML, Bundler .out,\n"
      "anchor text; FORMAT:FILE forces the format). Writes cameras.json (world coordinates,\n"
      "origin added back), frusta.ply (edges) and, with --dem or --mesh, footprints.geojson\n"
      "(the photos' outlines on the terrain, in its CRS) and drops the cameras that cannot see\n"
      "the terrain, by name (docs/cli.md, docs/viewsets.md).");
  cmd->add_option("--views", args->views,
                  "View set: sphere:N, hemisphere:N, cap:N:EL0:EL1:AZ0:AZ1, or a pose file "
                  "[FORMAT:]FILE with FORMAT csv, colmap, metashape, bundler or anchor")
      ->required();
  AddInputOptions(*cmd, args->input);
  AddResolutionOption(*cmd, args->resolution_px,
                      "Generated sets: square image side in pixels (default 640); photos are "
                      "exported at their own size");
  cmd->add_option("--distance", args->distance_factor,
                  "Generated sets: camera distance in bounding-sphere radii (> 1)")
      ->capture_default_str();
  cmd->add_option("--image-size", args->image_size,
                  "Bundler: photo size WIDTHxHEIGHT when the listed images cannot be read");
  cmd->add_option("--out", args->out, "Output folder (created; files written only on success)")
      ->required();
  cmd->add_flag("--quiet,-q", args->quiet,
                "No progress on stderr (warnings and errors still print)");
  cmd->callback([args, &action] {
    if (!IsPoseSpec(args->views) && args->input.dem.empty() && args->input.mesh.empty()) {
      throw CLI::RequiredError("--dem or --mesh (generated view set " + args->views + ")");
    }
    action = [args] { return RunViews(*args); };
  });
}

}  // namespace terrainfo::cli
