#include "src/app/converge.h"

#include <algorithm>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>

#include "src/app/channel_job.h"
#include "src/app/converge_outputs.h"
#include "src/app/outputs.h"
#include "src/app/view_loading.h"
#include "src/channel/channel.h"
#include "src/channel/rasterizer.h"
#include "src/core/error.h"
#include "src/core/output_dir.h"
#include "src/core/text.h"
#include "src/engines/engine_select.h"
#include "texture/field_agreement.h"
#include "viewsets/load_views.h"
#include "viewsets/poses.h"
#include "viewsets/viewsets.h"

namespace terrainfo::app {

using json = nlohmann::json;

namespace {

std::string Trim(const std::string& s) {
  const size_t b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t") - b + 1);
}

std::vector<std::string> SplitCommas(const std::string& text) {
  std::vector<std::string> items;
  size_t b = 0;
  for (;;) {
    const size_t comma = text.find(',', b);
    items.push_back(
        Trim(text.substr(b, comma == std::string::npos ? std::string::npos : comma - b)));
    if (comma == std::string::npos) break;
    b = comma + 1;
  }
  return items;
}

// A list option as messages show it: '' when empty.
std::string ListValue(const std::string& text) { return text.empty() ? "''" : text; }

// resolutions: comma-separated image sides in [16, 16384], each once; returned ascending.
std::vector<int> ParseResolutions(const std::string& text) {
  const std::string value = ListValue(text);
  const std::string expected =
      "expected a comma-separated list of image sides in pixels, e.g. 320,640,1280,2560";
  if (Trim(text).empty())
    throw FieldError("resolutions", value, "no resolution given; " + expected);
  std::vector<int> out;
  for (const std::string& item : SplitCommas(text)) {
    const auto v = ParseInt(item);
    if (!v) throw FieldError("resolutions", value, "'" + item + "' is not an integer; " + expected);
    if (*v < kMinResolution || *v > kMaxResolution) {
      throw FieldError("resolutions", value,
                       item + " is out of range; expected image sides from " +
                           std::to_string(kMinResolution) + " to " +
                           std::to_string(kMaxResolution) + " pixels");
    }
    if (std::find(out.begin(), out.end(), static_cast<int>(*v)) != out.end())
      throw FieldError("resolutions", value, item + " is listed twice");
    out.push_back(static_cast<int>(*v));
  }
  std::sort(out.begin(), out.end());
  return out;
}

// area: comma-separated area modes (ParseAreaSpec), each once, in the given order.
std::vector<AreaSpec> ParseAreaList(const std::string& text) {
  const std::string value = ListValue(text);
  if (Trim(text).empty()) {
    throw FieldError("area", value,
                     "no area mode given; expected a comma-separated list of pixels, analytic, "
                     "supersample:K");
  }
  std::vector<AreaSpec> out;
  for (const std::string& item : SplitCommas(text)) {
    AreaSpec spec;
    try {
      spec = ParseAreaSpec(item);
    } catch (const FieldError& e) {
      // ParseAreaSpec names the field and the item; name the whole list and the item instead.
      throw FieldError("area", value, "'" + item + "': " + e.expected());
    }
    for (const AreaSpec& s : out) {
      if (s.Name() == spec.Name())
        throw FieldError("area", value, spec.Name() + " is listed twice");
    }
    out.push_back(spec);
  }
  return out;
}

// The options the job checks before it reads anything, parsed.
struct Parsed {
  std::vector<int> resolutions;
  std::vector<AreaSpec> areas;
  RasterOptions raster;
  ViewSetOptions views;
  ChannelOptions channel;
};

Parsed Parse(const ConvergeOptions& o, bool quiet) {
  Parsed p;
  p.resolutions = ParseResolutions(o.resolutions);
  p.areas = ParseAreaList(o.area);
  p.raster.cull = ParseCullMode(o.cull);
  p.raster.near_m = o.near_m;
  p.raster.Check();
  p.views.distance_factor = o.distance_factor;
  p.views.resolution_px = p.resolutions.back();
  p.views.Check();
  p.channel = MakeChannelOptions(o.threads, o.alpha, quiet, o.store_mb);
  if (o.out.empty()) throw FieldError("out", "", "an output folder is required");
  return p;
}

using Scaled = std::vector<std::vector<double>>;  // scaled I1, I2, I3 per triangle

std::vector<const std::vector<double>*> Fields(const PolygonalMeasures& m) {
  return {&m.i1, &m.i2, &m.i3};
}

ConvergeRow CompareWithReference(const std::string& area, int resolution, size_t views_in_set,
                                 const ChannelResult& r, const Scaled& reference, int threads) {
  ConvergeRow row;
  row.area = area;
  row.resolution = resolution;
  row.ms_per_view = views_in_set > 0 ? (r.seconds_pass1 + r.seconds_pass2) /
                                           static_cast<double>(views_in_set) * 1000.0
                                     : 0.0;
  row.pixels_per_visible_triangle = r.pixels_per_visible_triangle;
  row.mutual_information_bits = r.polygonal.mutual_information_bits;
  row.seen_triangles = r.polygonal.seen_triangles;
  row.views = r.polygonal.used_views;
  row.seconds_pass1 = r.seconds_pass1;
  row.seconds_pass2 = r.seconds_pass2;
  row.second_pass_from_store = r.second_pass_from_store;
  // The three measures are compared in parallel unless one thread was asked for.
  const std::vector<FieldAgreement> a =
      CompareScaledFields(Fields(r.polygonal), reference, kClipFraction, threads != 1);
  for (size_t k = 0; k < 3; ++k) {
    row.spearman[k] = a[k].spearman;
    row.mad[k] = a[k].mad;
  }
  return row;
}

// The cameras depend on the resolution (their intrinsics): one view set per resolution. Photo
// poses are read (and screened, with their warnings) once, at their own size, then scaled to each
// resolution as their long side.
std::vector<ViewSet> ViewSets(const ConvergeOptions& o, const Mesh& mesh, const Parsed& p) {
  std::vector<ViewSet> sets;
  if (IsPoseSpec(o.views)) {
    ViewLoadOptions photo;
    photo.views = o.views;
    photo.resolution_px = 0;  // "full": the photos' own size
    photo.distance_factor = o.distance_factor;
    const ViewSet full = LoadJobViews(photo, mesh, MakeViewSourceOptions(photo));
    for (const int res : p.resolutions) {
      ViewSet set = full;
      for (Camera& c : set.cameras) c = ScaleToLongSide(c, res);
      sets.push_back(std::move(set));
    }
  } else {
    ViewSetOptions views = p.views;
    for (const int res : p.resolutions) {
      views.resolution_px = res;
      sets.push_back(MakeViewSet(o.views, mesh, views));
    }
  }
  return sets;
}

}  // namespace

void ConvergeOptions::Check() const { Parse(*this, true); }

ConvergeResult RunConverge(const ConvergeOptions& o, const JobProgress& progress) {
  const Stopwatch clock;
  const bool quiet = progress.quiet();
  GuardOutput(o.out, {{OptionName("dem"), o.input.dem},
                      {OptionName("mesh"), o.input.mesh},
                      {OptionName("views"), ViewSpecPath(o.views)}});
  // Every input is validated before any output exists.
  const Parsed p = Parse(o, quiet);
  const std::vector<int>& resolutions = p.resolutions;
  const std::vector<AreaSpec>& areas = p.areas;

  const JobInput input = LoadInput(o.input);
  const Mesh& mesh = input.mesh();
  const std::vector<ViewSet> view_sets = ViewSets(o, mesh, p);
  const ViewSet& finest = view_sets.back();
  const size_t views_in_set = finest.cameras.size();
  // Engines: the reference (pixels) and one per area mode; their construction refuses modes this
  // build cannot run, before the output folder exists.
  RasterOptions reference_options = p.raster;
  try {
    reference_options.area = ParseAreaSpec(o.reference);
  } catch (const InputError&) {
    throw FieldError("reference", o.reference,
                     "expected pixels, analytic or supersample:K (K from 2 to 16)");
  }
  const EngineKind engine_kind = ParseEngineKind(o.engine);
  const EngineChoice reference_choice =
      ChooseEngine(engine_kind, mesh, reference_options.area, finest.cameras);
  const auto reference_engine = MakeEngine(reference_choice.kind, mesh, reference_options);
  std::vector<std::unique_ptr<VisibilityEngine>> engines;
  json engines_json = json::object();
  engines_json[reference_options.area.Name()] = EngineKindName(reference_choice.kind);
  for (const AreaSpec& a : areas) {
    RasterOptions options = p.raster;
    options.area = a;
    const EngineChoice choice = ChooseEngine(engine_kind, mesh, a, finest.cameras);
    engines.push_back(MakeEngine(choice.kind, mesh, options));
    engines_json[a.Name()] = EngineKindName(choice.kind);
  }
  const int reference_resolution = resolutions.back();
  const std::string reference_name = reference_options.area.Name();
  bool reference_in_pairs = false;
  for (const AreaSpec& a : areas) reference_in_pairs |= a.Name() == reference_name;
  const size_t total_runs = areas.size() * resolutions.size() + (reference_in_pairs ? 0 : 1);
  if (!quiet) {
    const std::string what = input.dem ? std::to_string(input.dem->grid.width) + "×" +
                                             std::to_string(input.dem->grid.height) + " cells"
                                       : input.meshed->format_detail;
    std::fprintf(stderr,
                 "terrainfo converge: %s: %zu triangles (%s); %zu views (%s); %zu runs, "
                 "reference %s at %d px\n",
                 input.path.c_str(), mesh.NumTriangles(), what.c_str(), views_in_set,
                 finest.spec.c_str(), total_runs, reference_name.c_str(), reference_resolution);
  }
  OutputDir out(o.out);

  size_t run = 0;
  auto announce = [&](const std::string& area, int res, const char* note) {
    ++run;
    if (!quiet) {
      std::fprintf(stderr, "converge: run %zu/%zu %s at %d px%s ...\n", run, total_runs,
                   area.c_str(), res, note);
    }
  };
  auto report = [&](const ConvergeRow& r) {
    if (!quiet) {
      std::fprintf(stderr,
                   "converge: %s at %d px: %.3f ms/view, %.3g px per visible triangle, Spearman "
                   "I1 %.4f I2 %.4f I3 %.4f\n",
                   r.area.c_str(), r.resolution, r.ms_per_view, r.pixels_per_visible_triangle,
                   r.spearman[0], r.spearman[1], r.spearman[2]);
    }
  };

  ConvergeResult result;
  // The reference first; only its scaled I1, I2, I3 (and its own row) are kept.
  Scaled reference;
  {
    announce(reference_name, reference_resolution, " (reference)");
    const ChannelResult r =
        ComputeChannel(finest.cameras, mesh.NumTriangles(), *reference_engine, p.channel);
    if (r.polygonal.used_views == 0) {
      throw InputError(input.path + ": no view of " + finest.spec + " sees any triangle (check " +
                       OptionName("cull") + " and the view set)");
    }
    reference = ScaleFields(Fields(r.polygonal), kClipFraction);
    result.reference = CompareWithReference(reference_name, reference_resolution, views_in_set, r,
                                            reference, o.threads);
    report(result.reference);
  }

  std::vector<ConvergeRow>& rows = result.rows;
  if (!reference_in_pairs) rows.push_back(result.reference);
  for (size_t a = 0; a < areas.size(); ++a) {
    const std::string name = areas[a].Name();
    for (size_t k = 0; k < resolutions.size(); ++k) {
      if (name == reference_name && resolutions[k] == reference_resolution) {
        rows.push_back(result.reference);  // the reference run itself
        continue;
      }
      announce(name, resolutions[k], "");
      const ChannelResult r =
          ComputeChannel(view_sets[k].cameras, mesh.NumTriangles(), *engines[a], p.channel);
      rows.push_back(
          CompareWithReference(name, resolutions[k], views_in_set, r, reference, o.threads));
      report(rows.back());
    }
  }

  WriteTextFile(out.File("converge.csv").string(), ConvergeCsv(rows));
  std::vector<std::string> area_names;
  for (const AreaSpec& a : areas) area_names.push_back(a.Name());
  WriteConvergePlot(out.File("converge.svg").string(), area_names, resolutions, rows,
                    reference_resolution, reference_name, finest.spec);
  json j = NewSummary("converge");
  j["input"] = ConvergeInputJson(input);
  if (!input.dem) j["warnings"] = input.Warnings();
  j["view_set"] = {{"spec", finest.spec},
                   {"views_in_set", views_in_set},
                   {"distance_factor", o.distance_factor}};
  j["engine"] = o.engine;
  j["engines"] = engines_json;  // per area mode, the engine that ran it
  j["cull"] = CullModeName(p.raster.cull);
  j["near_m"] = p.raster.near_m;
  j["tsallis_alpha"] = o.alpha;
  j["threads"] = o.threads;
  j["store_mb"] = o.store_mb;
  j["resolutions"] = resolutions;
  j["area_modes"] = area_names;
  j["scaling_clip_fraction"] = kClipFraction;
  j["reference"] = ConvergeRowJson(result.reference);
  json rows_json = json::array();
  for (const ConvergeRow& r : rows) rows_json.push_back(ConvergeRowJson(r));
  j["rows"] = rows_json;
  j["runs"] = total_runs;
  j["seconds_import"] = input.seconds;
  j["seconds"] = clock.Seconds();
  WriteSummary(out, j);
  out.Commit();
  result.out = out.destination().string();
  result.resolutions = resolutions;
  result.runs = total_runs;
  result.view_spec = finest.spec;
  result.views_in_set = views_in_set;
  result.seconds = clock.Seconds();
  return result;
}

}  // namespace terrainfo::app
