// The in-memory sparse channel store: exact round trips, budget overflow, the block index, and
// pass 2 from the store (and sums added from it by blocks) giving the same bits as pass 2 by
// re-rendering (and sums added as rows come).
#include "src/channel/sparse_store.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "src/channel/area_code.h"
#include "src/channel/channel.h"
#include "src/channel/rasterizer.h"
#include "tests/test_util.h"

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

// Ascending ids in [0, n) with `gaps` between them and areas of the given kind.
ViewHits AscendingRow(std::mt19937_64& rng, uint32_t n, int kind) {
  ViewHits h;
  std::uniform_int_distribution<uint32_t> gap(1, 40);
  std::uniform_real_distribution<double> area(1e-4, 300);
  for (uint32_t z = gap(rng) - 1; z < n; z += gap(rng)) {
    const double a = area(rng);
    h.ids.push_back(z);
    h.areas.push_back(kind == 0 ? QuantizeArea(a) : kind == 1 ? static_cast<float>(a) : a);
    h.total += h.areas.back();
  }
  h.area_codes = kind == 0;
  return h;
}

// A row flagged as area codes is encoded without a separate check of its values (Add); one that
// holds a value that is not an area code must still be stored exactly, as ChooseRowEncoding says,
// in a store with a block index (which keeps working) and in one without.
TEST(SparseStore, RowFlaggedAsAreaCodesWithOtherValuesIsStoredExactly) {
  std::mt19937_64 rng(21);
  constexpr uint32_t kTriangles = 5000, kBlock = 700;
  for (const bool indexed : {true, false}) {
    SparseChannelStore store(size_t{1} << 30);
    if (indexed) store.IndexBlocks(kTriangles, kBlock);
    std::vector<ViewHits> rows;
    for (int v = 0; v < 4; ++v) rows.push_back(AscendingRow(rng, kTriangles, 0));
    rows[1].areas[rows[1].areas.size() / 2] = 0.1;  // not an area code: a float-free double
    rows[2].areas[0] = static_cast<float>(0.3);     // not an area code, but a float
    for (const ViewHits& r : rows) ASSERT_TRUE(store.Append(r));
    EXPECT_EQ(store.indexed(), indexed);
    for (size_t v = 0; v < rows.size(); ++v) {
      ViewHits out;
      store.Decode(v, out);
      EXPECT_EQ(out.ids, rows[v].ids) << v;
      EXPECT_EQ(out.areas, rows[v].areas) << v << " bit for bit";
      EXPECT_EQ(out.area_codes, v == 0 || v == 3) << v;
      if (!indexed) continue;
      std::vector<uint32_t> ids, all_ids;
      std::vector<double> areas, all_areas;
      for (size_t b = 0; b < store.blocks(); ++b) {
        store.DecodeBlock(v, b, ids, areas);
        all_ids.insert(all_ids.end(), ids.begin(), ids.end());
        all_areas.insert(all_areas.end(), areas.begin(), areas.end());
      }
      EXPECT_EQ(all_ids, rows[v].ids) << v;
      EXPECT_EQ(all_areas, rows[v].areas) << v;
    }
  }
}

