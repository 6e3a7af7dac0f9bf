#pragma once
// The files of terrainfo converge (docs/cli.md): converge.csv, the agreement plot converge.svg and
// the parts of summary.json that describe its rows and its input.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "src/app/converge.h"
#include "src/app/input.h"

namespace terrainfo::app {

// The clip fraction of the display scaling the measures are compared under (docs/method.md §6,
// ScaleToUnit).
constexpr double kClipFraction = 0.001;

// converge.csv: area,resolution,ms_per_view,pixels_per_visible_triangle,mutual_information_bits,
// seen_triangles,spearman_i1..i3,mad_i1..i3 (17 significant digits, nan for NaN).
std::string ConvergeCsv(const std::vector<ConvergeRow>& rows);

// One row as summary.json holds it (null for NaN).
nlohmann::json ConvergeRowJson(const ConvergeRow& row);

// summary.json "input": a DEM's grid, triangles, CRS and frame; a mesh's JobInput::Json and frame.
nlohmann::json ConvergeInputJson(const JobInput& input);

// converge.svg: Spearman of I1, I2, I3 against the resolution (log2), one line per area mode and
// measure, titled with the reference and the view set.
void WriteConvergePlot(const std::string& path, const std::vector<std::string>& areas,
                       const std::vector<int>& resolutions, const std::vector<ConvergeRow>& rows,
                       int reference_resolution, const std::string& reference_name,
                       const std::string& views_spec);

}  // namespace terrainfo::app
