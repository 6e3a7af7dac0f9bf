#include "src/app/demo.h"

#include <filesystem>

#include "src/core/error.h"
#include "src/core/install_paths.h"
#include "src/core/output_dir.h"

namespace terrainfo::app {

namespace fs = std::filesystem;

namespace {
constexpr const char* kSampleDem = "jacksboro_fault_dem.tif";
constexpr const char* kSampleOrthophoto = "jacksboro_orthophoto_utm.tif";  // synthetic, UTM 16N
}  // namespace

std::string SampleDem() {
  const fs::path dem = SamplesDir() / kSampleDem;
  if (!fs::exists(dem)) {
    throw InputError(dem.string() +
                     ": the bundled sample DEM is missing (reinstall terrainfo, or "
                     "set TERRAINFO_SAMPLES to the folder holding " +
                     kSampleDem + ")");
  }
  return dem.string();
}

DemoResult RunDemo(const DemoOptions& options, const JobProgress& progress) {
  DemoResult r;
  ChannelJobOptions channel = options.channel;
  r.dem = channel.input.dem = SampleDem();
  // The sample orthophoto is draped on the DEM, so that the demo ends with an enhanced texture.
  const fs::path ortho = SamplesDir() / kSampleOrthophoto;
  if (channel.texture.empty() && fs::exists(ortho)) channel.texture = ortho.string();
  progress.Print("terrainfo demo: %s (USGS NED, Jacksboro Fault, Tennessee; see samples/README.md)",
                 channel.input.dem.c_str());
  // The three steps stage into one folder, committed once at the end.
  const fs::path out = fs::absolute(channel.out).lexically_normal();
  r.out = out.string();
  const fs::path enhanced = out / "enhanced";
  OutputGroup group(out);
  r.channel = RunChannel(channel, progress);
  // The enhanced model (docs/enhance.md): I2 blended into the draped orthophoto, baked and
  // exported as OBJ/PLY/glb and an enhanced orthophoto GeoTIFF; every option at its default.
  EnhanceOptions enhance;
  enhance.channel = group.Staged(out).string();
  enhance.out = enhanced.string();
  r.enhance = RunEnhance(enhance, progress);
  // The HTML report of the run (docs/report.md).
  ReportOptions report;
  report.channel = group.Staged(out).string();
  report.enhance = group.Staged(enhanced).string();
  report.out = (out / "report").string();
  report.quiet = progress.quiet();
  r.report = RunReport(report, progress);
  group.Commit();
  return r;
}

}  // namespace terrainfo::app
