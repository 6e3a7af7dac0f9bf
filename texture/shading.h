#pragma once
// Scaling of information fields for display and the grey shading of docs/method.md §6, and image
// output.
#include <cstdint>
#include <string>
#include <vector>

namespace terrainfo {

// s(z) ∈ [0,1] = clamp((I − q_lo)/(q_hi − q_lo)) with q_lo, q_hi the quantiles at c/2 and 1 − c/2
// of the finite (seen) values (linear interpolation between order statistics). NaN in → NaN out.
// A constant field scales to 0. clip_fraction = c (display default 0.001; 0 gives min–max).
std::vector<double> ScaleToUnit(const std::vector<double>& values, double clip_fraction = 0.001);

// Grey value g = (1 − s)^power (docs/method.md §6), power > 0.
double GreyValue(double s, double power);

// Display grey of a field (the same formula for I1, I2 and I3: bright = low value): scales it and
// returns g per entry; unseen (NaN) entries take the darkest grey, g = 0 (s = 1).
std::vector<double> GreyShading(const std::vector<double>& values, double power,
                                double clip_fraction = 0.001);

// Writes an 8-bit PNG (OpenImageIO), row-major, grey in [0,1]; entries where `valid` is 0 become
// transparent (grey + alpha image). Throws IoError on failure.
void WriteGreyPng(const std::string& path, int width, int height, const std::vector<double>& grey,
                  const std::vector<uint8_t>& valid);

}  // namespace terrainfo
