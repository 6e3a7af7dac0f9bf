// terrainfo bestviews: the command line of the best-view selection (app/bestviews.h): N best views
// with coverage-quality discarding from a kept channel (docs/method.md §7), the chapter-5
// selections, two view sets compared, and survey planning with candidate viewpoints
// (docs/bestviews.md).
#include <cstdio>
#include <memory>

#include "src/app/bestviews.h"
#include "src/cli/commands.h"
#include "src/cli/input_options.h"
#include "src/core/error.h"
#include "src/app/bestviews_mpi.h"

namespace terrainfo::cli {

namespace {

int RunBestviewsJob(const app::BestviewsOptions& given) {
  app::BestviewsOptions options = given;
  options.distribution = app::BestviewsAcrossRanks();  // null unless mpirun started us
  const app::BestviewsResult r = app::RunBestviews(options, app::JobProgress(options.quiet));
  if (r.wrote && !r.compared && !options.quiet) {
    std::fprintf(stderr, "terrainfo: %zu views selected (%s), coverage %.4f, %.2f s\n", r.selected,
                 r.stop_reason.c_str(), r.coverage, r.seconds);
  }
  return kExitOk;
}

}  // namespace

void AddBestviewsCommand(CLI::App& app, Action& action) {
  auto a = std::make_shared<app::BestviewsOptions>();
  CLI::App* cmd = app.add_subcommand(
      "bestviews",
      "N best views with coverage-quality discarding (docs/method.md §7) from a channel kept by\n"
      "terrainfo channel --keep-channel. Writes bestviews.csv (rank,view,name,gain,\n"
      "cumulative_gain,coverage), bestviews.svg/.png (gain and coverage against rank),\n"
      "assignment.ply (per face the best selected view and its quality), uncovered.ply, for a DEM\n"
      "coverage.tif (a COG, with coverage.qml), for photo sets footprints.geojson/.gpkg;\n"
      "--chapter5 adds the I1/EI1 selections and exploratory tours, --candidates plans further\n"
      "views, --compare A B plots two view sets in one figure (docs/bestviews.md).");
  cmd->add_option("--channel", a->channel,
                  "Folder written by channel --keep-channel (or its channel.tfc)");
  cmd->add_option("--compare", a->compare, "Two such folders: both curves in one figure")
      ->expected(2);
  cmd->add_option("--score", a->score, "Viewpoint score weighing the triangles: vq1, vq2 or vq3")
      ->capture_default_str();
  cmd->add_option("--n", a->max_views, "Number of views to select (at most)")
      ->capture_default_str();
  cmd->add_option(
         "--criterion", a->criterion,
         "When a triangle is covered: any (seen by a selected view) or quality:T (seen with "
         "area > T x its best area)")
      ->capture_default_str();
  cmd->add_option("--coverage", a->coverage_target, "Coverage target in (0, 1]: stop when reached")
      ->capture_default_str();
  cmd->add_option(
      "--candidates", a->candidates,
      "Candidate viewpoints (sphere:N, hemisphere:N, cap:..., or a pose file): which of "
      "them best cover what the channel's views left uncovered or poorly seen");
  cmd->add_flag(
      "--chapter5", a->chapter5,
      "Also the thesis's chapter-5 selections: greedy I1 and EI1 (I'2, I'3) of the merged "
      "view set and the exploratory tours");
  cmd->add_option(
      "--tour-stop", a->tour_stop,
      "Exploratory tour: stop when EI1 of the visited set falls to this fraction of the "
      "first view's (default 0.25 with I'2, 0.15 with I'3)");
  cmd->add_option("--threads", a->threads,
                  "Threads for rendering candidates and building the selection (0 = all cores)")
      ->capture_default_str();
  AddInputOptions(*cmd, a->input);
  cmd->add_option("--out", a->out, "Output folder (created; files written only on success)")
      ->required();
  cmd->add_flag("--quiet,-q", a->quiet, "No progress on stderr (warnings and errors still print)");
  cmd->callback([a, &action] {
    if (a->channel.empty() == a->compare.empty()) {
      throw CLI::ValidationError("bestviews", "give either --channel DIR or --compare DIR_A DIR_B");
    }
    action = [a] { return RunBestviewsJob(*a); };
  });
}

}  // namespace terrainfo::cli
