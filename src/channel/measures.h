#pragma once
// The information measures of the visibility channel (docs/method.md §3–5), computed in one
// streaming pass over the views with O(|Z|) memory, never a dense views×triangles matrix.
//
// Pass 1 (PolygonalAccumulator): every view's row a_z(v) updates six per-triangle sums,
//   S_z = Σ_v a,  L_z = Σ_v a·log a,  P_z = Σ_v a·log a_t(v),  Q_z = Σ_v a·H(Z|v),
//   R_z = Σ_v a^α·a_t(v)^(1−α),  U_z = Σ_v a^α,
// from which Finish() gives I1, I2, I3 (bits) and the Tsallis I1α, I2α (nats) of docs/method.md §4.
// Pass 2 (ViewpointEvaluator): each view's row again, with the polygonal measures known, gives
// VMI, I2(v), I3(v) and VQ1–3 (docs/method.md §5).
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "src/channel/area_code.h"
#include "src/channel/engine.h"

namespace terrainfo {

struct ViewStats {
  double total = 0;         // a_t(v)
  double entropy_bits = 0;  // H(Z|v)
  size_t hits = 0;          // triangles with a_z(v) > 0
};

struct PolygonalMeasures {
  double alpha = 0.6;  // Tsallis entropic index used
  // Per triangle; NaN where unseen (S_z = 0).
  std::vector<double> p;                       // p(z)
  std::vector<double> i1, i2, i3;              // docs/method.md §4, bits
  std::vector<double> i1_tsallis, i2_tsallis;  // docs/method.md §4 (thesis eqs. 5.15, 5.17), nats
  std::vector<uint8_t> seen;                   // 1 when S_z > 0
  std::vector<ViewStats> views;                // per view, in AddView order (a_t = 0: dropped)
  double total_area = 0;                       // A
  double entropy_views_bits = 0;               // H(V)
  double entropy_triangles_bits = 0;           // H(Z)
  double mutual_information_bits = 0;          // I(V;Z) = H(Z) − Σ_v p(v) H(Z|v)
  double tsallis_entropy_views = 0;            // H_α(V), nats
  double tsallis_mutual_information = 0;       // MI_α = Σ_z p(z) I1α(z) (eq. 5.14)
  double tsallis_mutual_entropy = 0;           // ME_α = Σ_z p(z)^α I2α(z) (eq. 5.16)
  size_t seen_triangles = 0;
  size_t used_views = 0;  // views with a_t(v) > 0
  size_t nonzeros = 0;    // Σ_v (triangles seen by v)
};

class PolygonalAccumulator {
 public:
  // alpha: Tsallis entropic index, finite, > 0 and ≠ 1 (else FieldError for the field "alpha").
  PolygonalAccumulator(size_t num_triangles, double alpha);
  // Precomputes log2 a and a^α of every entry into the row (thread-safe; optional): lets the
  // expensive part of AddView run in parallel, in the threads that render.
  void Prepare(ViewHits& hits) const;
  // Adds one view's row. Results are bitwise reproducible for a fixed order of views, and the
  // same whether or not the row was prepared.
  void AddView(const ViewHits& hits);

  // AddView in two halves, for a caller that keeps the rows (ComputeChannel's sparse store) and
  // adds them up later by blocks of triangles, so that the sums being updated stay in cache:
  // AddViewStats(hits) records the view (as AddView does) without touching the triangles' sums,
  // and AddSums(v, ...) then adds entries of view v — every view's entries of a triangle in view
  // order, each view's in its row's order. The sums are then AddView's, bit for bit. AddSums is
  // thread-safe for disjoint triangles. AddViewStats is quicker on a row through PrepareStats.
  void PrepareStats(ViewHits& hits) const;  // Σ a·log2 a of the row, in the rendering thread
  void AddViewStats(const ViewHits& hits);
  void AddSums(size_t view, const uint32_t* ids, const double* areas, size_t count,
               bool area_codes);
  // Computes the measures and releases the accumulators.
  PolygonalMeasures Finish();
  // For distributed runs (src/mpi, docs/mpi.md): the six sums of every triangle as one array of
  // 6·|Z| doubles (S, L, P, Q, R, U per triangle), to be reduced across processes, and the
  // per-view statistics in AddView order, which the caller replaces by the whole view set's (in
  // view order) before Finish().
  double* RawSums() { return sums_.empty() ? nullptr : &sums_.front().s; }
  size_t NumRawSums() const { return sums_.size() * 6; }
  std::vector<ViewStats>& MutableViews() { return views_; }

 private:
  struct Sums {
    double s, l, p, q, r, u;
  };
  static_assert(sizeof(Sums) == 6 * sizeof(double), "RawSums() views the sums as doubles");
  std::vector<Sums> sums_;
  std::vector<ViewStats> views_;
  std::vector<double> pow_table_;  // k^α for small integer areas k
  // For rows of area codes (channel/area_code.h), a = (1 + m/1024)·2^e: log2 a = e + log2(1 +
  // m/1024) (AreaCodeLog2) and a^α = 2^(αe)·(1 + m/1024)^α from two small tables, without a libm
  // call.
  const std::array<double, 1024>* code_log2_mantissa_ = &AreaCodeLog2Mantissas();  // AreaCodeLog2's
  std::vector<double> code_pow_mantissa_, code_pow_exponent_;
  // Per view (AddViewStats order), the constants of its entries' terms: log2 a_t and a_t^(1−α).
  struct ViewTerms {
    double log_at, at_pow;
  };
  std::vector<ViewTerms> terms_;
  double alpha_;
  double EntryLog2(double a, bool area_code) const;  // log2 a, as Prepare gives it
  void EntryLogPow(double a, bool area_code, double& lg, double& pw) const;
};

struct ViewpointMeasures {
  // Per view, in the order of PolygonalMeasures::views; NaN for dropped views (a_t = 0).
  std::vector<double> p;              // p(v)
  std::vector<double> vmi, i2, i3;    // docs/method.md §5, bits
  std::vector<double> vq1, vq2, vq3;  // docs/method.md §5
};

// Pass 2. Holds per-triangle log2 p(z) and the min–max ranges of I1, I2, I3 over seen triangles
// (I'1, I'2 = scaled I1, I2; I'3 = 1 − scaled I3). Evaluate() is const and thread-safe.
class ViewpointEvaluator {
 public:
  explicit ViewpointEvaluator(const PolygonalMeasures& polygonal);
  struct Row {
    double vmi, i3, vq1, vq2, vq3;
  };
  Row Evaluate(const ViewHits& hits) const;
  // Evaluate in pieces, for rows read back by blocks of triangles: Add the row's entries piece by
  // piece, in the row's order, then Finish with a_t(v) — Evaluate's bits. Add is thread-safe.
  struct Partial {
    double log_p = 0, i2 = 0, vq1 = 0, vq2 = 0, vq3 = 0;
  };
  void Add(Partial& sums, const uint32_t* ids, const double* areas, size_t count) const;
  Row Finish(const Partial& sums, double total) const;
  // Assembles the per-view table; rows[v] must be Evaluate() of view v (ignored for dropped views).
  ViewpointMeasures Assemble(const std::vector<Row>& rows) const;

 private:
  // Per triangle, everything a view's sums need, in one cache line's worth: log2 p(z), I2(z), and
  // the scaled I1, I2 and 1 − I3 divided by S_z = p(z)·a_t (so that p(v|z)·x = a_z(v)·x/S_z).
  struct Coefficients {
    double log2_p, i2, vq1, vq2, vq3;
  };
  const PolygonalMeasures& m_;
  std::vector<Coefficients> coef_;
};

}  // namespace terrainfo
