// terrainfo converge: how close the polygonal information of each area mode and resolution is to
// a converged reference (pixel counting at the finest resolution), and what it costs (issue 3).
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <future>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "channel/channel.h"
#include "channel/rasterizer.h"
#include "cli/commands.h"
#include "engines/engine_select.h"
#include "viewsets/load_views.h"
#include "viewsets/poses.h"
#include "cli/outputs.h"
#include "core/error.h"
#include "core/output_dir.h"
#include "core/stats.h"
#include "core/text.h"
#include "cli/input.h"
#include "texture/shading.h"
#include "texture/svg_plot.h"
#include "viewsets/viewsets.h"

namespace terrainfo::cli {

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

constexpr double kClipFraction = 0.001;  // display scaling of SPEC.md §6 (ScaleToUnit)
constexpr int kMinResolution = 16, kMaxResolution = 16384;
constexpr const char* kCsvHeader =
    "area,resolution,ms_per_view,pixels_per_visible_triangle,mutual_information_bits,"
    "seen_triangles,spearman_i1,spearman_i2,spearman_i3,mad_i1,mad_i2,mad_i3";

struct ConvergeArgs {
  InputArgs input;  // --dem or --mesh
  std::string views;
  std::string resolutions = "320,640,1280,2560";
  std::string area = "pixels,analytic";
  std::string reference = "pixels";  // area mode of the reference run at the finest resolution
  std::string cull = "back";
  std::string engine = "auto";  // --engine (docs/engines.md), per area mode
  double alpha = 0.6;
  double distance_factor = 3.0;
  double near_m = 1e-3;
  int threads = 0;
  long long store_mb = -1;
  bool quiet = false;
  std::string out;
};

// One (area mode, resolution) run compared with the reference.
struct Row {
  std::string area;
  int resolution = 0;
  double ms_per_view = 0;
  double pixels_per_visible_triangle = 0;
  double mutual_information_bits = 0;
  size_t seen_triangles = 0;
  size_t views = 0;  // views used (a_t(v) > 0)
  std::array<double, 3> spearman{}, mad{};
  double seconds_pass1 = 0, seconds_pass2 = 0;
  bool second_pass_from_store = false;
};

double Since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

json Num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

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

// --resolutions: comma-separated image sides in [16, 16384], each once; returned ascending.
std::vector<int> ParseResolutions(const std::string& text) {
  const std::string subject = "--resolutions " + (text.empty() ? std::string("''") : text);
  if (Trim(text).empty()) {
    throw InputError(subject +
                     ": no resolution given; expected a comma-separated list of image "
                     "sides in pixels, e.g. 320,640,1280,2560");
  }
  std::vector<int> out;
  for (const std::string& item : SplitCommas(text)) {
    const auto v = ParseInt(item);
    if (!v) {
      throw InputError(subject + ": '" + item +
                       "' is not an integer; expected a comma-separated "
                       "list of image sides in pixels, e.g. 320,640,1280,2560");
    }
    if (*v < kMinResolution || *v > kMaxResolution) {
      throw InputError(subject + ": " + item + " is out of range; expected image sides from " +
                       std::to_string(kMinResolution) + " to " + std::to_string(kMaxResolution) +
                       " pixels");
    }
    if (std::find(out.begin(), out.end(), static_cast<int>(*v)) != out.end()) {
      throw InputError(subject + ": " + item + " is listed twice");
    }
    out.push_back(static_cast<int>(*v));
  }
  std::sort(out.begin(), out.end());
  return out;
}

// --area: comma-separated area modes (ParseAreaSpec), each once, in the given order.
std::vector<AreaSpec> ParseAreaList(const std::string& text) {
  const std::string subject = "--area " + (text.empty() ? std::string("''") : text);
  if (Trim(text).empty()) {
    throw InputError(subject +
                     ": no area mode given; expected a comma-separated list of "
                     "pixels, analytic, supersample:K");
  }
  std::vector<AreaSpec> out;
  for (const std::string& item : SplitCommas(text)) {
    AreaSpec spec;
    try {
      spec = ParseAreaSpec(item);
    } catch (const InputError& e) {
      // ParseAreaSpec names "--area ITEM: "; name the whole list and the item instead.
      std::string what = e.what();
      const std::string prefix = "--area " + item + ": ";
      if (what.rfind(prefix, 0) == 0) what = what.substr(prefix.size());
      throw InputError(subject + ": '" + item + "': " + what);
    }
    for (const AreaSpec& s : out) {
      if (s.Name() == spec.Name())
        throw InputError(subject + ": " + spec.Name() + " is listed twice");
    }
    out.push_back(spec);
  }
  return out;
}

using Scaled = std::array<std::vector<double>, 3>;  // scaled I1, I2, I3 per triangle

Scaled ScaleMeasures(const PolygonalMeasures& m) {
  return {ScaleToUnit(m.i1, kClipFraction), ScaleToUnit(m.i2, kClipFraction),
          ScaleToUnit(m.i3, kClipFraction)};
}

Row CompareWithReference(const std::string& area, int resolution, size_t views_in_set,
                         const ChannelResult& r, const Scaled& reference, int threads) {
  Row row;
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
  // The three measures are independent: compared in parallel unless one thread was asked for
  // (each comparison sorts its pairs: about 1 s per 5M triangles).
  const PolygonalMeasures& m = r.polygonal;
  const std::array<const std::vector<double>*, 3> fields = {&m.i1, &m.i2, &m.i3};
  auto compare = [&](int k) {
    const std::vector<double> scaled = ScaleToUnit(*fields[k], kClipFraction);
    row.spearman[k] = SpearmanRank(scaled, reference[k]);
    row.mad[k] = MeanAbsDifference(scaled, reference[k]);
  };
  if (threads == 1) {
    for (int k = 0; k < 3; ++k) compare(k);
  } else {
    std::array<std::future<void>, 3> jobs;
    for (int k = 0; k < 3; ++k) jobs[k] = std::async(std::launch::async, compare, k);
    for (auto& j : jobs) j.get();
  }
  return row;
}

std::string CsvText(const std::vector<Row>& rows) {
  std::string s = std::string(kCsvHeader) + "\n";
  for (const Row& r : rows) {
    s += r.area;
    s += ',';
    s += std::to_string(r.resolution);
    s += ',';
    AppendDouble(s, r.ms_per_view);
    s += ',';
    AppendDouble(s, r.pixels_per_visible_triangle);
    s += ',';
    AppendDouble(s, r.mutual_information_bits);
    s += ',';
    s += std::to_string(r.seen_triangles);
    for (const double v : r.spearman) {
      s += ',';
      AppendDouble(s, v);
    }
    for (const double v : r.mad) {
      s += ',';
      AppendDouble(s, v);
    }
    s += '\n';
  }
  return s;
}

json RowJson(const Row& r) {
  return {{"area", r.area},
          {"resolution", r.resolution},
          {"ms_per_view", r.ms_per_view},
          {"pixels_per_visible_triangle", r.pixels_per_visible_triangle},
          {"mutual_information_bits", Num(r.mutual_information_bits)},
          {"seen_triangles", r.seen_triangles},
          {"views", r.views},
          {"spearman_i1", Num(r.spearman[0])},
          {"spearman_i2", Num(r.spearman[1])},
          {"spearman_i3", Num(r.spearman[2])},
          {"mad_i1", Num(r.mad[0])},
          {"mad_i2", Num(r.mad[1])},
          {"mad_i3", Num(r.mad[2])},
          {"seconds_pass1", r.seconds_pass1},
          {"seconds_pass2", r.seconds_pass2},
          {"second_pass", r.second_pass_from_store ? "sparse store" : "re-render"}};
}

void WritePlot(const std::string& path, const std::vector<AreaSpec>& areas,
               const std::vector<int>& resolutions, const std::vector<Row>& rows,
               int reference_resolution, const std::string& reference_name,
               const std::string& views_spec) {
  std::vector<Series> series;
  for (const AreaSpec& a : areas) {
    const std::string name = a.Name();
    for (int k = 0; k < 3; ++k) {
      Series s;
      s.name = name + " I" + std::to_string(k + 1);
      for (const Row& r : rows) {
        if (r.area != name) continue;
        s.x.push_back(r.resolution);
        s.y.push_back(r.spearman[k]);
      }
      series.push_back(std::move(s));
    }
  }
  PlotOptions o;
  o.title = "Agreement with " + reference_name + " at " + std::to_string(reference_resolution) +
            " px (" + views_spec + ")";
  o.x_label = "resolution (image side, px; log2 scale)";
  o.y_label = "Spearman rank correlation of scaled I1, I2, I3";
  o.log2_x = true;
  o.y_max = 1.0;  // a correlation never exceeds 1
  o.x_ticks.assign(resolutions.begin(), resolutions.end());
  WriteSvgLinePlot(path, series, o);
}

int RunConverge(const ConvergeArgs& args) {
  const auto t_start = std::chrono::steady_clock::now();
  GuardOutput(args.out, {{"--dem", args.input.dem},
                         {"--mesh", args.input.mesh},
                         {"--views", ViewSpecPath(args.views)}});
  // Every input is validated before any output exists.
  const std::vector<int> resolutions = ParseResolutions(args.resolutions);
  const std::vector<AreaSpec> areas = ParseAreaList(args.area);
  RasterOptions raster;
  raster.cull = ParseCullMode(args.cull);
  raster.near_m = args.near_m;
  raster.Check();
  ViewSetOptions view_options;
  view_options.distance_factor = args.distance_factor;
  view_options.resolution_px = resolutions.back();
  view_options.Check();
  const ChannelOptions channel_options =
      MakeChannelOptions(args.threads, args.alpha, args.quiet, args.store_mb);
  if (args.out.empty()) throw InputError("--out: an output folder is required");

  const JobInput input = LoadInput(args.input);
  const Mesh& mesh = input.mesh();
  // The cameras depend on the resolution (their intrinsics): one view set per resolution. Photo
  // poses are read (and screened, with their warnings) once, at their own size, then scaled to
  // each resolution as their long side.
  std::vector<ViewSet> view_sets;
  if (IsPoseSpec(args.views)) {
    ChannelArgs photo;
    photo.views = args.views;
    photo.resolution_px = 0;  // "full": the photos' own size
    photo.distance_factor = args.distance_factor;
    const ViewSet full = LoadChannelViews(photo, mesh, MakeViewSourceOptions(photo));
    for (const int res : resolutions) {
      ViewSet set = full;
      for (Camera& c : set.cameras) c = ScaleToLongSide(c, res);
      view_sets.push_back(std::move(set));
    }
  } else {
    for (const int res : resolutions) {
      view_options.resolution_px = res;
      view_sets.push_back(MakeViewSet(args.views, mesh, view_options));
    }
  }
  const size_t views_in_set = view_sets.back().cameras.size();
  // Engines: the reference (pixels) and one per area mode; their construction refuses modes this
  // build cannot run, before the output folder exists.
  RasterOptions reference_options = raster;
  try {
    reference_options.area = ParseAreaSpec(args.reference);
  } catch (const InputError&) {
    throw InputError("--reference " + args.reference +
                     ": expected pixels, analytic or supersample:K (K from 2 to 16)");
  }
  const EngineKind engine_kind = ParseEngineKind(args.engine);
  const EngineChoice reference_choice =
      ChooseEngine(engine_kind, mesh, reference_options.area, view_sets.back().cameras);
  const auto reference_engine_ptr = MakeEngine(reference_choice.kind, mesh, reference_options);
  const VisibilityEngine& reference_engine = *reference_engine_ptr;
  std::vector<std::unique_ptr<VisibilityEngine>> engines;
  json engines_json = json::object();
  engines_json[reference_options.area.Name()] = EngineKindName(reference_choice.kind);
  for (const AreaSpec& a : areas) {
    RasterOptions o = raster;
    o.area = a;
    const EngineChoice choice = ChooseEngine(engine_kind, mesh, a, view_sets.back().cameras);
    engines.push_back(MakeEngine(choice.kind, mesh, o));
    engines_json[a.Name()] = EngineKindName(choice.kind);
  }
  const int reference_resolution = resolutions.back();
  const std::string reference_name = reference_options.area.Name();
  bool reference_in_pairs = false;
  for (const AreaSpec& a : areas) reference_in_pairs |= a.Name() == reference_name;
  const size_t total_runs = areas.size() * resolutions.size() + (reference_in_pairs ? 0 : 1);
  if (!args.quiet) {
    const std::string what = input.dem ? std::to_string(input.dem->grid.width) + "×" +
                                             std::to_string(input.dem->grid.height) + " cells"
                                       : input.meshed->format_detail;
    std::fprintf(stderr,
                 "terrainfo converge: %s: %zu triangles (%s); %zu views (%s); %zu runs, "
                 "reference %s at %d px\n",
                 input.path.c_str(), mesh.NumTriangles(), what.c_str(), views_in_set,
                 view_sets.back().spec.c_str(), total_runs, reference_name.c_str(),
                 reference_resolution);
  }
  OutputDir out(args.out);

  size_t run = 0;
  auto announce = [&](const std::string& area, int res, const char* note) {
    ++run;
    if (!args.quiet) {
      std::fprintf(stderr, "converge: run %zu/%zu %s at %d px%s ...\n", run, total_runs,
                   area.c_str(), res, note);
    }
  };
  auto report = [&](const Row& r) {
    if (!args.quiet) {
      std::fprintf(stderr,
                   "converge: %s at %d px: %.3f ms/view, %.3g px per visible triangle, Spearman "
                   "I1 %.4f I2 %.4f I3 %.4f\n",
                   r.area.c_str(), r.resolution, r.ms_per_view, r.pixels_per_visible_triangle,
                   r.spearman[0], r.spearman[1], r.spearman[2]);
    }
  };

  // The reference first; only its scaled I1, I2, I3 (and its own row) are kept.
  Scaled reference;
  Row reference_row;
  {
    announce(reference_name, reference_resolution, " (reference)");
    const ChannelResult r = ComputeChannel(view_sets.back().cameras, mesh.NumTriangles(),
                                           reference_engine, channel_options);
    if (r.polygonal.used_views == 0) {
      throw InputError(input.path + ": no view of " + view_sets.back().spec +
                       " sees any triangle (check --cull and the view set)");
    }
    reference = ScaleMeasures(r.polygonal);
    reference_row = CompareWithReference(reference_name, reference_resolution, views_in_set, r,
                                         reference, args.threads);
    report(reference_row);
  }

  std::vector<Row> rows;
  if (!reference_in_pairs) rows.push_back(reference_row);
  for (size_t a = 0; a < areas.size(); ++a) {
    const std::string name = areas[a].Name();
    for (size_t k = 0; k < resolutions.size(); ++k) {
      if (name == reference_name && resolutions[k] == reference_resolution) {
        rows.push_back(reference_row);  // the reference run itself
        continue;
      }
      announce(name, resolutions[k], "");
      const ChannelResult r =
          ComputeChannel(view_sets[k].cameras, mesh.NumTriangles(), *engines[a], channel_options);
      rows.push_back(
          CompareWithReference(name, resolutions[k], views_in_set, r, reference, args.threads));
      report(rows.back());
    }
  }

  WriteTextFile(out.File("converge.csv").string(), CsvText(rows));
  WritePlot(out.File("converge.svg").string(), areas, resolutions, rows, reference_resolution,
            reference_name, view_sets.back().spec);
  json j;
  j["terrainfo_version"] = TERRAINFO_VERSION;
  j["command"] = "converge";
  if (input.dem) {
    j["input"] = {
        {"dem", fs::absolute(input.path).string()}, {"width", input.dem->grid.width},
        {"height", input.dem->grid.height},         {"valid_cells", input.dem->valid_cells},
        {"triangles", mesh.NumTriangles()},         {"geographic", input.dem->geographic},
        {"crs_name", mesh.frame.crs_name},          {"frame", mesh.frame.Describe()}};
  } else {
    j["input"] = input.Json();  // as in channel's summary.json, plus the frame line
    j["input"]["frame"] = mesh.frame.Describe();
    j["warnings"] = input.Warnings();
  }
  j["view_set"] = {{"spec", view_sets.back().spec},
                   {"views_in_set", views_in_set},
                   {"distance_factor", args.distance_factor}};
  j["engine"] = args.engine;
  j["engines"] = engines_json;  // per area mode, the engine that ran it
  j["cull"] = CullModeName(raster.cull);
  j["near_m"] = raster.near_m;
  j["tsallis_alpha"] = args.alpha;
  j["threads"] = args.threads;
  j["store_mb"] = args.store_mb;
  j["resolutions"] = resolutions;
  std::vector<std::string> area_names;
  for (const AreaSpec& a : areas) area_names.push_back(a.Name());
  j["area_modes"] = area_names;
  j["scaling_clip_fraction"] = kClipFraction;
  j["reference"] = RowJson(reference_row);
  json rows_json = json::array();
  for (const Row& r : rows) rows_json.push_back(RowJson(r));
  j["rows"] = rows_json;
  j["runs"] = total_runs;
  j["seconds_import"] = input.seconds;
  j["seconds"] = Since(t_start);
  j["outputs"] = {"summary.json", "converge.csv", "converge.svg"};
  // Names from the input (materials, paths) need not be UTF-8: invalid bytes become U+FFFD.
  WriteTextFile(out.File("summary.json").string(),
                j.dump(2, ' ', false, json::error_handler_t::replace) + "\n");
  out.Commit();
  if (!args.quiet) {
    std::fprintf(stderr, "terrainfo converge: %zu runs in %.1f s; outputs in %s\n", total_runs,
                 Since(t_start), out.destination().c_str());
  }
  return kExitOk;
}

}  // namespace

