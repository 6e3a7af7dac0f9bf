// SVG line charts (texture/svg_plot.h).
#include "texture/svg_plot.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string_view>

#include "src/core/error.h"

namespace terrainfo {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void AppendEscaped(std::string& out, std::string_view text) {
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
}

// A coordinate: fixed, 2 decimals, C format (std::to_chars ignores the locale).
void AppendCoord(std::string& out, double v) {
  if (std::abs(v) < 0.005) v = 0;  // no "-0.00"
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, 2);
  out.append(buf, r.ptr);
}

// A tick label: the shortest text that reads back to v.
std::string TickLabel(double v) {
  if (v == 0) v = 0;  // -0 → 0
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

// Tableau 10, then golden-angle hues (HSL, s = 0.6, l = 0.45) for further series.
std::string Colour(size_t index) {
  static constexpr const char* kPalette[] = {"#4e79a7", "#f28e2b", "#e15759", "#76b7b2", "#59a14f",
                                             "#edc948", "#b07aa1", "#ff9da7", "#9c755f", "#bab0ac"};
  constexpr size_t kCount = sizeof kPalette / sizeof kPalette[0];
  if (index < kCount) return kPalette[index];
  const double h = std::fmod(static_cast<double>(index - kCount) * 137.508 + 15.0, 360.0) / 60.0;
  const double s = 0.6, l = 0.45;
  const double c = (1 - std::abs(2 * l - 1)) * s;
  const double x = c * (1 - std::abs(std::fmod(h, 2.0) - 1));
  double rgb[3] = {0, 0, 0};
  const int sector = static_cast<int>(h) % 6;
  const int order[6][3] = {{0, 1, 2}, {1, 0, 2}, {2, 0, 1}, {2, 1, 0}, {1, 2, 0}, {0, 2, 1}};
  // order[sector] says which of (c, x, 0) goes to r, g, b.
  const double parts[3] = {c, x, 0};
  for (int k = 0; k < 3; ++k) rgb[k] = parts[order[sector][k]];
  const double m = l - c / 2;
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", static_cast<int>(std::lround((rgb[0] + m) * 255)),
                static_cast<int>(std::lround((rgb[1] + m) * 255)),
                static_cast<int>(std::lround((rgb[2] + m) * 255)));
  return buf;
}

// 10^e, exact for |e| <= 22.
double Pow10(int e) {
  double p = 1;
  for (int k = 0; k < std::abs(e); ++k) p *= 10;
  return e >= 0 ? p : 1 / p;
}

// k·m·10^e computed so that it is the double nearest the decimal value (prints shortest).
double StepMultiple(long long k, int m, int e) {
  const double km = static_cast<double>(k) * m;
  return e >= 0 ? km * Pow10(e) : km / Pow10(-e);
}

struct NiceStep {
  int m = 1, e = 0;  // step = m·10^e, m ∈ {1, 2, 5}
  double Value() const { return StepMultiple(1, m, e); }
};

NiceStep ChooseStep(double span) {
  const double raw = span / 5;
  int e = static_cast<int>(std::floor(std::log10(raw)));
  const double f = raw / std::pow(10.0, e);
  int m = f < 1.5 ? 1 : f < 3.5 ? 2 : f < 7.5 ? 5 : 10;
  if (m == 10) {
    m = 1;
    ++e;
  }
  return {m, e};
}

// One axis in display units u (x itself, or log2 x), mapped to [0, 1] over [lo, hi].
struct Axis {
  bool log2 = false;
  double lo = 0, hi = 1;
  std::vector<double> ticks;  // data units
  double ToUnits(double v) const { return log2 ? std::log2(v) : v; }
  bool Shows(double v) const { return std::isfinite(v) && (!log2 || v > 0); }
  double Fraction(double v) const { return (ToUnits(v) - lo) / (hi - lo); }
};

