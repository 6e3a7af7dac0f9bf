#pragma once
// How close a run's measures are to convergence: estimated from the convergence study's table
// (EstimateAgreement: other terrains, not the run's mesh), and measured on the run's own mesh
// from a sample of its views at a finer resolution (EstimateFineMeasures).
#include <functional>
#include <optional>
#include <vector>

#include "src/channel/engine.h"
#include "src/channel/measures.h"
#include "src/channel/rasterizer.h"

namespace terrainfo {

struct AgreementEstimate {
  double spearman[3] = {0, 0, 0};  // estimated Spearman of scaled I1, I2, I3 with the reference
  bool outside_study = false;      // pixels_per_visible_triangle outside the studied range
};

// The study's lowest agreement over its terrains, interpolated in log scale between the studied
// points and clamped outside them: for pixel counting at the run's pixels per visible triangle
// (A / nonzeros: the count's noise), for analytic areas at the run's image side (the resolution
// of their visibility test). supersample:K is looked up as pixel counting with K² times the
// pixels per visible triangle.
std::optional<AgreementEstimate> EstimateAgreement(const AreaSpec& area,
                                                   double pixels_per_visible_triangle,
                                                   int resolution_px);

// The agreement the defaults must reach (issue 3): Spearman ≥ 0.98 for I1, I2 and I3.
inline constexpr double kAgreementTarget = 0.98;

}  // namespace terrainfo

namespace terrainfo {

// The in-run measurement of agreement (docs/convergence.md, "Measured agreement"): of k of the
// run's N views, one tile each is rendered again at a finer resolution (a two-stage sample: views
// by size, then a tile of each by size); the change that each finer tile makes to each
// triangle's I1, I2, I3 is summed over two interleaved halves of the sample and scaled up to all
// N views (Horvitz–Thompson estimates of a total), which gives per triangle two independent
// estimates of the change the whole run would see at the finer resolution. Their product
// estimates the change's square without the sampling noise's bias, so that the changes' spread
// among triangles of like value — what reorders them — can be measured (MeasuredSpearman).

// The k views sampled, systematically (evenly spread over the view order): k = N / 14 rounded,
// at least 8 (all views when N ≤ 8).
std::vector<size_t> AgreementSampleViews(size_t num_views);

// The sample the run measures with: k views (as many as AgreementSampleViews takes) drawn
// systematically with probability proportional to a size, x_v = hits² / a_t(v) (entries times
// entries per pixel: the views whose rows hold the most and the smallest triangles, where the
// resolution matters — on gentle relief the grazing views), each view at most once; `inclusion`
// is each drawn view's probability of being drawn, π_v = min(1, k·x_v / Σ x) (views with x_v = 0
// are never drawn: their rows are empty).
struct ViewSample {
  std::vector<size_t> views;      // ascending
  std::vector<double> inclusion;  // π_v of each
};
ViewSample AgreementSampleBySize(const std::vector<ViewStats>& views);

// The second stage of the sample: one tile of each drawn view's image (the image cut into
// tiles_per_side² tiles, AgreementTileBounds) is rendered at the finer resolution, drawn with
// probability q_t = 0.9·x_t / Σx + 0.1 / (number of tiles), x_t the tile's size (the view's size
// hits² / a_t(v) restricted to the triangles whose centroid projects into the tile): where the
// view's small triangles are, but every tile possibly. `u` is a uniform number in [0, 1); the
// tile is the one whose interval of the cumulated q holds it.
struct TileDraw {
  int tile = 0;
  double probability = 1;  // q_t
};
TileDraw DrawAgreementTile(const std::vector<double>& tile_sizes, double u);

// Pixel rectangle [x0, x1) × [y0, y1) of tile `tile` (row-major) of a width × height image cut
// into tiles_per_side² tiles at the integer boundaries floor(i·width / tiles_per_side).
struct PixelRect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};
PixelRect AgreementTileBounds(int width, int height, int tiles_per_side, int tile);

