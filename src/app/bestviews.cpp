#include "src/app/bestviews.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <functional>
#include <limits>
#include <optional>
#include <utility>

#include "src/app/outputs.h"
#include "src/app/view_loading.h"
#include "src/channel/channel.h"
#include "src/channel/rasterizer.h"
#include "src/core/error.h"
#include "src/core/output_dir.h"
#include "src/core/progress.h"
#include "src/core/stop.h"
#include "src/core/text.h"
#include "src/render/renderer.h"
#include "src/select/merged_views.h"
#include "terrain/export.h"
#include "terrain/gis_sidecars.h"
#include "texture/image_io.h"
#include "texture/png_plot.h"
#include "texture/shading.h"
#include "texture/svg_plot.h"
#include "viewsets/footprints.h"
#include "viewsets/georef.h"
#include "viewsets/raycast.h"

namespace terrainfo::app {

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string ChannelPath(const std::string& given) {
  const fs::path p(given);
  return fs::is_directory(p) ? (p / "channel.tfc").string() : p.string();
}

// A channel file with its metadata parsed.
struct LoadedChannel {
  std::string path;
  ChannelFile file;
  json meta;
  std::vector<Camera> cameras;
  std::vector<std::string> names;
};

// `read`: how the file is read (a distribution: each process keeps its own rows).
LoadedChannel LoadChannel(
    const std::string& given,
    const std::function<ChannelFile(const std::string&)>& read = ReadChannelFile) {
  LoadedChannel c;
  c.path = ChannelPath(given);
  c.file = read(c.path);
  CheckStop();
  c.meta = json::parse(c.file.header.metadata_json, nullptr, false);
  if (c.meta.is_discarded() || !c.meta.contains("cameras") ||
      c.meta["cameras"].size() != c.file.header.num_views) {
    ThrowInput(c.path, "corrupt: the metadata block is not the expected JSON");
  }
  for (const json& j : c.meta["cameras"]) {
    Camera cam;
    cam.name = j.at("name").get<std::string>();
    cam.center = {j["center"][0].get<double>(), j["center"][1].get<double>(),
                  j["center"][2].get<double>()};
    for (int k = 0; k < 9; ++k) cam.cam_from_world[k] = j["cam_from_world"][k].get<double>();
    cam.fx = j["fx"].get<double>(), cam.fy = j["fy"].get<double>();
    cam.cx = j["cx"].get<double>(), cam.cy = j["cy"].get<double>();
    cam.width = j["width"].get<int>(), cam.height = j["height"].get<int>();
    c.names.push_back(cam.name);
    c.cameras.push_back(cam);
  }
  return c;
}

// The terrain the channel was computed on: the given input when there is one, else the path
// recorded in the file; checked against the file's mesh fingerprint.
JobInput LoadTerrain(const LoadedChannel& c, const InputOptions& given) {
  InputOptions a = given;
  if (a.dem.empty() && a.mesh.empty()) {
    const json& in = c.meta["input"];
    (in.value("kind", "") == "dem" ? a.dem : a.mesh) = in.value("path", "");
    a.repair = in.value("repair", false);
    if (!a.dem.empty()) a.dem_options = RecordedDemOptions(in);
    a.allow_missing_textures = in.value("allow_missing_textures", false);
    a.allow_outside_textures = in.value("allow_outside_textures", false);
    if (!fs::exists(a.dem.empty() ? a.mesh : a.dem)) {
      ThrowInput(c.path, "its terrain " + (a.dem.empty() ? a.mesh : a.dem) +
                             " is not there any more; give it with " + OptionName("dem") + " or " +
                             OptionName("mesh"));
    }
  }
  JobInput input = LoadInput(a);
  CheckChannelMesh(c.path, c.file.header, input.mesh());
  return input;
}

std::string StepsCsv(const std::vector<BestViewsStep>& steps,
                     const std::vector<std::string>& names) {
  std::string s = "rank,view,name,gain,cumulative_gain,coverage\n";
  for (size_t r = 0; r < steps.size(); ++r) {
    const BestViewsStep& st = steps[r];
    s += std::to_string(r + 1) + "," + std::to_string(st.view) + "," + names[st.view];
    for (double x : {st.gain, st.cumulative_gain, st.coverage}) {
      s += ",";
      AppendCsvNumber(s, x);
    }
    s += "\n";
  }
  return s;
}

// The curves of one selection: gain and cumulative gain as fractions of Σ I'k, and coverage.
std::vector<Series> Curves(const BestViewsResult& r, const std::string& prefix) {
  Series gain{prefix + "gain", {}, {}}, cum{prefix + "cumulative gain", {}, {}},
      cov{prefix + "coverage", {}, {}};
  const double norm = r.total_importance > 0 ? r.total_importance : 1.0;
  for (size_t k = 0; k < r.steps.size(); ++k) {
    const double x = static_cast<double>(k + 1);
    gain.x.push_back(x), gain.y.push_back(r.steps[k].gain / norm);
    cum.x.push_back(x), cum.y.push_back(r.steps[k].cumulative_gain / norm);
    cov.x.push_back(x), cov.y.push_back(r.steps[k].coverage);
  }
  return {gain, cum, cov};
}

void WritePlots(OutputDir& out, const std::string& stem, const std::vector<Series>& series,
                const std::string& title) {
  PlotOptions o;
  o.title = title;
  o.x_label = "rank (views selected)";
  o.y_label = "gain / sum of I'k; coverage";
  o.y_min = 0;
  o.y_max = 1;
  o.x_min = 0;
  WriteSvgLinePlot(out.File(stem + ".svg").string(), series, o);
  WritePngLinePlot(out.File(stem + ".png").string(), series, o);
}

json StepProperties(size_t rank, const BestViewsStep& st, const std::string& name) {
  return {{"rank", rank},
          {"view", st.view},
          {"name", name},
          {"gain", st.gain},
          {"cumulative_gain", st.cumulative_gain},
          {"coverage", st.coverage}};
}

double FinalCoverage(const BestViewsResult& r) {
  return r.steps.empty() ? r.initial_coverage : r.steps.back().coverage;
}

json StepsJson(const BestViewsResult& r) {
  return {{"selected", r.steps.size()},
          {"stop_reason", r.stop_reason},
          {"initial_coverage", r.initial_coverage},
          {"final_coverage", FinalCoverage(r)},
          {"total_importance", r.total_importance}};
}

void WriteMeshOutputs(OutputDir& out, const JobInput& input, const ChannelTriangleStats& stats,
                      const std::vector<double>& importance, const BestViewsResult& r) {
  const Mesh& mesh = input.mesh();
  const size_t nz = mesh.NumTriangles();
  std::vector<double> view(nz, kNaN), rank(nz, kNaN), covered(nz), seen(nz), imp(nz);
  size_t views = 0;
  for (const BestViewsStep& st : r.steps) views = std::max(views, st.view + 1);
  std::vector<double> rank_by_view(views, kNaN);
  for (size_t k = 0; k < r.steps.size(); ++k) {
    rank_by_view[r.steps[k].view] = static_cast<double>(k + 1);
  }
  for (size_t z = 0; z < nz; ++z) {
    if (r.best_view[z] >= 0) {
      view[z] = static_cast<double>(r.best_view[z]);
      rank[z] = rank_by_view[static_cast<size_t>(r.best_view[z])];
    }
    covered[z] = r.covered[z];
    seen[z] = stats.seen[z];
    imp[z] = stats.seen[z] ? importance[z] : kNaN;
  }
  // The measures also per vertex (area-weighted means of the incident triangles, NaN ignored) for
  // tools that show vertex fields only; the integer-like fields stay per face.
  const std::vector<FaceField> faces = {
      {"best_view", view},  {"best_rank", rank}, {"quality", r.best_quality},
      {"covered", covered}, {"seen", seen},      {"importance", imp}};
  const std::vector<FaceField> vertices = {{"quality", VertexValues(mesh, r.best_quality)},
                                           {"importance", VertexValues(mesh, imp)}};
  WritePly(out.File("assignment.ply").string(), mesh, faces, vertices, "quality");
  WriteVtp(out.File("assignment.vtp").string(), mesh, faces, vertices);
  std::vector<uint8_t> uncovered(nz);
  for (size_t z = 0; z < nz; ++z) uncovered[z] = !r.covered[z];
  std::vector<size_t> kept;
  const Mesh sub = SubMesh(mesh, uncovered, kept);
  std::vector<double> sub_seen, sub_tri, sub_q;
  for (size_t z : kept) {
    sub_seen.push_back(stats.seen[z]);
    sub_tri.push_back(static_cast<double>(z));
    sub_q.push_back(r.best_quality[z]);
  }
  const std::vector<FaceField> sub_faces = {
      {"triangle", sub_tri}, {"seen", sub_seen}, {"quality", sub_q}};
  const std::vector<FaceField> sub_vertices = {{"quality", VertexValues(sub, sub_q)}};
  WritePly(out.File("uncovered.ply").string(), sub, sub_faces, sub_vertices, "quality");
  WriteVtp(out.File("uncovered.vtp").string(), sub, sub_faces, sub_vertices);
  WriteFrameJson(out.File("frame.json").string(), mesh.frame,
                 {{"assignment.ply", MeshAxes::kZUp},
                  {"assignment.vtp", MeshAxes::kZUp},
                  {"uncovered.ply", MeshAxes::kZUp},
                  {"uncovered.vtp", MeshAxes::kZUp}});
  if (input.dem) {
    std::vector<double> cov(nz);
    for (size_t z = 0; z < nz; ++z) cov[z] = stats.seen[z] ? (r.covered[z] ? 1.0 : 0.0) : kNaN;
    const std::vector<double> cells = CellValues(input.dem->grid, cov);
    WriteGeoTiff(out.File("coverage.tif").string(), input.dem->grid, cells, -9999.0, "coverage");
    WriteQgisStyle(out.File("coverage.qml").string(), FiniteRange(cells, true),
                   "covered by the selected views (1), seen but not covered (0)");
  }
}

// footprints.geojson of a photo set: the selected views' footprints, in rank order.
void WriteSelectedFootprints(OutputDir& out, const LoadedChannel& c, const Mesh& mesh,
                             const BestViewsResult& r) {
  const RayCaster caster(mesh);
  json fc = FeatureCollection("selected footprints", mesh.frame);
  for (size_t k = 0; k < r.steps.size(); ++k) {
    const Camera& cam = c.cameras[r.steps[k].view];
    fc["features"].push_back({{"type", "Feature"},
                              {"properties", StepProperties(k + 1, r.steps[k], cam.name)},
                              {"geometry", FootprintGeometry(cam, caster, mesh.frame)}});
  }
  const std::string geojson = out.File("footprints.geojson").string();  // listed first
  WriteFeatureFiles(fc, mesh.frame, geojson, out.File("footprints.gpkg").string());
}

// render_RANK_NAME.png of each selected view (its camera from the channel file), shaded with the
// grey of I2 (docs/method.md §6, p = 1; unseen triangles dark blue). Returns summary.json
// "renders".
json WriteRenders(OutputDir& out, const LoadedChannel& c, const Mesh& mesh,
                  const ChannelTriangleStats& stats, const BestViewsResult& r) {
  if (r.steps.empty()) return json::array();
  if (const auto why = OffscreenUnavailable()) {
    Warn("renders of the selected views skipped: " + *why);
    return "not written: " + *why;
  }
  RenderScene scene;
  scene.mesh = &mesh;
  scene.triangle_grey = GreyShading(stats.i2, 1.0);
  json renders = json::array();
  for (size_t k = 0; k < r.steps.size(); ++k) {
    const Camera& cam = c.cameras[r.steps[k].view];
    std::string name = cam.name;
    for (char& ch : name) {
      if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '-' && ch != '_' && ch != '.')
        ch = '_';
    }
    const std::string file = "render_" + std::to_string(k + 1) + "_" + name + ".png";
    const RenderResult rr = RenderView(scene, cam);
    WritePng(out.File(file).string(), rr.image);
    renders.push_back({{"rank", k + 1},
                       {"view", cam.name},
                       {"file", file},
                       {"shading", "grey i2"},
                       {"seconds", rr.seconds}});
  }
  return renders;
}

