#pragma once
// The AVX-512 kernels of the analytic areas (analytic_avx512.cpp) and what they share with the
// scalar code they mirror (analytic_areas.cpp): the batch of triangles awaiting their visible
// fraction and the share of passing samples. Internal to the rasterizer (rasterizer.h).
//
// The kernels do the scalar code's operations in the same order on each lane, and their file is
// the one compiled with -ffp-contract=off (no fused multiply-adds), so that both give the same
// bits. The scalar code is built for the target's baseline, which on x86-64 has no FMA
// instruction to contract into; only the kernels' target("avx512f") functions do.
#include <cstdint>

#include "src/channel/rasterizer.h"

#if defined(__x86_64__) && defined(__GNUC__)
#define TERRAINFO_X86_VECTOR 1
#else
#define TERRAINFO_X86_VECTOR 0
#endif

namespace terrainfo::raster {

// Triangles that cover no pixel centre, awaiting their visible fraction (MeasureAnalytic batches
// a cluster's), by component so that the fractions can be computed several at a time.
struct SampleBatch {
  static constexpr int kCapacity = 128;
  alignas(64) double x[3][kCapacity], y[3][kCapacity];  // vertices, pixels, positive area order
  alignas(64) double iz[3][kCapacity];                  // their 1/z
  alignas(64) uint32_t id[kCapacity];
  alignas(64) int32_t one_pixel[kCapacity];  // 1: every vertex lies in one pixel
  alignas(64) double fraction[kCapacity];    // the result
  int count = 0;
};

// Share of the three samples that pass, by (tested, visible).
inline constexpr double kShare[4][4] = {
    {0, 0, 0, 0}, {0, 1, 0, 0}, {0, 0.5, 1, 0}, {0, 1.0 / 3, 2.0 / 3, 1}};

// What MeasureBlockAvx512 found for its lanes (bit l: lane l).
struct BlockLanes {
  uint32_t simple = 0, special = 0;
  alignas(64) double area[8];
};

#if TERRAINFO_X86_VECTOR
// True when this CPU has AVX-512F and VL (asked once).
bool HaveAvx512();

// SampleFraction (analytic_areas.cpp) of every triangle of the batch, eight at a time, into
// b.fraction.
__attribute__((target("avx512f,avx512vl"))) void SampleFractionsAvx512(SampleBatch& b,
                                                                       const ItemBuffer& buf);

// Eight consecutive triangles for MeasureAnalytic (lanes: how many exist): per lane, the scalar
// path's tests and arithmetic in the same order. `tri` points at the first one's vertex indices,
// `projected` at the projected vertices (x, y, 1/z as float bits, flags: 16 bytes each). Lanes
// that are on screen, not degenerate, not culled, not flagged, not listed (covering no pixel
// centre) and inside the image are `simple`: their area goes to out.area and their vertices to the
// end of the batch, in lane order; the others that need measuring (clipped, flagged, listed)
// are `special`, left to the scalar path.
__attribute__((target("avx512f,avx512vl"))) void MeasureBlockAvx512(
    const uint32_t* tri, uint32_t first_id, int lanes, const int32_t* projected, int64_t w_fixed,
    int64_t h_fixed, bool cull_back, uint32_t listed, SampleBatch& batch, BlockLanes& out);
#endif

}  // namespace terrainfo::raster
