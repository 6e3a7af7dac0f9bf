#pragma once
// Test oracle: the channel measures computed straight from their definitions (docs/method.md §3–5,
// thesis eqs. 5.4, 5.5, 5.14–5.17) on a dense matrix a[v][z]. O(|V|·|Z|), for small channels only.
#include <cmath>
#include <limits>
#include <vector>

namespace terrainfo::test {

struct DenseMeasures {
  std::vector<double> i1, i2, i3, i1_tsallis, i2_tsallis;  // per triangle (NaN unseen)
  std::vector<double> pv, vmi, i2_v, i3_v, vq1, vq2, vq3;  // per view (NaN if a_t = 0)
  double hv = 0, hz = 0, mutual_information_bits = 0;
  double tsallis_mi = 0, tsallis_me = 0;  // eqs. 5.4 and 5.5, computed without I1α, I2α
};

inline DenseMeasures ComputeDense(const std::vector<std::vector<double>>& a, double alpha) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const size_t nv = a.size(), nz = a.empty() ? 0 : a[0].size();
  std::vector<double> at(nv, 0), sz(nz, 0);
  double total = 0;
  for (size_t v = 0; v < nv; ++v)
    for (size_t z = 0; z < nz; ++z) at[v] += a[v][z], sz[z] += a[v][z], total += a[v][z];
  DenseMeasures d;
  std::vector<double> pv(nv), pz(nz);
  for (size_t v = 0; v < nv; ++v) pv[v] = at[v] / total;
  for (size_t z = 0; z < nz; ++z) pz[z] = sz[z] / total;
  for (double p : pv)
    if (p > 0) d.hv -= p * std::log2(p);
  for (double p : pz)
    if (p > 0) d.hz -= p * std::log2(p);
  // H(Z|v) and I(V;Z) = Σ p(v,z) log p(v,z)/(p(v)p(z)).
  std::vector<double> hzv(nv, 0);
  for (size_t v = 0; v < nv; ++v)
    for (size_t z = 0; z < nz; ++z)
      if (a[v][z] > 0) {
        const double pzv = a[v][z] / at[v];
        hzv[v] -= pzv * std::log2(pzv);
        const double pvz = a[v][z] / total;
        d.mutual_information_bits += pvz * std::log2(pvz / (pv[v] * pz[z]));
      }
  // Per triangle, from the definitions.
  d.i1.assign(nz, nan), d.i2.assign(nz, nan), d.i3.assign(nz, nan);
  d.i1_tsallis.assign(nz, nan), d.i2_tsallis.assign(nz, nan);
  double hv_alpha = 0, sum_pz_alpha = 0;
  for (double p : pv)
    if (p > 0) hv_alpha += std::pow(p, alpha);
  hv_alpha = (1 - hv_alpha) / (alpha - 1);
  for (double p : pz)
    if (p > 0) sum_pz_alpha += std::pow(p, alpha);
  for (size_t z = 0; z < nz; ++z) {
    if (sz[z] <= 0) continue;
    double i1 = 0, hvz = 0, i3 = 0, t1 = 0, t2 = 0;
    for (size_t v = 0; v < nv; ++v) {
      if (a[v][z] <= 0) continue;
      const double pvz = a[v][z] / sz[z];
      i1 += pvz * std::log2(pvz / pv[v]);
      hvz -= pvz * std::log2(pvz);
      i3 += pvz * (d.hz - hzv[v]);
      t1 += std::pow(pvz, alpha) / std::pow(pv[v], alpha - 1);
      t2 += (pvz - std::pow(pvz, alpha)) / (alpha - 1);
    }
    d.i1[z] = i1, d.i2[z] = d.hv - hvz, d.i3[z] = i3;
    d.i1_tsallis[z] = (1 - t1) / (1 - alpha);        // eq. 5.15
    d.i2_tsallis[z] = hv_alpha / sum_pz_alpha - t2;  // eq. 5.17
  }
  // Eq. 5.4 and eq. 5.5 directly.
  double s54 = 0, cond = 0;
  for (size_t v = 0; v < nv; ++v)
    for (size_t z = 0; z < nz; ++z)
      if (a[v][z] > 0) {
        const double pvz = a[v][z] / total;
        s54 += std::pow(pvz, alpha) / (std::pow(pv[v], alpha - 1) * std::pow(pz[z], alpha - 1));
      }
  d.tsallis_mi = (1 - s54) / (1 - alpha);
  for (size_t z = 0; z < nz; ++z) {
    if (sz[z] <= 0) continue;
    double hz_alpha = 0;
    for (size_t v = 0; v < nv; ++v)
      if (a[v][z] > 0) {
        const double p = a[v][z] / sz[z];
        hz_alpha += (p - std::pow(p, alpha)) / (alpha - 1);
      }
    cond += std::pow(pz[z], alpha) * hz_alpha;
  }
  d.tsallis_me = hv_alpha - cond;
  // Viewpoint measures.
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (size_t z = 0; z < nz; ++z) {
    if (sz[z] <= 0) continue;
    const double f[3] = {d.i1[z], d.i2[z], d.i3[z]};
    for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], f[k]), hi[k] = std::max(hi[k], f[k]);
  }
  auto scaled = [&](int k, double x) {
    return hi[k] > lo[k] ? (x - lo[k]) / (hi[k] - lo[k]) : 0.0;
  };
  for (auto* f : {&d.pv, &d.vmi, &d.i2_v, &d.i3_v, &d.vq1, &d.vq2, &d.vq3}) f->assign(nv, nan);
  for (size_t v = 0; v < nv; ++v) {
    if (at[v] <= 0) continue;
    double vmi = 0, i3 = 0, q1 = 0, q2 = 0, q3 = 0;
    for (size_t z = 0; z < nz; ++z) {
      if (a[v][z] <= 0) continue;
      const double pzv = a[v][z] / at[v], pvz = a[v][z] / sz[z];
      vmi += pzv * std::log2(pzv / pz[z]);
      i3 += pzv * d.i2[z];
      q1 += pvz * scaled(0, d.i1[z]);
      q2 += pvz * scaled(1, d.i2[z]);
      q3 += pvz * (1 - scaled(2, d.i3[z]));
    }
    d.pv[v] = pv[v], d.vmi[v] = vmi, d.i2_v[v] = d.hz - hzv[v], d.i3_v[v] = i3;
    d.vq1[v] = q1, d.vq2[v] = q2, d.vq3[v] = q3;
  }
  return d;
}

}  // namespace terrainfo::test
