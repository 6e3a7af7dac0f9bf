// Display scaling and grey shading of information fields (docs/method.md §6), and grey PNG output.
#include "texture/shading.h"

#include <OpenImageIO/imageio.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <system_error>

#include "src/core/error.h"
#include "src/core/text.h"

namespace terrainfo {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void CheckClipFraction(double c) {
  if (!(c >= 0.0 && c < 1.0)) {
    ThrowInput("clip fraction " + FormatDouble(c),
               "out of range; expected 0 <= c < 1 (e.g. 0.001)");
  }
}

void CheckPower(double p) {
  if (!(p > 0.0) || !std::isfinite(p)) {
    ThrowInput("grey power " + FormatDouble(p),
               "not a positive number; expected p > 0 (e.g. 1, 2, 4)");
  }
}

// Where the quantile at fraction p of n sorted values lies: order statistic k plus frac of the
// step to k + 1 (linear interpolation between order statistics, the "type 7" rule).
struct QuantilePosition {
  size_t k = 0;
  double frac = 0;
};

QuantilePosition PositionOf(double p, size_t n) {
  const double h = p * static_cast<double>(n - 1);
  const size_t k = std::min(static_cast<size_t>(h), n - 1);
  return {k, h - static_cast<double>(k)};
}

// O(n): nth_element places order statistic k and the next one is the minimum of the rest. Only
// x[first, end) is searched, so after a call for k_lo the call for k_hi >= k_lo may start there.
double Quantile(std::vector<double>& x, size_t first, QuantilePosition at) {
  const auto begin = x.begin();
  std::nth_element(begin + static_cast<std::ptrdiff_t>(first),
                   begin + static_cast<std::ptrdiff_t>(at.k), x.end());
  if (at.frac == 0.0 || at.k + 1 == x.size()) return x[at.k];
  const double next = *std::min_element(begin + static_cast<std::ptrdiff_t>(at.k + 1), x.end());
  return x[at.k] + at.frac * (next - x[at.k]);
}

std::vector<double> FiniteValues(const std::vector<double>& values) {
  std::vector<double> finite;
  finite.reserve(values.size());
  for (double v : values) {
    if (std::isfinite(v)) finite.push_back(v);
  }
  return finite;
}

}  // namespace

// ±inf count as seen but take no part in the quantiles; they clamp to 1 and 0.
std::vector<double> ScaleToUnit(const std::vector<double>& values, double clip_fraction) {
  CheckClipFraction(clip_fraction);
  std::vector<double> x = FiniteValues(values);
  double q_lo = 0, q_hi = 0;
  if (!x.empty()) {
    const QuantilePosition lo = PositionOf(0.5 * clip_fraction, x.size());
    q_lo = Quantile(x, 0, lo);
    q_hi = Quantile(x, lo.k, PositionOf(1.0 - 0.5 * clip_fraction, x.size()));
  }
  const double range = q_hi - q_lo;
  std::vector<double> s(values.size());
  for (size_t i = 0; i < values.size(); ++i) {
    const double v = values[i];
    if (std::isnan(v))
      s[i] = kNaN;
    else if (!(range > 0))
      s[i] = 0.0;  // constant field
    else
      s[i] = std::clamp((v - q_lo) / range, 0.0, 1.0);
  }
  return s;
}

double GreyValue(double s, double power) {
  CheckPower(power);
  return std::pow(1.0 - std::clamp(s, 0.0, 1.0), power);
}

std::vector<double> GreyShading(const std::vector<double>& values, double power,
                                double clip_fraction) {
  CheckPower(power);
  std::vector<double> g = ScaleToUnit(values, clip_fraction);
  for (double& v : g) v = std::isnan(v) ? 0.0 : GreyValue(v, power);
  return g;
}

namespace {

std::vector<uint8_t> GreyAlphaPixels(const std::vector<double>& grey,
                                     const std::vector<uint8_t>& valid) {
  std::vector<uint8_t> px(2 * grey.size());
  for (size_t i = 0; i < grey.size(); ++i) {
    const double g = std::isnan(grey[i]) ? 0.0 : std::clamp(grey[i], 0.0, 1.0);
    px[2 * i] = valid[i] ? static_cast<uint8_t>(std::lround(255.0 * g)) : 0;
    px[2 * i + 1] = valid[i] ? 255 : 0;
  }
  return px;
}

// A hidden name beside the destination with the same extension, so OIIO keeps the format.
std::filesystem::path TemporaryName(const std::filesystem::path& path) {
  return path.parent_path() / ("." + path.stem().string() + ".partial-" +
                               std::to_string(::getpid()) + path.extension().string());
}

void WriteOrThrow(const std::string& path, const std::string& tmp, const OIIO::ImageSpec& spec,
                  const std::vector<uint8_t>& px) {
  auto out = OIIO::ImageOutput::create(path);
  if (!out) throw IoError(path + ": cannot create an image writer: " + OIIO::geterror());
  const bool ok =
      out->open(tmp, spec) && out->write_image(OIIO::TypeDesc::UINT8, px.data()) && out->close();
  if (!ok) throw IoError(path + ": cannot write image: " + out->geterror());
}

}  // namespace

// Written under a temporary name and renamed, so a failure leaves no partial PNG at `path`.
void WriteGreyPng(const std::string& path, int width, int height, const std::vector<double>& grey,
                  const std::vector<uint8_t>& valid) {
  const size_t n =
      static_cast<size_t>(std::max(width, 0)) * static_cast<size_t>(std::max(height, 0));
  if (width <= 0 || height <= 0 || grey.size() != n || valid.size() != n) {
    ThrowInput(path, "image " + std::to_string(width) + "x" + std::to_string(height) + " with " +
                         std::to_string(grey.size()) + " grey and " + std::to_string(valid.size()) +
                         " validity entries; expected width*height of each");
  }
  OIIO::ImageSpec spec(width, height, 2, OIIO::TypeDesc::UINT8);
  spec.channelnames = {"Y", "A"};
  spec.alpha_channel = 1;
  spec.attribute("oiio:UnassociatedAlpha", 1);  // grey is not premultiplied; store it as given
  const std::string tmp = TemporaryName(path).string();
  std::error_code ec;
  try {
    WriteOrThrow(path, tmp, spec, GreyAlphaPixels(grey, valid));
  } catch (...) {
    std::filesystem::remove(tmp, ec);
    throw;
  }
  std::error_code rename_ec;
  std::filesystem::rename(tmp, path, rename_ec);
  if (rename_ec) {
    std::filesystem::remove(tmp, ec);
    throw IoError(path + ": cannot move image into place: " + rename_ec.message());
  }
}

}  // namespace terrainfo
