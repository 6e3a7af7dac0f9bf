#include "src/app/converge_sample.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>

#include "src/app/converge_outputs.h"
#include "src/app/job.h"
#include "src/app/view_loading.h"
#include "src/channel/agreement.h"
#include "src/core/error.h"
#include "src/core/memory_budget.h"
#include "src/core/random.h"
#include "src/core/parallel_for.h"
#include "src/core/text.h"
#include "texture/field_agreement.h"
#include "viewsets/load_views.h"

namespace terrainfo::app {

using json = nlohmann::json;

namespace {

// Spearman over at most this many seen triangles (every m-th): its sampling error is then below
// 1e-3 where the agreement is near the target, and the sorts stay a small part of the run.
constexpr size_t kMaxCompared = 400000;
// A view's tile sizes (TileSizes) from at most about this many of its row's entries.
constexpr size_t kTileSizeEntries = 20000;

// Per tile of c's image (tiles_per_side², row-major), its size x_t = hits_t² / a_t: the row's
// entries whose triangle's centroid projects into the tile (those projecting outside the image
// counted in the nearest tile), and their areas.
std::vector<double> TileSizes(const Mesh& mesh, const Camera& c, const ViewHits& row,
                              int tiles_per_side) {
  const int t = tiles_per_side;
  std::vector<double> hits(size_t(t) * size_t(t), 0.0), area(hits.size(), 0.0);
  // Every stride-th entry: the sizes only weight the draw, and a few tens of thousands of
  // entries give them to within a few per cent.
  const size_t stride = std::max<size_t>(1, row.size() / kTileSizeEntries);
  for (size_t e = 0; e < row.size(); e += stride) {
    const uint32_t z = row.ids[e];
    if (z >= mesh.triangles.size()) continue;
    Vec3d centroid{0, 0, 0};
    for (const uint32_t i : mesh.triangles[z])
      centroid = centroid + mesh.vertices[i].ToDouble() * (1.0 / 3.0);
    const auto px = c.Project(centroid);
    if (!px) continue;
    const int tx = std::clamp(int(std::floor((*px)[0] * t / c.width)), 0, t - 1);
    const int ty = std::clamp(int(std::floor((*px)[1] * t / c.height)), 0, t - 1);
    hits[size_t(ty) * t + tx] += 1;
    area[size_t(ty) * t + tx] += row.areas[e];
  }
  for (size_t i = 0; i < hits.size(); ++i) hits[i] = area[i] > 0 ? hits[i] * hits[i] / area[i] : 0;
  return hits;
}

// A uniform number in [0, 1) that depends on the view alone (the first of SplitMix64 seeded
// with its index): the tile drawn for a view is the same in every run of the same views.
double UniformFor(size_t view) { return SplitMix{uint64_t(view)}.Uniform(); }

}  // namespace

AgreementSample::AgreementSample(const std::vector<Camera>& cameras, const AreaSpec& area)
    : cameras_(cameras) {
  int long_side = 0;
  for (const Camera& c : cameras) long_side = std::max({long_side, c.width, c.height});
  fine_long_side_ = long_side * factor_;
  // What is rendered finer is a tile: its side is the run's over kTilesPerSide (rounded up),
  // times the factor.
  const int tile_side = (long_side + kTilesPerSide - 1) / kTilesPerSide * factor_;
  const double tile_pixels = double(tile_side) * double(tile_side);
  const double buffer_bytes = tile_pixels * (area.mode == AreaMode::kAnalytic ? 20.0 : 8.0);
  if (cameras.empty()) {
    skipped_ = "no views";
  } else if (tile_side > kMaxResolution) {
    skipped_ = "the finer tile (" + std::to_string(tile_side) +
               " px) would exceed the largest image side, " + std::to_string(kMaxResolution);
  } else if (buffer_bytes > double(MemoryBudgetBytes()) / 4) {
    skipped_ = "one finer tile's render buffers (" + FormatBytes(buffer_bytes) +
               ") would exceed a quarter of " + MemoryBudgetText();
  }
  if (!skipped_.empty()) return;
}

json AgreementSample::Measure(const ChannelResult& run, const Mesh& mesh,
                              const VisibilityEngine& engine, int threads) {
  json j;
  if (!skipped_.empty()) {
    j["skipped"] = skipped_;
    return j;
  }
  const Stopwatch clock;
  const PolygonalMeasures& m = run.polygonal;
  // Compared over the seen triangles, at most kMaxCompared of them (every m-th).
  const size_t stride = std::max<size_t>(1, (m.seen_triangles + kMaxCompared - 1) / kMaxCompared);
  std::vector<uint32_t> compared;
  compared.reserve(m.seen_triangles / stride + 1);
  size_t seen = 0;
  for (size_t z = 0; z < m.p.size(); ++z) {
    if (m.seen[z] && seen++ % stride == 0) compared.push_back(uint32_t(z));
  }
  // First stage: views drawn by size (AgreementSampleBySize). Second stage, unit by unit as the
  // estimate needs it (two at a time, one per half): the view's row at the run's resolution —
  // the run's own (ChannelResult::kept_rows) or, where it was not kept, rendered again (the same
  // row: rendering is deterministic) —, one tile of it drawn by the sizes of the tiles in that row
  // (DrawAgreementTile), and the tile rendered at the run's resolution and at the finer one with
  // the tile's own camera (the view's camera cropped to the tile, scaled).
  const ViewSample sample = AgreementSampleBySize(m.views);
  views_ = sample.views;
  struct Slot {
    std::unique_ptr<EngineWorker> worker;
    ViewHits base, part, fine;
  };
  Slot slots[2] = {{engine.NewWorker(), {}, {}, {}}, {engine.NewWorker(), {}, {}, {}}};
  std::atomic<size_t> reused{0};
  const FineUnitSource units = [&](size_t unit, int slot) {
    Slot& s = slots[slot];
    const Camera& c = cameras_[views_[unit]];
    if (run.KeptRow(views_[unit], s.base)) {
      ++reused;
    } else {
      s.worker->Render(c, s.base);
    }
    const TileDraw draw =
        DrawAgreementTile(TileSizes(mesh, c, s.base, kTilesPerSide), UniformFor(views_[unit]));
    const PixelRect r = AgreementTileBounds(c.width, c.height, kTilesPerSide, draw.tile);
    s.worker->Render(CropCamera(c, r.x0, r.y0, r.x1, r.y1, factor_), s.fine);
    s.worker->Render(CropCamera(c, r.x0, r.y0, r.x1, r.y1, 1), s.part);
    return FineUnit{&s.base, &s.part, &s.fine, sample.inclusion[unit] * draw.probability};
  };
  FineChangeOptions options;
  options.compared = &compared;
  options.threads = ResolveThreads(threads);
  const FineChanges f = EstimateFineChanges(m, cameras_.size(), views_,
                                            1.0 / double(factor_ * factor_), units, options);
  reused_ = reused;
  const std::vector<double>* run_all[3] = {&m.i1, &m.i2, &m.i3};
  ParallelFor(3, ResolveThreads(threads), [&](size_t q) {
    std::vector<double> run_field(compared.size());
    for (size_t i = 0; i < compared.size(); ++i) run_field[i] = (*run_all[q])[compared[i]];
    spearman_[q] = MeasuredSpearman(run_field, f.half_a[q], f.half_b[q], f.sum_sq[q], f.num_views,
                                    f.sampled_views);
  });
  seconds_ = clock.Seconds();
  j["spearman_i1"] = NumberOrNull(spearman_[0]);
  j["spearman_i2"] = NumberOrNull(spearman_[1]);
  j["spearman_i3"] = NumberOrNull(spearman_[2]);
  j["fine_resolution"] = fine_long_side_;
  j["views_sampled"] = views_.size();
  j["tiles_per_view"] = kTilesPerSide * kTilesPerSide;
  j["rows_from_the_run"] = reused_;  // sampled views whose 1x row was the run's (not re-rendered)
  j["triangles_compared"] = compared.size();
  j["triangles_changed"] = f.changed_triangles;  // of those compared
  j["seconds"] = seconds_;
  j["basis"] =
      "measured on this mesh: the run's scaled I1, I2, I3 against an estimate of the same run at " +
      std::to_string(factor_) + "x the resolution, from one tile in " +
      std::to_string(kTilesPerSide * kTilesPerSide) + " of " + std::to_string(views_.size()) +
      " of its " + std::to_string(cameras_.size()) + " views rendered again at " +
      std::to_string(fine_long_side_) + " px (docs/convergence.md, Measured agreement)";
  return j;
}

std::function<std::vector<size_t>(const PolygonalMeasures&)> AgreementSample::RowsToKeep() const {
  if (!skipped_.empty()) return nullptr;
  return [](const PolygonalMeasures& m) { return AgreementSampleBySize(m.views).views; };
}

std::string AgreementAdvice(bool analytic) {
  const std::string resolution = OptionName("resolution_px");
  return analytic ? "Raise " + resolution
                  : "Use " + OptionName("area") + " analytic or raise " + resolution;
}

std::vector<std::string> AgreementSample::Warnings(const std::string& area,
                                                   int resolution_px) const {
  if (!skipped_.empty() || std::isnan(spearman_[0])) return {};
  const double lowest = std::min({spearman_[0], spearman_[1], spearman_[2]});
  if (!(lowest < kAgreementTarget)) return {};
  const std::string advice = AgreementAdvice(area == "analytic");
  char text[640];
  std::snprintf(text, sizeof text,
                "%s at %d px: measured agreement with the same run at %d px (a tile of each of "
                "%zu sampled views): "
                "Spearman I1 %.3f, I2 %.3f, I3 %.3f, below the target %.2f, so these measures "
                "are not converged (their agreement with converged ones is lower still; "
                "docs/convergence.md). %s, or measure it with terrainfo converge",
                area.c_str(), resolution_px, fine_long_side_, views_.size(), spearman_[0],
                spearman_[1], spearman_[2], kAgreementTarget, advice.c_str());
  return {text};
}

}  // namespace terrainfo::app