TEST(SparseStore, BlockIndexDecodesEachBlockOfARowAlone) {
  std::mt19937_64 rng(9);
  constexpr uint32_t kTriangles = 10000, kBlock = 300;
  SparseChannelStore store(size_t{1} << 30);
  store.IndexBlocks(kTriangles, kBlock);
  EXPECT_EQ(store.blocks(), 34u);  // ⌈10000 / 300⌉
  std::vector<ViewHits> rows;
  for (int v = 0; v < 9; ++v) rows.push_back(AscendingRow(rng, kTriangles, v % 3));
  rows[4] = ViewHits{};                         // a view that saw nothing
  rows[5].ids = {0, 299, 300, kTriangles - 1};  // block edges, and most blocks empty
  rows[5].areas = {1.0, 2.0, 3.0, 4.0};
  rows[5].area_codes = true;
  // Runs of consecutive ids: every triangle, and runs across block starts (300, 600).
  rows[6] = ViewHits{};
  for (uint32_t z = 0; z < kTriangles; ++z) rows[6].ids.push_back(z), rows[6].areas.push_back(0.5);
  rows[7] = ViewHits{};
  for (uint32_t z : {250u, 251u}) rows[7].ids.push_back(z);
  for (uint32_t z = 253; z <= 650; ++z) rows[7].ids.push_back(z);
  for (uint32_t z : {700u, 701u, 9999u}) rows[7].ids.push_back(z);
  for (size_t k = 0; k < rows[7].ids.size(); ++k) rows[7].areas.push_back(QuantizeArea(1.0 + k));
  rows[6].area_codes = rows[7].area_codes = true;
  const size_t before = store.bytes();
  for (const ViewHits& r : rows) ASSERT_TRUE(store.Append(r));
  ASSERT_TRUE(store.indexed());
  EXPECT_GE(store.bytes() - before, rows.size() * 35 * 16) << "the index is counted in bytes()";
  {
    // A row of consecutive ids costs its areas and three bytes per block (a run of up to 300
    // ids: a one-byte gap and a two-byte length), plus the index.
    SparseChannelStore one(size_t{1} << 30);
    one.IndexBlocks(kTriangles, kBlock);
    ASSERT_TRUE(one.Append(rows[6]));
    EXPECT_LE(one.bytes(), 2 * kTriangles + 34 * 3 + 35 * 16);
  }
  for (size_t v = 0; v < rows.size(); ++v) {
    std::vector<uint32_t> ids, all_ids;
    std::vector<double> areas, all_areas;
    for (size_t b = 0; b < store.blocks(); ++b) {
      const bool codes = store.DecodeBlock(v, b, ids, areas);
      EXPECT_EQ(codes, rows[v].area_codes && !rows[v].areas.empty()) << v;
      ASSERT_EQ(ids.size(), areas.size());
      for (uint32_t id : ids) {
        EXPECT_GE(id, b * kBlock);
        EXPECT_LT(id, (b + 1) * kBlock);
      }
      all_ids.insert(all_ids.end(), ids.begin(), ids.end());
      all_areas.insert(all_areas.end(), areas.begin(), areas.end());
    }
    EXPECT_EQ(all_ids, rows[v].ids) << "row " << v;
    EXPECT_EQ(all_areas, rows[v].areas) << "row " << v << " bit for bit";
  }
  // A row whose ids do not ascend cannot be indexed: indexing stops, every row still decodes.
  ViewHits shuffled = rows[0];
  std::swap(shuffled.ids[3], shuffled.ids[10]);
  ASSERT_TRUE(store.Append(shuffled));
  EXPECT_FALSE(store.indexed());
  rows.push_back(shuffled);
  for (size_t v = 0; v < rows.size(); ++v) {
    ViewHits back;
    store.Decode(v, back);
    EXPECT_EQ(back.ids, rows[v].ids) << v;
    EXPECT_EQ(back.areas, rows[v].areas) << v;
  }
  // Pixel counts (varint areas) cannot be indexed either, except an empty row.
  SparseChannelStore counts(size_t{1} << 30);
  counts.IndexBlocks(kTriangles, kBlock);
  ViewHits pixels;
  pixels.unit = 1.0;
  ASSERT_TRUE(counts.Append(pixels));
  EXPECT_TRUE(counts.indexed());
  pixels.ids = {1, 2, 3};
  pixels.areas = {1, 5, 2};
  pixels.unit = 1.0;
  pixels.total = 8;
  ASSERT_TRUE(counts.Append(pixels));
  EXPECT_FALSE(counts.indexed());
}

TEST(SparseStore, TryAppendOverTheBudgetLeavesTheStoreAsItWas) {
  std::mt19937_64 rng(10);
  SparseChannelStore store(20000);
  const ViewHits small = RandomRow(rng, 1000, true);
  ASSERT_TRUE(store.TryAppend(small));
  const size_t bytes = store.bytes();
  EXPECT_FALSE(store.TryAppend(RandomRow(rng, 20000, true)));
  EXPECT_FALSE(store.overflowed());
  EXPECT_EQ(store.bytes(), bytes);
  EXPECT_EQ(store.views(), 1u);
  ViewHits back;
  store.Decode(0, back);
  EXPECT_EQ(back.ids, small.ids);
  ASSERT_TRUE(store.TryAppend(small));  // the rejected row left no trace
  store.Decode(1, back);
  EXPECT_EQ(back.areas, small.areas);
}

void ExpectSameBits(const std::vector<double>& x, const std::vector<double>& y, const char* what) {
  ASSERT_EQ(x.size(), y.size()) << what;
  EXPECT_EQ(0, std::memcmp(x.data(), y.data(), x.size() * sizeof(double))) << what;
}

