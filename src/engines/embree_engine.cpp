#include "src/engines/embree_engine.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "src/core/error.h"

namespace terrainfo {

struct EmbreeEngine::State {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  std::string error;  // first error Embree reported
  // The triangles of vertex v are incident[first[v]] to incident[first[v + 1] − 1].
  std::vector<uint32_t> first, incident;
  ~State() {
    if (scene != nullptr) rtcReleaseScene(scene);
    if (device != nullptr) rtcReleaseDevice(device);
  }
};

namespace {

void OnError(void* user, RTCError code, const char* message) {
  auto* s = static_cast<EmbreeEngine::State*>(user);
  if (s->error.empty()) {
    s->error = "Embree error " + std::to_string(static_cast<int>(code)) + ": " +
               (message != nullptr ? message : "");
  }
}

// Whether the ray of direction d sees the back of triangle prim: its counter-clockwise (front)
// side, whose normal is (v1 − v0) × (v2 − v0), faces away, dot(n, d) >= 0.
bool SeesBack(const Mesh& mesh, unsigned prim, float dx, float dy, float dz) {
  const auto& t = mesh.triangles[prim];
  const Vec3f& a = mesh.vertices[t[0]];
  const Vec3f& b = mesh.vertices[t[1]];
  const Vec3f& c = mesh.vertices[t[2]];
  const double ux = double(b.x) - a.x, uy = double(b.y) - a.y, uz = double(b.z) - a.z;
  const double vx = double(c.x) - a.x, vy = double(c.y) - a.y, vz = double(c.z) - a.z;
  const double nx = uy * vz - uz * vy, ny = uz * vx - ux * vz, nz = ux * vy - uy * vx;
  return !(nx * dx + ny * dy + nz * dz < 0);
}

constexpr uint32_t kNone = 0xFFFFFFFFu;

// Triangles by vertex (counting sort, ascending ids per vertex): the triangles sharing an edge
// are found among those of one of its vertices.
void IndexIncidence(const Mesh& mesh, std::vector<uint32_t>& first,
                    std::vector<uint32_t>& incident) {
  const size_t nv = mesh.vertices.size(), nt = mesh.triangles.size();
  first.assign(nv + 1, 0);
  incident.resize(3 * nt);
  for (const auto& t : mesh.triangles) {
    for (uint32_t v : t) ++first[v + 1];
  }
  for (size_t v = 0; v < nv; ++v) first[v + 1] += first[v];
  std::vector<uint32_t> fill(first.begin(), first.end() - 1);
  for (uint32_t t = 0; t < nt; ++t) {
    for (uint32_t v : mesh.triangles[t]) incident[fill[v]++] = t;
  }
}

constexpr int kTile = 4;  // 4×4 pixels per 16-ray packet
// A ray that meets more back faces than this in a row is taken to see nothing (a closed mesh
// seen from inside, say); on a terrain from below it meets one.
constexpr int kMaxBackFaces = 64;

class EmbreeSource : public ItemSource {
 public:
  EmbreeSource(const EmbreeEngine::State& state, const Mesh& mesh, const RasterOptions& options)
      : state_(state),
        mesh_(mesh),
        snapper_(mesh, options),
        near_(options.near_m),
        cull_(options.cull == CullMode::kBack) {}

  void RenderItems(const Camera& cam, ItemBuffer& buf) override {
    buf.width = cam.width;
    buf.height = cam.height;
    buf.items.assign(static_cast<size_t>(cam.width) * cam.height, ItemBuffer::kEmpty);
    snapper_.SetView(cam);
    const auto& r = cam.cam_from_world;  // rows: camera axes in the world frame
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    alignas(64) int valid[16];
    alignas(64) RTCRayHit16 rh;
    for (int j0 = 0; j0 < cam.height; j0 += kTile) {
      for (int i0 = 0; i0 < cam.width; i0 += kTile) {
        for (int k = 0; k < 16; ++k) {
          const int i = i0 + (k & 3), j = j0 + (k >> 2);
          valid[k] = (i < cam.width && j < cam.height) ? -1 : 0;
          // Camera-frame direction with z = 1, so the ray parameter is the camera-frame depth
          // and tnear = near_m is the rasterizer's near plane.
          const double x = (i + 0.5 - cam.cx) / cam.fx, y = (j + 0.5 - cam.cy) / cam.fy;
          rh.ray.org_x[k] = static_cast<float>(cam.center.x);
          rh.ray.org_y[k] = static_cast<float>(cam.center.y);
          rh.ray.org_z[k] = static_cast<float>(cam.center.z);
          rh.ray.dir_x[k] = static_cast<float>(r[0] * x + r[3] * y + r[6]);
          rh.ray.dir_y[k] = static_cast<float>(r[1] * x + r[4] * y + r[7]);
          rh.ray.dir_z[k] = static_cast<float>(r[2] * x + r[5] * y + r[8]);
          rh.ray.tnear[k] = static_cast<float>(near_);
          rh.ray.tfar[k] = INFINITY;
          rh.ray.time[k] = 0;
          rh.ray.mask[k] = 0xFFFFFFFFu;
          rh.ray.id[k] = static_cast<unsigned>(k);
          rh.ray.flags[k] = 0;
          rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
          rh.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
        }
        // Back-face culling (CullMode::kBack) without a filter callback, which slows every
        // traversal: a lane whose nearest hit is a back face is traced again from just behind
        // it, so culled triangles neither count nor occlude.
        for (int pass = 0; pass < kMaxBackFaces; ++pass) {
          rtcIntersect16(valid, state_.scene, &context, &rh);
          bool again = false;
          for (int k = 0; k < 16; ++k) {
            if (valid[k] == 0) continue;
            if (rh.hit.geomID[k] == RTC_INVALID_GEOMETRY_ID) {
              valid[k] = 0;
              continue;
            }
            if (cull_ && SeesBack(mesh_, rh.hit.primID[k], rh.ray.dir_x[k], rh.ray.dir_y[k],
                                  rh.ray.dir_z[k])) {
              rh.ray.tnear[k] = std::nextafter(rh.ray.tfar[k], INFINITY);
              rh.ray.tfar[k] = INFINITY;
              rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
              again = true;
              continue;
            }
            const int i = i0 + (k & 3), j = j0 + (k >> 2);
            buf.items[static_cast<size_t>(j) * cam.width + i] = Snap(rh.hit.primID[k], i, j);
            valid[k] = 0;
          }
          if (!again) break;
        }
      }
    }
  }

