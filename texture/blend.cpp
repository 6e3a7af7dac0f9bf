// Texture blending modes of docs/method.md §6 and the histogram-equalisation baseline.
#include "texture/blend.h"

#include <algorithm>
#include <cmath>

#include "src/core/error.h"
#include "src/core/text.h"

namespace terrainfo {
namespace {

constexpr std::array<std::pair<BlendMode, const char*>, 7> kModes = {{
    {BlendMode::kGrey, "grey"},
    {BlendMode::kThermal, "thermal"},
    {BlendMode::kMultiply, "multiply"},
    {BlendMode::kOverlay, "overlay"},
    {BlendMode::kSoftLight, "softlight"},
    {BlendMode::kLuminosity, "luminosity"},
    {BlendMode::kEqualize, "equalize"},
}};

double Clamp01(double v) { return std::clamp(v, 0.0, 1.0); }

double Overlay(double base, double g) {
  return base <= 0.5 ? 2.0 * base * g : 1.0 - 2.0 * (1.0 - base) * (1.0 - g);
}

// W3C Compositing and Blending Level 1, soft-light: backdrop b, source s.
double SoftLight(double b, double s) {
  if (s <= 0.5) return b - (1.0 - 2.0 * s) * b * (1.0 - b);
  const double d = b <= 0.25 ? ((16.0 * b - 12.0) * b + 4.0) * b : std::sqrt(b);
  return b + (2.0 * s - 1.0) * (d - b);
}

// W3C SetLum + ClipColor, with Rec. 709 luminance.
Rgb SetLuminance(const Rgb& c, double l) {
  const double d = l - Luminance(c);
  Rgb r = {c[0] + d, c[1] + d, c[2] + d};
  const double lum = Luminance(r);
  const double lo = std::min({r[0], r[1], r[2]}), hi = std::max({r[0], r[1], r[2]});
  for (double& v : r) {
    if (lo < 0.0 && lum - lo > 0.0) v = lum + (v - lum) * lum / (lum - lo);
    if (hi > 1.0 && hi - lum > 0.0) v = lum + (v - lum) * (1.0 - lum) / (hi - lum);
  }
  return r;
}

Rgb Mix(const Rgb& t, const Rgb& b, double o) {
  return {(1 - o) * t[0] + o * b[0], (1 - o) * t[1] + o * b[1], (1 - o) * t[2] + o * b[2]};
}

}  // namespace

const char* BlendModeName(BlendMode mode) {
  for (const auto& [m, name] : kModes) {
    if (m == mode) return name;
  }
  return "?";
}

std::optional<BlendMode> ParseBlendMode(std::string_view name) {
  for (const auto& [m, n] : kModes) {
    if (name == n) return m;
  }
  return std::nullopt;
}

void BlendOptions::Check() const {
  if (!(weight >= 0.0 && weight <= 1.0)) {
    throw FieldError("weight", FormatDouble(weight), "expected a blend weight from 0 to 1");
  }
  if (!(opacity >= 0.0 && opacity <= 1.0)) {
    throw FieldError("opacity", FormatDouble(opacity), "expected an opacity from 0 to 1");
  }
  if (!(mean_grey > 0.0) || !std::isfinite(mean_grey)) {
    ThrowInput("mean grey " + FormatDouble(mean_grey),
               "the surface's mean grey L must be positive (every triangle is black: the "
               "measure is constant at its darkest?)");
  }
}

Rgb Thermal(double g) {
  const double x = Clamp01(g) * 4.0;
  if (x <= 1.0) return {0.0, x, 1.0};        // blue -> cyan
  if (x <= 2.0) return {0.0, 1.0, 2.0 - x};  // cyan -> green
  if (x <= 3.0) return {x - 2.0, 1.0, 0.0};  // green -> yellow
  return {1.0, 4.0 - x, 0.0};                // yellow -> red
}

double Luminance(const Rgb& c) { return 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2]; }

double SrgbToLinear(double s) {
  return s <= 0.04045 ? s / 12.92 : std::pow((s + 0.055) / 1.055, 2.4);
}

