#include "src/mpi/best_views_mpi.h"

#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>

#include "src/core/error.h"
#include "src/mpi/session.h"

namespace terrainfo::mpi {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kTieRelative = 1e-12;  // as SelectBestViews (best_views.cpp)
constexpr int kTagIds = 201, kTagAreas = 202;
constexpr size_t kChunk = size_t{1} << 26;  // elements per broadcast message

// p(v|z) I'k(z) of one channel entry: the expression of best_views.cpp, so the bits agree.
inline double Weight(double area, double sum, double importance) { return area / sum * importance; }

bool Covers(const CoverageCriterion& c, double area, double max_area) {
  return c.quality ? area / max_area > c.tau : area > 0;
}

void BcastIds(std::vector<uint32_t>& ids, int root) {
  for (size_t off = 0; off < ids.size(); off += kChunk) {
    MPI_Bcast(ids.data() + off, static_cast<int>(std::min(kChunk, ids.size() - off)), MPI_UINT32_T,
              root, MPI_COMM_WORLD);
  }
}

}  // namespace

DistributedChannel ReadDistributedChannel(const std::string& path) {
  const int rank = Rank(), size = Size();
  DistributedChannel dc;
  std::unique_ptr<TriangleStatsBuilder> builder;  // sized from the header, at the first row
  dc.file = ReadChannelFileRows(
      path,
      [&](size_t v) {
        if (static_cast<int>(v % static_cast<size_t>(size)) != rank) return false;
        dc.views.push_back(v);
        return true;
      },
      [&](const ChannelFileHeader& header, size_t, const ViewHits& row) {
        if (!builder) builder = std::make_unique<TriangleStatsBuilder>(header.num_triangles);
        builder->AddRow(row);
        dc.nonzeros += row.size();
      });
  if (!builder) builder = std::make_unique<TriangleStatsBuilder>(dc.file.header.num_triangles);
  dc.num_views = dc.file.header.num_views;
  dc.stats = builder->Finish();
  return dc;
}

