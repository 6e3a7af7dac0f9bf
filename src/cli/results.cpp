#include "src/cli/results.h"

#include <cstdio>

namespace terrainfo::cli {

void PrintChannelResult(const app::ChannelJobResult& r, bool quiet) {
  if (!r.wrote || quiet) return;
  std::fprintf(stderr, "terrainfo: I(V;Z) = %.6f bits, %zu/%zu triangles seen, %.1f s\n",
               r.mutual_information_bits, r.seen_triangles, r.triangles, r.seconds);
}

void PrintEnhanceResult(const app::EnhanceResult& r, bool quiet) {
  if (quiet) return;
  std::fprintf(
      stderr, "terrainfo enhance: %s, %s mode, L = %.4f, %zu texture(s), %.1f s; outputs in %s\n",
      r.measure.c_str(), r.mode.c_str(), r.mean_grey, r.textures.size(), r.seconds, r.out.c_str());
}

void PrintReportResult(const app::ReportResult& r, bool quiet, bool print_path) {
  if (print_path) std::printf("terrainfo report: %s\n", r.index.c_str());
  if (!quiet) {
    std::fprintf(stderr, "terrainfo report: %zu triangles in the viewer (of %zu%s)\n",
                 r.viewer_triangles, r.triangles,
                 r.decimated ? ", decimated by vertex clustering" : "");
  }
}

}  // namespace terrainfo::cli
