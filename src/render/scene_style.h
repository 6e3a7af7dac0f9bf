#pragma once
// The looks of a render (docs/render.md): a measure as colours, viewpoints as coloured markers, the
// overview camera and the colour bar. The renderer draws what these build (render/renderer.h).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "src/core/camera.h"
#include "src/core/image.h"
#include "src/render/renderer.h"

namespace terrainfo {

// A linear RGB colour on [0, 1] as 8-bit sRGB.
std::array<uint8_t, 3> SrgbColour(const std::array<double, 3>& linear);

// Per triangle, the thermal colour (blue g = 0 ... red g = 1, texture/blend.h Thermal) of the grey
// values `grey`; NaN (never seen) is near black.
std::vector<std::array<uint8_t, 3>> ThermalColours(const std::vector<double>& grey);

// Markers of radius radius_m at `centres` (mesh frame) coloured by `values`: thermal, the lowest
// finite value blue and the highest red (all 0.5 when they are equal); NaN values are near black.
std::vector<RenderMarker> ColouredMarkers(const std::vector<Vec3d>& centres,
                                          const std::vector<double>& values, double radius_m);

// A camera framing everything within reach_m of `center`, from the south-east and above, with a
// vertical field of view of fov_deg (the render when no view or eye is given).
Camera OverviewCamera(const Vec3d& center, double reach_m, int width, int height, double fov_deg);

// A vertical colour bar at the right edge of an RGBA image, black-framed: g = 1 at the top, 0 at
// the bottom, in thermal colours or grey (the grey shading's g, sRGB-coded as the renders show it).
void DrawColourBar(Image8& image, bool thermal);

}  // namespace terrainfo
