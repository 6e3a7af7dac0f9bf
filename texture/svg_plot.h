#pragma once
// A small SVG line-chart writer for the study and report plots (convergence, gain, coverage).
//
// The chart: a title on top, a rectangular plot area with a frame, tick marks, tick labels and
// light grid lines on both axes, an x label below and a y label (rotated) on the left, and a
// legend on the right listing every series with its colour. Each series is one <polyline> (drawn
// through its finite points in the given order, clipped to the plot area) plus a <circle> marker
// per point. Colours are distinct per series (the ten Tableau-10 colours, then golden-angle hues).
//
// Points with a non-finite x or y (and, on a log2 x axis, x <= 0) are skipped: the line joins
// the neighbouring points across the gap, and the point gets no marker. A series with no point left
// still gets its (empty) polyline and its legend entry.
//
// All text (title, labels, series names) is XML-escaped. Numbers are written in the C format
// whatever the global locale (std::to_chars): coordinates with 2 decimals, tick labels in the
// shortest form that reads back to the tick value (0.2, 640, 1e+06).
#include <limits>
#include <string>
#include <vector>

namespace terrainfo {

struct Series {
  std::string name;          // legend text
  std::vector<double> x, y;  // the points, drawn in this order; x.size() == y.size()
};

struct PlotOptions {
  std::string title, x_label, y_label;
  int width = 760, height = 480;  // whole image, pixels (at least 200 × 150)
  bool log2_x = false;            // x axis on a log2 scale (x <= 0 cannot be shown)
  // Axis ranges; NaN = from the data (a linear axis is widened to round tick values, a log2 axis
  // padded by 5 % of its span). On a log2 axis x_min/x_max are data values (not their log2).
  double x_min = std::numeric_limits<double>::quiet_NaN();
  double x_max = std::numeric_limits<double>::quiet_NaN();
  double y_min = std::numeric_limits<double>::quiet_NaN();
  double y_max = std::numeric_limits<double>::quiet_NaN();
  // Tick positions in data units; empty = automatic (linear: 1, 2 or 5 × 10^k steps, about 6
  // ticks; log2: the powers of two in the range). Ticks outside the range are not drawn.
  std::vector<double> x_ticks, y_ticks;
  bool markers = true;  // a circle at every drawn point
};

// The SVG document as text. Throws std::invalid_argument for a series whose x and y sizes differ,
// an image smaller than 200 × 150, or an empty or inverted explicit range.
std::string SvgLinePlot(const std::vector<Series>& series, const PlotOptions& options);

// Writes SvgLinePlot(series, options) to `path`; throws IoError when the file cannot be written.
void WriteSvgLinePlot(const std::string& path, const std::vector<Series>& series,
                      const PlotOptions& options);

}  // namespace terrainfo
