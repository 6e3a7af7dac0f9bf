// The in-memory sparse channel store: exact round trips, budget overflow, and pass 2 from the
// store giving the same bits as pass 2 by re-rendering.
#include "channel/sparse_store.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "channel/channel.h"
#include "channel/rasterizer.h"
#include "test_util.h"

namespace terrainfo {
namespace {

ViewHits RandomRow(std::mt19937_64& rng, size_t n, bool integer) {
  ViewHits h;
  std::uniform_int_distribution<uint32_t> id(0, 0xFFFFFFFEu);
  std::uniform_real_distribution<double> area(0.001, 5000);
  for (size_t k = 0; k < n; ++k) {
    // Mostly neighbours, sometimes far jumps in either direction, and the extreme ids.
    const uint32_t z = k == 0 ? 0xFFFFFFFEu : (k % 7 == 0 ? id(rng) : h.ids.back() + 2);
    h.ids.push_back(z);
    h.areas.push_back(integer ? std::floor(area(rng)) + 1 : area(rng));
    h.total += h.areas.back();
  }
  return h;
}

TEST(SparseStore, RoundTripsRowsExactly) {
  std::mt19937_64 rng(5);
  SparseChannelStore store(size_t{1} << 30);
  std::vector<ViewHits> rows;
  for (int v = 0; v < 30; ++v) {
    rows.push_back(RandomRow(rng, v == 3 ? 0 : 1000 + 37 * v, v % 3 != 0));
    ASSERT_TRUE(store.Append(rows.back()));
  }
  ASSERT_EQ(store.views(), rows.size());
  size_t nonzeros = 0;
  for (size_t v = 0; v < rows.size(); ++v) {
    ViewHits back;
    store.Decode(v, back);
    EXPECT_EQ(back.ids, rows[v].ids) << v;
    ASSERT_EQ(back.areas.size(), rows[v].areas.size());
    EXPECT_EQ(back.areas, rows[v].areas) << v;  // exact: no NaN in areas
    EXPECT_EQ(back.total, rows[v].total);
    nonzeros += rows[v].size();
  }
  EXPECT_EQ(store.nonzeros(), nonzeros);
}

TEST(SparseStore, NeighbouringIdsAndPixelCountsCostAboutTwoBytes) {
  SparseChannelStore store(size_t{1} << 30);
  ViewHits h;
  for (uint32_t z = 1000; z < 101000; z += 2) h.ids.push_back(z), h.areas.push_back(1 + z % 3);
  h.unit = 1.0;
  ASSERT_TRUE(store.Append(h));
  EXPECT_LE(static_cast<double>(store.bytes()) / h.size(), 2.01);
}

TEST(SparseStore, MultiplesOfAUnitAndFloatsRoundTripExactly) {
  SparseChannelStore store(size_t{1} << 30);
  ViewHits ninths, floats, doubles;
  for (uint32_t z = 0; z < 500; ++z) {
    ninths.ids.push_back(z), ninths.areas.push_back((z % 40) * (1.0 / 9.0));
    floats.ids.push_back(z), floats.areas.push_back(static_cast<float>(0.1 + z / 7.0));
    doubles.ids.push_back(z), doubles.areas.push_back(0.1 + z / 7.0);
  }
  ninths.unit = 1.0 / 9.0;
  ASSERT_TRUE(store.Append(ninths));
  const size_t after_ninths = store.bytes();
  ASSERT_TRUE(store.Append(floats));
  const size_t after_floats = store.bytes();
  ASSERT_TRUE(store.Append(doubles));
  EXPECT_LE(after_ninths, 2 * ninths.size()) << "varints of whole multiples of 1/9";
  EXPECT_LE(after_floats - after_ninths, 6 * floats.size()) << "floats";
  EXPECT_GE(store.bytes() - after_floats, 8 * doubles.size()) << "doubles stay doubles";
  const ViewHits* rows[3] = {&ninths, &floats, &doubles};
  for (size_t v = 0; v < 3; ++v) {
    ViewHits back;
    store.Decode(v, back);
    EXPECT_EQ(back.ids, rows[v]->ids);
    EXPECT_EQ(back.areas, rows[v]->areas) << "row " << v << " must decode bit for bit";
  }
}

TEST(SparseStore, OverflowFreesEverything) {
  std::mt19937_64 rng(6);
  SparseChannelStore store(20000);
  EXPECT_TRUE(store.Append(RandomRow(rng, 1000, true)));
  EXPECT_FALSE(store.Append(RandomRow(rng, 20000, true)));
  EXPECT_TRUE(store.overflowed());
  EXPECT_EQ(store.bytes(), 0u);
  EXPECT_FALSE(store.Append(RandomRow(rng, 10, true)));
  SparseChannelStore none(0);
  EXPECT_TRUE(none.overflowed());
}

TEST(SparseStore, PassTwoFromStoreEqualsPassTwoByRerendering) {
  const Mesh mesh = test::SyntheticTerrain(40, 40, 1.0, 0.3);
  std::vector<Camera> cams;
  for (int k = 0; k < 10; ++k) {
    const double az = 0.6 * k;
    cams.push_back(LookAtCamera("c" + std::to_string(k), {70 * std::sin(az), 70 * std::cos(az), 50},
                                {0, 0, 0}, {0, 0, 1}, 38.9, 90, 90));
  }
  RasterEngine engine(mesh, RasterOptions{});
  ChannelOptions with_store, rerender;
  with_store.quiet = rerender.quiet = true;
  rerender.store_budget_bytes = 0;
  const ChannelResult a = ComputeChannel(cams, mesh.NumTriangles(), engine, with_store);
  const ChannelResult b = ComputeChannel(cams, mesh.NumTriangles(), engine, rerender);
  EXPECT_TRUE(a.second_pass_from_store);
  EXPECT_GT(a.store_bytes, 0u);
  EXPECT_FALSE(b.second_pass_from_store);
  for (auto f : {&ViewpointMeasures::vmi, &ViewpointMeasures::i3, &ViewpointMeasures::vq1,
                        &ViewpointMeasures::vq2, &ViewpointMeasures::vq3}) {
    const auto& x = a.viewpoints.*f;
    const auto& y = b.viewpoints.*f;
    ASSERT_EQ(x.size(), y.size());
    EXPECT_EQ(0, std::memcmp(x.data(), y.data(), x.size() * sizeof(double)));
  }
}

}  // namespace
}  // namespace terrainfo
