// terrainfo channel: DEM in, the visibility channel and its information measures out.
#include <unistd.h>

#include <atomic>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <thread>

#include "channel/agreement.h"
#include "channel/channel.h"
#include "channel/rasterizer.h"
#include "cli/commands.h"
#include "cli/outputs.h"
#include "core/error.h"
#include "core/memory_budget.h"
#include "core/output_dir.h"
#include "core/progress.h"
#include "core/tasks.h"
#include "core/text.h"
#include "engines/engine_select.h"
#include "cli/input.h"
#include "cli/enhance.h"
#include "cli/keep_channel.h"
#include "terrain/dem.h"
#include "terrain/export.h"
#include "texture/shading.h"
#include "viewsets/poses.h"
#include "viewsets/viewsets.h"
#ifdef TERRAINFO_WITH_MPI
#include "cli/mpi_jobs.h"
#include "mpi/session.h"
#endif

namespace terrainfo::cli {

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

// The render buffers of one worker (item ids and depth; the analytic surface gradients too) for the
// largest view, checked against the memory budget before anything is drawn (docs/cli.md,
// "Limits"). One worker over the budget is an InputError naming --resolution; with --threads 0
// the worker count is lowered to what fits (a warning); an explicit --threads that does not fit is
// an InputError.
int FitRenderThreads(const std::vector<Camera>& cameras, const AreaSpec& area, int requested,
                     int resolution) {
  double pixels = 0;
  for (const Camera& c : cameras) pixels = std::max(pixels, double(c.width) * double(c.height));
  const double per_worker = pixels * (area.mode == AreaMode::kAnalytic ? 20.0 : 8.0);
  const double budget = double(MemoryBudgetBytes());
  const std::string at = "--resolution " + std::to_string(resolution);
  if (per_worker > budget) {
    throw InputError(at + ": one view's render buffers need " + FormatBytes(per_worker) +
                     ", above " + MemoryBudgetText() + "; lower --resolution");
  }
  const int hw = std::max(1u, std::thread::hardware_concurrency());
  const int threads = requested > 0 ? requested : hw;
  const int fit = static_cast<int>(std::min<double>(budget / std::max(per_worker, 1.0), 1e6));
  if (threads <= fit) return requested;
  if (requested > 0) {
    throw InputError("--threads " + std::to_string(requested) + " at " + at +
                     ": the render buffers need " + FormatBytes(per_worker * threads) + ", above " +
                     MemoryBudgetText() + "; use --threads " + std::to_string(fit) + " or fewer");
  }
  Warn(std::to_string(fit) + " worker threads instead of " + std::to_string(threads) + ": at " +
       at + " each needs " + FormatBytes(per_worker) + " of render buffers, and " +
       std::to_string(fit) + " fit within " + MemoryBudgetText());
  return fit;
}

double Since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// JSON has no NaN: absent values are null.
json Num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json SummaryJson(const ChannelArgs& args, const JobInput& input, const ViewSet& views,
                 const ChannelResult& r, const RasterOptions& raster, const EngineChoice& engine) {
  const PolygonalMeasures& m = r.polygonal;
  const Frame& f = input.mesh().frame;
  json j;
  j["terrainfo_version"] = TERRAINFO_VERSION;
  j["command"] = "channel";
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
  j["mutual_information_bits"] = Num(m.mutual_information_bits);
  j["entropy_views_bits"] = Num(m.entropy_views_bits);
  j["entropy_triangles_bits"] = Num(m.entropy_triangles_bits);
  j["tsallis_alpha"] = m.alpha;
  j["tsallis_entropy_views_nats"] = Num(m.tsallis_entropy_views);
  j["tsallis_mutual_information_nats"] = Num(m.tsallis_mutual_information);
  j["tsallis_mutual_entropy_nats"] = Num(m.tsallis_mutual_entropy);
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

// A warning when the study predicts that this run's measures are not converged (issue 3).
std::vector<std::string> AgreementWarnings(const AreaSpec& area, const ChannelResult& r,
                                           int resolution_px) {
  const auto e = EstimateAgreement(area, r.pixels_per_visible_triangle, resolution_px);
  if (!e) return {};
  if (std::min({e->spearman[0], e->spearman[1], e->spearman[2]}) >= kAgreementTarget) return {};
  char text[480];
  std::snprintf(text, sizeof text,
                "%s at %d px, %.3g pixels per visible triangle%s; estimated agreement with "
                "converged measures: Spearman I1 %.3f, I2 %.3f, I3 %.3f (target %.2f, "
                "docs/convergence.md). %s, or measure it with terrainfo converge",
                area.Name().c_str(), resolution_px, r.pixels_per_visible_triangle,
                e->outside_study ? " (outside the convergence study's range)" : "", e->spearman[0],
                e->spearman[1], e->spearman[2], kAgreementTarget,
                area.mode == AreaMode::kAnalytic ? "Raise --resolution"
                                                 : "Use --area analytic or raise --resolution");
  return {text};
}

// Threads for writing the outputs: the run's own; under mpirun, rank 0 (which alone writes) also
// takes the cores of the other ranks on its node (`node_ranks`, 1 otherwise), done by then.
int WriteThreads(int run_threads, int node_ranks) { return std::max(1, run_threads) * node_ranks; }

// The run's files, each an independent job on up to `threads` threads (the largest first; PLY
// and VTP once the three vertex fields are ready). On an error nothing is committed: the staged
// folder goes away with `out`.
void WriteChannelFiles(OutputDir& out, const JobInput& input, const ViewSet& views,
                       const Mesh& mesh, const ChannelResult& result, int threads) {
  const PolygonalMeasures& m = result.polygonal;
  const std::vector<FaceField> face_fields = {{"i1", m.i1}, {"i2", m.i2}, {"i3", m.i3}};
  std::vector<FaceField> vertex_fields = {{"i1", {}}, {"i2", {}}, {"i3", {}}};
  std::atomic<int> vertex_fields_left{3};
  TaskGroup jobs;
  jobs.Add([&](TaskGroup&) { WritePolygonalCsv(out.File("polygonal.csv").string(), m); });
  for (size_t k = 0; k < 3; ++k) {
    jobs.Add([&, k](TaskGroup& group) {
      vertex_fields[k].values = VertexValues(mesh, face_fields[k].values);
      if (--vertex_fields_left > 0) return;
      group.Then([&](TaskGroup&) {
        WriteVtp(out.File("polygonal.vtp").string(), mesh, face_fields, vertex_fields);
      });
      group.Then([&](TaskGroup&) {
        WritePly(out.File("polygonal.ply").string(), mesh, face_fields, vertex_fields);
      });
    });
  }
  if (input.dem) {  // the rasters lie on the DEM's grid: DEM input only
    const DemGrid& grid = input.dem->grid;
    for (size_t k = 0; k < 3; ++k) {
      jobs.Add([&, k](TaskGroup&) {
        const std::string& name = face_fields[k].name;
        WriteGeoTiff(out.File(name + ".tif").string(), grid,
                     CellValues(grid, face_fields[k].values), -9999.0,
                     "polygonal information " + name + " (bits)");
      });
    }
    jobs.Add([&](TaskGroup&) {
      // Display grey of I2, power 4 (SPEC.md §6), averaged per cell; nodata cells are transparent.
      const std::vector<double> grey = CellValues(grid, GreyShading(m.i2, 4.0));
      std::vector<uint8_t> valid(grey.size());
      for (size_t k = 0; k < grey.size(); ++k)
        valid[k] = grid.first_triangle[k] != DemGrid::kNoCell;
      WriteGreyPng(out.File("i2_grey.png").string(), grid.width, grid.height, grey, valid);
    });
  }
  jobs.Add([&](TaskGroup&) {
    WriteViewpointsCsv(out.File("viewpoints.csv").string(), views.cameras, mesh.frame,
                       result.viewpoints);
    WriteCamerasJson(out.File("cameras.json").string(), views.cameras, mesh.frame.origin);
  });
  jobs.Run(threads);
}

}  // namespace

// --store-mb: -1 = a quarter of the physical memory; otherwise MiB (0 = always re-render).
size_t StoreBudget(long long store_mb) {
  if (store_mb < -1)
    throw InputError("--store-mb " + std::to_string(store_mb) +
                     ": expected -1 (auto), 0 (re-render) or a size in MiB");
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

// --polygonal-from DIR: the earlier run's polygonal.csv, checked against this mesh (triangle count,
// and the input recorded in DIR/summary.json) and this --alpha (the Tsallis variants depend on it).
PolygonalTable ReadPolygonalFrom(const std::string& dir, const JobInput& input, double alpha) {
  const std::string summary_path = (std::filesystem::path(dir) / "summary.json").string();
  std::ifstream in(summary_path, std::ios::binary);
  if (!in) {
    throw InputError("--polygonal-from " + dir +
                     ": no summary.json (expected a terrainfo channel "
                     "output folder)");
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
                     FormatDouble(summary["tsallis_alpha"].get<double>()) + ", but --alpha is " +
                     FormatDouble(alpha) + "; expected the same entropic index");
  }
  return ReadPolygonalCsv((std::filesystem::path(dir) / "polygonal.csv").string(), n);
}

int RunChannelJob(const ChannelArgs& given) {
  GuardOutput(given.out, {{"--dem", given.input.dem},
                          {"--mesh", given.input.mesh},
                          {"--views", ViewSpecPath(given.views)},
                          {"--texture", given.texture},
                          {"--polygonal-from", given.polygonal_from}});
  ChannelArgs args = WithDefaultResolution(given);  // cmd_views.cpp: 640, or 1024 for photos
  const auto t_start = std::chrono::steady_clock::now();
#ifdef TERRAINFO_WITH_MPI
  // Under mpirun every rank runs this job; rank 0 alone prints and writes (docs/mpi.md).
  const bool distributed = mpi::Active();
  if (mpi::Rank() != 0) args.quiet = true;
#else
  const bool distributed = false;
#endif
  // Every input is validated before any output exists.
  RasterOptions raster;
  raster.cull = ParseCullMode(args.cull);
  raster.near_m = args.near_m;
  raster.area = ParseAreaSpec(args.area);
  raster.Check();
  const EngineKind engine_kind = ParseEngineKind(args.engine);
  const ViewSourceOptions view_options = MakeViewSourceOptions(args);
  ChannelOptions channel_options =
      MakeChannelOptions(args.threads, args.alpha, args.quiet, args.store_mb);
  int node_ranks = 1;          // ranks sharing this node (MPI), for the write phase
  std::vector<int> node_cpus;  // the cores they are bound to (MPI)
#ifdef TERRAINFO_WITH_MPI
  if (args.mpi_accumulate != "owners" && args.mpi_accumulate != "rows" &&
      args.mpi_accumulate != "sums") {
    throw InputError("--mpi-accumulate " + args.mpi_accumulate + ": expected owners, rows or sums");
  }
  // The automatic store budget (a quarter of the RAM) is shared by the ranks on a node.
  if (distributed) {
    node_ranks = mpi::RanksOnThisNode();  // collective: every rank, before the computation
    node_cpus = mpi::CpusOfThisNode();
    if (args.store_mb == -1) channel_options.store_budget_bytes /= static_cast<size_t>(node_ranks);
  }
#endif
  if (args.out.empty()) throw InputError("--out: an output folder is required");

  const JobInput input = LoadInput(args.input);
  const Mesh& mesh = input.mesh();
  std::shared_ptr<const PolygonalTable> kept_information;  // --polygonal-from
  if (!args.polygonal_from.empty()) {
    kept_information = std::make_shared<const PolygonalTable>(
        ReadPolygonalFrom(args.polygonal_from, input, args.alpha));
    channel_options.adjust_polygonal = [kept_information](PolygonalMeasures& m) {
      m.i1 = kept_information->i1;
      m.i2 = kept_information->i2;
      m.i3 = kept_information->i3;
      m.i1_tsallis = kept_information->i1_tsallis;
      m.i2_tsallis = kept_information->i2_tsallis;
    };
  }
  const ViewSet views = LoadChannelViews(args, mesh, view_options);  // generated or photos
  // --texture: the orthophoto is draped (checked) now and recorded for enhance (cmd_enhance.cpp).
  const json texture_json = args.texture.empty() ? json() : CheckDrapedTexture(args.texture, input);
  if (args.resolution_px == 0) args.resolution_px = LongestSide(views.cameras);  // "full"
  channel_options.threads =
      FitRenderThreads(views.cameras, raster.area, channel_options.threads, args.resolution_px);
  if (!args.quiet) {
    std::fprintf(stderr, "terrainfo: %s: %s; %zu views (%s) at %d px\n", input.path.c_str(),
                 input.Describe().c_str(), views.cameras.size(), views.spec.c_str(),
                 args.resolution_px);
  }
  // Across MPI ranks the output folder is created after the computation (mpi_jobs.h).
  std::optional<OutputDir> staged;
  if (!distributed) staged.emplace(args.out);

  const EngineChoice engine_choice = ChooseEngine(engine_kind, mesh, raster.area, views.cameras);
  const std::unique_ptr<VisibilityEngine> engine_ptr = MakeEngine(engine_choice.kind, mesh, raster);
  const VisibilityEngine& engine = *engine_ptr;
  if (!args.quiet) {
    std::fprintf(stderr, "terrainfo: engine %s (%s)\n", engine.Name(),
                 engine_choice.reason.c_str());
  }
  KeptChannel kept;  // --keep-channel: rows also streamed into channel.tfc (keep_channel.h)
  json mpi_json;     // summary.json "mpi" (distributed runs)
  const ChannelResult result = [&] {
#ifdef TERRAINFO_WITH_MPI
    if (distributed) {
      return ComputeChannelAcrossRanks(
          args, views.cameras, mesh, engine, channel_options,
          args.keep_channel
              ? ChannelFileMetadata(args, input, views, IsPoseSpec(args.views), raster)
              : std::string(),
          staged, kept, mpi_json);
    }
#endif
    return args.keep_channel
               ? ComputeChannelKeeping(
                     views.cameras, mesh, engine, channel_options,
                     staged->File("channel.tfc").string(),
                     ChannelFileMetadata(args, input, views, IsPoseSpec(args.views), raster), &kept)
               : ComputeChannel(views.cameras, mesh.NumTriangles(), engine, channel_options);
  }();
  if (!staged) return kExitOk;  // an MPI rank other than 0: rank 0 writes the outputs
  OutputDir& out = *staged;
  const PolygonalMeasures& m = result.polygonal;
  if (m.used_views == 0) {
    throw InputError(input.path + ": no view of " + views.spec +
                     " sees any triangle (check --cull and the view set" +
                     (input.dem ? ")"
                                : "; with --cull back, faces must face the views: try "
                                  "--repair or --cull none)"));
  }
  const std::vector<std::string> agreement =
      AgreementWarnings(raster.area, result, args.resolution_px);
  for (const std::string& w : agreement) Warn(w);
  std::vector<std::string> warnings = input.Warnings();
  warnings.insert(warnings.end(), agreement.begin(), agreement.end());

  const auto t0 = std::chrono::steady_clock::now();
#ifdef TERRAINFO_WITH_MPI
  mpi::RunOn(node_cpus);  // rank 0 alone writes: on its node's cores, not just the one it had
#endif
  WriteChannelFiles(out, input, views, mesh, result, WriteThreads(result.threads, node_ranks));
  std::vector<std::string> outputs = {"summary.json", "polygonal.csv", "viewpoints.csv",
                                      "cameras.json", "polygonal.ply", "polygonal.vtp"};
  if (input.dem) outputs.insert(outputs.end(), {"i1.tif", "i2.tif", "i3.tif", "i2_grey.png"});
  json summary = SummaryJson(args, input, views, result, raster, engine_choice);
  if (!args.polygonal_from.empty()) {
    // polygonal.* then hold the kept information; p and seen, and every viewpoint measure's
    // channel, are this run's.
    summary["polygonal_from"] = std::filesystem::absolute(args.polygonal_from).string();
  }
  if (args.keep_channel) {
    outputs.push_back("channel.tfc");
    summary["channel_file"] = {
        {"file", "channel.tfc"},
        {"bytes", kept.file_bytes},
        {"bytes_per_nonzero",
         kept.nonzeros > 0 ? double(kept.row_bytes) / double(kept.nonzeros) : 0.0},
        {"seconds_render", kept.seconds_render}};
  }
  if (!mpi_json.is_null()) summary["mpi"] = mpi_json;
  summary["warnings"] = warnings;
  if (!args.texture.empty()) summary["input"]["texture"] = texture_json;
  summary["seconds_write"] = Since(t0);
  summary["seconds"] = Since(t_start);
  summary["outputs"] = outputs;
  // Names from the input (materials, paths) need not be UTF-8: invalid bytes become U+FFFD.
  WriteTextFile(out.File("summary.json").string(),
                summary.dump(2, ' ', false, json::error_handler_t::replace) + "\n");
  out.Commit();
  if (!args.quiet) {
    std::fprintf(stderr, "terrainfo: I(V;Z) = %.6f bits, %zu/%zu triangles seen, %.1f s\n",
                 m.mutual_information_bits, m.seen_triangles, m.p.size(), Since(t_start));
  }
  return kExitOk;
}

void AddChannelOptions(CLI::App& cmd, ChannelArgs& a) {
  cmd.add_option("--views", a.views,
                 "View set: sphere:N, hemisphere:N or cap:N:EL0:EL1:AZ0:AZ1 (N = 12, 42, 162, 642, "
                 "2562, ...), or camera poses [FORMAT:]FILE (csv, colmap, metashape, bundler, "
                 "anchor; docs/viewsets.md)")
      ->capture_default_str();
  AddResolutionOption(cmd, a.resolution_px,
                      "Image side in pixels: generated sets square (default 640); photo sets at "
                      "the photo's aspect ratio with this long side (default 1024), 'full' = the "
                      "photo's own size");
  cmd.add_option("--image-size", a.image_size,
                 "Bundler poses: photo size WIDTHxHEIGHT when the listed images cannot be read");
  cmd.add_option("--area", a.area,
                 "How a triangle's area in a view is measured: pixels (count of pixel centres), "
                 "supersample:K (pixel centres at K x resolution, in tiles), analytic (exact "
                 "projected area x visible fraction)")
      ->capture_default_str();
  cmd.add_option("--engine", a.engine,
                 "Visibility engine: raster (Terrainfo's CPU rasterizer), embree (Embree ray "
                 "casting), osmesa (OpenGL item buffer on Mesa's llvmpipe, the reference method), "
                 "or auto (by mesh size and area mode; docs/engines.md)")
      ->capture_default_str();
  cmd.add_option("--cull", a.cull,
                 "Face handling: back (back faces neither count nor occlude) or none")
      ->capture_default_str();
  cmd.add_option("--alpha", a.alpha, "Tsallis entropic index (> 0, != 1)")->capture_default_str();
  cmd.add_option("--distance", a.distance_factor,
                 "Camera distance in bounding-sphere radii (> 1); fov = 2 asin(1/d)")
      ->capture_default_str();
  cmd.add_option("--near", a.near_m, "Near-plane distance in metres")->capture_default_str();
  cmd.add_option("--threads", a.threads,
                 "Worker threads, for the views and for writing the outputs (0 = all cores)")
      ->capture_default_str();
  cmd.add_option("--store-mb", a.store_mb,
                 "Memory budget in MiB for keeping the channel rows for pass 2 (per visible "
                 "triangle per view about 2.5 bytes for pixel counts, 3 for analytic areas); "
                 "-1 = a quarter of the RAM, 0 = re-render instead")
      ->capture_default_str();
  cmd.add_flag("--quiet,-q", a.quiet, "No progress on stderr (warnings and errors still print)");
}

void AddChannelCommand(CLI::App& app, Action& action) {
  auto args = std::make_shared<ChannelArgs>();
  CLI::App* cmd = app.add_subcommand(
      "channel",
      "Compute the visibility channel between a view set and a DEM (--dem) or a mesh (--mesh)\n"
      "and write the polygonal information I1, I2, I3 (and Tsallis variants) per triangle and\n"
      "the viewpoint measures (VMI, I2, I3, VQ1-3) per view. Outputs in --out: summary.json,\n"
      "polygonal.csv, viewpoints.csv, cameras.json, polygonal.ply, polygonal.vtp, and for a DEM "
      "also i1.tif,\n"
      "i2.tif, i3.tif, i2_grey.png (docs/cli.md).");
  AddInputOptions(*cmd, args->input);
  cmd->add_option(
      "--texture", args->texture,
      "With --dem: orthophoto draped on the DEM (checked and recorded in summary.json for "
      "terrainfo enhance; docs/enhance.md)");
  args->views.clear();  // required here: no default to show
  AddChannelOptions(*cmd, *args);
  cmd->get_option("--views")->required();
  cmd->add_option("--out", args->out, "Output folder (created; files written only on success)")
      ->required();
  cmd->add_option(
      "--polygonal-from", args->polygonal_from,
      "Keep I1, I2, I3 (and the Tsallis variants) of an earlier channel run on the same "
      "mesh (its output folder) and compute only the viewpoint measures on --views, e.g. "
      "a flight set scored with a hemisphere's information");
#ifdef TERRAINFO_WITH_MPI
  cmd->add_option("--mpi-accumulate", args->mpi_accumulate,
                  "Under mpirun: owners (each rank owns a range of triangles and adds their part "
                  "of every view in view order: the single-process result, bit for bit), rows "
                  "(rank 0 accumulates every view in view order: bit for bit too, but serial on "
                  "rank 0) or sums (per-rank sums reduced in a fixed order: equal to about 1e-14 "
                  "of each measure's range; docs/mpi.md)")
      ->default_val("owners");
#endif
  cmd->add_flag("--keep-channel", args->keep_channel,
                "Also write channel.tfc, every view's row (triangle ids and areas), for terrainfo "
                "bestviews (docs/bestviews.md)");
  cmd->callback([args, &action] {
    RequireInput(args->input);
    action = [args] { return RunChannelJob(*args); };
  });
}

}  // namespace terrainfo::cli
