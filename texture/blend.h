#pragma once
// Blending a grey value g into a texture colour T (docs/method.md §6), texel by texel.
//
// Contract. T is linear RGB in [0, 1] (8-bit sRGB texels are decoded first, results encoded
// back); g ∈ [0, 1] is the display grey of a measure (GreyValue, texture/shading.h); L > 0 is the
// area-weighted mean of g over the surface. Modes (w = weight, o = opacity):
//   grey        T·(1 + w·(g/L − 1))             keeps the mean luminance (Σ area·T·g/L = Σ area·T
//                                                for a uniform T); not clamped here
//   thermal     (1 − w)·T + w·thermal(g)        thermal: blue→cyan→green→yellow→red in four equal
//                                                segments of g (g = 0 blue, g = 1 red)
//   multiply    (1 − o)·T + o·T·g
//   overlay     (1 − o)·T + o·(T ≤ ½ ? 2·T·g : 1 − 2·(1 − T)·(1 − g))     per channel
//   softlight   (1 − o)·T + o·B, B the W3C compositing soft light of backdrop T, source g
//   luminosity  (1 − o)·T + o·SetLum(T, g)       T with its luminance replaced by g (hue and
//                                                saturation kept, W3C ClipColor)
//   equalize    the image-space baseline: histogram equalisation of the texture alone
//   (EqualizeImage)
// Luminance is Rec. 709 on linear RGB: 0.2126 R + 0.7152 G + 0.0722 B.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "src/core/image.h"

namespace terrainfo {

enum class BlendMode { kGrey, kThermal, kMultiply, kOverlay, kSoftLight, kLuminosity, kEqualize };

// "grey", "thermal", "multiply", "overlay", "softlight", "luminosity", "equalize".
const char* BlendModeName(BlendMode mode);
std::optional<BlendMode> ParseBlendMode(std::string_view name);

using Rgb = std::array<double, 3>;

struct BlendOptions {
  BlendMode mode = BlendMode::kGrey;
  double weight = 1.0;     // w of grey and thermal, in [0, 1]
  double opacity = 1.0;    // o of multiply, overlay, softlight, luminosity and equalize, in [0, 1]
  double mean_grey = 1.0;  // L: area-weighted mean of g over the surface, > 0
  void Check() const;      // FieldError naming weight or opacity; InputError for the mean grey
};

Rgb Thermal(double g);
double Luminance(const Rgb& c);
double SrgbToLinear(double srgb);  // both on [0, 1]
double LinearToSrgb(double linear);

// The blended colour of texture colour t (linear) and grey g (see the contract). Equalize returns
// t unchanged (it does not depend on g).
Rgb BlendColor(const Rgb& t, double g, const BlendOptions& options);

// Histogram equalisation of the texture alone: the 8-bit luma Y' = 0.2126 R' + 0.7152 G' +
// 0.0722 B' of the sRGB-coded pixels (alpha 0 excluded) is mapped through its cumulative histogram
// onto 0..255 and every pixel scaled to its new luma (a black pixel becomes grey), then mixed with
// the original at `opacity`. Alpha is kept.
Image8 EqualizeImage(const Image8& image, double opacity);

// Fast 8-bit encode/decode for baking: decode by table, encode by a 16384-entry table.
class SrgbCodec {
 public:
  SrgbCodec();
  double Decode(uint8_t v) const { return decode_[v]; }
  uint8_t Encode(double linear) const;

 private:
  std::array<double, 256> decode_{};
  std::array<uint8_t, 16385> encode_{};
};

}  // namespace terrainfo
