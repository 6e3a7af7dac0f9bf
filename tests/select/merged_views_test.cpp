// The chapter-5 selections (src/select/merged_views.h): the incremental merged information equals
// its definition, the greedy picks the minimiser at every step, EI1's target, and the tour.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "src/select/merged_views.h"

namespace terrainfo {
namespace {

SparseChannel Random(std::mt19937_64& rng, size_t nz, size_t nv) {
  SparseChannel ch;
  ch.num_triangles = nz;
  std::uniform_real_distribution<double> u(0, 1);
  for (size_t v = 0; v < nv; ++v) {
    ViewHits h;
    for (uint32_t z = 0; z < nz; ++z) {
      if (u(rng) < 0.4) {
        h.ids.push_back(z);
        h.areas.push_back(1 + double(rng() % 9));
        h.total += h.areas.back();
      }
    }
    ch.AppendRow(h);
  }
  return ch;
}

TEST(MergedViews, GreedyMinimisesTheDefinitionAtEveryStep) {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 10; ++trial) {
    const SparseChannel ch = Random(rng, 60, 8);
    std::vector<double> imp(60);
    for (double& x : imp) x = std::uniform_real_distribution<double>(0, 1)(rng);
    for (const auto& target : {TargetDistribution(ch, {}), TargetDistribution(ch, imp)}) {
      const std::vector<MergedStep> steps = GreedyMergedInformation(ch, target, 5);
      ASSERT_EQ(steps.size(), 5u);
      std::vector<size_t> chosen;
      for (const MergedStep& s : steps) {
        double best = INFINITY;
        size_t arg = 0;
        for (size_t v = 0; v < ch.NumViews(); ++v) {
          if (std::find(chosen.begin(), chosen.end(), v) != chosen.end()) continue;
          std::vector<size_t> with = chosen;
          with.push_back(v);
          const double x = MergedInformation(ch, target, with);
          if (x < best - 1e-12) best = x, arg = v;
        }
        EXPECT_EQ(s.view, arg);
        chosen.push_back(s.view);
        EXPECT_NEAR(s.information, MergedInformation(ch, target, chosen), 1e-10);
      }
    }
  }
}

TEST(MergedViews, AllViewsMergedGiveZeroI1) {
  // The merged set of every view has p(z|v̂) = p(z): I1 = 0.
  std::mt19937_64 rng(2);
  const SparseChannel ch = Random(rng, 30, 5);
  const std::vector<MergedStep> steps = GreedyMergedInformation(ch, TargetDistribution(ch, {}), 5);
  EXPECT_NEAR(steps.back().information, 0.0, 1e-12);
}

TEST(MergedViews, TourMovesToNeighboursAndStopsAtTheThreshold) {
  std::mt19937_64 rng(4);
  const SparseChannel ch = Random(rng, 50, 6);
  const std::vector<double> target = TargetDistribution(ch, {});
  // A ring 0-1-2-3-4-5-0.
  std::vector<std::vector<size_t>> ring(6);
  for (size_t v = 0; v < 6; ++v) ring[v] = {(v + 5) % 6, (v + 1) % 6};
  const std::vector<MergedStep> tour = ExploratoryTour(ch, target, ring, 6, 0.0);
  ASSERT_FALSE(tour.empty());
  for (size_t k = 1; k < tour.size(); ++k) {
    const auto& n = ring[tour[k - 1].view];
    EXPECT_TRUE(std::find(n.begin(), n.end(), tour[k].view) != n.end());
  }
  const std::vector<MergedStep> short_tour = ExploratoryTour(ch, target, ring, 6, 0.999999);
  EXPECT_EQ(short_tour.size(), tour[1].information <= 0.999999 * tour[0].information ? 2u : 1u);
}

TEST(MergedViews, SphereNeighboursOfAnIcosahedron) {
  // The 12 icosahedron vertices: each has exactly 5 neighbours.
  const double t = (1 + std::sqrt(5.0)) / 2;
  std::vector<Vec3d> d = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                          {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                          {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (const auto& n : SphereNeighbours(d)) EXPECT_EQ(n.size(), 5u);
}

}  // namespace
}  // namespace terrainfo
