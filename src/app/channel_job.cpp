// The channel job (app/channel_job.h): inputs checked, views loaded, the channel computed (here or
// across processes), its files written in parallel and the folder committed.
#include "src/app/channel_job.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <thread>

#include "src/app/channel_folder.h"
#include "src/app/converge_sample.h"
#include "src/app/keep_channel.h"
#include "src/app/outputs.h"
#include "src/channel/channel_file.h"
#include "src/channel/agreement.h"
#include "src/core/error.h"
#include "src/core/memory_budget.h"
#include "src/core/tasks.h"
#include "src/core/text.h"
#include "terrain/export.h"
#include "terrain/gis_sidecars.h"
#include "texture/shading.h"
#include "viewsets/poses.h"

namespace terrainfo::app {

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

json SummaryJson(const ChannelJobOptions& args, const JobInput& input, const ViewSet& views,
                 const ChannelResult& r, const RasterOptions& raster, const EngineChoice& engine) {
  const PolygonalMeasures& m = r.polygonal;
  const Frame& f = input.mesh().frame;
  json j = NewSummary("channel");
  j["input"] = input.Json();
  j["frame"] = {{"origin", {f.origin.x, f.origin.y, f.origin.z}},
                {"local_enu", f.local_enu},
                {"description", f.Describe()}};
  if (f.local_enu) {
    j["frame"]["enu_lat0_deg"] = f.enu_lat0_deg;
    j["frame"]["enu_lon0_deg"] = f.enu_lon0_deg;
    j["frame"]["enu_h0_m"] = f.enu_h0_m;
  }
  const Vec3d c = views.sphere.center + f.origin;
  j["view_set"] = {
      {"spec", views.spec},
      {"distance_factor", args.distance_factor},
      {"bounding_sphere", {{"center", {c.x, c.y, c.z}}, {"radius", views.sphere.radius}}}};
  j["engine"] = EngineKindName(engine.kind);
  j["engine_requested"] = args.engine;
  j["engine_reason"] = engine.reason;
  j["area_mode"] = raster.area.Name();
  j["cull"] = CullModeName(raster.cull);
  j["near_m"] = raster.near_m;
  j["views_in_set"] = views.cameras.size();
  j["views"] = m.used_views;
  j["views_dropped"] = views.cameras.size() - m.used_views;
  j["triangles"] = m.p.size();
  j["seen_triangles"] = m.seen_triangles;
  j["resolution"] = args.resolution_px;
  j["nonzeros"] = m.nonzeros;
  j["pixels_per_visible_triangle"] = r.pixels_per_visible_triangle;
  if (const auto e =
          EstimateAgreement(raster.area, r.pixels_per_visible_triangle, args.resolution_px)) {
    j["estimated_agreement"] = {
        {"spearman_i1", e->spearman[0]},
        {"spearman_i2", e->spearman[1]},
        {"spearman_i3", e->spearman[2]},
        {"outside_study", e->outside_study},
        {"basis", raster.area.mode == AreaMode::kAnalytic
                      ? "convergence study (docs/convergence.md): lowest agreement of analytic "
                        "areas at this resolution; measure it with terrainfo converge"
                      : "convergence study (docs/convergence.md): lowest agreement of pixel "
                        "counting at this pixels_per_visible_triangle; measure it with "
                        "terrainfo converge"}};
  }
  j["total_area_pixels"] = m.total_area;
  j["mutual_information_bits"] = NumberOrNull(m.mutual_information_bits);
  j["entropy_views_bits"] = NumberOrNull(m.entropy_views_bits);
  j["entropy_triangles_bits"] = NumberOrNull(m.entropy_triangles_bits);
  j["tsallis_alpha"] = m.alpha;
  j["tsallis_entropy_views_nats"] = NumberOrNull(m.tsallis_entropy_views);
  j["tsallis_mutual_information_nats"] = NumberOrNull(m.tsallis_mutual_information);
  j["tsallis_mutual_entropy_nats"] = NumberOrNull(m.tsallis_mutual_entropy);
  j["second_pass"] = r.second_pass_from_store ? "sparse store" : "re-render";
  j["store_bytes"] = r.store_bytes;
  j["store_bytes_per_nonzero"] =
      m.nonzeros > 0 ? static_cast<double>(r.store_bytes) / static_cast<double>(m.nonzeros) : 0.0;
  j["threads"] = r.threads;
  j["seconds_import"] = input.seconds;
  j["seconds_pass1"] = r.seconds_pass1;
  j["seconds_pass2"] = r.seconds_pass2;
  return j;
}

// A warning when the convergence study predicts that this run's measures are not converged.
std::vector<std::string> AgreementWarnings(const AreaSpec& area, const ChannelResult& r,
                                           int resolution_px) {
  const auto e = EstimateAgreement(area, r.pixels_per_visible_triangle, resolution_px);
  if (!e) return {};
  if (std::min({e->spearman[0], e->spearman[1], e->spearman[2]}) >= kAgreementTarget) return {};
  const std::string advice = AgreementAdvice(area.mode == AreaMode::kAnalytic);
  char text[480];
  std::snprintf(text, sizeof text,
                "%s at %d px, %.3g pixels per visible triangle%s; estimated agreement with "
                "converged measures: Spearman I1 %.3f, I2 %.3f, I3 %.3f (target %.2f, "
                "docs/convergence.md). %s, or measure it with terrainfo converge",
                area.Name().c_str(), resolution_px, r.pixels_per_visible_triangle,
                e->outside_study ? " (outside the convergence study's range)" : "", e->spearman[0],
                e->spearman[1], e->spearman[2], kAgreementTarget, advice.c_str());
  return {text};
}

// The paths of the run's files, asked of the output folder in the order summary.json lists them
// (before channel.tfc, which the computation writes).
struct ChannelFiles {
  std::string polygonal_csv, viewpoints_csv, cameras_json, polygonal_ply, polygonal_vtp, frame_json;
  std::vector<std::string> rasters;  // i1.tif, i2.tif, i3.tif (DEM input)
  std::vector<std::string> styles;   // i1.qml, i2.qml, i3.qml: their QGIS styles
  std::string grey_png;              // i2_grey.png (DEM input)
  std::string grey_pgw, grey_aux;    // its world file and PAM .aux.xml (CRS)
};

ChannelFiles NameChannelFiles(OutputDir& out, bool dem) {
  ChannelFiles f;
  f.polygonal_csv = out.File("polygonal.csv").string();
  f.viewpoints_csv = out.File("viewpoints.csv").string();
  f.cameras_json = out.File("cameras.json").string();
  f.polygonal_ply = out.File("polygonal.ply").string();
  f.polygonal_vtp = out.File("polygonal.vtp").string();
  f.frame_json = out.File("frame.json").string();
  if (dem) {
    for (const char* name : {"i1", "i2", "i3"}) {
      f.rasters.push_back(out.File(std::string(name) + ".tif").string());
      f.styles.push_back(out.File(std::string(name) + ".qml").string());
    }
    f.grey_png = out.File("i2_grey.png").string();
    f.grey_pgw = out.File("i2_grey.pgw").string();
    f.grey_aux = out.File("i2_grey.png.aux.xml").string();
  }
  return f;
}

// The run's files, each an independent job on up to `threads` threads (the largest first; PLY
// and VTP once the three vertex fields are ready). On an error nothing is committed: the staged
// folder goes away.
void WriteChannelFiles(const ChannelFiles& files, const JobInput& input, const ViewSet& views,
                       const Mesh& mesh, const ChannelResult& result, int threads) {
  const PolygonalMeasures& m = result.polygonal;
  const std::vector<FaceField> face_fields = {{"i1", m.i1}, {"i2", m.i2}, {"i3", m.i3}};
  std::vector<FaceField> vertex_fields = {{"i1", {}}, {"i2", {}}, {"i3", {}}};
  std::atomic<int> vertex_fields_left{3};
  TaskGroup jobs;
  jobs.Add([&](TaskGroup&) { WritePolygonalCsv(files.polygonal_csv, m); });
  jobs.Add([&](TaskGroup&) {
    WriteFrameJson(files.frame_json, mesh.frame,
                   {{"polygonal.ply", MeshAxes::kZUp}, {"polygonal.vtp", MeshAxes::kZUp}});
  });
  for (size_t k = 0; k < 3; ++k) {
    jobs.Add([&, k](TaskGroup& group) {
      vertex_fields[k].values = VertexValues(mesh, face_fields[k].values);
      if (--vertex_fields_left > 0) return;
      group.Then(
          [&](TaskGroup&) { WriteVtp(files.polygonal_vtp, mesh, face_fields, vertex_fields); });
      group.Then([&](TaskGroup&) {
        WritePly(files.polygonal_ply, mesh, face_fields, vertex_fields, "i2");
      });
    });
  }
  if (input.dem) {  // the rasters lie on the DEM's grid: DEM input only
    const DemGrid& grid = input.dem->grid;
    for (size_t k = 0; k < 3; ++k) {
      jobs.Add([&, k](TaskGroup&) {
        const std::vector<double> cells = CellValues(grid, face_fields[k].values);
        WriteGeoTiff(files.rasters[k], grid, cells, -9999.0, face_fields[k].name);
        WriteQgisStyle(files.styles[k], FiniteRange(cells, true),
                       "polygonal information " + face_fields[k].name + " (bits)");
      });
    }
    jobs.Add([&](TaskGroup&) {
      // Display grey of I2, power 4 (docs/method.md §6), averaged per cell; nodata transparent.
      const std::vector<double> grey = CellValues(grid, GreyShading(m.i2, 4.0));
      std::vector<uint8_t> valid(grey.size());
      for (size_t k = 0; k < grey.size(); ++k)
        valid[k] = grid.first_triangle[k] != DemGrid::kNoCell;
      WriteGreyPng(files.grey_png, grid.width, grid.height, grey, valid);
      WriteWorldFile(files.grey_pgw, grid);  // QGIS and GDAL place the PNG on the DEM's grid
      WritePamAux(files.grey_aux, grid);
    });
  }
  jobs.Add([&](TaskGroup&) {
    WriteViewpointsCsv(files.viewpoints_csv, views.cameras, mesh.frame, result.viewpoints);
    WriteCamerasJson(files.cameras_json, views.cameras, mesh.frame.origin);
  });
  jobs.Run(threads);
}

// polygonal_from: the earlier run's polygonal.csv, checked against this mesh (triangle count, and
// the input recorded in its summary.json) and this alpha (the Tsallis variants depend on it).
PolygonalTable ReadPolygonalFrom(const std::string& dir, const JobInput& input, double alpha) {
  const std::string summary_path = (fs::path(dir) / "summary.json").string();
  std::ifstream in(summary_path, std::ios::binary);
  if (!in) {
    throw FieldError("polygonal_from", dir,
                     "no summary.json (expected a terrainfo channel output folder)");
  }
  json summary;
  try {
    summary = json::parse(in);
  } catch (const json::exception& e) {
    throw InputError(summary_path + ": not valid JSON (" + e.what() + ")");
  }
  const size_t n = input.mesh().NumTriangles();
  if (!summary.contains("triangles") || !summary["triangles"].is_number_unsigned() ||
      summary["triangles"].get<size_t>() != n) {
    throw InputError(summary_path + ": field triangles: expected " + std::to_string(n) +
                     " (the triangles of " + input.path + "); the earlier run used another mesh");
  }
  if (summary.contains("tsallis_alpha") && summary["tsallis_alpha"].is_number() &&
      summary["tsallis_alpha"].get<double>() != alpha) {
    throw InputError(summary_path + ": field tsallis_alpha: " +
                     FormatDouble(summary["tsallis_alpha"].get<double>()) + ", but " +
                     OptionName("alpha") + " is " + FormatDouble(alpha) +
                     "; expected the same entropic index");
  }
  return ReadPolygonalCsv((fs::path(dir) / "polygonal.csv").string(), n);
}

}  // namespace