 private:
  // The rasterizer's answer at a centre Embree gave to triangle t: where t, its vertices snapped
  // to 1/256 pixel, does not contain the centre, the neighbour across an edge it fails (or one
  // across theirs, for centres by a vertex) that does; t where none does or the rasterizer would
  // clip t. Without this, 0.3–0.4 % of the centres of a terrain at 1–3 pixels per triangle go to
  // the other side of an edge than in the rasterizer and in llvmpipe, which snap alike.
  uint32_t Snap(uint32_t t, int i, int j) {
    const SnappedTest own = snapper_.Test(t, i, j);
    if (own.result != SnappedTest::kOutside) return t;
    uint32_t second[6];
    int num_second = 0;
    for (int k = 0; k < 3; ++k) {
      const uint32_t n = (own.failed_edges >> k) & 1 ? Neighbour(t, k) : kNone;
      if (n == kNone) continue;
      const SnappedTest r = snapper_.Test(n, i, j);
      if (r.result == SnappedTest::kInside) return n;
      if (r.result != SnappedTest::kOutside) continue;
      for (int q = 0; q < 3; ++q) {
        const uint32_t m = (r.failed_edges >> q) & 1 ? Neighbour(n, q) : kNone;
        if (m != kNone && m != t && num_second < 6) second[num_second++] = m;
      }
    }
    for (int s = 0; s < num_second; ++s) {
      if (snapper_.Test(second[s], i, j).result == SnappedTest::kInside) return second[s];
    }
    return t;
  }

  // The lowest-id other triangle sharing the edge opposite vertex k of t; kNone on a border.
  uint32_t Neighbour(uint32_t t, int k) const {
    const auto& tri = mesh_.triangles[t];
    const uint32_t a = tri[(k + 1) % 3], b = tri[(k + 2) % 3];
    for (uint32_t q = state_.first[a]; q < state_.first[a + 1]; ++q) {
      const uint32_t u = state_.incident[q];
      const auto& o = mesh_.triangles[u];
      if (u != t && (o[0] == b || o[1] == b || o[2] == b)) return u;
    }
    return kNone;
  }

  const EmbreeEngine::State& state_;  // the scene, and the vertex → triangles index
  const Mesh& mesh_;
  CentreSnapper snapper_;
  double near_;
  bool cull_;
};

}  // namespace

EmbreeEngine::EmbreeEngine(const Mesh& mesh, const RasterOptions& options)
    : mesh_(mesh), options_(options), state_(std::make_unique<State>()) {
  options_.Check();
  State& s = *state_;
  s.device = rtcNewDevice("verbose=0");
  if (s.device == nullptr) {
    throw Error("embree engine: could not create an Embree device (error " +
                std::to_string(static_cast<int>(rtcGetDeviceError(nullptr))) + ")");
  }
  rtcSetDeviceErrorFunction(s.device, OnError, &s);
  s.scene = rtcNewScene(s.device);
  // Neither COMPACT (index-only leaves: 30 % less BVH memory but 40 % slower traversal, measured
  // at 20M triangles) nor ROBUST (slower; the rays here never start on a surface).
  rtcSetSceneFlags(s.scene, RTC_SCENE_FLAG_NONE);
  rtcSetSceneBuildQuality(s.scene, RTC_BUILD_QUALITY_MEDIUM);
  RTCGeometry geom = rtcNewGeometry(s.device, RTC_GEOMETRY_TYPE_TRIANGLE);
  // Embree reads vertices with 16-byte loads: its own buffers are padded for that.
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(
      geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), mesh.vertices.size()));
  auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0,
                                                             RTC_FORMAT_UINT3, 3 * sizeof(unsigned),
                                                             mesh.triangles.size()));
  if (v == nullptr || idx == nullptr) {
    rtcReleaseGeometry(geom);
    throw Error("embree engine: " +
                (s.error.empty() ? std::string("buffer allocation failed") : s.error));
  }
  for (size_t k = 0; k < mesh.vertices.size(); ++k) {
    v[3 * k] = mesh.vertices[k].x, v[3 * k + 1] = mesh.vertices[k].y,
          v[3 * k + 2] = mesh.vertices[k].z;
  }
  for (size_t k = 0; k < mesh.triangles.size(); ++k) {
    for (int q = 0; q < 3; ++q) idx[3 * k + q] = mesh.triangles[k][q];
  }
  rtcCommitGeometry(geom);
  rtcAttachGeometry(s.scene, geom);
  rtcReleaseGeometry(geom);
  rtcCommitScene(s.scene);
  if (!s.error.empty()) throw Error("embree engine: " + s.error);
  IndexIncidence(mesh, s.first, s.incident);
}

EmbreeEngine::~EmbreeEngine() = default;

std::unique_ptr<EngineWorker> EmbreeEngine::NewWorker() const {
  return NewItemWorker(mesh_, options_, std::make_unique<EmbreeSource>(*state_, mesh_, options_));
}

}  // namespace terrainfo