void ExpectSameChannel(const ChannelResult& a, const ChannelResult& b, const std::string& label) {
  SCOPED_TRACE(label);
  ExpectSameBits(a.polygonal.p, b.polygonal.p, "p(z)");
  ExpectSameBits(a.polygonal.i1, b.polygonal.i1, "I1");
  ExpectSameBits(a.polygonal.i2, b.polygonal.i2, "I2");
  ExpectSameBits(a.polygonal.i3, b.polygonal.i3, "I3");
  ExpectSameBits(a.polygonal.i1_tsallis, b.polygonal.i1_tsallis, "I1 Tsallis");
  ExpectSameBits(a.polygonal.i2_tsallis, b.polygonal.i2_tsallis, "I2 Tsallis");
  EXPECT_EQ(a.polygonal.mutual_information_bits, b.polygonal.mutual_information_bits);
  for (auto f : {&ViewpointMeasures::p, &ViewpointMeasures::vmi, &ViewpointMeasures::i2,
                 &ViewpointMeasures::i3, &ViewpointMeasures::vq1, &ViewpointMeasures::vq2,
                 &ViewpointMeasures::vq3}) {
    ExpectSameBits(a.viewpoints.*f, b.viewpoints.*f, "viewpoint measure");
  }
}

TEST(SparseStore, SumsAddedFromTheStoreByBlocksGiveAddViewsBits) {
  const Mesh mesh = test::SyntheticTerrain(40, 40, 1.0, 0.3);
  std::vector<Camera> cams;
  for (int k = 0; k < 32; ++k) {
    const double az = 0.37 * k, h = 30 + 2.0 * k;
    cams.push_back(LookAtCamera("c" + std::to_string(k), {70 * std::sin(az), 70 * std::cos(az), h},
                                {0, 0, 0}, {0, 0, 1}, 38.9, 90, 90));
  }
  RasterOptions analytic;
  analytic.area = ParseAreaSpec("analytic");
  RasterEngine engine(mesh, analytic);
  ChannelOptions base;
  base.quiet = true;
  base.threads = 2;
  ChannelOptions blocks = base, one_block = base, rerender = base, over = base, forecast = base;
  blocks.sums_block_triangles = 100;  // 31 blocks of the 3042 triangles
  const ChannelResult a = ComputeChannel(cams, mesh.NumTriangles(), engine, blocks);
  EXPECT_TRUE(a.sums_from_store);
  EXPECT_TRUE(a.second_pass_from_store);
  const ChannelResult b = ComputeChannel(cams, mesh.NumTriangles(), engine, one_block);
  EXPECT_TRUE(b.sums_from_store);
  ExpectSameChannel(a, b, "one block");
  rerender.store_budget_bytes = 0;  // sums as rows come, pass 2 by re-rendering
  const ChannelResult c = ComputeChannel(cams, mesh.NumTriangles(), engine, rerender);
  EXPECT_FALSE(c.sums_from_store);
  EXPECT_FALSE(c.second_pass_from_store);
  ExpectSameChannel(a, c, "no store");
  // A store that fills up at about the sixth view: the rows so far are added from it, then it
  // is dropped and the later rows are added as they come.
  over.store_budget_bytes = a.store_bytes / 5;
  over.sums_block_triangles = 100;
  const ChannelResult d = ComputeChannel(cams, mesh.NumTriangles(), engine, over);
  EXPECT_FALSE(d.sums_from_store);
  EXPECT_FALSE(d.second_pass_from_store);
  ExpectSameChannel(a, d, "store over its budget");
  // A store that would hold 16 views but is forecast to overflow there.
  forecast.store_budget_bytes = a.store_bytes * 7 / 10;
  forecast.sums_block_triangles = 100;
  const ChannelResult e = ComputeChannel(cams, mesh.NumTriangles(), engine, forecast);
  EXPECT_FALSE(e.sums_from_store);
  EXPECT_FALSE(e.second_pass_from_store);
  ExpectSameChannel(a, e, "store forecast to overflow");
  // Pixel counts: rows in pixel-scan order are not indexed, the sums are added as rows come.
  RasterEngine pixels(mesh, RasterOptions{});
  const ChannelResult f = ComputeChannel(cams, mesh.NumTriangles(), pixels, base);
  EXPECT_FALSE(f.sums_from_store);
  EXPECT_TRUE(f.second_pass_from_store);
  ExpectSameChannel(f, ComputeChannel(cams, mesh.NumTriangles(), pixels, rerender), "pixels");
}

}  // namespace
}  // namespace terrainfo
