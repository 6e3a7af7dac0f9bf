// The AVX-512 kernels of the analytic areas (analytic_avx512.h), and whether this build and CPU
// have them (rasterizer.h). The only file compiled with -ffp-contract=off (src/channel/
// CMakeLists.txt): the kernels must round as the scalar code in analytic_areas.cpp does.
#include "src/channel/analytic_avx512.h"

#if TERRAINFO_X86_VECTOR
#include <immintrin.h>
#endif

#include <cstdint>

#include "src/channel/raster_internal.h"
#include "src/channel/rasterizer.h"

namespace terrainfo {

namespace raster {

#if TERRAINFO_X86_VECTOR
// (GCC 12 warns about the intrinsics' own deliberately undefined operands once inlined.)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
namespace {

// w0·v0 + w1·v1 + w2·v2, in SampleFraction's order.
__attribute__((target("avx512f,avx512vl"), always_inline)) inline __m512d Mix(
    __m512d w0, __m512d w1, __m512d w2, const __m512d (&v)[3]) {
  return _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(w0, v[0]), _mm512_mul_pd(w1, v[1])),
                       _mm512_mul_pd(w2, v[2]));
}

}  // namespace

// SampleFraction of eight triangles at a time with AVX-512: the same operations in the same order
// on each lane (this file is compiled without contraction into fused multiply-adds), so the same
// bits.
__attribute__((target("avx512f,avx512vl"))) void SampleFractionsAvx512(SampleBatch& b,
                                                                       const ItemBuffer& buf) {
  const __m512d width = _mm512_set1_pd(buf.width), height = _mm512_set1_pd(buf.height);
  const __m512d zero = _mm512_setzero_pd(), half = _mm512_set1_pd(0.5);
  const __m512d relative = _mm512_set1_pd(1e-5);
  const __m512d major = _mm512_set1_pd(2.0 / 3), minor = _mm512_set1_pd(1.0 / 6);
  const __m256i none = _mm256_setzero_si256(), one = _mm256_set1_epi32(1);
  const __m256i empty = _mm256_set1_epi32(static_cast<int>(ItemBuffer::kEmpty));
  const __m256i stride = _mm256_set1_epi32(buf.width);
  const void* items = buf.items.data();
  static_assert(sizeof(ItemBuffer::Surface) == 3 * sizeof(float));
  const float* surface = &buf.surface.data()->inv_z;  // three floats per pixel
  for (int c = 0; c < b.count; c += 8) {
    const __mmask8 lanes =
        b.count - c >= 8 ? 0xFF : static_cast<__mmask8>((1u << (b.count - c)) - 1);
    __m512d x[3], y[3], iz[3];
    for (int v = 0; v < 3; ++v) {
      x[v] = _mm512_maskz_loadu_pd(lanes, &b.x[v][c]);
      y[v] = _mm512_maskz_loadu_pd(lanes, &b.y[v][c]);
      iz[v] = _mm512_maskz_loadu_pd(lanes, &b.iz[v][c]);
    }
    const __m256i id = _mm256_maskz_loadu_epi32(lanes, &b.id[c]);
    const __mmask8 single = _mm256_mask_cmpneq_epi32_mask(
        lanes, _mm256_maskz_loadu_epi32(lanes, &b.one_pixel[c]), none);
    __m256i tested = none, visible = none, i0 = none, j0 = none, front0 = none;
    __m512d inv0 = zero, gx0 = zero, gy0 = zero;
    __mmask8 first = 0;
    for (int k = 0; k < 3; ++k) {
      const __m512d w0 = k == 0 ? major : minor, w1 = k == 1 ? major : minor,
                    w2 = k == 2 ? major : minor;
      const __m512d sx = Mix(w0, w1, w2, x), sy = Mix(w0, w1, w2, y), own = Mix(w0, w1, w2, iz);
      // Tested: every sample of a one-pixel triangle, the others' inside the image.
      const __mmask8 in_image = _mm512_mask_cmp_pd_mask(lanes, sx, zero, _CMP_GE_OQ) &
                                _mm512_cmp_pd_mask(sx, width, _CMP_LT_OQ) &
                                _mm512_cmp_pd_mask(sy, zero, _CMP_GE_OQ) &
                                _mm512_cmp_pd_mask(sy, height, _CMP_LT_OQ);
      const __mmask8 in = static_cast<__mmask8>(single | (in_image & ~single));
      __m256i i = _mm512_cvttpd_epi32(sx), j = _mm512_cvttpd_epi32(sy);
      // A one-pixel triangle's samples all read sample 0's pixel.
      const __mmask8 read = k == 0 ? in : static_cast<__mmask8>(in & ~single);
      if (k > 0) {
        i = _mm256_mask_blend_epi32(single, i, i0);
        j = _mm256_mask_blend_epi32(single, j, j0);
      }
      const __m256i p = _mm256_add_epi32(_mm256_mullo_epi32(j, stride), i);
      const __m256i p3 = _mm256_add_epi32(p, _mm256_add_epi32(p, p));
      __m256i front = _mm256_mmask_i32gather_epi32(none, read, p, items, 4);
      __m512d inv =
          _mm512_cvtps_pd(_mm256_mmask_i32gather_ps(_mm256_setzero_ps(), read, p3, surface, 4));
      __m512d gx =
          _mm512_cvtps_pd(_mm256_mmask_i32gather_ps(_mm256_setzero_ps(), read, p3, surface + 1, 4));
      __m512d gy =
          _mm512_cvtps_pd(_mm256_mmask_i32gather_ps(_mm256_setzero_ps(), read, p3, surface + 2, 4));
      if (k == 0) {
        i0 = i, j0 = j, front0 = front, inv0 = inv, gx0 = gx, gy0 = gy;
      } else {
        front = _mm256_mask_blend_epi32(single, front, front0);
        inv = _mm512_mask_blend_pd(single, inv, inv0);
        gx = _mm512_mask_blend_pd(single, gx, gx0);
        gy = _mm512_mask_blend_pd(single, gy, gy0);
      }
      const __m512d ci = _mm512_add_pd(_mm512_cvtepi32_pd(i), half);
      const __m512d cj = _mm512_add_pd(_mm512_cvtepi32_pd(j), half);
      const __m512d plane =
          _mm512_add_pd(_mm512_add_pd(inv, _mm512_mul_pd(gx, _mm512_sub_pd(sx, ci))),
                        _mm512_mul_pd(gy, _mm512_sub_pd(sy, cj)));
      const __m512d tolerance =
          _mm512_add_pd(_mm512_mul_pd(relative, plane),
                        _mm512_mul_pd(half, _mm512_add_pd(_mm512_abs_pd(gx), _mm512_abs_pd(gy))));
      const __mmask8 passes = _mm512_cmp_pd_mask(own, _mm512_sub_pd(plane, tolerance), _CMP_GE_OQ);
      const __mmask8 mine =
          _mm256_cmpeq_epi32_mask(front, id) | _mm256_cmpeq_epi32_mask(front, empty);
      const __mmask8 seen = in & (mine | passes);
      if (k == 0) first = seen & single;
      tested = _mm256_mask_add_epi32(tested, in, tested, one);
      visible = _mm256_mask_add_epi32(visible, seen, visible, one);
    }
    // A one-pixel triangle whose first sample passes: wholly visible. One whose first sample
    // fails: 3 tested, and its later samples see the same item (not its own, not empty).
    tested = _mm256_mask_mov_epi32(tested, first, one);
    visible = _mm256_mask_mov_epi32(visible, first, one);
    const __m256i index = _mm256_add_epi32(_mm256_slli_epi32(tested, 2), visible);
    _mm512_mask_storeu_pd(&b.fraction[c], lanes, _mm512_i32gather_pd(index, &kShare[0][0], 8));
  }
}

