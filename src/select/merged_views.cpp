#include "src/select/merged_views.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace terrainfo {

namespace {

double XLog2X(double x) { return x > 0 ? x * std::log2(x) : 0.0; }

// The running sums of a merged view set; Candidate() evaluates adding one view.
class MergedSet {
 public:
  MergedSet(const SparseChannel& ch, const std::vector<double>& target)
      : ch_(ch), log2_target_(target.size()), m_(ch.num_triangles, 0.0) {
    for (size_t z = 0; z < target.size(); ++z) {
      log2_target_[z] = target[z] > 0 ? std::log2(target[z]) : -INFINITY;
    }
  }
  // I(v̂ ∪ {v}); +inf when v adds nothing or hits a zero-target triangle.
  double Candidate(size_t v) const {
    double f = f_, g = g_;
    for (uint64_t k = ch_.row_begin[v]; k < ch_.row_begin[v + 1]; ++k) {
      const uint32_t z = ch_.ids[k];
      const double a = ch_.areas[k];
      f += XLog2X(m_[z] + a) - XLog2X(m_[z]);
      g += a * log2_target_[z];
    }
    const double t = t_ + ch_.totals[v];
    if (!(t > 0)) return INFINITY;
    const double value = (f - g) / t - std::log2(t);
    return std::isnan(value) ? INFINITY : value;
  }
  void Add(size_t v) {
    for (uint64_t k = ch_.row_begin[v]; k < ch_.row_begin[v + 1]; ++k) {
      const uint32_t z = ch_.ids[k];
      const double a = ch_.areas[k];
      f_ += XLog2X(m_[z] + a) - XLog2X(m_[z]);
      g_ += a * log2_target_[z];
      m_[z] += a;
    }
    t_ += ch_.totals[v];
  }

 private:
  const SparseChannel& ch_;
  std::vector<double> log2_target_, m_;
  double f_ = 0, g_ = 0, t_ = 0;
};

// Lowest-index minimiser of Candidate over `options` (finite values only); -1 when none.
int64_t Best(const MergedSet& set, const std::vector<size_t>& options, double* value) {
  int64_t best = -1;
  double best_value = INFINITY;
  for (size_t v : options) {
    const double x = set.Candidate(v);
    if (x < best_value || (x == best_value && best >= 0 && v < static_cast<size_t>(best))) {
      best = static_cast<int64_t>(v);
      best_value = x;
    }
  }
  *value = best_value;
  return std::isfinite(best_value) ? best : -1;
}

}  // namespace

std::vector<double> TargetDistribution(const SparseChannel& ch,
                                       const std::vector<double>& importance) {
  std::vector<double> t(ch.num_triangles, 0.0);
  for (size_t k = 0; k < ch.NumNonzeros(); ++k) t[ch.ids[k]] += ch.areas[k];
  if (!importance.empty()) {
    for (size_t z = 0; z < t.size(); ++z) {
      if (t[z] > 0) t[z] *= std::max(importance[z], kImportanceFloor);
    }
  }
  const double sum = std::accumulate(t.begin(), t.end(), 0.0);
  if (sum > 0) {
    for (double& x : t) x /= sum;
  }
  return t;
}

std::vector<MergedStep> GreedyMergedInformation(const SparseChannel& ch,
                                                const std::vector<double>& target,
                                                size_t max_views) {
  MergedSet set(ch, target);
  std::vector<size_t> left;
  for (size_t v = 0; v < ch.NumViews(); ++v) {
    if (ch.totals[v] > 0) left.push_back(v);
  }
  std::vector<MergedStep> steps;
  while (steps.size() < max_views && !left.empty()) {
    double value;
    const int64_t pick = Best(set, left, &value);
    if (pick < 0) break;
    set.Add(static_cast<size_t>(pick));
    steps.push_back({static_cast<size_t>(pick), value});
    left.erase(std::find(left.begin(), left.end(), static_cast<size_t>(pick)));
  }
  return steps;
}

std::vector<MergedStep> ExploratoryTour(const SparseChannel& ch, const std::vector<double>& target,
                                        const std::vector<std::vector<size_t>>& neighbours,
                                        size_t max_views, double stop_fraction) {
  MergedSet set(ch, target);
  std::vector<size_t> all;
  for (size_t v = 0; v < ch.NumViews(); ++v) {
    if (ch.totals[v] > 0) all.push_back(v);
  }
  std::vector<MergedStep> steps;
  std::vector<uint8_t> visited(ch.NumViews(), 0);
  double value;
  int64_t pick = Best(set, all, &value);
  if (pick < 0) return steps;
  const double stop = stop_fraction * value;
  for (;;) {
    const size_t v = static_cast<size_t>(pick);
    set.Add(v);
    visited[v] = 1;
    steps.push_back({v, value});
    if (value <= stop || steps.size() >= max_views) break;
    std::vector<size_t> next;
    for (size_t u : neighbours[v]) {
      if (!visited[u] && ch.totals[u] > 0) next.push_back(u);
    }
    pick = Best(set, next, &value);
    if (pick < 0) break;
  }
  return steps;
}

std::vector<std::vector<size_t>> SphereNeighbours(const std::vector<Vec3d>& d) {
  std::vector<std::vector<size_t>> out(d.size());
  for (size_t v = 0; v < d.size(); ++v) {
    std::vector<std::pair<double, size_t>> by_angle;
    for (size_t u = 0; u < d.size(); ++u) {
      if (u == v) continue;
      const double c = std::clamp(d[v].Dot(d[u]) / (d[v].Norm() * d[u].Norm()), -1.0, 1.0);
      by_angle.push_back({std::acos(c), u});
    }
    const size_t k = std::min<size_t>(6, by_angle.size());
    std::partial_sort(by_angle.begin(), by_angle.begin() + static_cast<std::ptrdiff_t>(k),
                      by_angle.end());
    for (size_t i = 0; i < k; ++i) {
      if (by_angle[i].first <= 1.3 * by_angle[0].first) out[v].push_back(by_angle[i].second);
    }
    std::sort(out[v].begin(), out[v].end());
  }
  return out;
}

std::vector<std::vector<size_t>> NearestNeighbours(const std::vector<Vec3d>& c, size_t k) {
  std::vector<std::vector<size_t>> out(c.size());
  for (size_t v = 0; v < c.size(); ++v) {
    std::vector<std::pair<double, size_t>> by_distance;
    for (size_t u = 0; u < c.size(); ++u) {
      if (u != v) by_distance.push_back({(c[u] - c[v]).Norm(), u});
    }
    const size_t n = std::min(k, by_distance.size());
    std::partial_sort(by_distance.begin(), by_distance.begin() + static_cast<std::ptrdiff_t>(n),
                      by_distance.end());
    for (size_t i = 0; i < n; ++i) out[v].push_back(by_distance[i].second);
    std::sort(out[v].begin(), out[v].end());
  }
  return out;
}

double MergedInformation(const SparseChannel& ch, const std::vector<double>& target,
                         const std::vector<size_t>& views) {
  std::vector<double> m(ch.num_triangles, 0.0);
  double t = 0;
  for (size_t v : views) {
    for (uint64_t k = ch.row_begin[v]; k < ch.row_begin[v + 1]; ++k) m[ch.ids[k]] += ch.areas[k];
    t += ch.totals[v];
  }
  double sum = 0;
  for (size_t z = 0; z < m.size(); ++z) {
    if (m[z] <= 0) continue;
    const double p = m[z] / t;
    sum += p * std::log2(p / target[z]);
  }
  return sum;
}

}  // namespace terrainfo
