// terrainfo demo: the command line of app::RunDemo (app/demo.h).
#include <cstdio>
#include <filesystem>
#include <memory>

#include "src/app/demo.h"
#include "src/cli/commands.h"
#include "src/cli/results.h"
#include "src/core/error.h"

namespace terrainfo::cli {

namespace fs = std::filesystem;

namespace {

int RunDemoCommand(const app::DemoOptions& options) {
  const bool quiet = options.channel.quiet;
  const app::DemoResult r = app::RunDemo(options, app::JobProgress(quiet));
  PrintChannelResult(r.channel, quiet);
  PrintEnhanceResult(r.enhance, quiet);
  PrintReportResult(r.report, quiet, false);
  const fs::path out = r.out, enhanced = fs::path(r.out) / "enhanced";
  std::printf("terrainfo demo: outputs written to %s\n", out.c_str());
  for (const auto& f : r.channel.summary["outputs"]) {
    std::printf("  %s\n", (out / f.get<std::string>()).c_str());
  }
  std::printf("terrainfo demo: enhanced model written to %s\n", enhanced.c_str());
  for (const char* f :
       {"enhanced.obj", "enhanced.glb", "enhanced.ply", "orthophoto_enhanced.tif"}) {
    if (fs::exists(enhanced / f)) std::printf("  %s\n", (enhanced / f).c_str());
  }
  std::printf("terrainfo report: %s\n", (out / "report" / "index.html").c_str());
  return kExitOk;
}

}  // namespace

void AddDemoCommand(CLI::App& app, Action& action) {
  auto options = std::make_shared<app::DemoOptions>();
  CLI::App* cmd = app.add_subcommand(
      "demo",
      "Run the channel job on the bundled sample DEM (samples/jacksboro_fault_dem.tif,\n"
      "hemisphere:642 at 640 px by default) and print where the outputs went.");
  AddChannelOptions(*cmd, options->channel);
  cmd->add_option("--out", options->channel.out, "Output folder")->capture_default_str();
  cmd->callback([options, &action] {
    action = [options] {
      options->channel.runner = app::ThisProcessChannelRunner(options->channel.mpi_accumulate);
      return RunDemoCommand(*options);
    };
  });
}

}  // namespace terrainfo::cli