// The chapter-5 selections: I1 and EI1 greedy of the merged set, and the exploratory tours.
void WriteChapter5(OutputDir& out, const LoadedChannel& c, const ChannelTriangleStats& stats,
                   const BestviewsOptions& a, const BestViewsOptions& o, json& summary) {
  const SparseChannel& ch = c.file.channel;
  const std::vector<double> imp2 = ScaledImportance(stats, ViewScore::kVq2);
  const std::vector<double> imp3 = ScaledImportance(stats, ViewScore::kVq3);
  const auto write = [&](const std::string& name, const std::vector<MergedStep>& steps) {
    std::string s = "rank,view,name,information_bits,coverage\n";
    std::vector<size_t> views;
    for (size_t r = 0; r < steps.size(); ++r) {
      views.push_back(steps[r].view);
      s += std::to_string(r + 1) + "," + std::to_string(steps[r].view) + "," +
           c.names[steps[r].view] + ",";
      AppendCsvNumber(s, steps[r].information);
      s += ",";
      AppendCsvNumber(s, CoverageOf(stats, CoveredBy(ch, stats, views, o.criterion)));
      s += "\n";
    }
    WriteTextFile(out.File(name).string(), s);
    summary["chapter5"][name] = steps.size();
  };
  write("selection_i1.csv", GreedyMergedInformation(ch, TargetDistribution(ch, {}), o.max_views));
  write("selection_ei1_i2.csv",
        GreedyMergedInformation(ch, TargetDistribution(ch, imp2), o.max_views));
  write("selection_ei1_i3.csv",
        GreedyMergedInformation(ch, TargetDistribution(ch, imp3), o.max_views));
  std::vector<std::vector<size_t>> neighbours;
  if (c.meta["views"].value("photos", false)) {
    std::vector<Vec3d> centres;
    for (const Camera& cam : c.cameras) centres.push_back(cam.center);
    neighbours = NearestNeighbours(centres);
  } else {
    const json& sc = c.meta["views"]["sphere_center"];
    const Vec3d centre{sc[0].get<double>(), sc[1].get<double>(), sc[2].get<double>()};
    std::vector<Vec3d> dirs;
    for (const Camera& cam : c.cameras) dirs.push_back(cam.center - centre);
    neighbours = SphereNeighbours(dirs);
  }
  const double stop2 = a.tour_stop >= 0 ? a.tour_stop : 0.25,
               stop3 = a.tour_stop >= 0 ? a.tour_stop : 0.15;
  write("tour_ei1_i2.csv",
        ExploratoryTour(ch, TargetDistribution(ch, imp2), neighbours, o.max_views, stop2));
  write("tour_ei1_i3.csv",
        ExploratoryTour(ch, TargetDistribution(ch, imp3), neighbours, o.max_views, stop3));
  summary["chapter5"]["tour_stop_i2"] = stop2;
  summary["chapter5"]["tour_stop_i3"] = stop3;
}

