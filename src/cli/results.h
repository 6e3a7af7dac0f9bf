#pragma once
// The final lines the commands print about a job's result (stderr unless quiet; stdout for the
// paths a user opens), shared by the commands and the demo that runs several jobs.
#include "src/app/channel_job.h"
#include "src/app/enhance.h"
#include "src/app/report.h"

namespace terrainfo::cli {

// "terrainfo: I(V;Z) = ... bits, seen/all triangles seen, S s" (stderr).
void PrintChannelResult(const app::ChannelJobResult& r, bool quiet);
// "terrainfo enhance: MEASURE, MODE mode, L = ..., N texture(s), S s; outputs in OUT" (stderr).
void PrintEnhanceResult(const app::EnhanceResult& r, bool quiet);
// "terrainfo report: INDEX" (stdout, when print_path) and the viewer's size (stderr).
void PrintReportResult(const app::ReportResult& r, bool quiet, bool print_path);

}  // namespace terrainfo::cli
