#include "texture/grey_field.h"

#include <cmath>
#include <utility>

#include "texture/shading.h"

namespace terrainfo {

namespace {

double TriangleArea(const Mesh& m, size_t z) {
  const auto& t = m.triangles[z];
  const Vec3d a = m.vertices[t[0]].ToDouble();
  return 0.5 * (m.vertices[t[1]].ToDouble() - a).Cross(m.vertices[t[2]].ToDouble() - a).Norm();
}

}  // namespace

std::vector<double> TriangleGrey(const std::vector<double>& values, bool obscurance, double power,
                                 double clip) {
  if (!obscurance) return GreyShading(values, power, clip);
  std::vector<double> inv(values.size());
  for (size_t z = 0; z < values.size(); ++z) inv[z] = 1.0 - values[z];
  return GreyShading(inv, power, clip);
}

GreyField MakeGreyField(const Mesh& mesh, std::vector<double> g, bool smooth) {
  GreyField f;
  f.smooth = smooth;
  f.vertex = VertexValues(mesh, g);
  for (double& v : f.vertex) v = std::isfinite(v) ? v : 0.0;
  f.face = std::move(g);
  double sum = 0, area = 0;
  for (size_t z = 0; z < mesh.NumTriangles(); ++z) {
    const double a = TriangleArea(mesh, z);
    const auto& t = mesh.triangles[z];
    const double gz = smooth ? (f.vertex[t[0]] + f.vertex[t[1]] + f.vertex[t[2]]) / 3.0 : f.face[z];
    sum += a * gz;
    area += a;
  }
  f.mean = area > 0 ? sum / area : 0.0;
  return f;
}

std::vector<AtlasTriangle> AtlasTriangles(const Mesh& mesh, const GreyField& field,
                                          const std::vector<std::array<float, 2>>& uvs,
                                          const std::vector<std::array<uint32_t, 3>>& triangle_uvs,
                                          const std::vector<uint32_t>& triangles) {
  std::vector<AtlasTriangle> out;
  out.reserve(triangles.size());
  for (const uint32_t z : triangles) {
    AtlasTriangle t;
    for (int k = 0; k < 3; ++k) {
      t.uv[static_cast<size_t>(k)] = uvs[triangle_uvs[z][static_cast<size_t>(k)]];
      t.g[static_cast<size_t>(k)] = field.Corner(mesh, z, k);
    }
    out.push_back(t);
  }
  return out;
}

std::vector<std::array<uint8_t, 3>> VertexColours(const std::vector<std::array<uint8_t, 3>>& given,
                                                  const GreyField& field,
                                                  const BlendOptions& blend) {
  const SrgbCodec codec;
  std::vector<std::array<uint8_t, 3>> out(field.vertex.size());
  if (blend.mode == BlendMode::kEqualize) {
    if (given.empty()) return {};
    Image8 strip{static_cast<int>(given.size()), 1, 3, {}};
    for (const auto& c : given) strip.pixels.insert(strip.pixels.end(), c.begin(), c.end());
    const Image8 eq = EqualizeImage(strip, blend.opacity);
    for (size_t v = 0; v < out.size(); ++v)
      out[v] = {eq.pixels[3 * v], eq.pixels[3 * v + 1], eq.pixels[3 * v + 2]};
    return out;
  }
  for (size_t v = 0; v < out.size(); ++v) {
    const Rgb t = given.empty() ? Rgb{blend.mean_grey, blend.mean_grey, blend.mean_grey}
                                : Rgb{codec.Decode(given[v][0]), codec.Decode(given[v][1]),
                                      codec.Decode(given[v][2])};
    const Rgb r = BlendColor(t, field.vertex[v], blend);
    out[v] = {codec.Encode(r[0]), codec.Encode(r[1]), codec.Encode(r[2])};
  }
  return out;
}

std::vector<double> UvPointGreys(const Mesh& mesh, const GreyField& field,
                                 const std::vector<std::array<uint32_t, 3>>& triangle_uvs,
                                 size_t uv_count) {
  std::vector<double> grey(uv_count, NAN);
  for (size_t z = 0; z < mesh.NumTriangles(); ++z) {
    for (int k = 0; k < 3; ++k)
      grey[triangle_uvs[z][static_cast<size_t>(k)]] = field.Corner(mesh, z, k);
  }
  return grey;
}

}  // namespace terrainfo
