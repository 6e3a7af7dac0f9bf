// The rasterizer's options as given: the cull and area-mode parsers and RasterOptions::Check
// (rasterizer.h). Bad values throw FieldError naming the RasterOptions field.
#include <cmath>
#include <string>

#include "src/channel/rasterizer.h"
#include "src/core/error.h"
#include "src/core/text.h"

namespace terrainfo {

CullMode ParseCullMode(const std::string& text) {
  if (text == "back") return CullMode::kBack;
  if (text == "none") return CullMode::kNone;
  throw FieldError("cull", text, "expected 'back' or 'none'");
}

const char* CullModeName(CullMode mode) { return mode == CullMode::kBack ? "back" : "none"; }

std::string AreaSpec::Name() const {
  switch (mode) {
    case AreaMode::kPixels: return "pixels";
    case AreaMode::kAnalytic: return "analytic";
    case AreaMode::kSupersample: return "supersample:" + std::to_string(factor);
  }
  return "?";
}

AreaSpec ParseAreaSpec(const std::string& text) {
  if (text == "pixels") return {AreaMode::kPixels, 1};
  if (text == "analytic") return {AreaMode::kAnalytic, 1};
  const std::string prefix = "supersample:";
  if (text.rfind(prefix, 0) == 0) {
    const auto k = ParseInt(text.substr(prefix.size()));
    if (k && *k >= 2 && *k <= 16) return {AreaMode::kSupersample, static_cast<int>(*k)};
    throw FieldError("area", text, "expected supersample:K with K from 2 to 16");
  }
  throw FieldError("area", text, "expected pixels, analytic or supersample:K");
}

void RasterOptions::Check() const {
  if (!(near_m > 0) || !std::isfinite(near_m)) {
    throw FieldError("near_m", FormatDouble(near_m), "expected a positive distance in metres");
  }
}

}  // namespace terrainfo
