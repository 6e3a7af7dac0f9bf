// UV-space rasterisation, seam padding and texel blending (texture/atlas_bake.h).
#include "texture/atlas_bake.h"
#include "src/core/tasks.h"

#include <algorithm>
#include <cmath>

#include "src/core/error.h"
#include "src/core/parallel_for.h"

namespace terrainfo {
namespace {

constexpr int kBandRows = 32;

struct PixelTriangle {
  double x[3], y[3];  // texel-space corner positions (x = u·W, y = (1 − v)·H)
};

PixelTriangle ToPixels(const AtlasTriangle& t, int width, int height) {
  PixelTriangle p;
  for (int k = 0; k < 3; ++k) {
    p.x[k] = static_cast<double>(t.uv[static_cast<size_t>(k)][0]) * width;
    p.y[k] = (1.0 - static_cast<double>(t.uv[static_cast<size_t>(k)][1])) * height;
  }
  return p;
}

// Rasterises one triangle into rows [row0, row1) of the field.
void RasterTriangle(const AtlasTriangle& t, const PixelTriangle& p, int width, int row0, int row1,
                    float* field, uint8_t* covered) {
  const double area = (p.x[1] - p.x[0]) * (p.y[2] - p.y[0]) - (p.x[2] - p.x[0]) * (p.y[1] - p.y[0]);
  if (!(std::abs(area) > 0.0)) return;
  const double inv = 1.0 / area;
  const double ymin = std::min({p.y[0], p.y[1], p.y[2]}), ymax = std::max({p.y[0], p.y[1], p.y[2]});
  const double xmin = std::min({p.x[0], p.x[1], p.x[2]}), xmax = std::max({p.x[0], p.x[1], p.x[2]});
  const int j0 = std::max(row0, static_cast<int>(std::ceil(ymin - 0.5)));
  const int j1 = std::min(row1 - 1, static_cast<int>(std::floor(ymax - 0.5)));
  const int i0 = std::max(0, static_cast<int>(std::ceil(xmin - 0.5)));
  const int i1 = std::min(width - 1, static_cast<int>(std::floor(xmax - 0.5)));
  constexpr double kEps = -1e-9;
  for (int j = j0; j <= j1; ++j) {
    const double cy = j + 0.5;
    for (int i = i0; i <= i1; ++i) {
      const double cx = i + 0.5;
      // Barycentric weights of corners 0, 1, 2 (signed areas of the opposite sub-triangles).
      const double w1 =
          ((cx - p.x[0]) * (p.y[2] - p.y[0]) - (p.x[2] - p.x[0]) * (cy - p.y[0])) * inv;
      const double w2 =
          ((p.x[1] - p.x[0]) * (cy - p.y[0]) - (cx - p.x[0]) * (p.y[1] - p.y[0])) * inv;
      const double w0 = 1.0 - w1 - w2;
      if (w0 < kEps || w1 < kEps || w2 < kEps) continue;
      const size_t at =
          static_cast<size_t>(j) * static_cast<size_t>(width) + static_cast<size_t>(i);
      field[at] = static_cast<float>(w0 * t.g[0] + w1 * t.g[1] + w2 * t.g[2]);
      covered[at] = 1;
    }
  }
}

// Multi-source breadth-first fill: every uncovered texel takes the value of the covered texel
// that reached it first (8-neighbourhood, sources and neighbours in scan order).
uint64_t PadField(int width, int height, std::vector<float>& field,
                  const std::vector<uint8_t>& covered) {
  const size_t w = static_cast<size_t>(width), n = w * static_cast<size_t>(height);
  std::vector<uint8_t> done(covered);
  std::vector<uint32_t> queue;
  auto neighbours = [&](size_t at, auto&& visit) {
    const size_t x = at % w, y = at / w;
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if ((dx | dy) == 0) continue;
        const long long nx = static_cast<long long>(x) + dx, ny = static_cast<long long>(y) + dy;
        if (nx < 0 || ny < 0 || nx >= width || ny >= height) continue;
        visit(static_cast<size_t>(ny) * w + static_cast<size_t>(nx));
      }
    }
  };
  for (size_t at = 0; at < n; ++at) {
    if (!covered[at]) continue;
    bool border = false;
    neighbours(at, [&](size_t q) { border = border || !covered[q]; });
    if (border) queue.push_back(static_cast<uint32_t>(at));
  }
  uint64_t padded = 0;
  for (size_t head = 0; head < queue.size(); ++head) {
    const size_t at = queue[head];
    neighbours(at, [&](size_t q) {
      if (done[q]) return;
      done[q] = 1;
      field[q] = field[at];
      queue.push_back(static_cast<uint32_t>(q));
      ++padded;
    });
  }
  return padded;
}

}  // namespace