Axis MakeAxis(const std::vector<double>& data, bool log2, double want_min, double want_max,
              const std::vector<double>& explicit_ticks, const char* name) {
  Axis a;
  a.log2 = log2;
  auto check_explicit = [&](double v, const char* which) {
    if (std::isnan(v)) return kNaN;
    if (!std::isfinite(v) || (log2 && v <= 0)) {
      throw std::invalid_argument(std::string("SvgLinePlot: ") + name + "_" + which +
                                  " is not a finite value the axis can show");
    }
    return a.ToUnits(v);
  };
  const double fixed_lo = check_explicit(want_min, "min"),
               fixed_hi = check_explicit(want_max, "max");
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const double v : data) {
    if (!a.Shows(v)) continue;
    lo = std::min(lo, a.ToUnits(v));
    hi = std::max(hi, a.ToUnits(v));
  }
  if (!std::isnan(fixed_lo)) lo = fixed_lo;
  if (!std::isnan(fixed_hi)) hi = fixed_hi;
  if (!std::isnan(fixed_lo) && !std::isnan(fixed_hi) && !(fixed_lo < fixed_hi)) {
    throw std::invalid_argument(std::string("SvgLinePlot: empty or inverted ") + name + " range");
  }
  if (lo > hi) {  // no data: a default range
    lo = std::isnan(fixed_hi) ? (std::isnan(fixed_lo) ? 0.0 : fixed_lo) : fixed_hi - 1;
    hi = std::isnan(fixed_hi) ? lo + 1 : fixed_hi;
  } else if (lo == hi) {  // one value: widen the free sides
    const double half = log2 ? 0.5 : (lo == 0 ? 1.0 : 0.1 * std::abs(lo));
    if (std::isnan(fixed_lo)) lo -= half;
    if (std::isnan(fixed_hi)) hi += half;
    if (lo == hi) hi = lo + 2 * half;
  }
  NiceStep step = ChooseStep(hi - lo);
  if (log2) {
    const double pad = 0.05 * (hi - lo);
    if (std::isnan(fixed_lo)) lo -= pad;
    if (std::isnan(fixed_hi)) hi += pad;
  } else {
    // Widen the free sides to multiples of the step.
    const double s = step.Value();
    if (std::isnan(fixed_lo))
      lo = StepMultiple(static_cast<long long>(std::floor(lo / s + 1e-9)), step.m, step.e);
    if (std::isnan(fixed_hi))
      hi = StepMultiple(static_cast<long long>(std::ceil(hi / s - 1e-9)), step.m, step.e);
    step = ChooseStep(hi - lo);
  }
  a.lo = lo;
  a.hi = hi;
  const double eps = 1e-9 * (hi - lo);
  if (!explicit_ticks.empty()) {
    for (const double t : explicit_ticks) {
      if (a.Shows(t) && a.ToUnits(t) >= lo - eps && a.ToUnits(t) <= hi + eps) a.ticks.push_back(t);
    }
  } else if (log2) {
    const long long k0 = static_cast<long long>(std::ceil(lo - 1e-9));
    const long long k1 = static_cast<long long>(std::floor(hi + 1e-9));
    const long long every = std::max(1LL, (k1 - k0 + 10) / 10);
    for (long long k = k0; k <= k1; k += every)
      a.ticks.push_back(std::ldexp(1.0, static_cast<int>(k)));
  } else {
    const double s = step.Value();
    const long long k0 = static_cast<long long>(std::ceil(lo / s - 1e-9));
    const long long k1 = static_cast<long long>(std::floor(hi / s + 1e-9));
    for (long long k = k0; k <= k1; ++k) a.ticks.push_back(StepMultiple(k, step.m, step.e));
  }
  return a;
}

size_t CodePoints(const std::string& s) {
  size_t n = 0;
  for (const char c : s) n += (static_cast<unsigned char>(c) & 0xC0) != 0x80;
  return n;
}

}  // namespace

