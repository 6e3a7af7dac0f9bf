// The three visibility engines against each other (issue 7, docs/engines.md): per-view visible
// pixel totals, the channel's measures in every area mode, hand-made scenes, and integer ids
// beyond float precision on OSMesa.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstring>
#include <memory>
#include <numbers>
#include <string>

#include "src/channel/channel.h"
#include "src/channel/measures.h"
#include "src/channel/rasterizer.h"
#include "src/core/error.h"
#include "src/core/stats.h"
#include "src/engines/embree_engine.h"
#include "src/engines/engine_select.h"
#include "src/engines/osmesa_engine.h"
#include "tests/test_util.h"
#include "viewsets/viewsets.h"

namespace terrainfo {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

bool HaveOsmesa() { return !OsmesaEngineUnavailable().has_value(); }

#define SKIP_WITHOUT_OSMESA(kind)                                                                  \
  if ((kind) == EngineKind::kOsmesa && !HaveOsmesa()) {                                            \
    TERRAINFO_SKIP_MISSING_DEP("no OSMesa core 4.5 context here: " << *OsmesaEngineUnavailable()); \
  }

ViewHits RenderWith(EngineKind kind, const Mesh& mesh, const Camera& cam, const RasterOptions& o) {
  const auto engine = MakeEngine(kind, mesh, o);
  ViewHits hits;
  engine->NewWorker()->Render(cam, hits);
  return hits;
}

double AreaOf(const ViewHits& hits, uint32_t id) {
  for (size_t k = 0; k < hits.size(); ++k) {
    if (hits.ids[k] == id) return hits.areas[k];
  }
  return 0.0;
}

ChannelResult RunChannelWith(EngineKind kind, const Mesh& mesh, const std::vector<Camera>& cams,
                             const std::string& area) {
  RasterOptions o;
  o.area = ParseAreaSpec(area);
  const auto engine = MakeEngine(kind, mesh, o);
  ChannelOptions c;
  c.threads = 2;
  c.quiet = true;
  return ComputeChannel(cams, mesh.NumTriangles(), *engine, c);
}

TEST(Engines, ParsesNamesAndChooses) {
  for (EngineKind k :
       {EngineKind::kAuto, EngineKind::kRaster, EngineKind::kEmbree, EngineKind::kOsmesa}) {
    EXPECT_EQ(ParseEngineKind(EngineKindName(k)), k);
  }
  EXPECT_THROW(ParseEngineKind("gpu"), InputError);
  EXPECT_THROW(ParseEngineKind(""), InputError);
  try {  // the library names the field; the CLI prints its flag (EnginesCli below)
    ParseEngineKind("gpu");
  } catch (const FieldError& e) {
    EXPECT_EQ(e.field(), "engine");
    EXPECT_EQ(std::string(e.what()), "engine: expected auto, raster, embree or osmesa, got 'gpu'");
  }
  const Mesh small = test::SyntheticTerrain(20, 20);
  EXPECT_EQ(ChooseEngine(EngineKind::kOsmesa, small, ParseAreaSpec("pixels"), {}).kind,
            EngineKind::kOsmesa);
  EXPECT_EQ(ChooseEngine(EngineKind::kAuto, small, ParseAreaSpec("pixels"), {}).kind,
            EngineKind::kRaster);
  EXPECT_EQ(ChooseEngine(EngineKind::kAuto, small, ParseAreaSpec("analytic"), {}).kind,
            EngineKind::kRaster);
  // Framing: the top camera of a 2 m wide view over a 20 m terrain sees 1 % of it; a sphere view
  // frames all of it.
  const Mesh wide = test::SyntheticTerrain(21, 21, 1.0, 0.1);
  const std::vector<Camera> close = {
      LookAtCamera("c", {10, 10, 10}, {10, 10, 0}, {0, 1, 0}, 2 * std::atan(0.1) / kDeg, 64, 64)};
  EXPECT_NEAR(MeanFraming(wide, close), 0.01, 0.006);
  const ViewSet far = MakeViewSet("hemisphere:12", wide, {});
  EXPECT_GT(MeanFraming(wide, far.cameras), 0.9);
}

class EachEngine : public ::testing::TestWithParam<EngineKind> {};

// A camera 10 m above the origin looking straight down; the image spans [−1, 1]² m at z = 0.
Camera Top(int px) {
  return LookAtCamera("top", {0, 0, 10}, {0, 0, 0}, {0, 1, 0}, 2 * std::atan(0.1) / kDeg, px, px);
}

TEST_P(EachEngine, SquareOfTwoTrianglesCountsItsPixelsAndCullsItsBack) {
  SKIP_WITHOUT_OSMESA(GetParam());
  // The square [−0.5, 0.5]² at z = 0, counter-clockwise from above: a quarter of the image,
  // 64² of 128² pixels, split along its diagonal.
  Mesh m;
  m.vertices = {{-0.5f, -0.5f, 0}, {0.5f, -0.5f, 0}, {0.5f, 0.5f, 0}, {-0.5f, 0.5f, 0}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  RasterOptions o;
  o.area = ParseAreaSpec("pixels");
  const ViewHits from_top = RenderWith(GetParam(), m, Top(128), o);
  EXPECT_EQ(from_top.total, 64.0 * 64.0);
  // The diagonal passes through pixel centres' corners only: each half is 64·63/2 + 64/2 ± 32.
  EXPECT_NEAR(AreaOf(from_top, 0), 2048, 33);
  EXPECT_NEAR(AreaOf(from_top, 1), 2048, 33);
  const Camera below =
      LookAtCamera("below", {0, 0, -10}, {0, 0, 0}, {0, 1, 0}, 2 * std::atan(0.1) / kDeg, 128, 128);
  EXPECT_EQ(RenderWith(GetParam(), m, below, o).total, 0.0) << "back faces are culled";
  o.cull = CullMode::kNone;
  EXPECT_EQ(RenderWith(GetParam(), m, below, o).total, 64.0 * 64.0) << "--cull none";
}

TEST_P(EachEngine, NearerTriangleHidesHalfOfTheOtherAndNearPlaneClips) {
  SKIP_WITHOUT_OSMESA(GetParam());
  // Triangle 0 at z = 0; triangle 1, 1 m higher, covers the left half of the image.
  Mesh m;
  m.vertices = {{-0.9f, -0.9f, 0}, {0.9f, -0.9f, 0}, {0.0f, 0.9f, 0}, {-3.0f, -3.0f, 1},
                {0.0f, -3.0f, 1},  {0.0f, 3.0f, 1},  {-3.0f, 3.0f, 1}};
  m.triangles = {{0, 1, 2}, {3, 4, 5}, {3, 5, 6}};
  RasterOptions o;
  o.area = ParseAreaSpec("pixels");
  const ViewHits raster = RenderWith(EngineKind::kRaster, m, Top(200), o);
  const ViewHits hits = RenderWith(GetParam(), m, Top(200), o);
  ASSERT_GT(AreaOf(raster, 0), 1000);
  EXPECT_NEAR(AreaOf(hits, 0), AreaOf(raster, 0), 0.002 * AreaOf(raster, 0) + 2);
  EXPECT_EQ(AreaOf(hits, 1) + AreaOf(hits, 2), 100.0 * 200.0) << "the upper square: the left half";
  // A near plane 9.5 m from the camera (z_world 0.5) removes the upper square: all of triangle 0
  // shows.
  o.near_m = 9.5;
  const ViewHits clipped = RenderWith(GetParam(), m, Top(200), o);
  EXPECT_EQ(AreaOf(clipped, 1) + AreaOf(clipped, 2), 0.0);
  Mesh lower = m;
  lower.triangles = {m.triangles[0]};
  const ViewHits alone = RenderWith(EngineKind::kRaster, lower, Top(200), o);
  EXPECT_NEAR(AreaOf(clipped, 0), AreaOf(alone, 0), 0.002 * AreaOf(alone, 0) + 2);
  EXPECT_GT(AreaOf(clipped, 0), AreaOf(hits, 0) * 1.5);
}

TEST_P(EachEngine, AgreesWithTheRasterizerOnATerrainInEveryAreaMode) {
  SKIP_WITHOUT_OSMESA(GetParam());
  const Mesh mesh = test::SyntheticTerrain(120, 120, 1.0, 6.0);  // 28,322 triangles
  ViewSetOptions vo;
  vo.resolution_px = 480;
  const ViewSet views = MakeViewSet("sphere:42", mesh, vo);
  for (const char* area : {"pixels", "supersample:2", "analytic"}) {
    const ChannelResult a = RunChannelWith(EngineKind::kRaster, mesh, views.cameras, area);
    const ChannelResult b = RunChannelWith(GetParam(), mesh, views.cameras, area);
    const PolygonalMeasures &pa = a.polygonal, &pb = b.polygonal;
    ASSERT_EQ(pa.used_views, pb.used_views) << area;
    // Per-view visible totals a_t(v) = p(v)·A: within 0.1 % for views seeing >= 1000 pixels.
    size_t compared = 0;
    for (size_t v = 0; v < views.cameras.size(); ++v) {
      const double ta = std::isnan(a.viewpoints.p[v]) ? 0 : a.viewpoints.p[v] * pa.total_area;
      const double tb = std::isnan(b.viewpoints.p[v]) ? 0 : b.viewpoints.p[v] * pb.total_area;
      if (std::max(ta, tb) < 1000) continue;
      ++compared;
      EXPECT_NEAR(tb, ta, 1e-3 * ta) << area << " view " << v;
    }
    EXPECT_GT(compared, views.cameras.size() / 3) << area;
    std::vector<double> x[3], y[3];
    for (size_t z = 0; z < pa.p.size(); ++z) {
      if (!pa.seen[z] || !pb.seen[z]) continue;
      x[0].push_back(pa.i1[z]), x[1].push_back(pa.i2[z]), x[2].push_back(pa.i3[z]);
      y[0].push_back(pb.i1[z]), y[1].push_back(pb.i2[z]), y[2].push_back(pb.i3[z]);
    }
    EXPECT_GT(x[0].size(), mesh.NumTriangles() * 8 / 10) << area;
    // Pixel counts at ~3 pixels per triangle are sampling noise, whose ranks move wherever a
    // centre goes to the other side of an edge: the Embree engine snaps its hits to the
    // rasterizer's 1/256-pixel vertex grid for that (0.997 without, docs/engines.md).
    const double least = 0.999;
    for (int k = 0; k < 3; ++k) {
      EXPECT_GE(SpearmanRank(x[k], y[k]), least)
          << area << " I" << k + 1 << ", " << a.pixels_per_visible_triangle
          << " px per visible triangle";
    }
    // The identities hold on every engine: Σ p(z) I_k(z) = I(V;Z).
    double s = 0;
    for (size_t z = 0; z < pb.p.size(); ++z) {
      if (pb.seen[z]) s += pb.p[z] * pb.i2[z];
    }
    EXPECT_NEAR(s, pb.mutual_information_bits, 1e-9 * pb.mutual_information_bits) << area;
  }
}

// The rasterizer's own items all pass the snapped centre test (the rule it was drawn with), and
// the Embree engine, which snaps its hits to that rule, gives nearly every pixel the rasterizer's
// triangle: per-triangle pixel counts differ in at most 0.05 % of the pixels (measured 0.015 %;
// 0.31 % without the snapping, docs/engines.md).
TEST(EmbreeEngine, SnapsItsHitsToTheRasterizersVertexGrid) {
  const Mesh mesh = test::SyntheticTerrain(120, 120, 1.0, 6.0);
  ViewSetOptions vo;
  vo.resolution_px = 480;
  const ViewSet views = MakeViewSet("sphere:42", mesh, vo);
  RasterOptions o;
  Rasterizer raster(mesh, o);
  CentreSnapper snapper(mesh, o);
  ItemBuffer buf;
  double moved = 0, total = 0;
  size_t tested = 0;
  for (size_t v = 0; v < views.cameras.size(); v += 3) {
    const Camera& cam = views.cameras[v];
    raster.Render(cam, buf);
    snapper.SetView(cam);
    for (int j = 0; j < cam.height; ++j) {
      for (int i = 0; i < cam.width; ++i) {
        const uint32_t id = buf.items[static_cast<size_t>(j) * cam.width + i];
        if (id == ItemBuffer::kEmpty) continue;
        ++tested;
        ASSERT_EQ(snapper.Test(id, i, j).result, SnappedTest::kInside)
            << "view " << v << " pixel " << i << "," << j;
      }
    }
    const ViewHits a = RenderWith(EngineKind::kRaster, mesh, cam, o);
    const ViewHits b = RenderWith(EngineKind::kEmbree, mesh, cam, o);
    std::vector<double> diff(mesh.NumTriangles(), 0.0);
    for (size_t k = 0; k < a.size(); ++k) diff[a.ids[k]] += a.areas[k];
    for (size_t k = 0; k < b.size(); ++k) diff[b.ids[k]] -= b.areas[k];
    for (double d : diff) moved += std::fabs(d);
    total += a.total;
  }
  EXPECT_GT(tested, 100000u);
  // Each pixel given to another triangle changes two counts by one.
  EXPECT_LT(0.5 * moved, 5e-4 * total) << 0.5 * moved << " of " << total << " pixels";
}

TEST_P(EachEngine, SameResultForAnyThreadCountInEveryAreaMode) {
  SKIP_WITHOUT_OSMESA(GetParam());
  const Mesh mesh = test::SyntheticTerrain(80, 80, 1.0, 4.0);
  ViewSetOptions vo;
  vo.resolution_px = 200;
  const ViewSet views = MakeViewSet("sphere:42", mesh, vo);
  for (const char* area : {"pixels", "analytic"}) {
    RasterOptions o;
    o.area = ParseAreaSpec(area);
    const auto engine = MakeEngine(GetParam(), mesh, o);
    ChannelOptions c;
    c.quiet = true;
    c.threads = 1;
    const ChannelResult one = ComputeChannel(views.cameras, mesh.NumTriangles(), *engine, c);
    c.threads = 3;
    const ChannelResult three = ComputeChannel(views.cameras, mesh.NumTriangles(), *engine, c);
    // Bit for bit (unseen triangles are NaN, so compare the bytes).
    const auto same = [](const std::vector<double>& a, const std::vector<double>& b) {
      return a.size() == b.size() &&
             std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
    };
    EXPECT_TRUE(same(one.polygonal.i2, three.polygonal.i2)) << area;
    EXPECT_TRUE(same(one.viewpoints.vmi, three.viewpoints.vmi)) << area;
  }
}

// One worker measures views of different sizes in turn (the whole terrain, a corner of it, a
// view from inside it that crosses the near plane): each analytic row must equal, bit for bit, the
// row a fresh worker gives for that view — nothing of an earlier view (pixel counts, coverage,
// the reused buffers of a row) may leak into a later one.
TEST_P(EachEngine, AnalyticRowsDoNotDependOnTheWorkersHistory) {
  SKIP_WITHOUT_OSMESA(GetParam());
  const Mesh mesh = test::SyntheticTerrain(80, 80, 1.0, 0.3);  // x, y in [−40, 40]
  RasterOptions o;
  o.area = ParseAreaSpec("analytic");
  const auto engine = MakeEngine(GetParam(), mesh, o);
  const float ground = mesh.vertices[40 * 81 + 40].z;  // the terrain at (0, 0)
  const std::vector<Camera> views = {
      LookAtCamera("whole", {0, 0, 150}, {0, 0, 0}, {0, 1, 0}, 40.0, 160, 120),
      LookAtCamera("corner", {-30, -30, 25}, {-32, -32, 0}, {0, 1, 0}, 30.0, 160, 120),
      LookAtCamera("inside", {0, 0, ground + 1.0}, {30, 5, ground - 2.0}, {0, 0, 1}, 100.0, 160,
                   120),
      LookAtCamera("oblique", {-70, 0, 40}, {0, 0, 0}, {0, 0, 1}, 60.0, 160, 120),
  };
  const std::vector<size_t> order = {0, 1, 2, 0, 3, 1, 3, 2, 0};
  const auto worker = engine->NewWorker();
  std::vector<ViewHits> rows(2);  // reused in turn, as ForEachViewOrdered's pool reuses rows
  size_t small = 0;
  for (size_t k = 0; k < order.size(); ++k) {
    const Camera& cam = views[order[k]];
    ViewHits& row = rows[k % 2];
    worker->Render(cam, row);
    ViewHits fresh;
    engine->NewWorker()->Render(cam, fresh);
    ASSERT_GT(fresh.size(), 0u) << cam.name;
    if (2 * fresh.size() < mesh.NumTriangles()) ++small;
    EXPECT_EQ(row.ids, fresh.ids) << cam.name << " after " << k << " views";
    EXPECT_EQ(row.areas, fresh.areas) << cam.name;
    EXPECT_EQ(row.codes, fresh.codes) << cam.name;
    EXPECT_EQ(row.total, fresh.total) << cam.name;
    EXPECT_EQ(row.area_log2_sum, fresh.area_log2_sum) << cam.name;
  }
  EXPECT_GT(small, 0u);  // rows that fill less than half the scratch (copied) and more (taken)
  EXPECT_LT(small, order.size());
}

INSTANTIATE_TEST_SUITE_P(Kinds, EachEngine,
                         ::testing::Values(EngineKind::kRaster, EngineKind::kEmbree,
                                           EngineKind::kOsmesa),
                         [](const auto& p) { return std::string(EngineKindName(p.param)); });

TEST(OsmesaEngine, EqualDepthGoesToTheLowerIdAsInTheRasterizer) {
  if (!HaveOsmesa()) {
    TERRAINFO_SKIP_MISSING_DEP(*OsmesaEngineUnavailable());
  }
  Mesh m;  // the same square twice, ids 0-1 and 2-3
  m.vertices = {{-0.5f, -0.5f, 0}, {0.5f, -0.5f, 0}, {0.5f, 0.5f, 0}, {-0.5f, 0.5f, 0}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}, {0, 1, 2}, {0, 2, 3}};
  RasterOptions o;
  o.area = ParseAreaSpec("pixels");
  for (EngineKind k : {EngineKind::kRaster, EngineKind::kOsmesa}) {
    const ViewHits h = RenderWith(k, m, Top(64), o);
    EXPECT_EQ(AreaOf(h, 2) + AreaOf(h, 3), 0.0) << EngineKindName(k);
    EXPECT_EQ(AreaOf(h, 0) + AreaOf(h, 1), 32.0 * 32.0) << EngineKindName(k);
  }
}

TEST(OsmesaEngine, TriangleIdsBeyondFloatPrecisionAreExact) {
  if (!HaveOsmesa()) {
    TERRAINFO_SKIP_MISSING_DEP(*OsmesaEngineUnavailable());
  }
  // 2^24 + 3 triangles, all degenerate but the last two: ids 16,777,217 and 16,777,218 are not
  // floats (an item buffer of floats would give 16,777,216 for both).
  const uint32_t n = (1u << 24) + 3;
  Mesh m;
  m.vertices = {{0, 0, 0}, {-0.5f, -0.5f, 0}, {0.5f, -0.5f, 0}, {0.5f, 0.5f, 0}, {-0.5f, 0.5f, 0}};
  m.triangles.assign(n, {0, 0, 0});
  m.triangles[n - 2] = {1, 2, 3};
  m.triangles[n - 1] = {1, 3, 4};
  RasterOptions o;
  o.area = ParseAreaSpec("pixels");
  const ViewHits h = RenderWith(EngineKind::kOsmesa, m, Top(64), o);
  ASSERT_EQ(h.size(), 2u);
  EXPECT_EQ(AreaOf(h, n - 2) + AreaOf(h, n - 1), 32.0 * 32.0);
  EXPECT_GT(AreaOf(h, n - 2), 400.0);
  EXPECT_GT(AreaOf(h, n - 1), 400.0);
}

// `terrainfo channel --engine`: the engine runs, summary.json says which and why; a bad value is a
// one-line error with exit code 3 and no output.
TEST(EngineCli, ChannelRecordsTheEngineAndRefusesAnUnknownOne) {
  test::TempDir dir;
  const std::string dem = (dir.path() / "dem.tif").string();
  std::vector<float> z(60 * 60);
  for (int j = 0; j < 60; ++j) {
    for (int i = 0; i < 60; ++i)
      z[static_cast<size_t>(j * 60 + i)] =
          static_cast<float>(20 * std::sin(i * 0.2) * std::cos(j * 0.15));
  }
  test::WriteRaster(dem, 60, 60, z, {500000, 10, 0, 5000000, 0, -10}, 32633);
  std::vector<std::string> kinds = {"raster", "embree"};
  if (HaveOsmesa()) kinds.push_back("osmesa");
  double info = -1;
  for (const std::string& kind : kinds) {
    const auto out = dir.path() / ("out_" + kind);
    const test::CliResult r =
        test::RunCli({"channel", "--dem", dem, "--views", "hemisphere:42", "--resolution", "128",
                      "--engine", kind, "--out", out.string(), "--quiet"});
    ASSERT_EQ(r.exit_code, 0) << kind << ": " << r.stderr_text;
    const auto j = nlohmann::json::parse(test::ReadFile(out / "summary.json"));
    EXPECT_EQ(j["engine"], kind);
    EXPECT_EQ(j["engine_requested"], kind);
    EXPECT_EQ(j["engine_reason"], "asked for");
    EXPECT_EQ(j["area_mode"], "analytic");
    const double i = j["mutual_information_bits"].get<double>();
    if (info < 0) info = i;
    EXPECT_NEAR(i, info, 1e-3 * info) << kind << ": analytic I(V;Z) agrees across engines";
  }
  const test::CliResult automatic =
      test::RunCli({"channel", "--dem", dem, "--views", "hemisphere:12", "--resolution", "64",
                    "--area", "pixels", "--out", (dir.path() / "auto").string(), "--quiet"});
  ASSERT_EQ(automatic.exit_code, 0) << automatic.stderr_text;
  const auto j = nlohmann::json::parse(test::ReadFile(dir.path() / "auto" / "summary.json"));
  EXPECT_EQ(j["engine"], "raster");
  EXPECT_EQ(j["engine_requested"], "auto");
  EXPECT_EQ(j["engine_reason"], "pixel counts on < 40M triangles");
  const test::CliResult bad =
      test::RunCli({"channel", "--dem", dem, "--views", "hemisphere:12", "--engine", "gpu", "--out",
                    (dir.path() / "bad").string()});
  EXPECT_EQ(bad.exit_code, 3);
  EXPECT_NE(bad.stderr_text.find("--engine: expected auto, raster, embree or osmesa, got 'gpu'"),
            std::string::npos)
      << bad.stderr_text;
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "bad"));
}