void BakeOptions::Check() const {
  blend.Check();
  if (blend.mode == BlendMode::kEqualize) {
    throw FieldError("mode", "equalize",
                     "equalisation is image-space and is not baked per triangle");
  }
  if (threads < 0 || threads > 1024) {
    throw FieldError("threads", std::to_string(threads), "expected 0 (all) to 1024");
  }
}

std::vector<float> BakeGreyField(int width, int height, const std::vector<AtlasTriangle>& triangles,
                                 int threads, std::vector<uint8_t>& covered, float fill) {
  const size_t n = static_cast<size_t>(width) * static_cast<size_t>(height);
  std::vector<float> field(n, fill);
  covered.assign(n, 0);
  const size_t bands = (static_cast<size_t>(height) + kBandRows - 1) / kBandRows;
  // Bin triangles by the row bands their bounding box touches, in triangle order.
  std::vector<std::vector<uint32_t>> bins(bands);
  std::vector<PixelTriangle> px(triangles.size());
  for (size_t z = 0; z < triangles.size(); ++z) {
    px[z] = ToPixels(triangles[z], width, height);
    const double ymin = std::min({px[z].y[0], px[z].y[1], px[z].y[2]});
    const double ymax = std::max({px[z].y[0], px[z].y[1], px[z].y[2]});
    if (!(ymax >= 0.0) || !(ymin <= height)) continue;  // also skips NaN UVs
    const long long j0 = std::max(0LL, static_cast<long long>(std::ceil(ymin - 0.5)));
    const long long j1 =
        std::min<long long>(height - 1, static_cast<long long>(std::floor(ymax - 0.5)));
    for (long long b = j0 / kBandRows; b <= j1 / kBandRows && j0 <= j1; ++b) {
      bins[static_cast<size_t>(b)].push_back(static_cast<uint32_t>(z));
    }
  }
  ParallelFor(bands, ResolveThreads(threads), [&](size_t b) {
    const int row0 = static_cast<int>(b) * kBandRows, row1 = std::min(height, row0 + kBandRows);
    for (const uint32_t z : bins[b]) {
      RasterTriangle(triangles[z], px[z], width, row0, row1, field.data(), covered.data());
    }
  });
  bool any = false;
  for (size_t k = 0; k < n && !any; ++k) any = covered[k] != 0;
  if (any) PadField(width, height, field, covered);
  return field;
}

Image8 BlendImage(const Image8& texture, const std::vector<float>& grey, const BlendOptions& blend,
                  int threads) {
  Image8 out = texture;
  const SrgbCodec codec;
  const int c = texture.channels;
  const size_t w = static_cast<size_t>(texture.width);
  ParallelFor(static_cast<size_t>(texture.height), ResolveThreads(threads), [&](size_t row) {
    for (size_t x = 0; x < w; ++x) {
      const size_t at = row * w + x;
      const float g = grey[at];
      if (std::isnan(g)) continue;
      uint8_t* p = out.pixels.data() + at * static_cast<size_t>(c);
      if (c >= 3) {
        const Rgb t = {codec.Decode(p[0]), codec.Decode(p[1]), codec.Decode(p[2])};
        const Rgb r = BlendColor(t, g, blend);
        for (int k = 0; k < 3; ++k) p[k] = codec.Encode(r[static_cast<size_t>(k)]);
      } else {  // grey texture: blend as a grey colour, keep its luminance
        const double v = codec.Decode(p[0]);
        p[0] = codec.Encode(Luminance(BlendColor({v, v, v}, g, blend)));
      }
    }
  });
  return out;
}

BakeResult BakeAtlas(const Image8& texture, const std::vector<AtlasTriangle>& triangles,
                     const BakeOptions& options) {
  options.Check();
  BakeResult r;
  std::vector<uint8_t> covered;
  const std::vector<float> field =
      BakeGreyField(texture.width, texture.height, triangles, options.threads, covered,
                    static_cast<float>(options.blend.mean_grey));
  for (const uint8_t c : covered) r.covered_texels += c;
  r.padded_texels = r.covered_texels > 0 ? texture.NumPixels() - r.covered_texels : 0;
  r.image = BlendImage(texture, field, options.blend, options.threads);
  return r;
}

}  // namespace terrainfo
