#include "src/render/scene_style.h"

#include <algorithm>
#include <cmath>

#include "texture/blend.h"

namespace terrainfo {

std::array<uint8_t, 3> SrgbColour(const std::array<double, 3>& c) {
  const SrgbCodec codec;
  return {codec.Encode(c[0]), codec.Encode(c[1]), codec.Encode(c[2])};
}

std::vector<std::array<uint8_t, 3>> ThermalColours(const std::vector<double>& grey) {
  const SrgbCodec codec;
  std::vector<std::array<uint8_t, 3>> out;
  out.reserve(grey.size());
  for (const double g : grey) {
    const Rgb c = std::isfinite(g) ? Thermal(g) : Rgb{0.02, 0.02, 0.02};
    out.push_back({codec.Encode(c[0]), codec.Encode(c[1]), codec.Encode(c[2])});
  }
  return out;
}

std::vector<RenderMarker> ColouredMarkers(const std::vector<Vec3d>& centres,
                                          const std::vector<double>& values, double radius_m) {
  double lo = INFINITY, hi = -INFINITY;
  for (double v : values)
    if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  const SrgbCodec codec;
  std::vector<RenderMarker> markers(centres.size());
  for (size_t k = 0; k < centres.size(); ++k) {
    const double s = !std::isfinite(values[k]) ? -1 : hi > lo ? (values[k] - lo) / (hi - lo) : 0.5;
    const Rgb c = s < 0 ? Rgb{0.05, 0.05, 0.05} : Thermal(s);
    markers[k].center = centres[k];
    markers[k].radius_m = radius_m;
    markers[k].color = {codec.Encode(c[0]), codec.Encode(c[1]), codec.Encode(c[2])};
  }
  return markers;
}

Camera OverviewCamera(const Vec3d& center, double reach_m, int width, int height, double fov_deg) {
  const Vec3d dir = Vec3d{0.55, -0.65, 0.52}.Normalized();
  const double dist = reach_m / std::sin(0.5 * fov_deg * M_PI / 180.0) * 1.05;
  return LookAtCamera("overview", center + dir * dist, center, {0, 0, 1}, fov_deg, width, height);
}

void DrawColourBar(Image8& img, bool thermal) {
  const int w = std::max(8, img.width / 40), h = img.height / 2;
  const int x0 = img.width - 2 * w, y0 = img.height / 4;
  const SrgbCodec codec;
  for (int y = y0 - 1; y <= y0 + h; ++y) {
    for (int x = x0 - 1; x <= x0 + w; ++x) {
      if (x < 0 || y < 0 || x >= img.width || y >= img.height) continue;
      uint8_t* p = img.At(x, y);
      const bool frame = x == x0 - 1 || x == x0 + w || y == y0 - 1 || y == y0 + h;
      const double g = 1.0 - static_cast<double>(y - y0) / std::max(1, h - 1);
      const Rgb c = thermal ? Thermal(std::clamp(g, 0.0, 1.0))
                            : Rgb{SrgbToLinear(g), SrgbToLinear(g), SrgbToLinear(g)};
      for (int k = 0; k < 3; ++k) p[k] = frame ? 0 : codec.Encode(c[static_cast<size_t>(k)]);
      p[3] = 255;
    }
  }
}

}  // namespace terrainfo