// The candidate views at the channel's resolution and distance; an error in the view set names
// candidates, not the views field.
ViewSet LoadCandidates(const LoadedChannel& c, const Mesh& mesh, const std::string& spec) {
  ViewLoadOptions load;
  load.views = spec;
  load.resolution_px = c.meta["raster"].value("resolution", 640);
  load.distance_factor = c.meta["views"].value("distance_factor", 3.0);
  try {
    return LoadJobViews(load, mesh, MakeViewSourceOptions(load));
  } catch (const FieldError& e) {
    if (e.field() != "view_spec") throw;
    throw FieldError("candidates", e.value(), e.expected());
  }
}

// Candidates: render the candidate views, merge them with the flown set, and select among the
// candidates what best covers what the flown set left uncovered or poorly seen.
void RunCandidates(OutputDir& out, const LoadedChannel& c, const JobInput& input,
                   const BestviewsOptions& a, const BestViewsOptions& o, json& summary,
                   const JobProgress& progress) {
  const Mesh& mesh = input.mesh();
  const json& raster_meta = c.meta["raster"];
  const ViewSet cands = LoadCandidates(c, mesh, a.candidates);
  RasterOptions raster;
  raster.area = ParseAreaSpec(raster_meta.value("area", "analytic"));
  raster.cull = ParseCullMode(raster_meta.value("cull", "back"));
  raster.near_m = raster_meta.value("near_m", 1e-3);
  raster.Check();
  SparseChannel merged = c.file.channel;
  const size_t flown = merged.NumViews();
  {
    const RasterEngine engine(mesh, raster);
    const auto counter = progress.Start("candidate views", cands.cameras.size());
    ForEachViewOrdered(cands.cameras, engine, ResolveThreads(a.threads),
                       [&](size_t, const ViewHits& hits) {
                         merged.AppendRow(hits);
                         counter->Add();
                       });
    counter->Finish();
  }
  const ChannelTriangleStats stats = ComputeTriangleStats(merged);
  const std::vector<double> importance = ScaledImportance(stats, o.score);
  std::vector<size_t> flown_views(flown);
  for (size_t v = 0; v < flown; ++v) flown_views[v] = v;
  const std::vector<uint8_t> covered = CoveredBy(merged, stats, flown_views, o.criterion);
  std::vector<uint8_t> allowed(merged.NumViews(), 0);
  std::fill(allowed.begin() + static_cast<std::ptrdiff_t>(flown), allowed.end(), 1);
  BestViewsOptions co = o;
  co.coverage_target = 1.0;  // planning: as much as the candidates can add, up to max_views
  const BestViewsResult r = SelectBestViews(merged, stats, importance, co, &allowed, &covered);

  std::string csv = "rank,candidate,name,x,y,z,gain,cumulative_gain,coverage\n";
  const RayCaster caster(mesh);
  json fc = FeatureCollection("candidates", mesh.frame);
  for (size_t k = 0; k < r.steps.size(); ++k) {
    const BestViewsStep& st = r.steps[k];
    const Camera& cam = cands.cameras[st.view - flown];
    const Vec3d p = MeshToGis(mesh.frame, cam.center);
    csv += std::to_string(k + 1) + "," + std::to_string(st.view - flown) + "," + cam.name;
    for (double x : {p.x, p.y, p.z, st.gain, st.cumulative_gain, st.coverage}) {
      csv += ",";
      AppendCsvNumber(csv, x);
    }
    csv += "\n";
    json props = StepProperties(k + 1, st, cam.name);
    props["candidate"] = st.view - flown;
    props.erase("view");
    json point = {{"type", "Feature"},
                  {"properties", props},
                  {"geometry", {{"type", "Point"}, {"coordinates", {p.x, p.y, p.z}}}}};
    props["kind"] = "footprint";
    point["properties"]["kind"] = "position";
    fc["features"].push_back(point);
    fc["features"].push_back({{"type", "Feature"},
                              {"properties", props},
                              {"geometry", FootprintGeometry(cam, caster, mesh.frame)}});
  }
  WriteTextFile(out.File("candidates.csv").string(), csv);
  const std::string geojson = out.File("candidates.geojson").string();  // listed first
  WriteFeatureFiles(fc, mesh.frame, geojson, out.File("candidates.gpkg").string());
  json j = StepsJson(r);
  j["spec"] = cands.spec;
  j["candidate_views"] = cands.cameras.size();
  j["coverage_flown"] = r.initial_coverage;
  j["coverage_gained"] = FinalCoverage(r) - r.initial_coverage;
  j["note"] = "coverage relative to the best view of flown and candidate views together";
  summary["candidates"] = j;
}

