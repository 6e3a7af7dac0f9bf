// terrainfo report: the command line of app::RunReport (app/report.h, docs/report.md).
#include <memory>

#include "src/app/report.h"
#include "src/cli/commands.h"
#include "src/cli/results.h"
#include "src/core/error.h"

namespace terrainfo::cli {

void AddReportCommand(CLI::App& app, Action& action) {
  auto a = std::make_shared<app::ReportOptions>();
  CLI::App* cmd = app.add_subcommand(
      "report",
      "Write an offline HTML report (REPORT/index.html, opens from disk with no server): run "
      "summary,\n"
      "a WebGL viewer (texture, I1, I2, I3, obscurance, enhanced blend; viewpoints; best views as\n"
      "frusta), the best-view gallery and gain/coverage chart, histograms and, for DEMs, the "
      "measure\n"
      "rasters beside a hillshade. Meshes over --max-triangles are decimated for the viewer "
      "(docs/report.md).");
  cmd->add_option("--channel", a->channel, "Folder written by terrainfo channel")->required();
  cmd->add_option("--enhance", a->enhance, "Folder written by terrainfo enhance (optional)");
  cmd->add_option("--bestviews", a->bestviews, "Folder written by terrainfo bestviews (optional)");
  cmd->add_option("--max-triangles", a->max_triangles,
                  "Triangle budget of the viewer (100 to 100000000)")
      ->check(CLI::Range(size_t{100}, size_t{100'000'000}))
      ->capture_default_str();
  cmd->add_option(
      "--texture", a->texture,
      "DEM inputs: orthophoto shown as the original texture (default: the one the channel or "
      "enhance run draped)");
  cmd->add_option(
         "--obscurance-rays", a->obscurance_rays,
         "Obscurance in the viewer: rays per triangle (0 = none; enhance's settings when its "
         "measure was obscurance)")
      ->capture_default_str();
  cmd->add_option("--obscurance-distance", a->obscurance_distance,
                  "Obscurance: d_max as a fraction of the bounding radius")
      ->capture_default_str();
  cmd->add_option("--threads", a->threads, "Worker threads for the obscurances (0 = all cores)")
      ->capture_default_str();
  cmd->add_option("--out", a->out, "Report folder (created; written only on success)")->required();
  cmd->add_flag("-q,--quiet", a->quiet, "No progress on stderr");
  cmd->callback([a, &action] {
    action = [a] {
      PrintReportResult(app::RunReport(*a, app::JobProgress(a->quiet)), a->quiet, true);
      return kExitOk;
    };
  });
}

}  // namespace terrainfo::cli