TEST(Totals, NothingOverflowsAt4096SquaredTimes10000Views) {
  // One triangle filling a 4096² item buffer: 2^24 pixels, counted exactly.
  ItemBuffer buf;
  buf.width = buf.height = 4096;
  buf.items.assign(size_t{4096} * 4096, 1);
  std::vector<uint32_t> counts(2, 0);
  ViewHits row;
  CountItems(buf, counts, row);
  ASSERT_EQ(row.size(), 1u);
  EXPECT_EQ(row.areas[0], 16777216.0);
  EXPECT_EQ(row.total, 16777216.0);
  // 10,000 such views into the double accumulators: A = 1.6777216e11 exactly (far beyond 2^32),
  // and every identity still holds.
  PolygonalAccumulator acc(2, 0.6);
  ViewHits split;  // two triangles sharing the frame 3:1, so the measures are not trivial
  split.ids = {0, 1};
  split.areas = {12582912.0, 4194304.0};
  split.total = 16777216.0;
  split.unit = 1.0;
  for (int v = 0; v < 10000; ++v) acc.AddView(v % 2 == 0 ? row : split);
  const PolygonalMeasures m = acc.Finish();
  EXPECT_EQ(m.total_area, 16777216.0 * 10000);
  EXPECT_EQ(m.used_views, 10000u);
  EXPECT_EQ(m.nonzeros, 15000u);
  EXPECT_NEAR(m.p[0] + m.p[1], 1.0, 1e-15);
  EXPECT_NEAR(m.p[0], 0.375, 1e-15);  // (0 + 0.75) / 2 of the frames: triangle 0 of split only
  EXPECT_NEAR(m.p[0] * m.i1[0] + m.p[1] * m.i1[1], m.mutual_information_bits, 1e-12);
}

}  // namespace
}  // namespace terrainfo
