#pragma once
// A raster (PNG) version of the SVG line charts (texture/svg_plot.h), for viewers that show no
// SVG: the same series and options, linear axes only, drawn with OpenImageIO. Frame, grid lines
// and ticks at 1/2/5 × 10^k steps, one coloured polyline (and optional square markers) per
// series, and — when OpenImageIO can find the DejaVu Sans font — title, axis labels, tick labels
// and a legend. Without a font the chart is drawn without text (the SVG always has it).
#include <string>
#include <vector>

#include "texture/svg_plot.h"

namespace terrainfo {

// Writes the chart as an 8-bit RGB PNG (options.width × options.height). log2_x is not
// supported (std::invalid_argument); IoError when the file cannot be written.
void WritePngLinePlot(const std::string& path, const std::vector<Series>& series,
                      const PlotOptions& options);

}  // namespace terrainfo
