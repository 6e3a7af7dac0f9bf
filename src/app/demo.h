#pragma once
// terrainfo demo as a library call: the channel job on the bundled sample DEM (with its sample
// orthophoto draped), the enhanced model and the HTML report, in one folder that appears whole or
// not at all (docs/cli.md).
#include <string>

#include "src/app/channel_job.h"
#include "src/app/enhance.h"
#include "src/app/job.h"
#include "src/app/report.h"

namespace terrainfo::app {

struct DemoOptions {
  DemoOptions() { channel.out = "terrainfo-demo"; }
  // The channel job's settings; its input is the sample DEM (input.dem is set by the job), its
  // texture the sample orthophoto unless one is given, its out the demo's folder.
  ChannelJobOptions channel;
};

struct DemoResult {
  std::string out;  // the demo's folder (absolute)
  std::string dem;  // the sample DEM used
  ChannelJobResult channel;
  EnhanceResult enhance;  // written to out/enhanced
  ReportResult report;    // written to out/report
};

// The sample DEM's path, or an InputError saying how to get it when the installation lacks it.
std::string SampleDem();

// Runs the three jobs, staged in one folder and committed once at the end.
DemoResult RunDemo(const DemoOptions& options, const JobProgress& progress);

}  // namespace terrainfo::app
