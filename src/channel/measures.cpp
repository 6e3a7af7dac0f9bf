#include "src/channel/measures.h"

#include <algorithm>
#include <bit>
#include <array>
#include <cmath>
#include <limits>
#include <string>

#include "src/channel/area_code.h"
#include "src/core/error.h"
#include "src/core/text.h"

namespace terrainfo {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kTable = 4096;

// log2 of the small integer pixel counts that dominate pixel mode, computed once.
const std::array<double, kTable>& Log2Table() {
  static const std::array<double, kTable> table = [] {
    std::array<double, kTable> t{};
    t[0] = -INFINITY;
    for (int k = 1; k < kTable; ++k) t[k] = std::log2(static_cast<double>(k));
    return t;
  }();
  return table;
}

inline bool SmallInteger(double a) { return a < kTable && a == std::floor(a); }

inline double Log2Area(double a) {
  return SmallInteger(a) ? Log2Table()[static_cast<int>(a)] : std::log2(a);
}

double Log2(double x) { return std::log2(x); }

}  // namespace

PolygonalAccumulator::PolygonalAccumulator(size_t num_triangles, double alpha)
    : sums_(num_triangles, Sums{0, 0, 0, 0, 0, 0}), pow_table_(kTable, 0.0), alpha_(alpha) {
  if (!std::isfinite(alpha) || alpha <= 0 || alpha == 1) {
    throw FieldError("alpha", FormatDouble(alpha),
                     "expected a Tsallis entropic index > 0 and different from 1");
  }
  for (int k = 1; k < kTable; ++k) pow_table_[k] = std::pow(static_cast<double>(k), alpha);
  code_pow_mantissa_.resize(1024);
  for (int m = 0; m < 1024; ++m) code_pow_mantissa_[m] = std::pow(1.0 + m / 1024.0, alpha);
  for (int e = kAreaCodeMinExponent; e <= kAreaCodeMaxExponent; ++e) {
    code_pow_exponent_.push_back(std::pow(std::ldexp(1.0, e), alpha));  // exact base: accurate
  }
}

inline double PolygonalAccumulator::EntryLog2(double a, bool area_code) const {
  return area_code ? AreaCodeLog2(a, *code_log2_mantissa_)
                   : Log2Area(a);  // codes: positive, normal
}

inline void PolygonalAccumulator::EntryLogPow(double a, bool area_code, double& lg,
                                              double& pw) const {
  lg = EntryLog2(a, area_code);
  if (area_code) {
    const uint64_t bits = std::bit_cast<uint64_t>(a);
    pw = code_pow_exponent_[(static_cast<int>(bits >> 52) - 1023) - kAreaCodeMinExponent] *
         code_pow_mantissa_[(bits >> 42) & 0x3FF];
    return;
  }
  pw = SmallInteger(a) ? pow_table_[static_cast<int>(a)] : std::exp2(alpha_ * lg);
}

void PolygonalAccumulator::Prepare(ViewHits& hits) const {
  const size_t n = hits.areas.size();
  hits.log2_areas.resize(n);
  hits.pow_areas.resize(n);
  hits.has_area_log2_sum = false;
  const bool codes = hits.area_codes;
  for (size_t k = 0; k < n; ++k)
    EntryLogPow(hits.areas[k], codes, hits.log2_areas[k], hits.pow_areas[k]);
}

void PolygonalAccumulator::PrepareStats(ViewHits& hits) const {
  hits.log2_areas.clear();
  hits.pow_areas.clear();
  if (hits.has_area_log2_sum) return;  // summed by the engine (Rasterizer::MeasureAnalytic)
  // The sum of AddView, term for term and in the same order.
  double sum_alog = 0;
  const bool codes = hits.area_codes;
  for (const double a : hits.areas) sum_alog += a * EntryLog2(a, codes);
  hits.area_log2_sum = sum_alog;
  hits.has_area_log2_sum = true;
}

void PolygonalAccumulator::AddViewStats(const ViewHits& hits) {
  ViewStats stats;
  stats.total = hits.total;
  stats.hits = hits.size();
  ViewTerms terms{0, 0};
  if (hits.total > 0) {
    double sum_alog = 0;
    if (hits.has_area_log2_sum) {
      sum_alog = hits.area_log2_sum;
    } else if (hits.log2_areas.size() == hits.size()) {
      for (size_t k = 0; k < hits.size(); ++k) sum_alog += hits.areas[k] * hits.log2_areas[k];
    } else {
      for (const double a : hits.areas) sum_alog += a * EntryLog2(a, hits.area_codes);
    }
    // H(Z|v) = log a_t − (Σ a log a)/a_t, known as soon as the view is rendered.
    terms.log_at = Log2(hits.total);
    stats.entropy_bits = terms.log_at - sum_alog / hits.total;
    terms.at_pow = std::pow(hits.total, 1.0 - alpha_);
  }
  views_.push_back(stats);
  terms_.push_back(terms);
}