BestViewsResult SelectBestViewsDistributed(const DistributedChannel& dc,
                                           const ChannelTriangleStats& s,
                                           const std::vector<double>& importance,
                                           const BestViewsOptions& options) {
  options.Check();
  const int rank = Rank(), size = Size();
  const auto ranks = static_cast<size_t>(size);
  const SparseChannel& ch = dc.file.channel;
  const size_t nl = ch.NumViews(), nz = ch.num_triangles;
  if (dc.num_views > static_cast<size_t>(std::numeric_limits<int>::max())) {
    throw InputError("bestviews across MPI ranks: more than 2^31 views");
  }
  BestViewsResult r;
  r.covered.assign(nz, 0);

  // The transpose of this rank's rows, and each local view's score over the uncovered triangles
  // (summed in stored order, as BuildTranspose does) and its count of them.
  std::vector<uint64_t> begin(nz + 1, 0);
  for (uint32_t z : ch.ids) ++begin[z + 1];
  for (size_t z = 0; z < nz; ++z) begin[z + 1] += begin[z];
  std::vector<uint64_t> fill(begin.begin(), begin.end() - 1);
  std::vector<uint32_t> t_view(ch.NumNonzeros());
  std::vector<double> t_weight(ch.NumNonzeros());
  std::vector<double> score(nl, 0.0);
  std::vector<uint64_t> uncovered(nl, 0);
  for (size_t l = 0; l < nl; ++l) {
    double sum = 0;
    for (uint64_t k = ch.row_begin[l]; k < ch.row_begin[l + 1]; ++k) {
      const uint32_t z = ch.ids[k];
      const double w = Weight(ch.areas[k], s.sum[z], importance[z]);
      const uint64_t slot = fill[z]++;
      t_view[slot] = static_cast<uint32_t>(l);
      t_weight[slot] = w;
      sum += w;
    }
    score[l] = sum;
    uncovered[l] = ch.RowSize(l);
  }
  std::vector<uint8_t> selectable(nl, 1);
  for (size_t z = 0; z < nz; ++z) {
    if (s.seen[z]) r.total_importance += importance[z];
  }

  r.initial_coverage = CoverageOf(s, r.covered);
  double coverage = r.initial_coverage, cumulative = 0;
  r.stop_reason = "no view sees an uncovered triangle";
  std::vector<uint32_t> newly;
  for (;;) {
    // Every rank holds the same steps and coverage: the same decision everywhere.
    if (r.steps.size() >= options.max_views) {
      r.stop_reason = "n";
      break;
    }
    if (coverage >= options.coverage_target) {
      r.stop_reason = "coverage";
      break;
    }
    // The best score of all ranks (max-loc: the view holding it comes along)...
    struct {
      double score;
      int view;
    } local{-std::numeric_limits<double>::infinity(), std::numeric_limits<int>::max()}, best{};
    for (size_t l = 0; l < nl; ++l) {
      if (selectable[l] && uncovered[l] > 0 && score[l] > local.score) {
        local = {score[l], static_cast<int>(dc.views[l])};
      }
    }
    MPI_Allreduce(&local, &best, 1, MPI_DOUBLE_INT, MPI_MAXLOC, MPI_COMM_WORLD);
    if (!std::isfinite(best.score)) break;
    // ...then the lowest view index within the tie band of it (PickView's rule).
    const double floor = best.score - kTieRelative * std::max(std::abs(best.score), 1e-300);
    long long mine = std::numeric_limits<long long>::max(), pick = 0;
    for (size_t l = 0; l < nl; ++l) {
      if (selectable[l] && uncovered[l] > 0 && score[l] >= floor) {
        mine = static_cast<long long>(dc.views[l]);
        break;
      }
    }
    MPI_Allreduce(&mine, &pick, 1, MPI_LONG_LONG, MPI_MIN, MPI_COMM_WORLD);
    const auto v = static_cast<size_t>(pick);
    const int owner = static_cast<int>(v % ranks);
    BestViewsStep step;
    step.view = v;
    double header[2] = {0, 0};  // gain, number of triangles covered
    newly.clear();
    if (owner == rank) {
      const size_t l = v / ranks;
      selectable[l] = 0;
      for (uint64_t k = ch.row_begin[l]; k < ch.row_begin[l + 1]; ++k) {
        const uint32_t z = ch.ids[k];
        if (!r.covered[z])
          header[0] += Weight(ch.areas[k], s.sum[z], importance[z]);  // stored order
      }
      for (uint64_t k = ch.row_begin[l]; k < ch.row_begin[l + 1]; ++k) {
        const uint32_t z = ch.ids[k];
        if (r.covered[z] || !Covers(options.criterion, ch.areas[k], s.max[z])) continue;
        r.covered[z] = 1;  // marked at once, as SelectBestViews does, so a repeated id counts once
        newly.push_back(z);
      }
      header[1] = static_cast<double>(newly.size());
    }
    // The winner broadcasts the triangles it covers, in its row's order.
    MPI_Bcast(header, 2, MPI_DOUBLE, owner, MPI_COMM_WORLD);
    newly.resize(static_cast<size_t>(header[1]));
    BcastIds(newly, owner);
    for (uint32_t z : newly) {
      r.covered[z] = 1;
      for (uint64_t j = begin[z]; j < begin[z + 1]; ++j) {
        score[t_view[j]] -= t_weight[j];
        --uncovered[t_view[j]];
      }
    }
    step.gain = header[0];
    step.newly_covered = newly.size();
    cumulative += step.gain;
    coverage = CoverageOf(s, r.covered);  // summed afresh in triangle order
    step.cumulative_gain = cumulative;
    step.coverage = coverage;
    r.steps.push_back(step);
  }

  // Per triangle, the selected view with the highest quality (first selected on ties): rank 0
  // receives the selected rows, in step order, and runs SelectBestViews's loop on them.
  std::vector<uint32_t> ids;
  std::vector<double> areas;
  if (rank == 0) {
    r.best_view.assign(nz, -1);
    r.best_quality.assign(nz, kNaN);
  }
  for (const BestViewsStep& step : r.steps) {
    const int owner = static_cast<int>(step.view % ranks);
    const size_t l = step.view / ranks;
    if (rank == owner) {
      ids.assign(ch.ids.begin() + static_cast<std::ptrdiff_t>(ch.row_begin[l]),
                 ch.ids.begin() + static_cast<std::ptrdiff_t>(ch.row_begin[l + 1]));
      areas.assign(ch.areas.begin() + static_cast<std::ptrdiff_t>(ch.row_begin[l]),
                   ch.areas.begin() + static_cast<std::ptrdiff_t>(ch.row_begin[l + 1]));
      if (rank != 0) {
        MPI_Send(ids.data(), static_cast<int>(ids.size()), MPI_UINT32_T, 0, kTagIds,
                 MPI_COMM_WORLD);
        MPI_Send(areas.data(), static_cast<int>(areas.size()), MPI_DOUBLE, 0, kTagAreas,
                 MPI_COMM_WORLD);
      }
    } else if (rank == 0) {
      MPI_Status status;
      MPI_Probe(owner, kTagIds, MPI_COMM_WORLD, &status);
      int count = 0;
      MPI_Get_count(&status, MPI_UINT32_T, &count);
      ids.resize(static_cast<size_t>(count));
      areas.resize(static_cast<size_t>(count));
      MPI_Recv(ids.data(), count, MPI_UINT32_T, owner, kTagIds, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      MPI_Recv(areas.data(), count, MPI_DOUBLE, owner, kTagAreas, MPI_COMM_WORLD,
               MPI_STATUS_IGNORE);
    }
    if (rank != 0) continue;
    for (size_t k = 0; k < ids.size(); ++k) {
      const uint32_t z = ids[k];
      const double q = areas[k] / s.max[z];
      if (r.best_view[z] < 0 || q > r.best_quality[z]) {
        r.best_view[z] = static_cast<int64_t>(step.view);
        r.best_quality[z] = q;
      }
    }
  }
  return r;
}

}  // namespace terrainfo::mpi
