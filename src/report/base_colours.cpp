#include "src/report/base_colours.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <unordered_map>

namespace terrainfo {

std::array<double, 4> SampleBilinear(const Image8& image, double u, double v) {
  const int w = image.width, h = image.height, ch = image.channels;
  // Texel (i, j) has its centre at u = (i + ½)/W, v = 1 − (j + ½)/H. Inside [0, 1] the edge texels
  // are clamped (an orthophoto's UVs reach exactly 0 and 1); outside, the texture repeats.
  auto coord = [](double t) { return t < 0 || t > 1 ? t - std::floor(t) : t; };
  const double x = coord(u) * w - 0.5, y = (1.0 - coord(v)) * h - 0.5;
  const double fx = std::floor(x), fy = std::floor(y);
  const double tx = x - fx, ty = y - fy;
  auto clamp = [](double k, int n) {
    return static_cast<int>(std::min<double>(std::max<double>(k, 0), n - 1));
  };
  const int x0 = clamp(fx, w), x1 = clamp(fx + 1, w), y0 = clamp(fy, h), y1 = clamp(fy + 1, h);
  std::array<double, 4> out{0, 0, 0, 0};
  const int xs[4] = {x0, x1, x0, x1}, ys[4] = {y0, y0, y1, y1};
  const double ws[4] = {(1 - tx) * (1 - ty), tx * (1 - ty), (1 - tx) * ty, tx * ty};
  for (int k = 0; k < 4; ++k) {
    const uint8_t* p = image.At(xs[k], ys[k]);
    const double grey = ch <= 2;
    const double r = p[0], g = grey ? p[0] : p[1], b = grey ? p[0] : p[2];
    const double a = image.HasAlpha() ? p[ch - 1] / 255.0 : 1.0;
    // Premultiplied by alpha, so that transparent texels (no data) do not darken the mean.
    out[0] += ws[k] * a * r / 255.0, out[1] += ws[k] * a * g / 255.0,
        out[2] += ws[k] * a * b / 255.0;
    out[3] += ws[k] * a;
  }
  return out;
}

namespace {

// The texture image triangle z is drawn with: its material's, when it has one and all three
// corners have UVs; nullptr otherwise.
const Image8* TextureOf(const ColourSources& s, size_t z) {
  const uint32_t m = z < s.triangle_material.size() ? s.triangle_material[z] : ColourSources::kNone;
  const Image8* image =
      m != ColourSources::kNone && m < s.material_images.size() ? s.material_images[m] : nullptr;
  if (!image || image->width <= 0 || image->height <= 0 || z >= s.triangle_uvs.size())
    return nullptr;
  for (uint32_t uv : s.triangle_uvs[z]) {
    if (uv == ColourSources::kNone) return nullptr;
  }
  return image;
}

}  // namespace

std::array<std::vector<double>, 3> TriangleColours(const Mesh& mesh, const ColourSources& s) {
  const size_t n = mesh.NumTriangles();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::array<std::vector<double>, 3> out;
  for (auto& f : out) f.assign(n, nan);
  // Barycentric points and weights of the 7-point rule (exact for cubics).
  static const double kPts[7][3] = {{1, 0, 0},
                                    {0, 1, 0},
                                    {0, 0, 1},
                                    {0.5, 0.5, 0},
                                    {0, 0.5, 0.5},
                                    {0.5, 0, 0.5},
                                    {1.0 / 3, 1.0 / 3, 1.0 / 3}};
  static const double kW[7] = {3, 3, 3, 8, 8, 8, 27};
  for (size_t z = 0; z < n; ++z) {
    const uint32_t m =
        z < s.triangle_material.size() ? s.triangle_material[z] : ColourSources::kNone;
    if (const Image8* image = TextureOf(s, z)) {
      const auto& t = s.triangle_uvs[z];
      double num[3] = {0, 0, 0}, den = 0;
      for (int k = 0; k < 7; ++k) {
        double u = 0, v = 0;
        for (int c = 0; c < 3; ++c) {
          u += kPts[k][c] * s.uvs[t[static_cast<size_t>(c)]][0];
          v += kPts[k][c] * s.uvs[t[static_cast<size_t>(c)]][1];
        }
        const std::array<double, 4> c = SampleBilinear(*image, u, v);  // premultiplied
        for (int q = 0; q < 3; ++q) num[q] += kW[k] * c[static_cast<size_t>(q)];
        den += kW[k] * c[3];
      }
      if (den > 0) {
        for (int q = 0; q < 3; ++q) out[static_cast<size_t>(q)][z] = num[q] / den;
      }
      continue;
    }
    if (!s.vertex_colors.empty()) {
      const auto& t = mesh.triangles[z];
      for (int q = 0; q < 3; ++q) {
        double sum = 0;
        for (int c = 0; c < 3; ++c)
          sum += s.vertex_colors[t[static_cast<size_t>(c)]][static_cast<size_t>(q)];
        out[static_cast<size_t>(q)][z] = sum / (3 * 255.0);
      }
      continue;
    }
    if (m != ColourSources::kNone && m < s.material_kd.size() && m < s.material_has_kd.size() &&
        s.material_has_kd[m]) {
      for (int q = 0; q < 3; ++q)
        out[static_cast<size_t>(q)][z] = s.material_kd[m][static_cast<size_t>(q)];
    }
  }
  return out;
}

TexturedViewerMesh SplitForTextures(const Mesh& mesh, const ColourSources& s,
                                    const std::vector<bool>& coloured) {
  TexturedViewerMesh out;
  const size_t n = mesh.NumTriangles();
  // Texture of each triangle (-1: none), images numbered in order of first use.
  std::vector<int> tex(n, -1);
  std::map<const Image8*, int> index;
  for (size_t z = 0; z < n; ++z) {
    const Image8* image = TextureOf(s, z);
    if (!image || (z < coloured.size() && !coloured[z])) continue;
    auto [it, fresh] = index.try_emplace(image, static_cast<int>(out.images.size()));
    if (fresh) out.images.push_back(image);
    tex[z] = it->second;
  }
  // Triangles by texture, -1 last; stable within a group.
  std::vector<uint32_t> order(n);
  for (size_t z = 0; z < n; ++z) order[z] = static_cast<uint32_t>(z);
  const int none = static_cast<int>(out.images.size());
  auto key = [&](uint32_t z) { return tex[z] < 0 ? none : tex[z]; };
  std::stable_sort(order.begin(), order.end(),
                   [&](uint32_t a, uint32_t b) { return key(a) < key(b); });
  std::unordered_map<uint64_t, uint32_t> split;  // (vertex, uv index + 1, or 0) -> viewer vertex
  split.reserve(mesh.NumVertices() * 2);
  out.triangles.reserve(n);
  for (uint32_t z : order) {
    const bool t = tex[z] >= 0;
    std::array<uint32_t, 3> tri{};
    for (size_t c = 0; c < 3; ++c) {
      const uint32_t v = mesh.triangles[z][c];
      const uint64_t uv = t ? uint64_t{s.triangle_uvs[z][c]} + 1 : 0;
      const uint64_t k = (uint64_t{v} << 32) | uv;
      auto [it, fresh] = split.try_emplace(k, static_cast<uint32_t>(out.source_vertex.size()));
      if (fresh) {
        out.source_vertex.push_back(v);
        out.uvs.push_back(t ? s.uvs[s.triangle_uvs[z][c]] : std::array<float, 2>{0, 0});
        out.textured.push_back(t ? 1 : 0);
      }
      tri[c] = it->second;
    }
    const int g = tex[z];
    if (out.groups.empty() || out.groups.back().texture != g) {
      out.groups.push_back({static_cast<uint32_t>(out.triangles.size()), 0, g});
    }
    out.groups.back().count++;
    out.triangles.push_back(tri);
    out.source_triangle.push_back(z);
  }
  return out;
}

}  // namespace terrainfo
