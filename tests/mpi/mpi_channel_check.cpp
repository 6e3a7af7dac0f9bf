// The distributed channel in process, under `mpirun -np K` (tests/mpi/mpi_channel_test.sh):
//
//   mpi_channel_check equal
//     every rank runs the channel of a synthetic terrain through the runner of src/mpi
//     (mpi::MakeChannelRunner) with each accumulation, and rank 0 compares it with ComputeChannel
//     in one process: owners and rows bit for bit (measures and the gathered rows), sums within
//     1e-12 of each measure's largest value. Prints "equal: ok" on rank 0; exit 1 on a difference.
//   mpi_channel_check fail MODE RANK
//     ChannelOptions::fault_hook throws on rank RANK at the first view it renders (MODE: owners,
//     rows or sums; the other ranks take 20 ms more per view, so that RANK gets one). The rank that
//     fails gets the exception out of the computation and aborts the job as the CLI does
//     (mpi::AbortJob: "terrainfo: rank R: error: MESSAGE", MPI_Abort); a rank whose computation
//     returned prints "rank R: the channel completed".
//   mpi_channel_check job MODE RANK DIR
//     the same failure in the whole `channel` job (app::RunChannel on a DEM each rank writes to
//     DIR/dem_R.tif, the output folder DIR/out): the script then checks that DIR/out was never
//     created (and no staging folder was left beside it).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <memory>
#include <numbers>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "src/app/channel_job.h"
#include "src/app/job.h"
#include "src/channel/channel.h"
#include "src/channel/channel_runner.h"
#include "src/channel/rasterizer.h"
#include "src/core/error.h"
#include "src/mpi/channel_runner_mpi.h"
#include "src/mpi/session.h"
#include "tests/test_util.h"

