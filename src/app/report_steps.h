#pragma once
// The steps of the report job (app/report.h): the run folders read back, the model's own colours,
// and the report's images and viewer data. Internal to src/app; app/report.cpp runs them in order.
#include <array>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "src/app/job.h"
#include "src/app/outputs.h"
#include "src/app/report.h"
#include "src/core/image.h"
#include "src/core/mesh.h"
#include "src/core/output_dir.h"
#include "src/report/base_colours.h"
#include "src/report/report_files.h"
#include "terrain/dem.h"

namespace terrainfo::app::report_job {

// --- The run folders (app/report_inputs.cpp) ---

// summary.json of a folder written by `terrainfo COMMAND`, given as options field `field`.
nlohmann::json ReadSummary(const std::string& dir, const std::string& field,
                           const std::string& command);
// Histogram of the finite values: {"lo", "hi", "counts"} (lo and hi null when there are none).
nlohmann::json Histogram(const std::vector<double>& values, int bins);
// viewpoints.csv: {"names", "measures"}; `centres` gets the camera centres (relative to `origin`).
nlohmann::json ReadViewpoints(const std::filesystem::path& path, const Vec3d& origin,
                              std::vector<float>& centres);
// bestviews.csv (or compare.csv's two sets): {"summary", "sets", "compare"}.
nlohmann::json ReadBestViews(const std::string& dir, const nlohmann::json& summary);
// The best views must come from this channel: same triangle count, views within viewpoints.csv.
void CheckSameChannel(const std::string& dir, const nlohmann::json& summary,
                      const nlohmann::json& best, const nlohmann::json& channel,
                      const nlohmann::json& viewpoints);
// The channel's cameras (cameras.json), centres relative to `origin`; null without the file.
nlohmann::json ReadCameras(const std::filesystem::path& path, const Vec3d& origin,
                           const nlohmann::json& viewpoints);
// Links to the files a run's summary.json lists.
nlohmann::json FileLinks(const std::string& dir, const nlohmann::json& summary);
// The channel's DEM, re-read (nullopt for a mesh input, or when the DEM is gone: warned).
std::optional<DemResult> ReadChannelDem(const nlohmann::json& summary, size_t triangles,
                                        const JobProgress& progress);

// Obscurances W (1 = open) of the viewer's mesh, with enhance's settings when its blend used
// obscurances, else the options'; nullopt when rays is 0.
struct Obscurances {
  std::vector<double> w;
  nlohmann::json info;  // report.json/data.js "obscurance"
};
std::optional<Obscurances> ComputeReportObscurance(const ReportOptions& options,
                                                   const nlohmann::json& enhance, const Mesh& mesh,
                                                   const JobProgress& progress);

// --- The model's own colours (app/report_viewer.cpp) ---

// The model's colours per triangle (docs/report.md, "Original texture"): a mesh input's textures,
// vertex colours or materials, or a DEM's orthophoto (options.texture, else the one the channel or
// enhance run draped); nullopt when the model has none.
struct BaseColours {
  std::array<std::vector<double>, 3> rgb;
  nlohmann::json source;
  std::vector<std::unique_ptr<Image8>> images;  // the textures (stable addresses for `sources`)
  ColourSources sources;
  bool textured = false;  // some triangles have a texture image
};
std::optional<BaseColours> ReadBaseColours(const ReportOptions& options,
                                           const nlohmann::json& channel,
                                           const nlohmann::json& enhance,
                                           const std::optional<DemResult>& dem, const Mesh& mesh,
                                           const JobProgress& progress);

// --- The report's files (app/report_viewer.cpp) ---

// Per-vertex display scale s in [0, 1] of a per-triangle field (docs/method.md §6: grey =
// (1 - s)^power); vertices no seen triangle touches get s = 1 (darkest).
std::vector<float> VertexScale(const Mesh& mesh, const std::vector<double>& per_triangle);
// Per-vertex RGBA (sRGB 8-bit; alpha 0 where the model has no colour) of per-triangle colours.
std::vector<uint8_t> VertexRgba(const Mesh& mesh, const std::vector<double>& r,
                                const std::vector<double>& g, const std::vector<double>& b);
// For DEM inputs: img/hillshade.png and the I1-I3 greys (power 4) as PNG rasters; returns
// data.js "dem_images".
nlohmann::json WriteDemImages(OutputDir& out, const DemResult& dem, const PolygonalTable& table);
// Copies `src` into the report folder as `name`.
void CopyInto(OutputDir& out, const std::filesystem::path& src, const std::string& name);
// The offscreen renders of terrainfo bestviews copied into img/: {"RANK": "img/FILE"}.
nlohmann::json CopyRenders(OutputDir& out, const std::string& dir, const nlohmann::json& summary);
// The viewer's textures written into img/ (JPEG) and embedded as buffers; data.js "textures".
nlohmann::json WriteViewerTextures(OutputDir& out, const std::vector<const Image8*>& images,
                                   std::vector<report::Buffer>& buffers);

}  // namespace terrainfo::app::report_job
