#pragma once
// The chapter-5 view selections of the thesis (§5.4.2, docs/method.md §7), on a sparse channel.
//
// A set of views v̂ acts as one merged view: p(z|v̂) = Σ_{v∈v̂} a_z(v) / Σ_{v∈v̂} a_t(v)
// (thesis eqs. 5.20–5.21). Its information against a target distribution t(z) is
//     I(v̂) = Σ_z p(z|v̂) log2( p(z|v̂) / t(z) )
// with t = p(z) for I1 (Feixas 2009) and t = p'(z) = p(z)·imp(z) / Σ p(z)·imp(z) for EI1
// (eqs. 5.22–5.23), imp = I'2 or I'3 floored at kImportanceFloor so that no seen triangle has
// t(z) = 0 (which would make every view that sees it infinitely bad).
//
// Greedy: the first view minimises I({v}), each next one minimises I(v̂ ∪ {v}); ties → lowest
// index. With M_z = Σ_{v̂} a_z, T = Σ_{v̂} a_t, F = Σ M_z log2 M_z, G = Σ M_z log2 t(z):
// I(v̂) = (F − G)/T − log2 T, and adding v changes F and G only on v's row, so a step costs
// O(nonzeros of the unselected views).
// Exploratory tour: start at the view with the lowest I({v}); then move to the unvisited
// neighbour of the current view that minimises I(visited ∪ {v}); stop when I(visited) falls to
// `stop_fraction` of the first view's value (the thesis uses 0.25 with I'2, 0.15 with I'3), after
// max_views views, or when the current view has no unvisited neighbour.
#include <cstddef>
#include <string>
#include <vector>

#include "src/channel/channel_file.h"
#include "src/core/geometry.h"

namespace terrainfo {

inline constexpr double kImportanceFloor = 1e-3;

struct MergedStep {
  size_t view = 0;
  double information = 0;  // I(v̂) of the views selected so far, bits
};

// Target distribution t(z): p(z) (importance empty) or p'(z) with imp = max(importance, floor).
// Unseen triangles get 0.
std::vector<double> TargetDistribution(const SparseChannel& channel,
                                       const std::vector<double>& importance);

// Greedy minimisation of the merged set's information, up to max_views views.
std::vector<MergedStep> GreedyMergedInformation(const SparseChannel& channel,
                                                const std::vector<double>& target,
                                                size_t max_views);

// The exploratory tour over neighbours[v] (view indices).
std::vector<MergedStep> ExploratoryTour(const SparseChannel& channel,
                                        const std::vector<double>& target,
                                        const std::vector<std::vector<size_t>>& neighbours,
                                        size_t max_views, double stop_fraction);

// Neighbours on a generated (sphere) set: among the 6 directions closest to v's (seen from the
// sphere centre), those within 1.3× the angle of the closest — on an icosphere, its mesh edges.
std::vector<std::vector<size_t>> SphereNeighbours(const std::vector<Vec3d>& directions);
// Neighbours on a flight set: the 6 nearest camera centres.
std::vector<std::vector<size_t>> NearestNeighbours(const std::vector<Vec3d>& centres, size_t k = 6);

// I(v̂) computed directly from its definition (for tests and readers).
double MergedInformation(const SparseChannel& channel, const std::vector<double>& target,
                         const std::vector<size_t>& views);

}  // namespace terrainfo
