// make_study_mesh KIND N OUT.ply — the non-DEM meshes of the convergence study
// (docs/convergence.md), made reproducibly (fixed seeds) and triangulated by CGAL:
//  cliff    a near-vertical fractal rock face 60 m wide and 40 m high with an overhanging top,
//           scanned from one station 30 m in front of its foot as a terrestrial laser scanner does
//           it: rays on an even azimuth/elevation grid (so the density on the face falls with
//           range and with the incidence angle, and occluded parts get no point), each hit moved
//           along its ray by range noise (5 mm + 100 ppm), then 2.5-D Delaunay in the scanner's
//           angular coordinates (the usual way a single scan is meshed): slivers along depth
//           discontinuities and the grazing parts, long triangles at the boundary, included.
//  remesh   a rough fractal hillside (200 m square, a 35 m scarp across it) sampled at random
//           with a density that varies 30-fold over the surface, as photogrammetric dense points
//           are, triangulated by Delaunay in plan: irregular triangles of widely spread sizes.
//  closed   a closed boulder: random points on a sphere, their convex hull (CGAL), displaced
//           radially by fractal noise (±25 %): an irregular closed surface with concavities.
// N is the number of points (vertices). The file is binary little-endian PLY with faces
// oriented outward / towards the scanner, so that --cull back applies. Prints the triangle-shape
// statistics (triangle count, aspect ratio quantiles, area spread, share of steep and overhanging
// faces) as one JSON line.
//   make_study_mesh stats-dem DEM.tif — the same statistics for a DEM's grid triangles.
#include <gdal_priv.h>

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <CGAL/convex_hull_3.h>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <numbers>
#include <random>
#include <string>
#include <vector>

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_2<uint32_t, K>;
using Tds = CGAL::Triangulation_data_structure_2<Vb>;
using Delaunay = CGAL::Delaunay_triangulation_2<K, Tds>;

