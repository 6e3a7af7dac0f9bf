#include "src/app/views.h"

#include <algorithm>
#include <memory>
#include <optional>
#include <vector>

#include "src/app/outputs.h"
#include "src/core/error.h"
#include "src/core/output_dir.h"
#include "src/core/progress.h"
#include "viewsets/footprints.h"
#include "viewsets/load_views.h"

namespace terrainfo::app {

using json = nlohmann::json;

namespace {

json Vec(const Vec3d& v) { return json::array({v.x, v.y, v.z}); }

// The diagonal of the box around the camera centres and the terrain (1 when it is a point).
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

bool HasTerrain(const InputOptions& input) { return !input.dem.empty() || !input.mesh.empty(); }

}  // namespace

ViewLoadOptions ViewsOptions::ViewLoad() const {
  // Photos are exported at their own size; generated sets at resolution_px.
  return {views, IsPoseSpec(views) ? 0 : resolution_px, distance_factor, image_size};
}

void ViewsOptions::Check() const {
  MakeViewSourceOptions(ViewLoad());
  if (out.empty()) throw FieldError("out", "", "an output folder is required");
  if (!IsPoseSpec(views) && !HasTerrain(input)) {
    throw InputError(OptionName("dem") + " or " + OptionName("mesh") +
                     ": required for the generated view set " + views);
  }
}

ViewsResult RunViews(const ViewsOptions& o, const JobProgress& progress) {
  GuardOutput(o.out, {{OptionName("dem"), o.input.dem},
                      {OptionName("mesh"), o.input.mesh},
                      {OptionName("views"), ViewSpecPath(o.views)}});
  o.Check();
  const ViewSourceOptions source = MakeViewSourceOptions(o.ViewLoad());
  const bool has_terrain = HasTerrain(o.input);
  std::optional<JobInput> input;
  std::unique_ptr<RayCaster> caster;
  LoadedViews loaded;
  Frame frame;
  if (has_terrain) {
    input = LoadInput(o.input);
    caster = std::make_unique<RayCaster>(input->mesh());
    loaded = LoadViews(o.views, input->mesh(), *caster, source);
    frame = input->mesh().frame;
  } else {
    // Without a terrain: the poses as read, in their own frame (nothing to screen against).
    const PoseSet poses = ReadPoses(o.views, source.read);
    loaded.photos = true;
    loaded.format = poses.format;
    loaded.pose_frame = poses.frame;
    loaded.notes = poses.notes;
    loaded.set.spec = o.views;
    loaded.set.cameras = poses.cameras;
  }
  WarnLoaded(loaded);
  const std::vector<Camera>& cams = loaded.set.cameras;
  const double fallback = 0.1 * Extent(cams, input ? &input->mesh() : nullptr);
  std::vector<double> depth;
  for (const Camera& c : cams) depth.push_back(FrustumDepth(c, caster.get(), fallback));

  const std::string frame_text =
      has_terrain ? frame.Describe() : "pose file frame: " + loaded.pose_frame.Describe();
  OutputDir out(o.out);
  WriteCamerasJson(out.File("cameras.json").string(), cams, frame.origin);
  WriteTextFile(out.File("frusta.ply").string(), FrustaPly(cams, depth, frame.origin, frame_text));
  if (caster) {
    json fc = FeatureCollection("footprints", frame);
    const auto counter = progress.Start("footprints", cams.size());
    for (const Camera& c : cams) {
      fc["features"].push_back(FootprintFeature(c, *caster, frame));
      counter->Add();
    }
    counter->Finish();
    const std::string geojson = out.File("footprints.geojson").string();  // listed first
    WriteFeatureFiles(fc, frame, geojson, out.File("footprints.gpkg").string());
  }
  json dropped = json::array();
  for (const DroppedView& d : loaded.dropped) {
    dropped.push_back({{"name", d.name}, {"reason", d.reason}});
  }
  json summary = NewSummary("views");
  summary.update({{"spec", o.views},
                  {"format", loaded.format},
                  {"pose_frame", loaded.photos ? loaded.pose_frame.Describe() : "generated"},
                  {"frame", frame_text},
                  {"origin", Vec(frame.origin)},
                  {"crs_name", has_terrain ? frame.crs_name : loaded.pose_frame.crs},
                  {"terrain", has_terrain ? input->path : ""},
                  {"views", cams.size()},
                  {"views_dropped", dropped},
                  {"notes", loaded.notes}});
  WriteSummary(out, summary);
  out.Commit();

  ViewsResult r;
  r.out = o.out;
  r.format = loaded.format;
  r.views = cams.size();
  r.dropped = loaded.dropped.size();
  r.footprints = caster != nullptr;
  r.summary = std::move(summary);
  return r;
}

}  // namespace terrainfo::app
