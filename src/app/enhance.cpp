// The enhance job (app/enhance.h): options checked, the measure read (or the channel run, or
// obscurances cast), the grey field blended into every texture and the exports written.
#include "src/app/enhance.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <iterator>
#include <map>
#include <optional>

#include "src/app/enhance_steps.h"
#include "src/core/error.h"
#include "src/core/stop.h"
#include "src/core/text.h"
#include "texture/image_io.h"
#include "texture/obscurance.h"

namespace terrainfo::app {

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

constexpr const char* kMeasures[] = {"i1", "i2", "i3", "i1_tsallis", "i2_tsallis", "obscurance"};

BlendMode CheckedMode(const std::string& mode) {
  const auto m = ParseBlendMode(mode);
  if (!m) {
    throw FieldError(
        "mode", mode,
        "expected grey, thermal, multiply, overlay, softlight, luminosity or equalize");
  }
  return *m;
}

// Runs a nested options struct's Check, its FieldError reported under this job's field for it.
void CheckAs(const std::function<void()>& check, const std::map<std::string, std::string>& fields) {
  try {
    check();
  } catch (const FieldError& e) {
    const auto it = fields.find(e.field());
    if (it == fields.end()) throw;
    throw FieldError(it->second, e.value(), e.expected());
  }
}

// The inputs the output folder must not replace: the options' and those the channel folder
// records.
NamedInputs EnhanceInputs(const EnhanceOptions& o) {
  NamedInputs inputs = {{OptionName("channel"), o.channel},
                        {OptionName("dem"), o.channel_job.input.dem},
                        {OptionName("mesh"), o.channel_job.input.mesh},
                        {OptionName("views"), ViewSpecPath(o.channel_job.views)},
                        {OptionName("texture"), o.texture}};
  for (const auto& i : RecordedInputs(OptionName("channel"), o.channel)) inputs.push_back(i);
  return inputs;
}

}  // namespace

void EnhanceOptions::Check() const {
  CheckedMode(mode);
  if (std::find(std::begin(kMeasures), std::end(kMeasures), measure) == std::end(kMeasures)) {
    throw FieldError("measure", measure,
                     "expected i1, i2, i3, i1_tsallis, i2_tsallis or obscurance");
  }
  if (interpolation != "vertex" && interpolation != "face") {
    throw FieldError("interpolation", interpolation, "expected vertex or face");
  }
  if (!(power > 0.0) || !std::isfinite(power)) {
    throw FieldError("power", FormatDouble(power), "expected a positive exponent, e.g. 1, 2 or 4");
  }
  if (!(clip >= 0.0 && clip < 1.0)) {
    throw FieldError("clip", FormatDouble(clip), "expected a clip fraction 0 <= c < 1, e.g. 0.001");
  }
  BlendOptions b;
  b.weight = weight;
  b.opacity = opacity;
  b.Check();
  ObscuranceOptions o;
  o.rays = obscurance_rays;
  o.max_distance_fraction = obscurance_distance;
  o.threads = channel_job.threads;
  CheckAs([&o] { o.Check(); },
          {{"rays", "obscurance_rays"}, {"max_distance_fraction", "obscurance_distance"}});
  OrthoOptions t;
  t.max_texture_side = texture_size;
  CheckAs([&t] { t.Check(); }, {{"max_texture_side", "texture_size"}});
  if (obj_up != "z" && obj_up != "y") throw FieldError("obj_up", obj_up, "expected z or y");
  if (out.empty()) throw FieldError("out", "", "an output folder is required");
}