BestviewsResult RunCompare(const BestviewsOptions& a, const BestViewsOptions& o) {
  const Stopwatch clock;
  OutputDir out(a.out);
  std::vector<Series> series;
  std::string csv = "set,rank,view,name,gain,cumulative_gain,coverage\n";
  json summary = NewSummary("bestviews --compare");
  summary.update({{"score", ViewScoreName(o.score)},
                  {"criterion", o.criterion.Name()},
                  {"n", o.max_views},
                  {"coverage_target", o.coverage_target},
                  {"sets", json::array()}});
  std::vector<uint64_t> prints;
  for (size_t i = 0; i < 2; ++i) {
    const LoadedChannel c = LoadChannel(a.compare[i]);
    prints.push_back(c.file.header.mesh_fingerprint);
    const ChannelTriangleStats stats = ComputeTriangleStats(c.file.channel);
    const std::vector<double> imp = ScaledImportance(stats, o.score);
    const BestViewsResult r = SelectBestViews(c.file.channel, stats, imp, o);
    std::string label = c.meta["views"].value("spec", a.compare[i]);
    if (c.meta["views"].value("photos", false)) label = fs::path(label).filename().string();
    for (Series& s : Curves(r, label + ": ")) series.push_back(std::move(s));
    const std::string rows = StepsCsv(r.steps, c.names);
    for (size_t p = rows.find('\n') + 1; p < rows.size();) {
      const size_t e = rows.find('\n', p);
      csv += std::string(i == 0 ? "A" : "B") + "," + rows.substr(p, e - p + 1);
      p = e + 1;
    }
    json s = StepsJson(r);
    s["set"] = i == 0 ? "A" : "B";
    s["channel"] = c.path;
    s["views"] = label;
    summary["sets"].push_back(s);
  }
  if (prints[0] != prints[1]) {
    Warn(OptionName("compare") + ": the two channels were computed on different meshes");
  }
  summary["same_mesh"] = prints[0] == prints[1];
  WriteTextFile(out.File("compare.csv").string(), csv);
  WritePlots(
      out, "compare", series,
      std::string("N best views (") + ViewScoreName(o.score) + ", " + o.criterion.Name() + ")");
  WriteSummary(out, summary);
  out.Commit();
  BestviewsResult result;
  result.out = a.out;
  result.compared = true;
  result.wrote = true;
  result.seconds = clock.Seconds();
  result.summary = std::move(summary);
  return result;
}

}  // namespace