namespace {

// One entry's terms: the single definition of what AddView and AddSums add.
struct EntryTerms {
  double log_at, entropy_bits, at_pow;
};
template <class Sums>
inline void AddEntry(Sums& s, double a, double lg, double pw, const EntryTerms& t) {
  s.s += a;
  s.l += a * lg;
  s.p += a * t.log_at;
  s.q += a * t.entropy_bits;
  s.r += pw * t.at_pow;
  s.u += pw;
}

}  // namespace

void PolygonalAccumulator::AddSums(size_t view, const uint32_t* ids, const double* areas,
                                   size_t count, bool area_codes) {
  const ViewStats& v = views_.at(view);
  if (v.total <= 0) return;
  const EntryTerms t{terms_[view].log_at, v.entropy_bits, terms_[view].at_pow};
  double lg, pw;
  for (size_t k = 0; k < count; ++k) {
    EntryLogPow(areas[k], area_codes, lg, pw);
    AddEntry(sums_[ids[k]], areas[k], lg, pw, t);
  }
}

void PolygonalAccumulator::AddView(const ViewHits& hits) {
  AddViewStats(hits);
  const size_t view = views_.size() - 1;
  if (hits.total <= 0) return;
  if (hits.log2_areas.size() != hits.size() || hits.pow_areas.size() != hits.size()) {
    AddSums(view, hits.ids.data(), hits.areas.data(), hits.size(), hits.area_codes);
    return;
  }
  const EntryTerms t{terms_[view].log_at, views_[view].entropy_bits, terms_[view].at_pow};
  for (size_t k = 0; k < hits.size(); ++k) {
    AddEntry(sums_[hits.ids[k]], hits.areas[k], hits.log2_areas[k], hits.pow_areas[k], t);
  }
}

PolygonalMeasures PolygonalAccumulator::Finish() {
  PolygonalMeasures m;
  m.alpha = alpha_;
  m.views = std::move(views_);
  const double alpha = alpha_;
  double total = 0, sum_p_hzv = 0;
  for (const ViewStats& v : m.views) total += v.total;
  m.total_area = total;
  double hv = 0, sum_pv_alpha = 0;
  for (const ViewStats& v : m.views) {
    if (v.total <= 0) continue;
    const double pv = v.total / total;
    hv -= pv * Log2(pv);
    sum_p_hzv += pv * v.entropy_bits;
    sum_pv_alpha += std::pow(pv, alpha);
    ++m.used_views;
    m.nonzeros += v.hits;
  }
  m.entropy_views_bits = hv;
  m.tsallis_entropy_views = (1.0 - sum_pv_alpha) / (alpha - 1.0);

  const size_t n = sums_.size();
  m.p.assign(n, kNaN);
  m.seen.assign(n, 0);
  double hz = 0, sum_pz_alpha = 0;
  for (size_t z = 0; z < n; ++z) {
    if (sums_[z].s <= 0) continue;
    const double pz = sums_[z].s / total;
    m.p[z] = pz;
    m.seen[z] = 1;
    ++m.seen_triangles;
    hz -= pz * Log2(pz);
    sum_pz_alpha += std::pow(pz, alpha);
  }
  m.entropy_triangles_bits = hz;
  m.mutual_information_bits = hz - sum_p_hzv;

  m.i1.assign(n, kNaN);
  m.i2.assign(n, kNaN);
  m.i3.assign(n, kNaN);
  m.i1_tsallis.assign(n, kNaN);
  m.i2_tsallis.assign(n, kNaN);
  const double log_a = Log2(total);
  const double a_pow = std::pow(total, alpha - 1.0);
  const double i2a_base = m.tsallis_entropy_views / sum_pz_alpha;
  for (size_t z = 0; z < n; ++z) {
    const Sums& s = sums_[z];
    if (s.s <= 0) continue;
    const double log_s = Log2(s.s);
    const double s_pow = std::pow(s.s, -alpha);
    m.i1[z] = (s.l - s.p) / s.s - log_s + log_a;
    m.i2[z] = hv - log_s + s.l / s.s;
    m.i3[z] = hz - s.q / s.s;
    m.i1_tsallis[z] = (1.0 - s_pow * a_pow * s.r) / (1.0 - alpha);
    m.i2_tsallis[z] = i2a_base - (1.0 - s_pow * s.u) / (alpha - 1.0);
    m.tsallis_mutual_information += m.p[z] * m.i1_tsallis[z];
    m.tsallis_mutual_entropy += std::pow(m.p[z], alpha) * m.i2_tsallis[z];
  }
  sums_.clear();
  sums_.shrink_to_fit();
  terms_.clear();
  return m;
}