// (MeasureBlockAvx512: see analytic_avx512.h.)
__attribute__((target("avx512f,avx512vl"))) void MeasureBlockAvx512(
    const uint32_t* tri, uint32_t first_id, int lanes, const int32_t* projected, int64_t w_fixed,
    int64_t h_fixed, bool cull_back, uint32_t listed, SampleBatch& batch, BlockLanes& out) {
  const __mmask8 active = static_cast<__mmask8>((1u << lanes) - 1);
  const __m512i triple = _mm512_setr_epi32(0, 3, 6, 9, 12, 15, 18, 21, 0, 0, 0, 0, 0, 0, 0, 0);
  const __m256i zero = _mm256_setzero_si256();
  // The 3·lanes vertex indices, loaded as they lie (the 16 first, then the rest) and dealt out
  // to the lanes: vertex k of lane l is index 3l + k of the 24.
  const uint32_t words = 3u * static_cast<uint32_t>(lanes);
  const __m512i first16 = _mm512_maskz_loadu_epi32(
      static_cast<__mmask16>(words >= 16 ? 0xFFFF : (1u << words) - 1), tri);
  const __m512i last8 = words > 16 ? _mm512_maskz_loadu_epi32(
                                         static_cast<__mmask16>((1u << (words - 16)) - 1), tri + 16)
                                   : _mm512_setzero_si512();
  __m256i x[3], y[3], iz_bits[3], flags = zero;
  for (int k = 0; k < 3; ++k) {
    const __m256i v = _mm512_castsi512_si256(
        _mm512_permutex2var_epi32(first16, _mm512_add_epi32(triple, _mm512_set1_epi32(k)), last8));
    const __m256i twice = _mm256_add_epi32(v, v);  // in 8-byte units: a vertex is two
    const __m512i xy =
        _mm512_mask_i32gather_epi64(_mm512_setzero_si512(), active, twice, projected, 8);
    const __m512i zf =
        _mm512_mask_i32gather_epi64(_mm512_setzero_si512(), active, twice, projected + 2, 8);
    x[k] = _mm512_cvtepi64_epi32(xy);
    y[k] = _mm512_cvtepi64_epi32(_mm512_srli_epi64(xy, 32));
    iz_bits[k] = _mm512_cvtepi64_epi32(zf);
    flags = _mm256_or_si256(flags, _mm512_cvtepi64_epi32(_mm512_srli_epi64(zf, 32)));
  }
  const __mmask8 flagged = _mm256_mask_cmpneq_epi32_mask(active, flags, zero);
  const __m256i min_x = _mm256_min_epi32(_mm256_min_epi32(x[0], x[1]), x[2]);
  const __m256i max_x = _mm256_max_epi32(_mm256_max_epi32(x[0], x[1]), x[2]);
  const __m256i min_y = _mm256_min_epi32(_mm256_min_epi32(y[0], y[1]), y[2]);
  const __m256i max_y = _mm256_max_epi32(_mm256_max_epi32(y[0], y[1]), y[2]);
  // (x1 − x0)(y2 − y0) − (x2 − x0)(y1 − y0): differences below 2^31, products exact in 64 bits.
  const __m512i area2 =
      _mm512_sub_epi64(_mm512_mul_epi32(_mm512_cvtepi32_epi64(_mm256_sub_epi32(x[1], x[0])),
                                        _mm512_cvtepi32_epi64(_mm256_sub_epi32(y[2], y[0]))),
                       _mm512_mul_epi32(_mm512_cvtepi32_epi64(_mm256_sub_epi32(x[2], x[0])),
                                        _mm512_cvtepi32_epi64(_mm256_sub_epi32(y[1], y[0]))));
  const __m256i wf = _mm256_set1_epi32(static_cast<int32_t>(w_fixed));
  const __m256i hf = _mm256_set1_epi32(static_cast<int32_t>(h_fixed));
  const __m512i zero64 = _mm512_setzero_si512();
  __mmask8 rejected = _mm256_cmple_epi32_mask(max_x, zero) | _mm256_cmpge_epi32_mask(min_x, wf) |
                      _mm256_cmple_epi32_mask(max_y, zero) | _mm256_cmpge_epi32_mask(min_y, hf) |
                      _mm512_cmpeq_epi64_mask(area2, zero64);
  if (cull_back) rejected |= _mm512_cmpgt_epi64_mask(area2, zero64);
  const __mmask8 measured = static_cast<__mmask8>(active & ~flagged & ~rejected);
  const __mmask8 inside = _mm256_cmpge_epi32_mask(min_x, zero) &
                          _mm256_cmple_epi32_mask(max_x, wf) &
                          _mm256_cmpge_epi32_mask(min_y, zero) & _mm256_cmple_epi32_mask(max_y, hf);
  const __mmask8 simple = static_cast<__mmask8>(measured & inside & ~listed);
  out.simple = simple;
  out.special =
      static_cast<uint32_t>(((active & flagged) | (measured & ~simple) | (active & listed)) & 0xFF);
  if (simple == 0) return;
  // To positive area, as Orient does: vertices 1 and 2 swap where the area is negative.
  const __mmask8 negative = _mm512_cmplt_epi64_mask(area2, zero64);
  const __m256i x1 = _mm256_mask_blend_epi32(negative, x[1], x[2]),
                x2 = _mm256_mask_blend_epi32(negative, x[2], x[1]);
  const __m256i y1 = _mm256_mask_blend_epi32(negative, y[1], y[2]),
                y2 = _mm256_mask_blend_epi32(negative, y[2], y[1]);
  const __m256i z1 = _mm256_mask_blend_epi32(negative, iz_bits[1], iz_bits[2]);
  const __m256i z2 = _mm256_mask_blend_epi32(negative, iz_bits[2], iz_bits[1]);
  const __m512i positive = _mm512_abs_epi64(area2);
  // double(area2), rounded as the scalar conversion rounds it: the high 32 bits times 2^32 plus
  // the low 32 bits, both exact, so that the sum is the only rounding.
  const __m512d high = _mm512_cvtepi32_pd(_mm512_cvtepi64_epi32(_mm512_srli_epi64(positive, 32)));
  const __m512d low = _mm512_cvtepu32_pd(_mm512_cvtepi64_epi32(positive));
  const double pixel_area = 0.5 / double(kSub * kSub);
  const __m512d area =
      _mm512_mul_pd(_mm512_add_pd(_mm512_mul_pd(high, _mm512_set1_pd(4294967296.0)), low),
                    _mm512_set1_pd(pixel_area));
  _mm512_store_pd(out.area, area);
  const __m512d unit = _mm512_set1_pd(1.0 / double(kSub));  // exact: a power of two
  const int at = batch.count;
  const __m256i xs[3] = {x[0], x1, x2}, ys[3] = {y[0], y1, y2}, zs[3] = {iz_bits[0], z1, z2};
  for (int k = 0; k < 3; ++k) {
    _mm512_mask_compressstoreu_pd(&batch.x[k][at], simple,
                                  _mm512_mul_pd(_mm512_cvtepi32_pd(xs[k]), unit));
    _mm512_mask_compressstoreu_pd(&batch.y[k][at], simple,
                                  _mm512_mul_pd(_mm512_cvtepi32_pd(ys[k]), unit));
    _mm512_mask_compressstoreu_pd(&batch.iz[k][at], simple,
                                  _mm512_cvtps_pd(_mm256_castsi256_ps(zs[k])));
  }
  const __m256i ids = _mm256_add_epi32(_mm256_set1_epi32(static_cast<int32_t>(first_id)),
                                       _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7));
  _mm256_mask_compressstoreu_epi32(&batch.id[at], simple, ids);
  const __m256i one_pixel =
      _mm256_maskz_mov_epi32(_mm256_cmpeq_epi32_mask(_mm256_srai_epi32(min_x, kSubBits),
                                                     _mm256_srai_epi32(max_x, kSubBits)) &
                                 _mm256_cmpeq_epi32_mask(_mm256_srai_epi32(min_y, kSubBits),
                                                         _mm256_srai_epi32(max_y, kSubBits)),
                             _mm256_set1_epi32(1));
  _mm256_mask_compressstoreu_epi32(&batch.one_pixel[at], simple, one_pixel);
  batch.count = at + __builtin_popcount(simple);
}

#pragma GCC diagnostic pop

bool HaveAvx512() {
  static const bool have = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl");
  return have;
}
#endif

}  // namespace raster

bool VectorKernelsCompiled() { return TERRAINFO_X86_VECTOR != 0; }

bool VectorSamplesAvailable() {
#if TERRAINFO_X86_VECTOR
  return raster::HaveAvx512();
#else
  return false;
#endif
}

}  // namespace terrainfo
