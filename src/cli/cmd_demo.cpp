// terrainfo demo: the main job on the bundled sample DEM.
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "cli/commands.h"
#include "cli/enhance.h"
#include "core/error.h"
#include "core/install_paths.h"
#include "core/output_dir.h"

namespace terrainfo::cli {

namespace fs = std::filesystem;

namespace {

constexpr const char* kSampleDem = "jacksboro_fault_dem.tif";
constexpr const char* kSampleOrthophoto = "jacksboro_orthophoto_utm.tif";  // synthetic, UTM 16N

int RunDemo(ChannelArgs args) {
  const fs::path dem = SamplesDir() / kSampleDem;
  if (!fs::exists(dem)) {
    throw InputError(dem.string() +
                     ": the bundled sample DEM is missing (reinstall terrainfo, or "
                     "set TERRAINFO_SAMPLES to the folder holding " +
                     kSampleDem + ")");
  }
  args.input.dem = dem.string();
  // The sample orthophoto is draped on the DEM, so that the demo ends with an enhanced texture.
  const fs::path ortho = SamplesDir() / kSampleOrthophoto;
  if (args.texture.empty() && fs::exists(ortho)) args.texture = ortho.string();
  if (!args.quiet) {
    std::fprintf(stderr,
                 "terrainfo demo: %s (USGS NED, Jacksboro Fault, Tennessee; see "
                 "samples/README.md)\n",
                 args.input.dem.c_str());
  }
  // The three steps (channel, enhance, report) stage into one folder, committed once at the end:
  // the demo's folder appears whole or not at all (docs/cli.md).
  const fs::path out = fs::absolute(args.out).lexically_normal();
  const fs::path enhanced = out / "enhanced";
  OutputGroup group(out);
  const int rc = RunChannelJob(args);
  if (rc != kExitOk) return rc;
  // Then the enhanced model (docs/enhance.md): I2 blended into the draped orthophoto, baked and
  // exported as OBJ/PLY/glb and an enhanced orthophoto GeoTIFF.
  const int enhance_rc =
      RunEnhanceOfChannel(group.Staged(out).string(), enhanced.string(), args.quiet);
  if (enhance_rc != kExitOk) return enhance_rc;
  // The demo ends with the HTML report of the run (docs/report.md).
  ReportArgs report;
  report.channel = group.Staged(out).string();
  report.enhance = group.Staged(enhanced).string();
  report.out = (out / "report").string();
  report.quiet = args.quiet;
  report.print_path = false;
  const int report_rc = RunReport(report);
  if (report_rc != kExitOk) return report_rc;
  group.Commit();
  std::printf("terrainfo demo: outputs written to %s\n", out.c_str());
  for (const char* f :
       {"summary.json", "polygonal.csv", "viewpoints.csv", "cameras.json", "polygonal.ply",
        "polygonal.vtp", "i1.tif", "i2.tif", "i3.tif", "i2_grey.png"}) {
    std::printf("  %s\n", (out / f).c_str());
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
  auto args = std::make_shared<ChannelArgs>();
  args->out = "terrainfo-demo";
  CLI::App* cmd = app.add_subcommand(
      "demo",
      "Run the channel job on the bundled sample DEM (samples/jacksboro_fault_dem.tif,\n"
      "hemisphere:642 at 640 px by default) and print where the outputs went.");
  AddChannelOptions(*cmd, *args);
  cmd->add_option("--out", args->out, "Output folder")->capture_default_str();
  cmd->callback([args, &action] { action = [args] { return RunDemo(*args); }; });
}

}  // namespace terrainfo::cli
