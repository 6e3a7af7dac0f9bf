#pragma once
// The agreement a channel run measures on its own mesh (docs/convergence.md, "Measured
// agreement"): a sample of its views (drawn by size), of each one tile of the image (drawn by the
// size of its part of the view's row) rendered again at the run's resolution and at twice it, the
// finer tiles' effect on every triangle's I1, I2, I3 scaled up to the whole view set
// (EstimateFineChanges), and the run's measures compared with the estimate (MeasuredSpearman: the
// Spearman of the scaled fields, as terrainfo converge compares them). Written to summary.json as
// measured_agreement.
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "src/channel/agreement.h"
#include "src/channel/channel.h"
#include "src/channel/rasterizer.h"
#include "src/core/camera.h"
#include "src/core/mesh.h"

namespace terrainfo::app {

// The finer resolution is this many times the run's (each side).
inline constexpr int kMeasuredFineFactor = 2;
// Each sampled view's image is cut into this many tiles a side, of which one is rendered finer.
inline constexpr int kTilesPerSide = 2;

// The advice of an agreement warning: raise the resolution, and with another area mode than
// analytic first use analytic (option names as the front end spells them).
std::string AgreementAdvice(bool analytic);

class AgreementSample {
 public:
  // cameras: the run's views. The measurement is skipped (skipped() names why) when a finer
  // tile would exceed the largest image side or a fraction of the memory budget.
  AgreementSample(const std::vector<Camera>& cameras, const AreaSpec& area);
  const std::string& skipped() const { return skipped_; }
  // After the run: draws the views (AgreementSampleBySize), takes their rows at the run's
  // resolution from run.kept_rows (ChannelOptions::keep_rows = RowsToKeep()) or renders them
  // again, draws a tile of each (DrawAgreementTile, by where the row's triangles project in the
  // mesh), renders the tiles at both resolutions with `engine` on up to `threads` threads and
  // compares. Returns summary.json's measured_agreement block (with "skipped" and no figures when
  // skipped).
  nlohmann::json Measure(const ChannelResult& run, const Mesh& mesh, const VisibilityEngine& engine,
                         int threads);
  // Spearman I1, I2, I3 measured (NaN when skipped), and the warning when one is below the target.
  const double* spearman() const { return spearman_; }
  std::vector<std::string> Warnings(const std::string& area, int resolution_px) const;
  double seconds() const { return seconds_; }
  // The views Measure will draw, for ChannelOptions::keep_rows (none when skipped).
  std::function<std::vector<size_t>(const PolygonalMeasures&)> RowsToKeep() const;

 private:
  const std::vector<Camera>& cameras_;
  std::vector<size_t> views_;
  std::string skipped_;
  double spearman_[3] = {NAN, NAN, NAN};
  double seconds_ = 0;
  int fine_long_side_ = 0;
  int factor_ = kMeasuredFineFactor;
  size_t reused_ = 0;  // sampled rows taken from the run
};

}  // namespace terrainfo::app