void AddConvergeCommand(CLI::App& app, Action& action) {
  auto a = std::make_shared<ConvergeArgs>();
  CLI::App* cmd = app.add_subcommand(
      "converge",
      "Convergence study: compute the channel of a DEM (--dem) or a mesh (--mesh) for every\n"
      "area mode and resolution and compare\n"
      "the scaled I1, I2, I3 with a reference (pixel counting at the finest resolution): Spearman\n"
      "rank correlation, mean absolute difference, cost in ms per view. Outputs in --out:\n"
      "converge.csv, converge.svg, summary.json (docs/cli.md).");
  AddInputOptions(*cmd, a->input);
  cmd->add_option("--views", a->views,
                  "View set: sphere:N, hemisphere:N or cap:N:EL0:EL1:AZ0:AZ1 (N = 12, 42, 162, "
                  "642, 2562, ...), or camera poses [FORMAT:]FILE, rendered at each resolution as "
                  "the photos' long side")
      ->required();
  cmd->add_option("--resolutions", a->resolutions,
                  "Comma-separated square image sides in pixels (16 to 16384, each once); the "
                  "finest, counted in pixels, is the reference")
      ->capture_default_str();
  cmd->add_option("--area", a->area,
                  "Comma-separated area modes to compare: pixels, analytic, supersample:K (K = 2 "
                  "to 16); each runs at every resolution")
      ->capture_default_str();
  cmd->add_option("--reference", a->reference,
                  "Area mode of the reference run at the finest resolution: pixels (the thesis's "
                  "count), supersample:K for pixel counting at K x the finest resolution when "
                  "the finest pixel run is itself not converged, or analytic (self-convergence, "
                  "for meshes too dense for either)")
      ->capture_default_str();
  cmd->add_option("--out", a->out, "Output folder (created; files written only on success)")
      ->required();
  cmd->add_option(
         "--engine", a->engine,
         "Visibility engine for every run: auto, raster, embree or osmesa (docs/engines.md)")
      ->capture_default_str();
  cmd->add_option("--cull", a->cull,
                  "Face handling: back (back faces neither count nor occlude) or none")
      ->capture_default_str();
  cmd->add_option("--alpha", a->alpha, "Tsallis entropic index (> 0, != 1)")->capture_default_str();
  cmd->add_option("--distance", a->distance_factor,
                  "Camera distance in bounding-sphere radii (> 1); fov = 2 asin(1/d)")
      ->capture_default_str();
  cmd->add_option("--near", a->near_m, "Near-plane distance in metres")->capture_default_str();
  cmd->add_option("--threads", a->threads, "Worker threads (0 = all cores)")->capture_default_str();
  cmd->add_option("--store-mb", a->store_mb,
                  "Memory budget in MiB for keeping the channel rows for pass 2; -1 = a quarter "
                  "of the RAM, 0 = re-render instead")
      ->capture_default_str();
  cmd->add_flag("--quiet,-q", a->quiet, "No progress on stderr (warnings and errors still print)");
  cmd->callback([a, &action] {
    RequireInput(a->input);
    action = [a] { return RunConverge(*a); };
  });
}

}  // namespace terrainfo::cli