EnhanceResult RunEnhance(const EnhanceOptions& o, const JobProgress& progress) {
  const Stopwatch clock;
  GuardOutput(o.out, EnhanceInputs(o));
  o.Check();
  const BlendMode mode = CheckedMode(o.mode);
  const bool smooth = o.interpolation == "vertex";
  const bool obscurance = o.measure == "obscurance";

  // The measure: from the channel folder, or the channel job run first into OUT/channel.
  std::optional<OutputDir> out;
  enhance::Source src;
  bool ran_channel = false;
  if (o.channel.empty()) {
    out.emplace(o.out);
    ran_channel = enhance::RunsChannel(o);
    src = ran_channel ? enhance::RunChannelInto(o, out->File("channel").string(), progress)
                      : enhance::LoadInputOnly(o);
  } else {
    src = enhance::LoadChannelFolder(o.channel, o);
  }
  CheckStop();  // between the job's steps: a job stopped from outside (core/stop.h)
  const JobInput& input = src.input;
  const Mesh& mesh = input.mesh();
  if (!src.texture.empty() && !input.dem) {
    throw FieldError("texture", src.texture,
                     "drapes an orthophoto on a DEM (" + OptionName("dem") +
                         "); a mesh brings its own textures (map_Kd)");
  }
  // Draping (and every texture check) before the staging folder exists.
  std::optional<DrapedTexture> drape;
  if (!src.texture.empty()) {
    OrthoOptions oo;
    oo.max_texture_side = o.texture_size;
    oo.quiet = progress.quiet();
    drape = DrapeOrthophoto(src.texture, input.dem->grid, oo);
    FillWithoutData(drape->image);  // opaque: the exports' materials are OPAQUE
  }
  CheckStop();
  json obscurance_json;
  if (obscurance) obscurance_json = enhance::ComputeObscurances(o, mesh, src.values, progress);

  const GreyField field =
      MakeGreyField(mesh, TriangleGrey(src.values, obscurance, o.power, o.clip), smooth);
  BlendOptions blend;
  blend.mode = mode;
  blend.weight = o.weight;
  blend.opacity = o.opacity;
  blend.mean_grey = field.mean;
  if (blend.mode == BlendMode::kGrey) blend.Check();  // L > 0 matters to grey only
  if (!(blend.mean_grey > 0.0)) blend.mean_grey = 1.0;

  enhance::Model model = enhance::PlanModel(input, src.texture, drape);
  if (blend.mode == BlendMode::kEqualize && !model.textured && model.given_colours.empty()) {
    ThrowInput(input.path, OptionName("mode") +
                               " equalize equalises the texture alone, and this model has "
                               "neither a texture nor vertex colours (use " +
                               OptionName("texture") + " ORTHO for a DEM)");
  }
  // Read every texture before writing anything.
  for (enhance::Bake& b : model.bakes) {
    CheckStop();
    if (!b.plan.triangles.empty() && !b.image) b.image = ReadImage(b.plan.source);
  }
  CheckStop();
  if (!out) out.emplace(o.out);
  // The files in summary.json's order: the exports, the textures, the orthophoto.
  for (const char* f :
       {"enhanced.obj", "enhanced.mtl", "enhanced.ply", "enhanced.glb", "frame.json"})
    out->File(f);
  EnhanceResult result;
  for (const enhance::Bake& b : model.bakes) {
    if (b.plan.triangles.empty()) continue;
    out->File(b.plan.output);
    result.textures.push_back(b.plan.output);
  }
  if (!src.texture.empty()) out->File("orthophoto_enhanced.tif");

  const int threads = o.channel_job.threads;
  const json textures = enhance::WriteTextures(*out, model, field, blend, threads, progress);
  CheckStop();
  model.exported.vertex_colors = VertexColours(model.given_colours, field, blend);
  const json ortho_json =
      src.texture.empty()
          ? json()
          : enhance::WriteOrthophoto(*out, src.texture, input, field, blend, threads, progress);
  CheckStop();
  enhance::WriteExports(*out, model.exported, o.measure, src.values, field, model.textured,
                        o.obj_up == "y" ? MeshAxes::kYUp : MeshAxes::kZUp);

  json j = NewSummary("enhance");
  j["input"] = input.Json();
  if (!src.texture.empty()) j["input"]["texture"] = fs::absolute(src.texture).string();
  j["channel"] = src.channel;
  j["measure"] = o.measure;
  j["mode"] = BlendModeName(blend.mode);
  j["power"] = o.power;
  j["weight"] = o.weight;
  j["opacity"] = o.opacity;
  j["interpolation"] = o.interpolation;
  j["clip_fraction"] = o.clip;
  j["obj_up"] = o.obj_up;
  j["mean_grey"] = field.mean;
  j["triangles"] = mesh.NumTriangles();
  j["textured"] = model.textured;
  j["textures"] = textures;
  if (!ortho_json.is_null()) j["orthophoto"] = ortho_json;
  if (drape)
    j["drape"] = {{"coverage", drape->coverage},
                  {"reprojected", drape->reprojected},
                  {"orthophoto_crs", drape->ortho_crs_name}};
  if (!obscurance_json.is_null()) j["obscurance"] = obscurance_json;
  j["warnings"] = input.Warnings();
  j["seconds"] = clock.Seconds();
  enhance::WriteEnhanceSummary(*out, j, ran_channel);
  out->Commit();

  result.out = o.out;
  result.measure = o.measure;
  result.mode = BlendModeName(blend.mode);
  result.mean_grey = field.mean;
  result.triangles = mesh.NumTriangles();
  result.textured = model.textured;
  result.orthophoto = !src.texture.empty();
  result.ran_channel = ran_channel;
  result.summary = std::move(j);
  result.seconds = clock.Seconds();
  return result;
}

}  // namespace terrainfo::app
