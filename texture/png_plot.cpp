// PNG line charts (texture/png_plot.h).
#include "texture/png_plot.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "src/core/error.h"
#include "src/core/text.h"

namespace terrainfo {
namespace {

constexpr float kPalette[10][3] = {
    {0.12f, 0.47f, 0.71f}, {1.00f, 0.50f, 0.05f}, {0.17f, 0.63f, 0.17f}, {0.84f, 0.15f, 0.16f},
    {0.58f, 0.40f, 0.74f}, {0.55f, 0.34f, 0.29f}, {0.89f, 0.47f, 0.76f}, {0.50f, 0.50f, 0.50f},
    {0.74f, 0.74f, 0.13f}, {0.09f, 0.75f, 0.81f}};

struct Axis {
  double lo, hi, step;
};

// A 1/2/5 × 10^k step giving about six ticks, and the range widened to whole steps.
Axis MakeAxis(double lo, double hi, double fixed_lo, double fixed_hi) {
  if (std::isfinite(fixed_lo)) lo = fixed_lo;
  if (std::isfinite(fixed_hi)) hi = fixed_hi;
  if (!std::isfinite(lo) || !std::isfinite(hi)) lo = 0, hi = 1;
  if (hi <= lo) hi = lo + (lo == 0 ? 1 : std::abs(lo));
  const double raw = (hi - lo) / 6, mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * mag >= raw) {
      step = m * mag;
      break;
    }
  }
  if (!std::isfinite(fixed_lo)) lo = std::floor(lo / step) * step;
  if (!std::isfinite(fixed_hi)) hi = std::ceil(hi / step) * step;
  return {lo, hi, step};
}

class Canvas {
 public:
  Canvas(int w, int h) : buf_(OIIO::ImageSpec(w, h, 3, OIIO::TypeDesc::UINT8)) {
    const float white[3] = {1, 1, 1};
    OIIO::ImageBufAlgo::fill(buf_, white);
  }
  void Line(double x0, double y0, double x1, double y1, const float* c, int width = 1) {
    for (int d = 0; d < width; ++d) {
      const double o = d - (width - 1) / 2.0;
      const bool steep = std::abs(y1 - y0) > std::abs(x1 - x0);
      OIIO::ImageBufAlgo::render_line(
          buf_, int(std::lround(x0 + (steep ? o : 0))), int(std::lround(y0 + (steep ? 0 : o))),
          int(std::lround(x1 + (steep ? o : 0))), int(std::lround(y1 + (steep ? 0 : o))), {c, 3});
    }
  }
  void Box(int x0, int y0, int x1, int y1, const float* c, bool fill) {
    OIIO::ImageBufAlgo::render_box(buf_, x0, y0, x1, y1, {c, 3}, fill);
  }
  void Text(int x, int y, const std::string& s, int size, OIIO::ImageBufAlgo::TextAlignX ax) {
    if (!font_ok_ || s.empty()) return;
    const float black[3] = {0.1f, 0.1f, 0.1f};
    font_ok_ = OIIO::ImageBufAlgo::render_text(buf_, x, y, s, size, "DejaVuSans", {black, 3}, ax);
  }
  void Save(const std::string& path) {
    if (!buf_.write(path, OIIO::TypeDesc::UINT8, "png")) {
      throw IoError(path + ": cannot write the PNG plot: " + buf_.geterror());
    }
  }

 private:
  OIIO::ImageBuf buf_;
  bool font_ok_ = true;
};

std::string Label(double v, double step) {
  if (std::abs(v) < step * 1e-9) v = 0;
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", v);
  return text;
}

}  // namespace

void WritePngLinePlot(const std::string& path, const std::vector<Series>& series,
                      const PlotOptions& o) {
  if (o.log2_x) throw std::invalid_argument("PNG plot: log2 x axis not supported");
  if (o.width < 200 || o.height < 150) throw std::invalid_argument("PNG plot: image too small");
  double xlo = INFINITY, xhi = -INFINITY, ylo = INFINITY, yhi = -INFINITY;
  for (const Series& s : series) {
    if (s.x.size() != s.y.size()) throw std::invalid_argument("PNG plot: x and y sizes differ");
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      xlo = std::min(xlo, s.x[i]), xhi = std::max(xhi, s.x[i]);
      ylo = std::min(ylo, s.y[i]), yhi = std::max(yhi, s.y[i]);
    }
  }
  const Axis ax = MakeAxis(xlo, xhi, o.x_min, o.x_max), ay = MakeAxis(ylo, yhi, o.y_min, o.y_max);
  const int left = 70, right = o.width - 250, top = 40, bottom = o.height - 55;
  const auto px = [&](double x) { return left + (x - ax.lo) / (ax.hi - ax.lo) * (right - left); };
  const auto py = [&](double y) { return bottom - (y - ay.lo) / (ay.hi - ay.lo) * (bottom - top); };
  Canvas c(o.width, o.height);
  const float grid[3] = {0.9f, 0.9f, 0.9f}, frame[3] = {0.2f, 0.2f, 0.2f};
  using AX = OIIO::ImageBufAlgo::TextAlignX;
  for (double t = ax.lo; t <= ax.hi + ax.step * 1e-9; t += ax.step) {
    c.Line(px(t), top, px(t), bottom, grid);
    c.Line(px(t), bottom, px(t), bottom + 5, frame);
    c.Text(int(px(t)), bottom + 20, Label(t, ax.step), 12, AX::Center);
  }
  for (double t = ay.lo; t <= ay.hi + ay.step * 1e-9; t += ay.step) {
    c.Line(left, py(t), right, py(t), grid);
    c.Line(left - 5, py(t), left, py(t), frame);
    c.Text(left - 8, int(py(t)) + 4, Label(t, ay.step), 12, AX::Right);
  }
  c.Box(left, top, right, bottom, frame, false);
  for (size_t k = 0; k < series.size(); ++k) {
    const float* col = kPalette[k % 10];
    const Series& s = series[k];
    bool have = false;
    double x0 = 0, y0 = 0;
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      const double x = std::clamp(px(s.x[i]), double(left), double(right));
      const double y = std::clamp(py(s.y[i]), double(top), double(bottom));
      if (have) c.Line(x0, y0, x, y, col, 2);
      if (o.markers) c.Box(int(x) - 2, int(y) - 2, int(x) + 2, int(y) + 2, col, true);
      x0 = x, y0 = y, have = true;
    }
    const int ly = top + 10 + 20 * int(k);
    c.Line(right + 12, ly, right + 36, ly, col, 3);
    c.Text(right + 42, ly + 5, s.name, 12, AX::Left);
  }
  c.Text(o.width / 2, 25, o.title, 15, AX::Center);
  c.Text((left + right) / 2, o.height - 15, o.x_label, 13, AX::Center);
  c.Text(8, top - 10, o.y_label, 13, AX::Left);
  c.Save(path);
}

}  // namespace terrainfo
