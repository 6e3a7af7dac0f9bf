// The enhance job's source (app/enhance_steps.h): the measure from a channel folder or from the
// channel job run first, or obscurances by ray casting.
#include <filesystem>
#include <optional>

#include "src/app/channel_folder.h"
#include "src/app/enhance_steps.h"
#include "src/app/outputs.h"
#include "src/core/error.h"
#include "texture/obscurance.h"
#include "viewsets/raycast.h"

namespace terrainfo::app::enhance {

namespace fs = std::filesystem;
using json = nlohmann::json;

Source LoadChannelFolder(const std::string& folder, const EnhanceOptions& o) {
  const fs::path dir = folder;
  const fs::path sj = dir / "summary.json";
  if (!fs::is_directory(dir)) ThrowInput(dir.string(), "channel folder not found");
  if (!fs::exists(sj))
    ThrowInput(sj.string(), "not found; expected the output folder of terrainfo channel");
  const json summary = json::parse(ReadFileBytes(sj.string()), nullptr, false);
  if (summary.is_discarded() || !summary.is_object()) ThrowInput(sj.string(), "is not valid JSON");
  Source s;
  s.input = LoadInput(InputOfChannelFolder(dir, summary));
  s.texture = o.texture;
  const json& input = summary.at("input");
  if (s.texture.empty() && input.contains("texture")) {
    s.texture = input["texture"].value("path", std::string());
  }
  if (o.measure != "obscurance") {
    s.values = ReadMeasureColumn(dir / "polygonal.csv", o.measure, s.input.mesh().NumTriangles());
  }
  s.channel = {{"folder", RecordedPath(dir).string()},
               {"view_set", summary.value("view_set", json::object()).value("spec", std::string())},
               {"resolution", summary.value("resolution", json())},
               {"area_mode", summary.value("area_mode", json())}};
  return s;
}

bool RunsChannel(const EnhanceOptions& o) {
  return !(o.measure == "obscurance" && o.channel_job.views.empty());
}

Source LoadInputOnly(const EnhanceOptions& o) {
  Source s;
  s.input = LoadInput(o.channel_job.input);
  s.texture = o.texture;
  s.channel = nullptr;
  return s;
}

Source RunChannelInto(const EnhanceOptions& o, const std::string& dir,
                      const JobProgress& progress) {
  if (o.channel_job.views.empty()) {
    throw FieldError("views", "",
                     "a view set is required to compute " + o.measure + " (or give " +
                         OptionName("channel") + " DIR of an earlier terrainfo channel run)");
  }
  ChannelJobOptions c = o.channel_job;
  c.out = dir;
  c.texture = o.texture;
  c.quiet = progress.quiet();
  const ChannelJobResult r = RunChannel(c, progress);
  if (r.wrote) {
    progress.Note("I(V;Z) = %.6f bits, %zu/%zu triangles seen, %.1f s", r.mutual_information_bits,
                  r.seen_triangles, r.triangles, r.seconds);
  }
  Source s = LoadChannelFolder(dir, o);
  s.channel["folder"] = "channel";
  return s;
}

json ComputeObscurances(const EnhanceOptions& o, const Mesh& mesh, std::vector<double>& values,
                        const JobProgress& progress) {
  const RayCaster caster(mesh);
  ObscuranceOptions oo;
  oo.rays = o.obscurance_rays;
  oo.max_distance_fraction = o.obscurance_distance;
  oo.threads = o.channel_job.threads;
  const Stopwatch clock;
  const ObscuranceResult r =
      ComputeObscurance(mesh, oo, [&caster](const Vec3d& p, const Vec3d& d, double t_max) {
        const auto hit = caster.Cast(p, d, 0.0);
        return hit && hit->t <= t_max ? std::optional<double>(hit->t) : std::nullopt;
      });
  values = r.obscurance;
  const json info = {{"rays_per_triangle", oo.rays},
                     {"max_distance_fraction", oo.max_distance_fraction},
                     {"max_distance_m", r.max_distance_m},
                     {"rays_cast", r.rays_cast},
                     {"seconds", clock.Seconds()}};
  progress.Print("enhance: obscurances of %zu triangles (%d rays each) in %.1f s",
                 mesh.NumTriangles(), oo.rays, clock.Seconds());
  return info;
}

}  // namespace terrainfo::app::enhance