namespace terrainfo {
namespace {

// Three rings of views above the terrain, and one below it (it sees only back faces: dropped).
std::vector<Camera> Cameras() {
  std::vector<Camera> cams;
  const double deg = std::numbers::pi / 180.0;
  for (double el : {20.0, 45.0, 70.0}) {
    for (int k = 0; k < 9; ++k) {
      const double az = (40.0 * k + el) * deg;
      const Vec3d eye{90 * std::cos(el * deg) * std::sin(az),
                      90 * std::cos(el * deg) * std::cos(az), 90 * std::sin(el * deg)};
      cams.push_back(LookAtCamera("view" + std::to_string(cams.size()), eye, {0, 0, 0}, {0, 0, 1},
                                  38.9, 96, 96));
    }
  }
  cams.push_back(LookAtCamera("below", {3, 2, -90}, {0, 0, 0}, {0, 1, 0}, 38.9, 96, 96));
  return cams;
}

struct Row {
  std::vector<uint32_t> ids;
  std::vector<double> areas;
  double total = 0, unit = 0;
};

bool SameBits(const void* a, const void* b, size_t bytes) { return std::memcmp(a, b, bytes) == 0; }

template <typename T>
bool SameBits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && SameBits(a.data(), b.data(), a.size() * sizeof(T));
}

int failures = 0;

void Check(bool ok, const std::string& what) {
  if (!ok) {
    std::fprintf(stderr, "FAIL: %s\n", what.c_str());
    ++failures;
  }
}

// Within `rel` of the largest finite |value| of the reference; NaN where the reference is NaN.
bool Close(const std::vector<double>& ref, const std::vector<double>& got, double rel) {
  if (ref.size() != got.size()) return false;
  double scale = 0;
  for (double x : ref) {
    if (std::isfinite(x)) scale = std::max(scale, std::fabs(x));
  }
  for (size_t k = 0; k < ref.size(); ++k) {
    if (std::isnan(ref[k]) != std::isnan(got[k])) return false;
    if (!std::isnan(ref[k]) && std::fabs(ref[k] - got[k]) > rel * scale) return false;
  }
  return true;
}

void CompareMeasures(const ChannelResult& ref, const ChannelResult& got, bool exact,
                     const std::string& what) {
  const PolygonalMeasures &a = ref.polygonal, &b = got.polygonal;
  const std::vector<
      std::pair<const char*, std::pair<const std::vector<double>*, const std::vector<double>*>>>
      columns = {{"p", {&a.p, &b.p}},
                 {"i1", {&a.i1, &b.i1}},
                 {"i2", {&a.i2, &b.i2}},
                 {"i3", {&a.i3, &b.i3}},
                 {"i1_tsallis", {&a.i1_tsallis, &b.i1_tsallis}},
                 {"i2_tsallis", {&a.i2_tsallis, &b.i2_tsallis}},
                 {"vmi", {&ref.viewpoints.vmi, &got.viewpoints.vmi}},
                 {"view i2", {&ref.viewpoints.i2, &got.viewpoints.i2}},
                 {"view i3", {&ref.viewpoints.i3, &got.viewpoints.i3}},
                 {"vq1", {&ref.viewpoints.vq1, &got.viewpoints.vq1}},
                 {"vq2", {&ref.viewpoints.vq2, &got.viewpoints.vq2}},
                 {"vq3", {&ref.viewpoints.vq3, &got.viewpoints.vq3}},
                 {"view p", {&ref.viewpoints.p, &got.viewpoints.p}}};
  for (const auto& [name, pair] : columns) {
    Check(exact ? SameBits(*pair.first, *pair.second) : Close(*pair.first, *pair.second, 1e-12),
          what + ": " + name);
  }
  Check(SameBits(a.seen, b.seen), what + ": seen");
  Check(a.seen_triangles == b.seen_triangles && a.used_views == b.used_views &&
            a.nonzeros == b.nonzeros && a.views.size() == b.views.size(),
        what + ": counts");
  const double mi[2] = {a.mutual_information_bits, b.mutual_information_bits};
  Check(exact ? SameBits(&mi[0], &mi[1], sizeof(double))
              : std::fabs(mi[0] - mi[1]) <= 1e-12 * std::fabs(mi[0]),
        what + ": I(V;Z)");
}

int Equal() {
  const bool root = mpi::Rank() == 0;
  const Mesh mesh = test::SyntheticTerrain(40, 40, 1.0, 0.3);
  const std::vector<Camera> cams = Cameras();
  const std::unique_ptr<ChannelRunner> local = MakeLocalChannelRunner();
  for (const char* area : {"analytic", "pixels"}) {
    RasterOptions raster;
    raster.area = ParseAreaSpec(area);
    RasterEngine engine(mesh, raster);
    ChannelOptions options;
    options.threads = 2;
    options.quiet = true;
    // The single-process reference and its rows (computed on every rank: no MPI in it).
    std::vector<Row> ref_rows;
    ChannelRowSink ref_sink;
    ref_sink.row = [&](size_t, const ViewHits& h) {
      ref_rows.push_back({h.ids, h.areas, h.total, h.unit});
    };
    const ChannelResult ref = local->Run(cams, mesh.NumTriangles(), engine, options, &ref_sink);
    for (const char* mode : {"owners", "rows", "sums"}) {
      for (const size_t budget : {size_t{1} << 30, size_t{0}}) {  // store, or re-render
        const std::string what =
            std::string(area) + ", " + mode + (budget == 0 ? ", re-rendered" : ", from the store");
        const std::unique_ptr<ChannelRunner> runner =
            mpi::MakeChannelRunner(mpi::ParseAccumulation(mode));
        Check(runner->distributed() && runner->leader() == root, what + ": runner");
        ChannelOptions o = options;
        o.store_budget_bytes = budget;
        bool opened = false;
        std::vector<Row> rows;
        std::vector<size_t> order;
        ChannelRowSink sink;
        sink.open = [&] { opened = true; };
        sink.row = [&](size_t v, const ViewHits& h) {
          Check(opened, what + ": a row before open");
          order.push_back(v);
          rows.push_back({h.ids, h.areas, h.total, h.unit});
        };
        ChannelRunInfo info;
        const ChannelResult got = runner->Run(cams, mesh.NumTriangles(), engine, o, &sink, &info);
        if (!root) {
          Check(!opened && rows.empty(), what + ": rows on a rank other than 0");
          continue;
        }
        CompareMeasures(ref, got, std::string(mode) != "sums", what);
        Check(info.ranks == mpi::Size() && info.accumulation == mode, what + ": info");
        size_t views = 0;
        for (size_t n : info.views_per_rank) views += n;
        Check(views == cams.size(), what + ": views per rank");
        Check(rows.size() == ref_rows.size(), what + ": gathered rows");
        for (size_t v = 0; v < rows.size() && v < ref_rows.size(); ++v) {
          Check(order[v] == v, what + ": row order");
          Check(SameBits(rows[v].ids, ref_rows[v].ids) &&
                    SameBits(rows[v].areas, ref_rows[v].areas) &&
                    rows[v].total == ref_rows[v].total && rows[v].unit == ref_rows[v].unit,
                what + ": row " + std::to_string(v));
        }
      }
    }
  }
  try {
    mpi::ParseAccumulation("tree");
    Check(false, "ParseAccumulation accepted tree");
  } catch (const FieldError& e) {
    Check(e.field() == "mpi_accumulate" && e.MessageAs("--mpi-accumulate") ==
                                               "--mpi-accumulate tree: expected owners, rows or "
                                               "sums",
          std::string("ParseAccumulation: ") + e.what());
  }
  if (root && failures == 0) std::printf("equal: ok (%d ranks)\n", mpi::Size());
  return failures == 0 ? 0 : 1;
}

int Fail(const std::string& mode, int failing_rank) {
  const int rank = mpi::Rank();
  const Mesh mesh = test::SyntheticTerrain(40, 40, 1.0, 0.3);
  const std::vector<Camera> cams = Cameras();
  RasterOptions raster;
  raster.area = ParseAreaSpec("analytic");
  RasterEngine engine(mesh, raster);
  ChannelOptions options;
  options.threads = 2;
  options.quiet = true;
  options.fault_hook = [failing_rank](int r, size_t v) {
    if (r == failing_rank) {
      throw Error("view " + std::to_string(v) + ": failure injected for the test");
    }
    // The other ranks slow down, so that the failing one surely gets a view to fail on.
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  };
  try {
    const std::unique_ptr<ChannelRunner> runner =
        mpi::MakeChannelRunner(mpi::ParseAccumulation(mode));
    runner->Run(cams, mesh.NumTriangles(), engine, options);
  } catch (const std::exception& e) {
    mpi::AbortJob(e.what(), kExitFailure);
  }
  std::printf("rank %d: the channel completed\n", rank);
  return 0;
}

int FailJob(const std::string& mode, int failing_rank, const std::string& dir) {
  const int rank = mpi::Rank();
  const int n = 40;
  std::vector<float> z(static_cast<size_t>(n) * n);
  for (int r = 0; r < n; ++r) {
    for (int c = 0; c < n; ++c) z[static_cast<size_t>(r * n + c)] = float(std::sin(0.3 * c) * r);
  }
  const std::string dem = dir + "/dem_" + std::to_string(rank) + ".tif";
  test::WriteRaster(dem, n, n, z, {500000.0, 1.0, 0.0, 5200000.0, 0.0, -1.0}, 32633);
  app::ChannelJobOptions options;
  options.input.dem = dem;
  options.views = "hemisphere:42";
  options.resolution_px = 64;
  options.threads = 2;
  options.quiet = true;
  options.out = dir + "/out";
  options.fault_hook = [failing_rank](int r, size_t v) {
    if (r == failing_rank) {
      throw Error("view " + std::to_string(v) + ": failure injected for the test");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  };
  try {
    options.runner = app::ThisProcessChannelRunner(mode);
    app::RunChannel(options, app::JobProgress(true));
  } catch (const std::exception& e) {
    mpi::AbortJob(e.what(), kExitFailure);
  }
  std::printf("rank %d: the channel completed\n", rank);
  return 0;
}

}  // namespace
}  // namespace terrainfo

int main(int argc, char** argv) {
  terrainfo::mpi::Session session(&argc, &argv);
  if (!terrainfo::mpi::Active()) {
    std::fprintf(stderr, "mpi_channel_check: start it with mpirun\n");
    return 2;
  }
  const std::string what = argc > 1 ? argv[1] : "";
  if (what == "equal" && argc == 2) return terrainfo::Equal();
  if (what == "fail" && argc == 4) return terrainfo::Fail(argv[2], std::atoi(argv[3]));
  if (what == "job" && argc == 5) return terrainfo::FailJob(argv[2], std::atoi(argv[3]), argv[4]);
  std::fprintf(stderr,
               "usage: mpi_channel_check equal | fail owners|rows|sums RANK | job MODE RANK DIR\n");
  return 2;
}