int FitRenderThreads(const std::vector<Camera>& cameras, const AreaSpec& area, int requested,
                     int resolution) {
  double pixels = 0;
  for (const Camera& c : cameras) pixels = std::max(pixels, double(c.width) * double(c.height));
  const double per_worker = pixels * (area.mode == AreaMode::kAnalytic ? 20.0 : 8.0);
  const double budget = double(MemoryBudgetBytes());
  const std::string resolution_name = OptionName("resolution_px");
  const std::string at = resolution_name + " " + std::to_string(resolution);
  if (per_worker > budget) {
    throw InputError(at + ": one view's render buffers need " + FormatBytes(per_worker) +
                     ", above " + MemoryBudgetText() + "; lower " + resolution_name);
  }
  const int threads = ResolveThreads(requested);
  const int fit = static_cast<int>(std::min<double>(budget / std::max(per_worker, 1.0), 1e6));
  if (threads <= fit) return requested;
  const std::string threads_name = OptionName("threads");
  if (requested > 0) {
    throw InputError(threads_name + " " + std::to_string(requested) + " at " + at +
                     ": the render buffers need " + FormatBytes(per_worker * threads) + ", above " +
                     MemoryBudgetText() + "; use " + threads_name + " " + std::to_string(fit) +
                     " or fewer");
  }
  Warn(std::to_string(fit) + " worker threads instead of " + std::to_string(threads) + ": at " +
       at + " each needs " + FormatBytes(per_worker) + " of render buffers, and " +
       std::to_string(fit) + " fit within " + MemoryBudgetText());
  return fit;
}

