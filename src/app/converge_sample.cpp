#include "src/app/converge_sample.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "src/app/converge_outputs.h"
#include "src/app/job.h"
#include "src/app/view_loading.h"
#include "src/channel/agreement.h"
#include "src/core/error.h"
#include "src/core/memory_budget.h"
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

}  // namespace

AgreementSample::AgreementSample(const std::vector<Camera>& cameras, const AreaSpec& area)
    : cameras_(cameras) {
  int long_side = 0;
  for (const Camera& c : cameras) long_side = std::max({long_side, c.width, c.height});
  fine_long_side_ = long_side * factor_;
  const double fine_pixels = double(fine_long_side_) * double(fine_long_side_);
  const double buffer_bytes = fine_pixels * (area.mode == AreaMode::kAnalytic ? 20.0 : 8.0);
  if (cameras.empty()) {
    skipped_ = "no views";
  } else if (fine_long_side_ > kMaxResolution) {
    skipped_ = "the finer image (" + std::to_string(fine_long_side_) +
               " px) would exceed the largest image side, " + std::to_string(kMaxResolution);
  } else if (buffer_bytes > double(MemoryBudgetBytes()) / 4) {
    skipped_ = "one finer view's render buffers (" + FormatBytes(buffer_bytes) +
               ") would exceed a quarter of " + MemoryBudgetText();
  }
  if (!skipped_.empty()) return;
}

json AgreementSample::Measure(const ChannelResult& run, const VisibilityEngine& engine,
                              int threads) {
  json j;
  if (!skipped_.empty()) {
    j["skipped"] = skipped_;
    return j;
  }
  const Stopwatch clock;
  // The views drawn by size (AgreementSampleBySize): their rows at the run's resolution are the
  // run's own (ChannelResult::kept_rows, from the sparse store) or, where the store did not hold
  // them, rendered again (the same rows: rendering is deterministic); at the finer resolution
  // rendered, on up to `threads` workers.
  const ViewSample sample = AgreementSampleBySize(run.polygonal.views);
  views_ = sample.views;
  std::vector<ViewHits> base(views_.size()), fine(views_.size());
  std::vector<const ViewHits*> base_rows(views_.size()), fine_rows(views_.size());
  std::vector<Camera> fine_cameras;
  // Renders to do: (sampled index, fine?), the fine ones (the larger) first.
  std::vector<std::pair<size_t, bool>> renders;
  for (size_t i = 0; i < views_.size(); ++i) {
    const size_t v = views_[i];
    fine_cameras.push_back(
        ScaleToLongSide(cameras_[v], factor_ * std::max(cameras_[v].width, cameras_[v].height)));
    renders.push_back({i, true});
  }
  for (size_t i = 0; i < views_.size(); ++i) {
    fine_rows[i] = &fine[i];
    base_rows[i] = &base[i];
    for (const auto& [v, row] : run.kept_rows) {
      if (v == views_[i]) base_rows[i] = &row;  // the run's own row, not copied
    }
    if (base_rows[i] == &base[i]) {
      renders.push_back({i, false});
    } else {
      ++reused_;
    }
  }
  ParallelFor(
      renders.size(), ResolveThreads(threads), [&] { return engine.NewWorker(); },
      [&](size_t k, std::unique_ptr<EngineWorker>& worker) {
        const auto [i, is_fine] = renders[k];
        if (is_fine) {
          worker->Render(fine_cameras[i], fine[i]);
        } else {
          worker->Render(cameras_[views_[i]], base[i]);
        }
      });
  double base_pixels = 0, fine_pixels = 0;
  for (size_t i = 0; i < views_.size(); ++i) {
    base_pixels = double(cameras_[views_[i]].width) * cameras_[views_[i]].height;
    fine_pixels = double(fine_cameras[i].width) * fine_cameras[i].height;
  }
  const PolygonalMeasures& m = run.polygonal;
  const FineChanges f = EstimateFineChanges(m, cameras_.size(), views_, sample.inclusion, base_rows,
                                            fine_rows, base_pixels / fine_pixels);
  // Compared over the seen triangles, at most kMaxCompared of them (every m-th).
  const size_t stride = std::max<size_t>(1, (m.seen_triangles + kMaxCompared - 1) / kMaxCompared);
  std::vector<double> run_fields[3];
  std::vector<float> half_a[3], half_b[3], sum_sq[3];
  const std::vector<double>* run_all[3] = {&m.i1, &m.i2, &m.i3};
  size_t seen = 0;
  for (size_t z = 0; z < m.p.size(); ++z) {
    if (!m.seen[z] || seen++ % stride != 0) continue;
    for (int q = 0; q < 3; ++q) {
      run_fields[q].push_back((*run_all[q])[z]);
      half_a[q].push_back(f.half_a[q][z]);
      half_b[q].push_back(f.half_b[q][z]);
      sum_sq[q].push_back(f.sum_sq[q][z]);
    }
  }
  for (int q = 0; q < 3; ++q)
    spearman_[q] = MeasuredSpearman(run_fields[q], half_a[q], half_b[q], sum_sq[q], f.num_views,
                                    f.sampled_views);
  seconds_ = clock.Seconds();
  j["spearman_i1"] = NumberOrNull(spearman_[0]);
  j["spearman_i2"] = NumberOrNull(spearman_[1]);
  j["spearman_i3"] = NumberOrNull(spearman_[2]);
  j["fine_resolution"] = fine_long_side_;
  j["views_sampled"] = views_.size();
  j["rows_from_the_run"] = reused_;  // sampled views whose 1x row was the run's (not re-rendered)
  j["triangles_compared"] = run_fields[0].size();
  j["triangles_changed"] = f.changed_triangles;
  j["seconds"] = seconds_;
  j["basis"] =
      "measured on this mesh: the run's scaled I1, I2, I3 against an estimate of the same run at " +
      std::to_string(factor_) + "x the resolution, from " + std::to_string(views_.size()) +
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
                "%s at %d px: measured agreement with the same run at %d px (%zu sampled views): "
                "Spearman I1 %.3f, I2 %.3f, I3 %.3f, below the target %.2f, so these measures "
                "are not converged (their agreement with converged ones is lower still; "
                "docs/convergence.md). %s, or measure it with terrainfo converge",
                area.c_str(), resolution_px, fine_long_side_, views_.size(), spearman_[0],
                spearman_[1], spearman_[2], kAgreementTarget, advice.c_str());
  return {text};
}

}  // namespace terrainfo::app