ViewpointEvaluator::ViewpointEvaluator(const PolygonalMeasures& m) : m_(m) {
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  const std::vector<double>* fields[3] = {&m.i1, &m.i2, &m.i3};
  for (size_t z = 0; z < m.p.size(); ++z) {
    if (!m.seen[z]) continue;
    for (int k = 0; k < 3; ++k) {
      const double x = (*fields[k])[z];
      if (!std::isfinite(x)) continue;  // information kept from another run may lack triangles
      lo[k] = std::min(lo[k], x);
      hi[k] = std::max(hi[k], x);
    }
  }
  double lo_k[3], inv_range[3];
  for (int k = 0; k < 3; ++k) {
    lo_k[k] = std::isfinite(lo[k]) ? lo[k] : 0.0;
    // A constant field scales to 0 (docs/method.md §6).
    inv_range[k] = hi[k] > lo[k] ? 1.0 / (hi[k] - lo[k]) : 0.0;
  }
  coef_.assign(m.p.size(), Coefficients{kNaN, kNaN, kNaN, kNaN, kNaN});
  for (size_t z = 0; z < m.p.size(); ++z) {
    if (!m.seen[z]) continue;
    const double inv_s = 1.0 / (m.p[z] * m.total_area);
    // A triangle without a finite value (kept information of a run that did not see it)
    // contributes nothing to the sums that use that value.
    const auto finite = [](double x) { return std::isfinite(x) ? x : 0.0; };
    coef_[z] = {Log2(m.p[z]), finite(m.i2[z]), finite(inv_s * ((m.i1[z] - lo_k[0]) * inv_range[0])),
                finite(inv_s * ((m.i2[z] - lo_k[1]) * inv_range[1])),
                finite(inv_s * (1.0 - (m.i3[z] - lo_k[2]) * inv_range[2]))};
  }
}

void ViewpointEvaluator::Add(Partial& sums, const uint32_t* ids, const double* areas,
                             size_t count) const {
  // Σ p(z|v)·x = (Σ a·x)/a_t(v) and Σ p(v|z)·x = Σ a·(x/S_z): no division per entry.
  for (size_t k = 0; k < count; ++k) {
    const Coefficients& c = coef_[ids[k]];
    const double a = areas[k];
    sums.log_p += a * c.log2_p;
    sums.i2 += a * c.i2;
    sums.vq1 += a * c.vq1;
    sums.vq2 += a * c.vq2;
    sums.vq3 += a * c.vq3;
  }
}

ViewpointEvaluator::Row ViewpointEvaluator::Finish(const Partial& sums, double total) const {
  Row row{0, 0, 0, 0, 0};
  if (total <= 0) return row;
  row.vmi = -sums.log_p / total;  // −Σ p(z|v) log p(z); Assemble subtracts H(Z|v)
  row.i3 = sums.i2 / total;
  row.vq1 = sums.vq1;
  row.vq2 = sums.vq2;
  row.vq3 = sums.vq3;
  return row;
}

ViewpointEvaluator::Row ViewpointEvaluator::Evaluate(const ViewHits& hits) const {
  if (hits.total <= 0) return Row{0, 0, 0, 0, 0};
  Partial sums;
  Add(sums, hits.ids.data(), hits.areas.data(), hits.size());
  return Finish(sums, hits.total);
}

ViewpointMeasures ViewpointEvaluator::Assemble(const std::vector<Row>& rows) const {
  ViewpointMeasures out;
  const size_t nv = m_.views.size();
  for (auto* f : {&out.p, &out.vmi, &out.i2, &out.i3, &out.vq1, &out.vq2, &out.vq3}) {
    f->assign(nv, kNaN);
  }
  for (size_t v = 0; v < nv; ++v) {
    const ViewStats& s = m_.views[v];
    if (s.total <= 0) continue;
    out.p[v] = s.total / m_.total_area;
    out.i2[v] = m_.entropy_triangles_bits - s.entropy_bits;
    out.vmi[v] = rows[v].vmi - s.entropy_bits;  // VMI = −H(Z|v) − Σ_z p(z|v) log p(z)
    out.i3[v] = rows[v].i3;
    out.vq1[v] = rows[v].vq1;
    out.vq2[v] = rows[v].vq2;
    out.vq3[v] = rows[v].vq3;
  }
  return out;
}

}  // namespace terrainfo