struct FineChanges {
  // Per compared triangle (FineChangeOptions::compared; all triangles when not given) and measure
  // (I1, I2, I3): the change estimated from the even-numbered and from the odd-numbered sampled
  // units (0 where the run saw nothing).
  std::vector<float> half_a[3], half_b[3];
  std::vector<float> sum_sq[3];  // Σ over the sampled units of δ² / π (estimates Σ δ² over all)
  size_t num_views = 0, sampled_views = 0;
  size_t changed_triangles = 0;  // compared triangles whose rows differ between the resolutions
};

// One sampled unit's rows: the view's row at the run's resolution (base); where the unit is a
// tile of the view, the tile's row at the run's resolution (part), else nullptr (the unit is the
// whole view); the unit's row at the finer resolution (fine); and its inclusion probability.
struct FineUnit {
  const ViewHits* base = nullptr;
  const ViewHits* part = nullptr;
  const ViewHits* fine = nullptr;
  double inclusion = 1;
};
// Supplies unit j's rows, on `slot` 0 or 1 (the half it belongs to, each half on one thread):
// they need stay valid only until the next call with the same slot, so that a unit's rows can be
// rendered or decoded as they are needed and only two units' rows are held at a time.
using FineUnitSource = std::function<FineUnit(size_t j, int slot)>;

struct FineChangeOptions {
  // Where given, the triangles (ascending) whose changes are estimated, and the outputs' order;
  // else every triangle. The in-run measurement compares at most 400 000 seen triangles.
  const std::vector<uint32_t>* compared = nullptr;
  int threads = 1;  // the two halves are estimated on up to this many (at most 2) threads
};

// From the run's measures `m` (over num_views views, in view order) and, for each sampled unit j
// of view views[j], its rows (`units`; the finer row's areas multiplied by fine_area_scale to be
// in the run's pixels). The view's finer row is the unit's finer row where the unit is the whole
// view, else base − part + fine (the rest of the image unchanged). Each finer row replaces its
// run row in the triangles' sums (S, L, P, Q of docs/method.md §4, recovered from m; the views'
// a_t(v), H(Z|v) and H(V), H(Z) kept), one unit at a time; the changes δ of each half are summed
// and weighted by 1 / (π · the half's share of the sample): with π = k/N, N / (units in the half).
FineChanges EstimateFineChanges(const PolygonalMeasures& m, size_t num_views,
                                const std::vector<size_t>& views, double fine_area_scale,
                                const FineUnitSource& units, const FineChangeOptions& options = {});
// The same with the rows given: base[j], fine[j] and, where the units are tiles, (*part)[j];
// inclusion[j] each unit's π.
FineChanges EstimateFineChanges(const PolygonalMeasures& m, size_t num_views,
                                const std::vector<size_t>& views,
                                const std::vector<double>& inclusion,
                                const std::vector<const ViewHits*>& base,
                                const std::vector<const ViewHits*>& fine, double fine_area_scale,
                                const std::vector<const ViewHits*>* part = nullptr,
                                const FineChangeOptions& options = {});

// The Spearman correlation between the run's values `run` of one measure (seen triangles only)
// and the finer run's, from the two halves' changes a, b of the same triangles. A change e_z moves
// triangle z by about n·f(I_z)·(e_z − ē) ranks, f the density of the run's values at I_z and ē
// the mean change of the triangles of like value, so that 1 − ρ ≈ (6/n) Σ_z f(I_z)² (e_z − ē)²
// (Spearman's formula). The square is estimated by the product of the halves' deviations, which
// err independently: the sampling noise, large for a few views, cancels instead of adding up.
// Triangles are grouped by the run's value (groups of ≥ 500, at most 200) for f and ē. NaN for
// fewer than two triangles.
double MeasuredSpearman(const std::vector<double>& run, const std::vector<float>& a,
                        const std::vector<float>& b, const std::vector<float>& sum_sq,
                        size_t num_views, size_t sampled_views);

}  // namespace terrainfo
