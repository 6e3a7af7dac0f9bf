// The channel driver on rendered terrains: identities, agreement with the dense definitions, and
// bitwise-identical results for any thread count.
#include "src/channel/channel.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <numbers>

#include "src/channel/rasterizer.h"
#include "tests/channel/dense_reference.h"
#include "tests/test_util.h"

namespace terrainfo {
namespace {

// Cameras on two rings above the terrain plus one below (it sees only back faces: dropped).
std::vector<Camera> RingCameras(int per_ring, int px) {
  std::vector<Camera> cams;
  const double deg = std::numbers::pi / 180.0;
  for (double el : {25.0, 60.0}) {
    for (int k = 0; k < per_ring; ++k) {
      const double az = (360.0 * k / per_ring + 7.0) * deg;
      const Vec3d eye{90 * std::cos(el * deg) * std::sin(az),
                      90 * std::cos(el * deg) * std::cos(az), 90 * std::sin(el * deg)};
      cams.push_back(LookAtCamera("ring" + std::to_string(cams.size()), eye, {0, 0, 0}, {0, 0, 1},
                                  38.9, px, px));
    }
  }
  cams.push_back(LookAtCamera("below", {3, 2, -90}, {0, 0, 0}, {0, 1, 0}, 38.9, px, px));
  return cams;
}

ChannelResult RunChannel(const Mesh& mesh, const std::vector<Camera>& cams, int threads) {
  RasterEngine engine(mesh, RasterOptions{});
  ChannelOptions opt;
  opt.threads = threads;
  opt.quiet = true;
  return ComputeChannel(cams, mesh.NumTriangles(), engine, opt);
}

bool BitwiseEqual(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

TEST(Channel, RenderedTerrainMatchesDenseDefinitionsAndIdentities) {
  const Mesh mesh = test::SyntheticTerrain(40, 40, 1.0, 0.3);
  const auto cams = RingCameras(8, 96);
  const ChannelResult r = RunChannel(mesh, cams, 2);
  const PolygonalMeasures& m = r.polygonal;
  // The dense matrix from the same engine, view by view.
  RasterEngine engine(mesh, RasterOptions{});
  auto worker = engine.NewWorker();
  std::vector<std::vector<double>> a(cams.size(), std::vector<double>(mesh.NumTriangles(), 0));
  for (size_t v = 0; v < cams.size(); ++v) {
    ViewHits hits;
    worker->Render(cams[v], hits);
    for (size_t k = 0; k < hits.size(); ++k) a[v][hits.ids[k]] = hits.areas[k];
  }
  const test::DenseMeasures d = test::ComputeDense(a, m.alpha);
  const double I = m.mutual_information_bits;
  ASSERT_GT(I, 0.1);
  EXPECT_NEAR(I, d.mutual_information_bits, 1e-12 * I);
  EXPECT_EQ(m.used_views, cams.size() - 1) << "the view from below sees only back faces";
  EXPECT_GT(m.seen_triangles, mesh.NumTriangles() / 2);
  double s[3] = {0, 0, 0}, sv[3] = {0, 0, 0};
  for (size_t z = 0; z < m.p.size(); ++z) {
    if (!m.seen[z]) {
      EXPECT_TRUE(std::isnan(m.i1[z]) && std::isnan(m.i2[z]) && std::isnan(m.i3[z]));
      continue;
    }
    EXPECT_NEAR(m.i1[z], d.i1[z], 1e-10 * std::max(1.0, std::fabs(d.i1[z])));
    EXPECT_NEAR(m.i2[z], d.i2[z], 1e-10 * std::max(1.0, std::fabs(d.i2[z])));
    EXPECT_NEAR(m.i3[z], d.i3[z], 1e-10 * std::max(1.0, std::fabs(d.i3[z])));
    s[0] += m.p[z] * m.i1[z], s[1] += m.p[z] * m.i2[z], s[2] += m.p[z] * m.i3[z];
  }
  const ViewpointMeasures& vp = r.viewpoints;
  for (size_t v = 0; v < cams.size(); ++v) {
    if (std::isnan(vp.p[v])) continue;
    EXPECT_NEAR(vp.vmi[v], d.vmi[v], 1e-10 * std::max(1.0, d.vmi[v]));
    EXPECT_NEAR(vp.vq2[v], d.vq2[v], 1e-10 * std::max(1.0, d.vq2[v]));
    sv[0] += vp.p[v] * vp.vmi[v], sv[1] += vp.p[v] * vp.i2[v], sv[2] += vp.p[v] * vp.i3[v];
  }
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(s[k], I, 1e-9 * I) << "Σ p(z) I" << k + 1 << "(z)";
    EXPECT_NEAR(sv[k], I, 1e-9 * I) << "Σ p(v) I" << k + 1 << "(v)";
  }
  EXPECT_GT(r.pixels_per_visible_triangle, 0.0);
}

TEST(Channel, SameResultForAnyThreadCount) {
  const Mesh mesh = test::SyntheticTerrain(50, 50, 1.0, 0.3);
  const auto cams = RingCameras(12, 80);
  const ChannelResult one = RunChannel(mesh, cams, 1);
  for (int threads : {2, 3}) {
    const ChannelResult many = RunChannel(mesh, cams, threads);
    const PolygonalMeasures &a = one.polygonal, &b = many.polygonal;
    EXPECT_EQ(a.mutual_information_bits, b.mutual_information_bits);
    EXPECT_TRUE(BitwiseEqual(a.i1, b.i1)) << threads;
    EXPECT_TRUE(BitwiseEqual(a.i2, b.i2)) << threads;
    EXPECT_TRUE(BitwiseEqual(a.i3, b.i3)) << threads;
    EXPECT_TRUE(BitwiseEqual(a.i1_tsallis, b.i1_tsallis)) << threads;
    EXPECT_TRUE(BitwiseEqual(a.i2_tsallis, b.i2_tsallis)) << threads;
    EXPECT_TRUE(BitwiseEqual(one.viewpoints.vmi, many.viewpoints.vmi)) << threads;
    EXPECT_TRUE(BitwiseEqual(one.viewpoints.vq3, many.viewpoints.vq3)) << threads;
    EXPECT_EQ(many.threads, threads);
  }
}

// An engine whose rows depend on nothing but the view index: lets the ordered driver be checked
// for consuming every row exactly once and in order, whatever the thread timing.
class FakeEngine : public VisibilityEngine {
 public:
  struct Worker : EngineWorker {
    void Render(const Camera& cam, ViewHits& hits) override {
      hits.Clear();
      const uint32_t v = static_cast<uint32_t>(std::stoul(cam.name));
      for (uint32_t k = 0; k < 1 + v % 5; ++k)
        hits.ids.push_back((v + k) % 17), hits.areas.push_back(k + 1);
      for (double x : hits.areas) hits.total += x;
      if (v == 13) throw_if_asked();
    }
    std::function<void()> throw_if_asked;
  };
  explicit FakeEngine(bool fail) : fail_(fail) {}
  std::unique_ptr<EngineWorker> NewWorker() const override {
    auto w = std::make_unique<Worker>();
    w->throw_if_asked = [this] {
      if (fail_) throw std::runtime_error("engine failed on view 13");
    };
    return w;
  }
  const char* Name() const override { return "fake"; }

 private:
  bool fail_;
};

TEST(Channel, OrderedDriverConsumesEveryViewOnceInOrder) {
  std::vector<Camera> cams(200);
  for (size_t v = 0; v < cams.size(); ++v) cams[v].name = std::to_string(v);
  FakeEngine engine(false);
  std::vector<size_t> order;
  ForEachViewOrdered(cams, engine, 3, [&](size_t v, const ViewHits& hits) {
    order.push_back(v);
    EXPECT_EQ(hits.size(), 1 + v % 5);
  });
  ASSERT_EQ(order.size(), cams.size());
  for (size_t v = 0; v < order.size(); ++v) EXPECT_EQ(order[v], v);
}

TEST(Channel, EngineErrorsPropagate) {
  std::vector<Camera> cams(40);
  for (size_t v = 0; v < cams.size(); ++v) cams[v].name = std::to_string(v);
  FakeEngine engine(true);
  EXPECT_THROW(ForEachViewOrdered(cams, engine, 2, [](size_t, const ViewHits&) {}),
               std::runtime_error);
}

}  // namespace
}  // namespace terrainfo