struct V3 {
  double x, y, z;
};
V3 operator-(V3 a, V3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
V3 operator+(V3 a, V3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
V3 operator*(double s, V3 a) { return {s * a.x, s * a.y, s * a.z}; }
double Dot(V3 a, V3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
V3 Cross(V3 a, V3 b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
double Norm(V3 a) { return std::sqrt(Dot(a, a)); }

using Tri = std::array<uint32_t, 3>;

// Fractal noise: a sum of random-direction sine waves in 2-D or 3-D with amplitude ∝
// wavelength^1.3 (as make_synthetic_dem's rough relief), from `largest` down to `smallest`.
struct Waves {
  struct Wave {
    V3 k;
    double phase, amplitude;
  };
  std::vector<Wave> waves;
  Waves(uint64_t seed, double largest, double smallest, double amplitude, bool three_d) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0, 1);
    const int n = 40;
    for (int k = 0; k < n; ++k) {
      const double wl = largest * std::pow(smallest / largest, k / double(n - 1));
      const double kk = 2 * std::numbers::pi / wl, a = 2 * std::numbers::pi * u(rng);
      const double c = three_d ? 2 * u(rng) - 1 : 0, s = std::sqrt(1 - c * c);
      waves.push_back({{kk * s * std::cos(a), kk * s * std::sin(a), kk * c},
                       2 * std::numbers::pi * u(rng),
                       amplitude * wl / largest * std::pow(wl / largest, 0.3) * (0.5 + u(rng))});
    }
  }
  double operator()(V3 p) const {
    double v = 0;
    for (const Wave& w : waves) v += w.amplitude * std::sin(Dot(w.k, p) + w.phase);
    return v;
  }
};

// The cliff's face: x = CliffX(y, z), the rock on the side x < CliffX. It rises at about 80°, and
// its top 40 % leans out over the foot by up to 6 m (an overhang), with fractal roughness of up
// to a few metres.
double CliffX(const Waves& rough, double y, double z) {
  const double t = std::clamp(z / 40.0, 0.0, 1.0);
  const double lean = 12.0 * std::pow(std::max(0.0, (t - 0.6) / 0.4), 1.5);
  return lean - 0.18 * z + rough({y, z, 0});
}

void Orient(std::vector<Tri>& tris, const std::vector<V3>& v, auto outward) {
  for (Tri& t : tris) {
    const V3 n = Cross(v[t[1]] - v[t[0]], v[t[2]] - v[t[0]]);
    const V3 c = (1.0 / 3.0) * (v[t[0]] + v[t[1]] + v[t[2]]);
    if (Dot(n, outward(c)) < 0) std::swap(t[1], t[2]);
  }
}

std::vector<Tri> DelaunayOf(const std::vector<std::pair<K::Point_2, uint32_t>>& points) {
  Delaunay dt(points.begin(), points.end());
  std::vector<Tri> tris;
  tris.reserve(2 * points.size());
  for (auto f = dt.finite_faces_begin(); f != dt.finite_faces_end(); ++f)
    tris.push_back({f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()});
  return tris;
}

void Cliff(size_t n, std::vector<V3>& v, std::vector<Tri>& tris) {
  const Waves rough(20261221, 60.0, 0.15, 1.2, false);
  const V3 scanner{30.0, 0.0, 1.7};
  std::mt19937_64 rng(7);
  std::normal_distribution<double> gauss(0, 1);
  // Azimuth ±50° (the face's width seen from 30 m), elevation −3° to 58°: a grid of about n rays.
  const double az0 = -50 * std::numbers::pi / 180, az1 = -az0;
  const double el0 = -3 * std::numbers::pi / 180, el1 = 58 * std::numbers::pi / 180;
  const double step = std::sqrt((az1 - az0) * (el1 - el0) / double(n));
  std::vector<std::pair<K::Point_2, uint32_t>> points;
  for (double el = el0; el <= el1; el += step) {
    for (double az = az0; az <= az1; az += step) {
      const V3 d{-std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)};
      // March until the ray enters the rock (x < CliffX), then bisect; within 120 m, above the
      // ground (z ≥ 0) and the top (z ≤ 40).
      auto inside = [&](double t) {
        const V3 p = scanner + t * d;
        return p.x < CliffX(rough, p.y, p.z);
      };
      double t0 = std::max(0.0, (scanner.x - 25.0) / -d.x), t1 = -1;
      for (double t = t0 + 0.2; t < 120; t += 0.2) {
        const V3 p = scanner + t * d;
        if (p.z < 0 || p.z > 40) break;
        if (inside(t)) {
          t1 = t;
          break;
        }
        t0 = t;
      }
      if (t1 < 0) continue;
      for (int k = 0; k < 30; ++k) {
        const double m = 0.5 * (t0 + t1);
        (inside(m) ? t1 : t0) = m;
      }
      const double range = 0.5 * (t0 + t1);
      const double noisy = range + (0.005 + 1e-4 * range) * gauss(rng);
      points.push_back({K::Point_2(az, el), static_cast<uint32_t>(v.size())});
      v.push_back(scanner + noisy * d);
    }
  }
  tris = DelaunayOf(points);
  Orient(tris, v, [&](V3 c) { return scanner - c; });
}

void Remesh(size_t n, std::vector<V3>& v, std::vector<Tri>& tris) {
  const Waves rough(20261222, 200.0, 0.5, 30.0, false);
  const Waves density(99, 200.0, 40.0, 1.0, false);
  auto height = [&](double x, double y) {
    return 35.0 / (1 + std::exp(-(x - 0.3 * y - 100) / 6.0)) + rough({x, y, 0});
  };
  std::mt19937_64 rng(20261223);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<std::pair<K::Point_2, uint32_t>> points;
  // Rejection sampling: acceptance exp(k·density) normalised, a 30-fold spread of point density.
  while (v.size() < n) {
    const double x = 200 * u(rng), y = 200 * u(rng);
    const double w = std::exp(std::log(30.0) * (0.5 + 0.5 * std::tanh(2.5 * density({x, y, 0}))));
    if (u(rng) * 30.0 > w) continue;
    points.push_back({K::Point_2(x, y), static_cast<uint32_t>(v.size())});
    v.push_back({x, y, height(x, y)});
  }
  tris = DelaunayOf(points);
  Orient(tris, v, [](V3) { return V3{0, 0, 1}; });
}

void Closed(size_t n, std::vector<V3>& v, std::vector<Tri>& tris) {
  using Mesh = CGAL::Surface_mesh<K::Point_3>;
  std::mt19937_64 rng(20261224);
  std::normal_distribution<double> gauss(0, 1);
  std::vector<K::Point_3> dirs;
  for (size_t k = 0; k < n; ++k) {
    V3 d{gauss(rng), gauss(rng), gauss(rng)};
    d = (1.0 / Norm(d)) * d;
    dirs.emplace_back(d.x, d.y, d.z);
  }
  Mesh hull;
  CGAL::convex_hull_3(dirs.begin(), dirs.end(), hull);
  const Waves bumps(20261225, 2.0, 0.02, 0.25, true);
  for (const auto vi : hull.vertices()) {
    const K::Point_3& p = hull.point(vi);
    const V3 d{p.x(), p.y(), p.z()};
    const double r = 10.0 * (1 + std::clamp(bumps(d), -0.25, 0.25));
    v.push_back(r * d);
  }
  for (const auto f : hull.faces()) {
    Tri t{};
    int k = 0;
    for (const auto vi : CGAL::vertices_around_face(hull.halfedge(f), hull))
      t[k++] = static_cast<uint32_t>(vi.idx());
    tris.push_back(t);
  }
  Orient(tris, v, [](V3 c) { return c; });  // star-shaped about the origin
}

double Quantile(std::vector<double> x, double q) {
  if (x.empty()) return 0;
  const size_t k = std::min(x.size() - 1, static_cast<size_t>(q * double(x.size())));
  std::nth_element(x.begin(), x.begin() + k, x.end());
  return x[k];
}

// Shape statistics: aspect = longest edge / shortest altitude, scaled so that an equilateral
// triangle has 1 (a DEM cell's right isosceles halves: 1.73); area spread as the ratio of the
// 90th to the 10th percentile; steep = |n_z| < 0.5 (slope over 60°); overhang = n_z < −0.05.
void PrintStats(const char* name, const std::vector<V3>& v, const std::vector<Tri>& tris) {
  std::vector<double> aspect, area;
  size_t steep = 0, overhang = 0, slivers = 0;
  for (const Tri& t : tris) {
    const V3 a = v[t[0]], b = v[t[1]], c = v[t[2]];
    const V3 n = Cross(b - a, c - a);
    const double area2 = Norm(n);
    if (!(area2 > 0)) continue;
    const double lmax = std::max({Norm(b - a), Norm(c - b), Norm(a - c)});
    const double q = lmax / (area2 / lmax) * std::sqrt(3.0) / 2;
    aspect.push_back(q);
    area.push_back(0.5 * area2);
    const double nz = n.z / area2;
    steep += std::abs(nz) < 0.5;
    overhang += nz < -0.05;
    slivers += q > 10;
  }
  const double m = double(aspect.size());
  std::printf(
      "{\"mesh\": \"%s\", \"vertices\": %zu, \"triangles\": %zu, \"aspect_median\": %.3g, "
      "\"aspect_p90\": %.3g, \"aspect_p99\": %.3g, \"slivers_aspect_over_10\": %.4f, "
      "\"area_p90_over_p10\": %.3g, \"area_max_over_median\": %.3g, \"steep\": %.4f, "
      "\"overhanging\": %.4f}\n",
      name, v.size(), aspect.size(), Quantile(aspect, 0.5), Quantile(aspect, 0.9),
      Quantile(aspect, 0.99), slivers / m, Quantile(area, 0.9) / Quantile(area, 0.1),
      *std::max_element(area.begin(), area.end()) / Quantile(area, 0.5), steep / m, overhang / m);
}

void WritePly(const std::string& path, const std::vector<V3>& v, const std::vector<Tri>& tris) {
  std::ofstream out(path, std::ios::binary);
  out << "ply\nformat binary_little_endian 1.0\ncomment made by make_study_mesh\nelement vertex "
      << v.size() << "\nproperty float x\nproperty float y\nproperty float z\nelement face "
      << tris.size() << "\nproperty list uchar int vertex_indices\nend_header\n";
  for (const V3& p : v) {
    const float f[3] = {float(p.x), float(p.y), float(p.z)};
    out.write(reinterpret_cast<const char*>(f), sizeof f);
  }
  for (const Tri& t : tris) {
    const uint8_t three = 3;
    const int32_t i[3] = {int32_t(t[0]), int32_t(t[1]), int32_t(t[2])};
    out.write(reinterpret_cast<const char*>(&three), 1);
    out.write(reinterpret_cast<const char*>(i), sizeof i);
  }
  if (!out) {
    std::fprintf(stderr, "make_study_mesh: cannot write %s\n", path.c_str());
    std::exit(1);
  }
}

// The DEM's grid as make_synthetic_dem and terrainfo cut it (two triangles a cell), for the
// statistics only: cell centres at their heights.
int DemStats(const char* path) {
  GDALAllRegister();
  GDALDataset* ds = static_cast<GDALDataset*>(GDALOpen(path, GA_ReadOnly));
  if (!ds) return 1;
  const int w = ds->GetRasterXSize(), h = ds->GetRasterYSize();
  double gt[6];
  ds->GetGeoTransform(gt);
  std::vector<float> z(size_t(w) * h);
  if (ds->GetRasterBand(1)->RasterIO(GF_Read, 0, 0, w, h, z.data(), w, h, GDT_Float32, 0, 0) !=
      CE_None)
    return 1;
  GDALClose(ds);
  // Geographic DEMs: degrees to metres at the centre latitude.
  const bool geographic = std::abs(gt[1]) < 0.01;
  const double lat = (gt[3] + gt[5] * h / 2) * std::numbers::pi / 180;
  const double sx = geographic ? 111320.0 * std::cos(lat) : 1, sy = geographic ? 110540.0 : 1;
  std::vector<V3> v;
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) v.push_back({c * gt[1] * sx, r * gt[5] * sy, z[size_t(r) * w + c]});
  std::vector<Tri> tris;
  for (int r = 0; r + 1 < h; ++r) {
    for (int c = 0; c + 1 < w; ++c) {
      const uint32_t a = r * w + c, b = a + 1, d = a + w, e = d + 1;
      tris.push_back({a, d, b});
      tris.push_back({b, d, e});
    }
  }
  PrintStats(path, v, tris);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 3 && std::strcmp(argv[1], "stats-dem") == 0) return DemStats(argv[2]);
  if (argc != 4) {
    std::fprintf(stderr,
                 "usage: make_study_mesh cliff|remesh|closed POINTS OUT.ply\n"
                 "       make_study_mesh stats-dem DEM.tif\n");
    return 2;
  }
  const std::string kind = argv[1];
  const long n = std::atol(argv[2]);
  if (n < 100) return 2;
  std::vector<V3> v;
  std::vector<Tri> tris;
  if (kind == "cliff") {
    Cliff(size_t(n), v, tris);
  } else if (kind == "remesh") {
    Remesh(size_t(n), v, tris);
  } else if (kind == "closed") {
    Closed(size_t(n), v, tris);
  } else {
    return 2;
  }
  WritePly(argv[3], v, tris);
  PrintStats(argv[3], v, tris);
  return 0;
}
