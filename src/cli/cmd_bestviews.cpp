// terrainfo bestviews: N best views with coverage-quality discarding from a kept channel
// (SPEC.md §7), the chapter-5 selections, two view sets compared, and survey planning with
// candidate viewpoints (docs/bestviews.md).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <functional>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "channel/channel.h"
#include "channel/channel_file.h"
#include "channel/rasterizer.h"
#include "cli/commands.h"
#include "cli/input.h"
#include "cli/outputs.h"
#include "core/error.h"
#include "core/output_dir.h"
#include "core/progress.h"
#include "core/text.h"
#include "render/renderer.h"
#include "select/best_views.h"
#include "select/merged_views.h"
#include "terrain/export.h"
#include "texture/image_io.h"
#include "texture/png_plot.h"
#include "texture/shading.h"
#include "texture/svg_plot.h"
#include "viewsets/georef.h"
#include "viewsets/load_views.h"
#include "viewsets/poses.h"
#ifdef TERRAINFO_WITH_MPI
#include "mpi/best_views_mpi.h"
#include "mpi/session.h"
#endif

namespace terrainfo::cli {

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct BestviewsArgs {
  std::string channel;               // --channel DIR (or the .tfc file)
  std::vector<std::string> compare;  // --compare DIR_A DIR_B
  std::string score = "vq1", criterion = "quality:0.5", candidates;
  int n = 10;
  double coverage = 0.9;
  bool chapter5 = false;
  double tour_stop = -1;  // -1: 0.25 with I'2, 0.15 with I'3 (thesis §5.4.2)
  int threads = 0;
  InputArgs input;  // --dem/--mesh: the terrain, when it is no longer where the channel file says
  bool quiet = false;
  std::string out;
};

double Since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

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

// `read`: how the file is read (across MPI ranks: each rank keeps its own rows, docs/mpi.md).
LoadedChannel LoadChannel(
    const std::string& given,
    const std::function<ChannelFile(const std::string&)>& read = ReadChannelFile) {
  LoadedChannel c;
  c.path = ChannelPath(given);
  c.file = read(c.path);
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

// The terrain the channel was computed on: --dem/--mesh when given, else the path recorded in
// the file; checked against the file's mesh fingerprint.
JobInput LoadTerrain(const LoadedChannel& c, const InputArgs& given) {
  InputArgs a = given;
  if (a.dem.empty() && a.mesh.empty()) {
    const json& in = c.meta["input"];
    (in.value("kind", "") == "dem" ? a.dem : a.mesh) = in.value("path", "");
    a.repair = in.value("repair", false);
    a.allow_missing_textures = in.value("allow_missing_textures", false);
    a.allow_outside_textures = in.value("allow_outside_textures", false);
    if (!fs::exists(a.dem.empty() ? a.mesh : a.dem)) {
      ThrowInput(c.path, "its terrain " + (a.dem.empty() ? a.mesh : a.dem) +
                             " is not there any more; give it with --dem or --mesh");
    }
  }
  JobInput input = LoadInput(a);
  CheckChannelMesh(c.path, c.file.header, input.mesh());
  return input;
}

BestViewsOptions MakeOptions(const BestviewsArgs& a) {
  BestViewsOptions o;
  o.score = ParseViewScore(a.score);
  o.criterion = ParseCriterion(a.criterion);
  if (a.n < 1) throw InputError("--n " + std::to_string(a.n) + ": expected at least 1 view");
  o.max_views = static_cast<size_t>(a.n);
  o.coverage_target = a.coverage;
  o.Check();
  return o;
}

std::string StepsCsv(const std::vector<BestViewsStep>& steps,
                     const std::vector<std::string>& names) {
  std::string s = "rank,view,name,gain,cumulative_gain,coverage\n";
  for (size_t r = 0; r < steps.size(); ++r) {
    const BestViewsStep& st = steps[r];
    s += std::to_string(r + 1) + "," + std::to_string(st.view) + "," + names[st.view] + ",";
    AppendDouble(s, st.gain);
    s += ",";
    AppendDouble(s, st.cumulative_gain);
    s += ",";
    AppendDouble(s, st.coverage);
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

json GeoJsonCrs(const Frame& f) {
  if (f.local_enu || f.crs_name.rfind("EPSG:", 0) != 0) return nullptr;
  return {{"type", "name"},
          {"properties", {{"name", "urn:ogc:def:crs:EPSG::" + f.crs_name.substr(5)}}}};
}

// The footprint polygon of a camera in GIS coordinates (counter-clockwise, closed), or null.
json FootprintGeometry(const Camera& c, const RayCaster& caster, const Frame& frame) {
  std::vector<Vec3d> ring;
  for (const Vec3d& p : Footprint(c, caster, 16)) ring.push_back(MeshToGis(frame, p));
  if (ring.size() < 3) return nullptr;
  double area2 = 0;
  for (size_t k = 0; k < ring.size(); ++k) {
    const Vec3d &a = ring[k], &b = ring[(k + 1) % ring.size()];
    area2 += a.x * b.y - b.x * a.y;
  }
  if (area2 < 0) std::reverse(ring.begin(), ring.end());
  ring.push_back(ring.front());
  json coords = json::array();
  for (const Vec3d& p : ring) coords.push_back(json::array({p.x, p.y}));
  return {{"type", "Polygon"}, {"coordinates", json::array({coords})}};
}

json FeatureCollection(const std::string& name, const Frame& frame) {
  json fc = {{"type", "FeatureCollection"}, {"name", name}, {"features", json::array()}};
  if (const json crs = GeoJsonCrs(frame); !crs.is_null()) fc["crs"] = crs;
  return fc;
}

json StepProperties(size_t rank, const BestViewsStep& st, const std::string& name) {
  return {{"rank", rank},
          {"view", st.view},
          {"name", name},
          {"gain", st.gain},
          {"cumulative_gain", st.cumulative_gain},
          {"coverage", st.coverage}};
}

// The mesh of the triangles flagged in `keep`, vertices compacted, same frame.
Mesh SubMesh(const Mesh& mesh, const std::vector<uint8_t>& keep, std::vector<size_t>& kept) {
  Mesh sub;
  sub.frame = mesh.frame;
  std::vector<uint32_t> remap(mesh.NumVertices(), 0xFFFFFFFFu);
  for (size_t z = 0; z < mesh.NumTriangles(); ++z) {
    if (!keep[z]) continue;
    std::array<uint32_t, 3> t{};
    for (int k = 0; k < 3; ++k) {
      uint32_t& r = remap[mesh.triangles[z][k]];
      if (r == 0xFFFFFFFFu) {
        r = static_cast<uint32_t>(sub.vertices.size());
        sub.vertices.push_back(mesh.vertices[mesh.triangles[z][k]]);
      }
      t[k] = r;
    }
    sub.triangles.push_back(t);
    kept.push_back(z);
  }
  return sub;
}

void WriteMeshOutputs(OutputDir& out, const JobInput& input, const ChannelTriangleStats& stats,
                      const std::vector<double>& importance, const BestViewsResult& r,
                      std::vector<std::string>& outputs) {
  const Mesh& mesh = input.mesh();
  const size_t nz = mesh.NumTriangles();
  std::vector<double> view(nz, kNaN), rank(nz, kNaN), covered(nz), seen(nz), imp(nz);
  size_t views = 0;
  for (const BestViewsStep& st : r.steps) views = std::max(views, st.view + 1);
  std::vector<double> rank_by_view(views, kNaN);
  for (size_t k = 0; k < r.steps.size(); ++k)
    rank_by_view[r.steps[k].view] = static_cast<double>(k + 1);
  for (size_t z = 0; z < nz; ++z) {
    if (r.best_view[z] >= 0) {
      view[z] = static_cast<double>(r.best_view[z]);
      rank[z] = rank_by_view[static_cast<size_t>(r.best_view[z])];
    }
    covered[z] = r.covered[z];
    seen[z] = stats.seen[z];
    imp[z] = stats.seen[z] ? importance[z] : kNaN;
  }
  WritePly(out.File("assignment.ply").string(), mesh,
           {{"best_view", view},
            {"best_rank", rank},
            {"quality", r.best_quality},
            {"covered", covered},
            {"seen", seen},
            {"importance", imp}});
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
  WritePly(out.File("uncovered.ply").string(), sub,
           {{"triangle", sub_tri}, {"seen", sub_seen}, {"quality", sub_q}});
  outputs.insert(outputs.end(), {"assignment.ply", "uncovered.ply"});
  if (input.dem) {
    std::vector<double> cov(nz);
    for (size_t z = 0; z < nz; ++z) cov[z] = stats.seen[z] ? (r.covered[z] ? 1.0 : 0.0) : kNaN;
    WriteGeoTiff(out.File("coverage.tif").string(), input.dem->grid,
                 CellValues(input.dem->grid, cov), -9999.0,
                 "covered by the selected views (1), seen but not covered (0)");
    outputs.push_back("coverage.tif");
  }
}

// render_RANK_NAME.png of each selected view (its camera from the channel file), shaded with the
// grey of I2 (SPEC.md §6, p = 1; unseen triangles dark blue). Returns summary.json "renders".
json WriteRenders(OutputDir& out, const LoadedChannel& c, const Mesh& mesh,
                  const ChannelTriangleStats& stats, const BestViewsResult& r,
                  std::vector<std::string>& outputs) {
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
    outputs.push_back(file);
    renders.push_back({{"rank", k + 1},
                       {"view", cam.name},
                       {"file", file},
                       {"shading", "grey i2"},
                       {"seconds", rr.seconds}});
  }
  return renders;
}

json StepsJson(const BestViewsResult& r) {
  return {{"selected", r.steps.size()},
          {"stop_reason", r.stop_reason},
          {"initial_coverage", r.initial_coverage},
          {"final_coverage", r.steps.empty() ? r.initial_coverage : r.steps.back().coverage},
          {"total_importance", r.total_importance}};
}

// The chapter-5 selections: I1 and EI1 greedy of the merged set, and the exploratory tours.
void WriteChapter5(OutputDir& out, const LoadedChannel& c, const ChannelTriangleStats& stats,
                   const BestviewsArgs& a, const BestViewsOptions& o, json& summary,
                   std::vector<std::string>& outputs) {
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
      AppendDouble(s, steps[r].information);
      s += ",";
      AppendDouble(s, CoverageOf(stats, CoveredBy(ch, stats, views, o.criterion)));
      s += "\n";
    }
    WriteTextFile(out.File(name).string(), s);
    outputs.push_back(name);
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

// --candidates: render the candidate views, merge them with the flown set, and select among the
// candidates what best covers what the flown set left uncovered or poorly seen.
void RunCandidates(OutputDir& out, const LoadedChannel& c, const JobInput& input,
                   const BestviewsArgs& a, const BestViewsOptions& o, json& summary,
                   std::vector<std::string>& outputs) {
  const Mesh& mesh = input.mesh();
  const json& raster_meta = c.meta["raster"];
  ChannelArgs ca;
  ca.views = a.candidates;
  ca.resolution_px = raster_meta.value("resolution", 640);
  ca.distance_factor = c.meta["views"].value("distance_factor", 3.0);
  ViewSet cands;
  try {
    cands = LoadChannelViews(ca, mesh, MakeViewSourceOptions(ca));
  } catch (const InputError& e) {
    // The view readers name --views; here the set is --candidates.
    std::string what = e.what();
    for (size_t at = what.find("--views"); at != std::string::npos;
         at = what.find("--views", at + 12)) {
      what.replace(at, 7, "--candidates");
    }
    throw InputError(what);
  }
  RasterOptions raster;
  raster.area = ParseAreaSpec(raster_meta.value("area", "analytic"));
  raster.cull = ParseCullMode(raster_meta.value("cull", "back"));
  raster.near_m = raster_meta.value("near_m", 1e-3);
  raster.Check();
  SparseChannel merged = c.file.channel;
  const size_t flown = merged.NumViews();
  {
    const RasterEngine engine(mesh, raster);
    Progress progress("candidate views", cands.cameras.size(), a.quiet);
    const unsigned hw = std::thread::hardware_concurrency();
    ForEachViewOrdered(cands.cameras, engine,
                       a.threads > 0 ? a.threads : static_cast<int>(hw ? hw : 1),
                       [&](size_t, const ViewHits& hits) {
                         merged.AppendRow(hits);
                         progress.Add();
                       });
    progress.Finish();
  }
  const ChannelTriangleStats stats = ComputeTriangleStats(merged);
  const std::vector<double> importance = ScaledImportance(stats, o.score);
  std::vector<size_t> flown_views(flown);
  for (size_t v = 0; v < flown; ++v) flown_views[v] = v;
  const std::vector<uint8_t> covered = CoveredBy(merged, stats, flown_views, o.criterion);
  std::vector<uint8_t> allowed(merged.NumViews(), 0);
  std::fill(allowed.begin() + static_cast<std::ptrdiff_t>(flown), allowed.end(), 1);
  BestViewsOptions co = o;
  co.coverage_target = 1.0;  // planning: as much as the candidates can add, up to --n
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
      AppendDouble(csv, x);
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
  WriteTextFile(out.File("candidates.geojson").string(), fc.dump() + "\n");
  outputs.insert(outputs.end(), {"candidates.csv", "candidates.geojson"});
  json j = StepsJson(r);
  j["spec"] = cands.spec;
  j["candidate_views"] = cands.cameras.size();
  j["coverage_flown"] = r.initial_coverage;
  j["coverage_gained"] =
      (r.steps.empty() ? r.initial_coverage : r.steps.back().coverage) - r.initial_coverage;
  j["note"] = "coverage relative to the best view of flown and candidate views together";
  summary["candidates"] = j;
}

int RunCompare(const BestviewsArgs& a, const BestViewsOptions& o) {
  OutputDir out(a.out);
  std::vector<Series> series;
  std::string csv = "set,rank,view,name,gain,cumulative_gain,coverage\n";
  json summary = {{"terrainfo_version", TERRAINFO_VERSION},
                  {"command", "bestviews --compare"},
                  {"score", ViewScoreName(o.score)},
                  {"criterion", o.criterion.Name()},
                  {"n", o.max_views},
                  {"coverage_target", o.coverage_target},
                  {"sets", json::array()}};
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
  if (prints[0] != prints[1]) Warn("--compare: the two channels were computed on different meshes");
  summary["same_mesh"] = prints[0] == prints[1];
  WriteTextFile(out.File("compare.csv").string(), csv);
  WritePlots(
      out, "compare", series,
      std::string("N best views (") + ViewScoreName(o.score) + ", " + o.criterion.Name() + ")");
  summary["outputs"] = {"summary.json", "compare.csv", "compare.svg", "compare.png"};
  WriteTextFile(out.File("summary.json").string(),
                summary.dump(2, ' ', false, json::error_handler_t::replace) + "\n");
  out.Commit();
  return kExitOk;
}

int RunBestviews(const BestviewsArgs& a) {
  NamedInputs inputs = {{"--channel", a.channel}};
  for (const std::string& c : a.compare) inputs.emplace_back("--compare", c);
  for (const auto& i : RecordedInputs("--channel", a.channel)) inputs.push_back(i);
  GuardOutput(a.out, inputs);
  const BestViewsOptions o = MakeOptions(a);
  if (a.tour_stop != -1 && !(a.tour_stop >= 0 && a.tour_stop < 1)) {
    throw InputError("--tour-stop " + FormatDouble(a.tour_stop) +
                     ": expected a fraction in [0, 1)");
  }
  if (a.out.empty()) throw InputError("--out: an output folder is required");
#ifdef TERRAINFO_WITH_MPI
  // Across MPI ranks (docs/mpi.md): the selection is distributed; --compare, --chapter5 and
  // --candidates need the whole channel in one process.
  if (mpi::Size() > 1 && (!a.compare.empty() || a.chapter5 || !a.candidates.empty())) {
    throw InputError(
        "--compare, --chapter5 and --candidates run in one process: start them "
        "without mpirun (docs/mpi.md)");
  }
  const bool distributed =
      mpi::Active() && a.compare.empty() && !a.chapter5 && a.candidates.empty();
  const bool quiet = a.quiet || mpi::Rank() != 0;
  mpi::DistributedChannel dist;
#else
  const bool distributed = false;
  const bool quiet = a.quiet;
#endif
  if (!a.compare.empty()) return RunCompare(a, o);
  const auto t_start = std::chrono::steady_clock::now();
#ifdef TERRAINFO_WITH_MPI
  const LoadedChannel c =
      !distributed ? LoadChannel(a.channel) : LoadChannel(a.channel, [&](const std::string& path) {
        dist = mpi::ReadDistributedChannel(path);
        ChannelFile header_only;  // the rows stay in `dist`, each rank with its own
        header_only.header = dist.file.header;
        header_only.file_bytes = dist.file.file_bytes;
        header_only.channel.num_triangles = dist.file.channel.num_triangles;
        return header_only;
      });
#else
  const LoadedChannel c = LoadChannel(a.channel);
#endif
  const double seconds_read = Since(t_start);
  const JobInput input = LoadTerrain(c, a.input);
  const Mesh& mesh = input.mesh();
  // Across MPI ranks rank 0 creates the output folder after the selection: a rank failing in it
  // leaves nothing behind.
  std::optional<OutputDir> staged;
  if (!distributed) staged.emplace(a.out);

  auto t0 = std::chrono::steady_clock::now();
  const SparseChannel& ch = c.file.channel;
  size_t views_in_channel = ch.NumViews(), nonzeros = ch.NumNonzeros();
#ifdef TERRAINFO_WITH_MPI
  const ChannelTriangleStats stats = distributed ? std::move(dist.stats) : ComputeTriangleStats(ch);
  const std::vector<double> importance = ScaledImportance(stats, o.score);
  const BestViewsResult r = distributed
                                ? mpi::SelectBestViewsDistributed(dist, stats, importance, o)
                                : SelectBestViews(ch, stats, importance, o);
  if (distributed) views_in_channel = dist.num_views, nonzeros = dist.nonzeros;
#else
  const ChannelTriangleStats stats = ComputeTriangleStats(ch);
  const std::vector<double> importance = ScaledImportance(stats, o.score);
  const BestViewsResult r = SelectBestViews(ch, stats, importance, o);
#endif
  const double seconds_select = Since(t0);
  if (!staged) {
#ifdef TERRAINFO_WITH_MPI
    if (mpi::Rank() != 0) return kExitOk;  // rank 0 writes the outputs
#endif
    staged.emplace(a.out);
  }
  OutputDir& out = *staged;

  WriteTextFile(out.File("bestviews.csv").string(), StepsCsv(r.steps, c.names));
  std::vector<std::string> outputs = {"summary.json", "bestviews.csv", "bestviews.svg",
                                      "bestviews.png"};
  WritePlots(out, "bestviews", Curves(r, ""),
             std::string("N best views of ") + c.meta["views"].value("spec", "") + " (" +
                 ViewScoreName(o.score) + ", " + o.criterion.Name() + ")");
  WriteMeshOutputs(out, input, stats, importance, r, outputs);
  if (c.meta["views"].value("photos", false)) {
    const RayCaster caster(mesh);
    json fc = FeatureCollection("selected footprints", mesh.frame);
    for (size_t k = 0; k < r.steps.size(); ++k) {
      const Camera& cam = c.cameras[r.steps[k].view];
      fc["features"].push_back({{"type", "Feature"},
                                {"properties", StepProperties(k + 1, r.steps[k], cam.name)},
                                {"geometry", FootprintGeometry(cam, caster, mesh.frame)}});
    }
    WriteTextFile(out.File("footprints.geojson").string(), fc.dump() + "\n");
    outputs.push_back("footprints.geojson");
  }
  json summary = {{"terrainfo_version", TERRAINFO_VERSION},
                  {"command", "bestviews"},
                  {"channel", c.path},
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
                  {"seconds_select", seconds_select}};
  summary.update(StepsJson(r));
#ifdef TERRAINFO_WITH_MPI
  if (distributed)
    summary["mpi"] = {{"ranks", mpi::Size()}, {"rows", "view v on rank v mod ranks"}};
#endif
  if (a.chapter5) WriteChapter5(out, c, stats, a, o, summary, outputs);
  if (!a.candidates.empty()) RunCandidates(out, c, input, a, o, summary, outputs);
  summary["renders"] = WriteRenders(out, c, mesh, stats, r, outputs);
  summary["outputs"] = outputs;
  summary["seconds"] = Since(t_start);
  WriteTextFile(out.File("summary.json").string(),
                summary.dump(2, ' ', false, json::error_handler_t::replace) + "\n");
  out.Commit();
  if (!quiet) {
    std::fprintf(stderr, "terrainfo: %zu views selected (%s), coverage %.4f, %.2f s\n",
                 r.steps.size(), r.stop_reason.c_str(),
                 r.steps.empty() ? r.initial_coverage : r.steps.back().coverage, Since(t_start));
  }
  return kExitOk;
}

}  // namespace

void AddBestviewsCommand(CLI::App& app, Action& action) {
  auto a = std::make_shared<BestviewsArgs>();
  CLI::App* cmd = app.add_subcommand(
      "bestviews",
      "N best views with coverage-quality discarding (SPEC.md section 7) from a channel kept by\n"
      "terrainfo channel --keep-channel. Writes bestviews.csv (rank,view,name,gain,\n"
      "cumulative_gain,coverage), bestviews.svg/.png (gain and coverage against rank),\n"
      "assignment.ply (per face the best selected view and its quality), uncovered.ply, for a DEM\n"
      "coverage.tif, for photo sets footprints.geojson; --chapter5 adds the I1/EI1 selections and\n"
      "exploratory tours, --candidates plans further views, --compare A B plots two view sets in\n"
      "one figure (docs/bestviews.md).");
  cmd->add_option("--channel", a->channel,
                  "Folder written by channel --keep-channel (or its channel.tfc)");
  cmd->add_option("--compare", a->compare, "Two such folders: both curves in one figure")
      ->expected(2);
  cmd->add_option("--score", a->score, "Viewpoint score weighing the triangles: vq1, vq2 or vq3")
      ->capture_default_str();
  cmd->add_option("--n", a->n, "Number of views to select (at most)")->capture_default_str();
  cmd->add_option(
         "--criterion", a->criterion,
         "When a triangle is covered: any (seen by a selected view) or quality:T (seen with "
         "area > T x its best area)")
      ->capture_default_str();
  cmd->add_option("--coverage", a->coverage, "Coverage target in (0, 1]: stop when reached")
      ->capture_default_str();
  cmd->add_option(
      "--candidates", a->candidates,
      "Candidate viewpoints (sphere:N, hemisphere:N, cap:..., or a pose file): which of "
      "them best cover what the channel's views left uncovered or poorly seen");
  cmd->add_flag(
      "--chapter5", a->chapter5,
      "Also the thesis's chapter-5 selections: greedy I1 and EI1 (I'2, I'3) of the merged "
      "view set and the exploratory tours");
  cmd->add_option(
      "--tour-stop", a->tour_stop,
      "Exploratory tour: stop when EI1 of the visited set falls to this fraction of the "
      "first view's (default 0.25 with I'2, 0.15 with I'3)");
  cmd->add_option("--threads", a->threads, "Threads for rendering candidates (0 = all cores)")
      ->capture_default_str();
  AddInputOptions(*cmd, a->input);
  cmd->add_option("--out", a->out, "Output folder (created; files written only on success)")
      ->required();
  cmd->add_flag("--quiet,-q", a->quiet, "No progress on stderr (warnings and errors still print)");
  cmd->callback([a, cmd, &action] {
    if (a->channel.empty() == a->compare.empty()) {
      throw CLI::ValidationError("bestviews", "give either --channel DIR or --compare DIR_A DIR_B");
    }
    (void)cmd;
    action = [a] { return RunBestviews(*a); };
  });
}

}  // namespace terrainfo::cli