double LinearToSrgb(double l) {
  l = Clamp01(l);
  return l <= 0.0031308 ? 12.92 * l : 1.055 * std::pow(l, 1.0 / 2.4) - 0.055;
}

Rgb BlendColor(const Rgb& t, double g, const BlendOptions& o) {
  switch (o.mode) {
    case BlendMode::kGrey: {
      const double f = 1.0 + o.weight * (g / o.mean_grey - 1.0);
      return {t[0] * f, t[1] * f, t[2] * f};
    }
    case BlendMode::kThermal: return Mix(t, Thermal(g), o.weight);
    case BlendMode::kMultiply: return Mix(t, {t[0] * g, t[1] * g, t[2] * g}, o.opacity);
    case BlendMode::kOverlay:
      return Mix(t, {Overlay(t[0], g), Overlay(t[1], g), Overlay(t[2], g)}, o.opacity);
    case BlendMode::kSoftLight:
      return Mix(t, {SoftLight(t[0], g), SoftLight(t[1], g), SoftLight(t[2], g)}, o.opacity);
    case BlendMode::kLuminosity: return Mix(t, SetLuminance(t, g), o.opacity);
    case BlendMode::kEqualize: return t;
  }
  return t;
}

Image8 EqualizeImage(const Image8& image, double opacity) {
  const int c = image.channels;
  const bool colour = c >= 3;
  const size_t n = image.NumPixels();
  auto luma = [&](const uint8_t* p) {
    return colour ? static_cast<int>(std::lround(0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2]))
                  : static_cast<int>(p[0]);
  };
  auto opaque = [&](const uint8_t* p) { return !image.HasAlpha() || p[c - 1] != 0; };
  std::array<uint64_t, 256> hist{};
  for (size_t k = 0; k < n; ++k) {
    const uint8_t* p = image.pixels.data() + k * static_cast<size_t>(c);
    if (opaque(p)) ++hist[static_cast<size_t>(std::clamp(luma(p), 0, 255))];
  }
  // Classic equalisation: map = round(255 · (cdf − cdf_min) / (N − cdf_min)).
  std::array<double, 256> map{};
  uint64_t total = 0, cdf_min = 0, cdf = 0;
  for (uint64_t h : hist) total += h;
  for (size_t v = 0; v < 256; ++v) {
    if (cdf_min == 0 && hist[v] > 0) cdf_min = hist[v];
    cdf += hist[v];
    map[v] = total > cdf_min
                 ? 255.0 * static_cast<double>(cdf - cdf_min) / static_cast<double>(total - cdf_min)
                 : static_cast<double>(v);
  }
  Image8 out = image;
  for (size_t k = 0; k < n; ++k) {
    const uint8_t* p = image.pixels.data() + k * static_cast<size_t>(c);
    if (!opaque(p)) continue;
    uint8_t* q = out.pixels.data() + k * static_cast<size_t>(c);
    const int y = std::clamp(luma(p), 0, 255);
    const double target = map[static_cast<size_t>(y)];
    const int bands = colour ? 3 : 1;
    for (int b = 0; b < bands; ++b) {
      const double eq = y > 0 ? std::min(255.0, p[b] * target / y) : target;
      q[b] = static_cast<uint8_t>(std::lround((1.0 - opacity) * p[b] + opacity * eq));
    }
  }
  return out;
}

SrgbCodec::SrgbCodec() {
  for (int v = 0; v < 256; ++v) decode_[static_cast<size_t>(v)] = SrgbToLinear(v / 255.0);
  const size_t last = encode_.size() - 1;
  for (size_t k = 0; k <= last; ++k) {
    encode_[k] = static_cast<uint8_t>(
        std::lround(255.0 * LinearToSrgb(static_cast<double>(k) / static_cast<double>(last))));
  }
}

uint8_t SrgbCodec::Encode(double linear) const {
  const double x = Clamp01(linear) * static_cast<double>(encode_.size() - 1);
  return encode_[static_cast<size_t>(x + 0.5)];
}

}  // namespace terrainfo