BestViewsOptions BestviewsOptions::Selection() const {
  BestViewsOptions o;
  o.score = ParseViewScore(score);
  o.criterion = ParseCriterion(criterion);
  if (max_views < 1) {
    throw FieldError("max_views", std::to_string(max_views), "expected at least 1 view");
  }
  o.max_views = static_cast<size_t>(max_views);
  o.coverage_target = coverage_target;
  o.threads = threads;
  o.Check();
  return o;
}

void BestviewsOptions::Check() const {
  if (channel.empty() == compare.empty()) {
    throw InputError("give either " + OptionName("channel") + " DIR or " + OptionName("compare") +
                     " DIR_A DIR_B");
  }
  if (!compare.empty() && compare.size() != 2) {
    throw FieldError("compare", std::to_string(compare.size()) + " folders",
                     "expected two, DIR_A DIR_B");
  }
  Selection();
  if (tour_stop != -1 && !(tour_stop >= 0 && tour_stop < 1)) {
    throw FieldError("tour_stop", FormatDouble(tour_stop), "expected a fraction in [0, 1)");
  }
  if (out.empty()) throw FieldError("out", "", "an output folder is required");
}

BestviewsResult RunBestviews(const BestviewsOptions& a, const JobProgress& progress) {
  NamedInputs inputs = {{OptionName("channel"), a.channel}};
  for (const std::string& c : a.compare) inputs.emplace_back(OptionName("compare"), c);
  for (const auto& i : RecordedInputs(OptionName("channel"), a.channel)) inputs.push_back(i);
  GuardOutput(a.out, inputs);
  a.Check();
  const BestViewsOptions o = a.Selection();
  // A distribution spreads the selection over its processes (docs/mpi.md); compare, chapter5 and
  // candidates need the whole channel in one.
  BestviewsDistribution* const spread =
      a.distribution && a.distribution->Spreads(a) ? a.distribution.get() : nullptr;
  if (!a.compare.empty()) return RunCompare(a, o);
  const Stopwatch clock;
  const LoadedChannel c =
      spread ? LoadChannel(a.channel, [&](const std::string& path) { return spread->Read(path); })
             : LoadChannel(a.channel);
  const double seconds_read = clock.Seconds();
  const JobInput input = LoadTerrain(c, a.input);
  CheckStop();
  const Mesh& mesh = input.mesh();
  // A distribution's leader creates the output folder after the selection: a process failing in
  // it leaves nothing behind.
  std::optional<OutputDir> staged;
  if (!spread) staged.emplace(a.out);

  const Stopwatch select_clock;
  const SparseChannel& ch = c.file.channel;
  size_t views_in_channel = ch.NumViews(), nonzeros = ch.NumNonzeros();
  ChannelTriangleStats stats;
  std::vector<double> importance;
  BestViewsResult r;
  json mpi;
  if (spread) {
    DistributedSelection d = spread->Select(o);
    stats = std::move(d.stats);
    importance = std::move(d.importance);
    r = std::move(d.result);
    views_in_channel = d.views_in_channel, nonzeros = d.nonzeros;
    mpi = std::move(d.mpi);
  } else {
    stats = ComputeTriangleStats(ch);
    importance = ScaledImportance(stats, o.score);
    r = SelectBestViews(ch, stats, importance, o);
  }
  const double seconds_select = select_clock.Seconds();
  BestviewsResult result;
  result.out = a.out;
  result.selected = r.steps.size();
  result.stop_reason = r.stop_reason;
  result.coverage = FinalCoverage(r);
  if (!staged) {
    if (!spread->Leader()) return result;  // the leader writes the outputs
    staged.emplace(a.out);
  }
  OutputDir& out = *staged;

  WriteTextFile(out.File("bestviews.csv").string(), StepsCsv(r.steps, c.names));
  WritePlots(out, "bestviews", Curves(r, ""),
             std::string("N best views of ") + c.meta["views"].value("spec", "") + " (" +
                 ViewScoreName(o.score) + ", " + o.criterion.Name() + ")");
  CheckStop();
  WriteMeshOutputs(out, input, stats, importance, r);
  CheckStop();
  if (c.meta["views"].value("photos", false)) WriteSelectedFootprints(out, c, mesh, r);
  json summary = NewSummary("bestviews");
  summary.update({{"channel", c.path},
                  {"views", c.meta["views"].value("spec", "")},
                  {"terrain", input.path},
                  {"score", ViewScoreName(o.score)},
                  {"criterion", o.criterion.Name()},
                  {"n", o.max_views},
                  {"coverage_target", o.coverage_target},
                  {"views_in_channel", views_in_channel},
                  {"triangles", ch.num_triangles},
                  {"seen_triangles", std::count(stats.seen.begin(), stats.seen.end(), 1)},
                  {"nonzeros", nonzeros},
                  {"channel_file_bytes", c.file.file_bytes},
                  {"seconds_read", seconds_read},
                  {"seconds_select", seconds_select}});
  summary.update(StepsJson(r));
  if (spread) summary["mpi"] = mpi;
  CheckStop();
  if (a.chapter5) WriteChapter5(out, c, stats, a, o, summary);
  CheckStop();
  if (!a.candidates.empty()) RunCandidates(out, c, input, a, o, summary, progress);
  CheckStop();
  summary["renders"] = WriteRenders(out, c, mesh, stats, r);
  CheckStop();
  summary["seconds"] = clock.Seconds();
  WriteSummary(out, summary);
  out.Commit();
  result.wrote = true;
  result.seconds = clock.Seconds();
  result.summary = std::move(summary);
  return result;
}

}  // namespace terrainfo::app
