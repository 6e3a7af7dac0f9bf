#pragma once
// Reading back a `terrainfo channel` output folder (docs/cli.md): the input its summary.json
// records, one measure column of polygonal.csv, and the check of an orthophoto draped on a DEM.
// Shared by the channel, enhance and render jobs.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "src/app/input.h"

namespace terrainfo::app {

// Checks that `texture` can be draped on the DEM of `input` (InputError otherwise: a mesh input,
// an unreadable image, an unsupported pixel format, no overlap) and returns what summary.json
// records under input.texture: path (absolute), size, bands, crs_name, reprojected, coverage.
nlohmann::json CheckDrapedTexture(const std::string& texture, const JobInput& input);

// The input a `terrainfo channel` folder records in its summary.json, with the mesh import
// options it was read with (InputError when it records none or the input is gone).
InputOptions InputOfChannelFolder(const std::filesystem::path& dir, const nlohmann::json& summary);

// One column of polygonal.csv ("i1", "i2", ...), NaN for unseen triangles (empty fields, or an
// earlier version's nan); InputError for a missing file or column, a bad number or a row count
// other than `triangles`.
std::vector<double> ReadMeasureColumn(const std::filesystem::path& csv, const std::string& column,
                                      size_t triangles);

}  // namespace terrainfo::app