std::string SvgLinePlot(const std::vector<Series>& series, const PlotOptions& options) {
  if (options.width < 200 || options.height < 150) {
    throw std::invalid_argument("SvgLinePlot: image smaller than 200 x 150");
  }
  std::vector<double> xs, ys;
  for (const Series& s : series) {
    if (s.x.size() != s.y.size()) {
      throw std::invalid_argument("SvgLinePlot: series '" + s.name + "' has " +
                                  std::to_string(s.x.size()) + " x and " +
                                  std::to_string(s.y.size()) + " y values");
    }
    for (size_t i = 0; i < s.x.size(); ++i) {
      // Only points that are drawn decide the ranges.
      if (std::isfinite(s.x[i]) && std::isfinite(s.y[i]) && (!options.log2_x || s.x[i] > 0)) {
        xs.push_back(s.x[i]);
        ys.push_back(s.y[i]);
      }
    }
  }
  const Axis ax = MakeAxis(xs, options.log2_x, options.x_min, options.x_max, options.x_ticks, "x");
  const Axis ay = MakeAxis(ys, false, options.y_min, options.y_max, options.y_ticks, "y");

  // Layout.
  const double width = options.width, height = options.height;
  size_t longest = 0;
  for (const Series& s : series) longest = std::max(longest, CodePoints(s.name));
  const double left = 72, top = options.title.empty() ? 20 : 44, bottom = 56;
  double legend_w = series.empty() ? 0 : 44 + 7.0 * static_cast<double>(longest);
  legend_w = std::min(legend_w, std::max(0.0, width - left - 20 - 100));
  const double right = 20 + legend_w;
  const double pw = width - left - right, ph = height - top - bottom;
  auto px = [&](double x) { return left + ax.Fraction(x) * pw; };
  auto py = [&](double y) { return top + (1 - ay.Fraction(y)) * ph; };

  std::string o;
  o.reserve(4096);
  auto coord = [&o](double v) { AppendCoord(o, v); };
  auto attr = [&](const char* name, double v) {
    o += ' ';
    o += name;
    o += "=\"";
    coord(v);
    o += '"';
  };
  o += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  o += "<svg xmlns=\"http://www.w3.org/2000/svg\"";
  attr("width", width);
  attr("height", height);
  o += " viewBox=\"0 0 ";
  coord(width);
  o += ' ';
  coord(height);
  o += "\" font-family=\"sans-serif\">\n";
  if (!options.title.empty()) {
    o += "<title>";
    AppendEscaped(o, options.title);
    o += "</title>\n";
  }
  // The clip area is 4 px larger than the frame so markers on the edge stay whole.
  o += "<defs><clipPath id=\"plot-area\"><rect";
  attr("x", left - 4);
  attr("y", top - 4);
  attr("width", pw + 8);
  attr("height", ph + 8);
  o += "/></clipPath></defs>\n";
  o += "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";

  // Grid, ticks and tick labels.
  o += "<g class=\"grid\" stroke=\"#e3e3e3\" stroke-width=\"1\">\n";
  for (const double t : ax.ticks) {
    o += "<line";
    attr("x1", px(t));
    attr("y1", top);
    attr("x2", px(t));
    attr("y2", top + ph);
    o += "/>\n";
  }
  for (const double t : ay.ticks) {
    o += "<line";
    attr("x1", left);
    attr("y1", py(t));
    attr("x2", left + pw);
    attr("y2", py(t));
    o += "/>\n";
  }
  o += "</g>\n";
  o += "<rect class=\"frame\"";
  attr("x", left);
  attr("y", top);
  attr("width", pw);
  attr("height", ph);
  o += " fill=\"none\" stroke=\"#333333\" stroke-width=\"1\"/>\n";
  o += "<g class=\"x-ticks\" font-size=\"11\" text-anchor=\"middle\" fill=\"#333333\">\n";
  for (const double t : ax.ticks) {
    o += "<line";
    attr("x1", px(t));
    attr("y1", top + ph);
    attr("x2", px(t));
    attr("y2", top + ph + 5);
    o += " stroke=\"#333333\"/><text";
    attr("x", px(t));
    attr("y", top + ph + 18);
    o += '>';
    AppendEscaped(o, TickLabel(t));
    o += "</text>\n";
  }
  o += "</g>\n";
  o += "<g class=\"y-ticks\" font-size=\"11\" text-anchor=\"end\" fill=\"#333333\">\n";
  for (const double t : ay.ticks) {
    o += "<line";
    attr("x1", left - 5);
    attr("y1", py(t));
    attr("x2", left);
    attr("y2", py(t));
    o += " stroke=\"#333333\"/><text";
    attr("x", left - 8);
    attr("y", py(t) + 4);
    o += '>';
    AppendEscaped(o, TickLabel(t));
    o += "</text>\n";
  }
  o += "</g>\n";

  // Title and axis labels.
  if (!options.title.empty()) {
    o += "<text class=\"title\"";
    attr("x", left + pw / 2);
    attr("y", 26);
    o += " font-size=\"16\" text-anchor=\"middle\">";
    AppendEscaped(o, options.title);
    o += "</text>\n";
  }
  if (!options.x_label.empty()) {
    o += "<text class=\"x-label\"";
    attr("x", left + pw / 2);
    attr("y", height - 14);
    o += " font-size=\"13\" text-anchor=\"middle\">";
    AppendEscaped(o, options.x_label);
    o += "</text>\n";
  }
  if (!options.y_label.empty()) {
    const double x = 18, y = top + ph / 2;
    o += "<text class=\"y-label\"";
    attr("x", x);
    attr("y", y);
    o += " transform=\"rotate(-90 ";
    coord(x);
    o += ' ';
    coord(y);
    o += ")\" font-size=\"13\" text-anchor=\"middle\">";
    AppendEscaped(o, options.y_label);
    o += "</text>\n";
  }

  // Series.
  for (size_t k = 0; k < series.size(); ++k) {
    const Series& s = series[k];
    const std::string colour = Colour(k);
    std::vector<std::pair<double, double>> points;
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (ax.Shows(s.x[i]) && std::isfinite(s.y[i])) points.emplace_back(px(s.x[i]), py(s.y[i]));
    }
    o += "<g class=\"series\" clip-path=\"url(#plot-area)\">\n<polyline fill=\"none\" stroke=\"";
    o += colour;
    o += "\" stroke-width=\"2\" stroke-linejoin=\"round\" points=\"";
    for (size_t i = 0; i < points.size(); ++i) {
      if (i > 0) o += ' ';
      coord(points[i].first);
      o += ',';
      coord(points[i].second);
    }
    o += "\"/>\n";
    if (options.markers) {
      for (const auto& [x, y] : points) {
        o += "<circle";
        attr("cx", x);
        attr("cy", y);
        o += " r=\"3\" fill=\"" + colour + "\"/>\n";
      }
    }
    o += "</g>\n";
  }

  // Legend.
  if (!series.empty()) {
    o += "<g class=\"legend\" font-size=\"12\">\n";
    const double lx = left + pw + 16;
    for (size_t k = 0; k < series.size(); ++k) {
      const double ly = top + 10 + 20 * static_cast<double>(k);
      const std::string colour = Colour(k);
      o += "<line";
      attr("x1", lx);
      attr("y1", ly);
      attr("x2", lx + 22);
      attr("y2", ly);
      o += " stroke=\"" + colour + "\" stroke-width=\"2\"/><circle";
      attr("cx", lx + 11);
      attr("cy", ly);
      o += " r=\"3\" fill=\"" + colour + "\"/><text";
      attr("x", lx + 28);
      attr("y", ly + 4);
      o += '>';
      AppendEscaped(o, series[k].name);
      o += "</text>\n";
    }
    o += "</g>\n";
  }
  o += "</svg>\n";
  return o;
}

void WriteSvgLinePlot(const std::string& path, const std::vector<Series>& series,
                      const PlotOptions& options) {
  const std::string text = SvgLinePlot(series, options);
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) throw IoError(path + ": cannot open for writing");
  const bool wrote = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  const bool closed = std::fclose(f) == 0;
  if (!wrote || !closed) throw IoError(path + ": write failed (disk full?)");
}

}  // namespace terrainfo
