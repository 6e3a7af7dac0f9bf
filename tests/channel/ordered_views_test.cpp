// The ordered consumer (channel/ordered_views.h) with claims of its caller's choosing, the local
// ChannelRunner (channel/channel_runner.h), ChannelOptions::fault_hook and the options' errors.
#include "src/channel/ordered_views.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <memory>
#include <optional>
#include <stdexcept>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "src/channel/channel.h"
#include "src/channel/channel_runner.h"
#include "src/channel/rasterizer.h"
#include "src/core/error.h"
#include "tests/test_util.h"

namespace terrainfo {
namespace {

// Row v holds 1 + v % 5 entries; views with v % 7 == 3 take longer, so rows finish out of order.
class SlowFakeEngine : public VisibilityEngine {
 public:
  std::unique_ptr<EngineWorker> NewWorker() const override {
    struct W : EngineWorker {
      void Render(const Camera& cam, ViewHits& hits) override {
        const size_t v = std::stoul(cam.name);
        if (v % 7 == 3) std::this_thread::sleep_for(std::chrono::milliseconds(2));
        hits.Clear();
        for (size_t k = 0; k <= v % 5; ++k) {
          hits.ids.push_back(static_cast<uint32_t>(k));
          hits.areas.push_back(1.0);
        }
        hits.total = static_cast<double>(hits.size());
      }
    };
    return std::make_unique<W>();
  }
  const char* Name() const override { return "slow fake"; }
};

std::vector<Camera> NamedCameras(size_t n) {
  std::vector<Camera> cams(n);
  for (size_t v = 0; v < n; ++v) cams[v].name = std::to_string(v);
  return cams;
}

TEST(OrderedViews, ConsumesInClaimOrderWithinTheRowsAhead) {
  const std::vector<Camera> cams = NamedCameras(60);
  SlowFakeEngine engine;
  // Claims every third view, backwards: 59, 56, ..., 2.
  std::vector<size_t> claimed;
  size_t next = 62;
  std::atomic<int> prepared{0};
  std::vector<size_t> consumed;
  std::atomic<size_t> in_flight{0}, most_in_flight{0};
  ForEachClaimedView(
      cams, engine, 4,
      [&]() -> std::optional<size_t> {
        if (next < 3) return std::nullopt;
        next -= 3;
        claimed.push_back(next);
        const size_t now = ++in_flight;
        if (now > most_in_flight) most_in_flight = now;
        return next;
      },
      [&](size_t v, ViewHits& hits) {
        EXPECT_EQ(hits.size(), 1 + v % 5);
        EXPECT_EQ(hits.log2_areas.size(), hits.size()) << "prepared first";
        consumed.push_back(v);
        --in_flight;
        ViewHits taken;
        std::swap(taken, hits);  // consume may take the row's contents
      },
      [&](ViewHits& hits) {
        hits.log2_areas.assign(hits.size(), 0.0);
        ++prepared;
      },
      3);
  EXPECT_EQ(consumed, claimed);
  ASSERT_EQ(consumed.size(), 20u);
  EXPECT_EQ(consumed.front(), 59u);
  EXPECT_EQ(prepared, 20);
  EXPECT_LE(most_in_flight, 3u);
}

TEST(OrderedViews, AClaimBeyondTheLastViewEndsTheClaims) {
  const std::vector<Camera> cams = NamedCameras(10);
  SlowFakeEngine engine;
  size_t next = 0;
  int calls_after_end = 0;
  std::vector<size_t> consumed;
  ForEachClaimedView(
      cams, engine, 3,
      [&]() -> std::optional<size_t> {
        if (next > cams.size()) ++calls_after_end;
        return next++;  // as a shared counter does: it goes on counting
      },
      [&](size_t v, ViewHits&) { consumed.push_back(v); });
  ASSERT_EQ(consumed.size(), cams.size());
  for (size_t v = 0; v < consumed.size(); ++v) EXPECT_EQ(consumed[v], v);
  EXPECT_EQ(calls_after_end, 0) << "claim is not called again once it ran out";
}

TEST(OrderedViews, ErrorsFromClaimOrConsumeStopTheWorkers) {
  const std::vector<Camera> cams = NamedCameras(50);
  SlowFakeEngine engine;
  size_t next = 0;
  EXPECT_THROW(ForEachClaimedView(
                   cams, engine, 3,
                   [&]() -> std::optional<size_t> {
                     if (next == 20) throw std::runtime_error("claim failed");
                     return next++;
                   },
                   [](size_t, ViewHits&) {}),
               std::runtime_error);
  std::vector<size_t> consumed;
  EXPECT_THROW(ForEachViewOrdered(cams, engine, 3,
                                  [&](size_t v, const ViewHits&) {
                                    if (v == 7) throw std::runtime_error("consume failed");
                                    consumed.push_back(v);
                                  }),
               std::runtime_error);
  EXPECT_EQ(consumed.size(), 7u);
}

std::vector<Camera> RingCameras(int per_ring, int px) {
  std::vector<Camera> cams;
  const double deg = 3.14159265358979323846 / 180.0;
  for (double el : {25.0, 60.0}) {
    for (int k = 0; k < per_ring; ++k) {
      const double az = (360.0 * k / per_ring + 7.0) * deg;
      const Vec3d eye{90 * std::cos(el * deg) * std::sin(az),
                      90 * std::cos(el * deg) * std::cos(az), 90 * std::sin(el * deg)};
      cams.push_back(LookAtCamera("ring" + std::to_string(cams.size()), eye, {0, 0, 0}, {0, 0, 1},
                                  38.9, px, px));
    }
  }
  return cams;
}

bool SameBits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

// keep_rows: the named views' pass-1 rows come back exactly as a worker renders them (the
// measured agreement takes them instead of rendering them again): from the store, or, with the
// store off, as pass 2 renders them again.
TEST(ComputeChannel, KeepsTheRowsItIsAskedFor) {
  const Mesh mesh = test::SyntheticTerrain(30, 30, 1.0, 0.3);
  const std::vector<Camera> cams = RingCameras(6, 64);
  RasterOptions analytic;
  analytic.area.mode = AreaMode::kAnalytic;
  RasterEngine engine(mesh, analytic);
  ChannelOptions options;
  options.threads = 2;
  options.quiet = true;
  std::vector<size_t> asked_views_of;
  options.keep_rows = [&](const PolygonalMeasures& m) {
    asked_views_of.push_back(m.views.size());
    return std::vector<size_t>{4, 1, 99, 4};  // 99: no such view, ignored; 4 once
  };
  ChannelOptions no_store = options;
  no_store.store_budget_bytes = 0;
  const std::unique_ptr<EngineWorker> worker = engine.NewWorker();
  for (const ChannelOptions& o : {options, no_store}) {
    const ChannelResult r = ComputeChannel(cams, mesh.NumTriangles(), engine, o);
    EXPECT_EQ(r.second_pass_from_store, o.store_budget_bytes != 0);
    ASSERT_EQ(r.kept_views.size(), 2u);
    EXPECT_EQ(std::set<size_t>(r.kept_views.begin(), r.kept_views.end()), (std::set<size_t>{1, 4}));
    for (const size_t v : {size_t(1), size_t(4)}) {
      ViewHits row, rendered;
      ASSERT_TRUE(r.KeptRow(v, row)) << v;
      worker->Render(cams[v], rendered);
      EXPECT_EQ(row.ids, rendered.ids) << v;
      EXPECT_TRUE(SameBits(row.areas, rendered.areas)) << v;
      EXPECT_EQ(row.total, rendered.total) << v;
      EXPECT_EQ(row.area_codes, rendered.area_codes) << v;
      EXPECT_FALSE(row.ids.empty()) << v;
    }
    ViewHits none;
    EXPECT_FALSE(r.KeptRow(0, none));
  }
  EXPECT_EQ(asked_views_of, (std::vector<size_t>{cams.size(), cams.size()}));
}

TEST(LocalChannelRunner, RunsComputeChannelAndStreamsTheRowsAfterOpening) {
  const Mesh mesh = test::SyntheticTerrain(30, 30, 1.0, 0.3);
  const std::vector<Camera> cams = RingCameras(6, 64);
  RasterEngine engine(mesh, RasterOptions{});
  ChannelOptions options;
  options.threads = 2;
  options.quiet = true;
  const ChannelResult direct = ComputeChannel(cams, mesh.NumTriangles(), engine, options);

  const std::unique_ptr<ChannelRunner> runner = MakeLocalChannelRunner();
  EXPECT_FALSE(runner->distributed());
  EXPECT_TRUE(runner->leader());
  EXPECT_EQ(runner->processes_on_node(), 1);
  bool opened = false;
  std::vector<size_t> rows, hooked, faults;
  ChannelRowSink sink;
  sink.open = [&] {
    EXPECT_TRUE(rows.empty());
    opened = true;
  };
  sink.row = [&](size_t v, const ViewHits&) {
    EXPECT_TRUE(opened);
    rows.push_back(v);
  };
  ChannelOptions with_hooks = options;
  with_hooks.on_row = [&](size_t v, const ViewHits&) { hooked.push_back(v); };
  with_hooks.fault_hook = [&](int rank, size_t v) {
    EXPECT_EQ(rank, 0);
    faults.push_back(v);
  };
  ChannelRunInfo info;
  const ChannelResult run =
      runner->Run(cams, mesh.NumTriangles(), engine, with_hooks, &sink, &info);
  EXPECT_TRUE(SameBits(run.polygonal.i2, direct.polygonal.i2));
  EXPECT_TRUE(SameBits(run.viewpoints.vmi, direct.viewpoints.vmi));
  ASSERT_EQ(rows.size(), cams.size());
  for (size_t v = 0; v < rows.size(); ++v) EXPECT_EQ(rows[v], v);
  EXPECT_EQ(hooked, rows);
  EXPECT_EQ(faults, rows);
  EXPECT_EQ(info.ranks, 1);
  EXPECT_EQ(info.views_per_rank, std::vector<size_t>{cams.size()});

  ChannelOptions failing = options;
  failing.fault_hook = [](int, size_t v) {
    if (v == 5) throw Error("view 5: failure injected for the test");
  };
  EXPECT_THROW(runner->Run(cams, mesh.NumTriangles(), engine, failing), Error);
}

TEST(ChannelOptions, ErrorsNameTheirField) {
  ChannelOptions o;
  o.threads = 2000;
  try {
    o.Check();
    FAIL() << "threads 2000 accepted";
  } catch (const FieldError& e) {
    EXPECT_EQ(e.field(), "threads");
    EXPECT_STREQ(e.what(), "threads 2000: expected 0 (all) to 1024");
  }
  o.threads = 0;
  o.alpha = 1;
  try {
    o.Check();
    FAIL() << "alpha 1 accepted";
  } catch (const FieldError& e) {
    EXPECT_EQ(e.field(), "alpha");
    EXPECT_EQ(e.MessageAs("--alpha"),
              "--alpha 1: expected a Tsallis entropic index > 0 and different from 1");
  }
  // Nothing opens before the options are checked.
  const std::unique_ptr<ChannelRunner> runner = MakeLocalChannelRunner();
  bool opened = false;
  ChannelRowSink sink;
  sink.open = [&] { opened = true; };
  SlowFakeEngine engine;
  EXPECT_THROW(runner->Run(NamedCameras(3), 5, engine, o, &sink), FieldError);
  EXPECT_FALSE(opened);
}

}  // namespace
}  // namespace terrainfo