size_t StoreBudget(long long store_mb) {
  if (store_mb < -1) {
    throw FieldError("store_mb", std::to_string(store_mb),
                     "expected -1 (auto), 0 (re-render) or a size in MiB");
  }
  if (store_mb >= 0) return static_cast<size_t>(store_mb) << 20;
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
  return pages > 0 && page > 0 ? static_cast<size_t>(pages) * static_cast<size_t>(page) / 4
                               : size_t{1} << 30;
}

ChannelOptions MakeChannelOptions(int threads, double alpha, bool quiet, long long store_mb) {
  ChannelOptions options;
  options.threads = threads;
  options.alpha = alpha;
  options.quiet = quiet;
  options.store_budget_bytes = StoreBudget(store_mb);
  options.Check();
  return options;
}

ChannelJobResult RunChannel(const ChannelJobOptions& given, const JobProgress& given_progress) {
  GuardOutput(given.out, {{OptionName("dem"), given.input.dem},
                          {OptionName("mesh"), given.input.mesh},
                          {OptionName("views"), ViewSpecPath(given.views)},
                          {OptionName("texture"), given.texture},
                          {OptionName("polygonal_from"), given.polygonal_from}});
  ChannelJobOptions args = given;
  args.resolution_px = DefaultedResolution(args.views, args.resolution_px);
  const Stopwatch clock;
  const std::shared_ptr<ChannelRunner> runner =
      args.runner ? args.runner : std::shared_ptr<ChannelRunner>(MakeLocalChannelRunner());
  const bool distributed = runner->distributed();
  const bool leader = runner->leader();
  // Across ranks every process runs this job; the leader alone prints and writes.
  const JobProgress progress(given_progress.quiet() || !leader);
  if (!leader) args.quiet = true;
  // Every input is validated before any output exists.
  RasterOptions raster;
  raster.cull = ParseCullMode(args.cull);
  raster.near_m = args.near_m;
  raster.area = ParseAreaSpec(args.area);
  raster.Check();
  const EngineKind engine_kind = ParseEngineKind(args.engine);
  const ViewSourceOptions view_options = MakeViewSourceOptions(args.ViewLoad());
  ChannelOptions channel_options =
      MakeChannelOptions(args.threads, args.alpha, args.quiet, args.store_mb);
  channel_options.fault_hook = args.fault_hook;
  // The automatic store budget (a quarter of the RAM) is shared by the processes of a node.
  if (args.store_mb == -1) {
    channel_options.store_budget_bytes /= static_cast<size_t>(runner->processes_on_node());
  }
  ChannelCapture* const capture = args.capture;
  if (args.out.empty() && !capture) throw FieldError("out", "", "an output folder is required");

  const std::shared_ptr<const JobInput> input_ptr =
      args.loaded_input ? args.loaded_input
                        : std::make_shared<const JobInput>(LoadInput(args.input));
  const JobInput& input = *input_ptr;
  const Mesh& mesh = input.mesh();
  if (!args.polygonal_from.empty()) {
    auto kept_information = std::make_shared<const PolygonalTable>(
        ReadPolygonalFrom(args.polygonal_from, input, args.alpha));
    channel_options.adjust_polygonal = [kept_information](PolygonalMeasures& m) {
      m.i1 = kept_information->i1;
      m.i2 = kept_information->i2;
      m.i3 = kept_information->i3;
      m.i1_tsallis = kept_information->i1_tsallis;
      m.i2_tsallis = kept_information->i2_tsallis;
    };
  }
  const ViewSet views = LoadJobViews(args.ViewLoad(), mesh, view_options);
  if (capture && capture->on_views) capture->on_views(views.cameras.size());
  // texture: the orthophoto is draped (checked) now and recorded for enhance.
  const json texture_json = args.texture.empty() ? json() : CheckDrapedTexture(args.texture, input);
  if (args.resolution_px == 0) args.resolution_px = LongestSide(views.cameras);  // "full"
  channel_options.threads =
      FitRenderThreads(views.cameras, raster.area, channel_options.threads, args.resolution_px);
  // The agreement measured on this mesh after the run (docs/convergence.md). Not across ranks
  // (the leader alone would render the sample), nor with polygonal_from (kept measures).
  AgreementSample agreement_sample(views.cameras, raster.area);
  const bool measure_agreement =
      args.measure_agreement && args.polygonal_from.empty() && !distributed;
  if (measure_agreement) channel_options.keep_rows = agreement_sample.RowsToKeep();
  progress.Note("%s: %s; %zu views (%s) at %d px", input.path.c_str(), input.Describe().c_str(),
                views.cameras.size(), views.spec.c_str(), args.resolution_px);
  // In one process the output folder exists from here; across ranks the leader creates it once
  // every rank has finished both passes (ChannelRowSink::open, or after Run).
  std::optional<OutputDir> staged;
  ChannelFiles files;
  const auto create_out = [&] {
    if (staged || !leader || args.out.empty()) return;
    staged.emplace(args.out);
    files = NameChannelFiles(*staged, input.dem.has_value());
  };
  if (!distributed) create_out();

  const EngineChoice engine_choice = ChooseEngine(engine_kind, mesh, raster.area, views.cameras);
  const std::unique_ptr<VisibilityEngine> engine_ptr = MakeEngine(engine_choice.kind, mesh, raster);
  const VisibilityEngine& engine = *engine_ptr;
  progress.Note("engine %s (%s)", engine.Name(), engine_choice.reason.c_str());
  // keep_channel: every pass-1 row also streamed, in view order, into channel.tfc.
  KeptChannel kept;
  std::unique_ptr<ChannelFileWriter> writer;
  ChannelRowSink sink;
  const bool capture_rows = capture && capture->rows && leader;
  const bool keep_file = args.keep_channel && !args.out.empty();
  if (keep_file || capture_rows) {
    sink.open = [&] {
      create_out();
      const ChannelFileHeader header = ChannelFileHeaderOf(
          mesh, views.cameras.size(),
          ChannelFileMetadata(args, input, views, IsPoseSpec(args.views), raster));
      if (keep_file)
        writer = std::make_unique<ChannelFileWriter>(staged->File("channel.tfc").string(), header);
      if (capture_rows) capture->header = header;
    };
    sink.row = [&](size_t, const ViewHits& hits) {
      if (writer) writer->Append(hits);
      if (capture_rows) capture->channel.AppendRow(hits);
    };
  }
  if (capture_rows) {
    capture->channel = SparseChannel();
    capture->channel.num_triangles = mesh.NumTriangles();
  }
  const Stopwatch render_clock;
  ChannelRunInfo info;
  ChannelResult result = runner->Run(views.cameras, mesh.NumTriangles(), engine, channel_options,
                                     keep_file || capture_rows ? &sink : nullptr, &info);
  if (writer) {
    writer->Finish();
    kept.file_bytes = writer->bytes();
    kept.row_bytes = writer->row_bytes();
    kept.nonzeros = writer->nonzeros();
  }
  kept.seconds_render = render_clock.Seconds();
  json mpi_json;  // summary.json "mpi" (distributed runs)
  if (distributed) {
    mpi_json = {{"ranks", info.ranks},
                {"threads_per_rank", result.threads},
                {"views_per_rank", info.views_per_rank},
                {"distribution", info.distribution},
                {"accumulation", info.accumulation},
                {"reduction", info.reduction},
                {"sums_bytes", info.sums_bytes},
                {"seconds_reduce", info.seconds_reduce}};
  }
  create_out();
  ChannelJobResult job;
  // Not the leader: the leader writes the outputs. Without an output folder (a capture only)
  // nothing is written.
  if (!leader) return job;
  const PolygonalMeasures& m = result.polygonal;
  if (m.used_views == 0) {
    const std::string cull = OptionName("cull");
    throw InputError(input.path + ": no view of " + views.spec + " sees any triangle (check " +
                     cull + " and the view set" +
                     (input.dem ? ")"
                                : "; with " + cull + " back, faces must face the views: try " +
                                      OptionName("repair") + " or " + cull + " none)"));
  }
  json measured_agreement;
  if (measure_agreement) {
    progress.Note("measuring the agreement: views at %dx the resolution", kMeasuredFineFactor);
    measured_agreement = agreement_sample.Measure(result, mesh, engine, result.threads);
  }
  // The measured agreement's warning where it was measured, else the study's estimate's.
  const std::vector<std::string> agreement =
      measured_agreement.contains("spearman_i2")
          ? agreement_sample.Warnings(raster.area.Name(), args.resolution_px)
          : AgreementWarnings(raster.area, result, args.resolution_px);
  for (const std::string& w : agreement) Warn(w);
  std::vector<std::string> warnings = input.Warnings();
  warnings.insert(warnings.end(), agreement.begin(), agreement.end());

  const Stopwatch write_clock;
  // The leader alone writes: across ranks on its node's cores too, the others being done.
  runner->UseNodeCores();
  const int write_threads = std::max(1, result.threads) * runner->processes_on_node();
  if (staged) WriteChannelFiles(files, input, views, mesh, result, write_threads);
  json summary = SummaryJson(args, input, views, result, raster, engine_choice);
  if (!args.polygonal_from.empty()) {
    // polygonal.* then hold the kept information; p and seen, and every viewpoint measure's
    // channel, are this run's.
    summary["polygonal_from"] = fs::absolute(args.polygonal_from).string();
  }
  if (keep_file) {
    summary["channel_file"] = {
        {"file", "channel.tfc"},
        {"bytes", kept.file_bytes},
        {"bytes_per_nonzero",
         kept.nonzeros > 0 ? double(kept.row_bytes) / double(kept.nonzeros) : 0.0},
        {"seconds_render", kept.seconds_render}};
  }
  if (!mpi_json.is_null()) summary["mpi"] = mpi_json;
  if (!measured_agreement.is_null()) {
    measured_agreement["fraction_of_run"] = agreement_sample.seconds() / clock.Seconds();
    summary["measured_agreement"] = measured_agreement;
  }
  summary["warnings"] = warnings;
  if (!args.texture.empty()) summary["input"]["texture"] = texture_json;
  summary["seconds_write"] = write_clock.Seconds();
  summary["seconds"] = clock.Seconds();
  if (staged) {
    summary = WriteSummary(*staged, std::move(summary));
    staged->Commit();
  }
  job.out = args.out;
  job.input_path = input.path;
  job.description = input.Describe();
  job.views = views.cameras.size();
  job.resolution_px = args.resolution_px;
  job.engine = engine.Name();
  job.mutual_information_bits = m.mutual_information_bits;
  job.seen_triangles = m.seen_triangles;
  job.triangles = m.p.size();
  job.seconds = clock.Seconds();
  job.wrote = staged.has_value();
  if (capture) {
    capture->input = input_ptr;
    capture->views = views;
    capture->photos = IsPoseSpec(args.views);
    capture->result = std::move(result);
    capture->summary = summary;
  }
  job.summary = std::move(summary);
  return job;
}

}  // namespace terrainfo::app
