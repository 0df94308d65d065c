// Alg. 4's external ray-casting baseline through Embree 3 (embree_info_gain.h).
#include "articover/experiments/embree_info_gain.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <thread>

#include "articover/core/error.h"

#if defined(ARTICOVER_HAVE_EMBREE)
#include <embree3/rtcore.h>
#endif

namespace articover::experiments {

#if defined(ARTICOVER_HAVE_EMBREE)

bool EmbreeInfoGainAvailable() { return true; }
std::string EmbreeVersion() { return RTC_VERSION_STRING; }

namespace {

std::string DeviceError(RTCDevice device) {
  switch (rtcGetDeviceError(device)) {
    case RTC_ERROR_NONE:
      return "no error";
    case RTC_ERROR_INVALID_ARGUMENT:
      return "invalid argument";
    case RTC_ERROR_INVALID_OPERATION:
      return "invalid operation";
    case RTC_ERROR_OUT_OF_MEMORY:
      return "out of memory";
    case RTC_ERROR_UNSUPPORTED_CPU:
      return "unsupported CPU";
    case RTC_ERROR_CANCELLED:
      return "cancelled";
    default:
      return "unknown error";
  }
}

// One mesh in world coordinates, as Embree's float buffers and in double for the normals.
struct WorldMesh {
  std::vector<Vec3> p_W;  // per vertex
  const TriangleMesh* mesh = nullptr;
};

}  // namespace

struct EmbreeInfoGain::Impl {
  const World* world = nullptr;
  gpu::InfoGainParams params;
  double eps_m = 1e-4;
  int threads = 1;
  RTCDevice device = nullptr;
  RTCScene obstacles = nullptr;  // every visual geometry that is not an ROI
  RTCScene rois = nullptr;       // the ROI surfaces, geometry id = ROI index
  std::vector<WorldMesh> roi_W;  // per ROI
  std::vector<uint32_t> roi_offset;
  std::vector<uint8_t> blocked;  // per global texel: not an ROI texel, or observed
  std::vector<uint32_t> stamp;   // per global texel: the last evaluation that counted it
  uint32_t generation = 0;

  ~Impl() {
    if (obstacles) rtcReleaseScene(obstacles);
    if (rois) rtcReleaseScene(rois);
    if (device) rtcReleaseDevice(device);
  }

  void Check(const char* what) const {
    if (rtcGetDeviceError(device) != RTC_ERROR_NONE) {
      throw EnvironmentError(std::string("Embree: ") + what + " failed: " + DeviceError(device));
    }
  }

  // Adds mesh (link frame) at X_WL to scene as geometry `id` (or the next id when id < 0).
  void Attach(RTCScene scene, const TriangleMesh& mesh, const Iso3& X_WL, int id,
              std::vector<Vec3>* p_W) {
    const size_t nv = mesh.positions.size(), nt = mesh.indices.size() / 3;
    if (p_W) p_W->clear();
    if (nv == 0 || nt == 0) return;
    RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(
        g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), nv));
    auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
        g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), nt));
    if (v == nullptr || idx == nullptr) {
      rtcReleaseGeometry(g);
      Check("rtcSetNewGeometryBuffer");
      throw EnvironmentError("Embree: rtcSetNewGeometryBuffer returned no buffer");
    }
    if (p_W) p_W->resize(nv);
    for (size_t i = 0; i < nv; ++i) {
      const Vec3 q = X_WL * mesh.positions[i].cast<double>();
      if (p_W) (*p_W)[i] = q;
      v[3 * i] = float(q.x());
      v[3 * i + 1] = float(q.y());
      v[3 * i + 2] = float(q.z());
    }
    std::copy(mesh.indices.begin(), mesh.indices.begin() + 3 * nt, idx);
    rtcCommitGeometry(g);
    if (id >= 0) {
      rtcAttachGeometryByID(scene, g, unsigned(id));
    } else {
      rtcAttachGeometry(scene, g);
    }
    rtcReleaseGeometry(g);
    Check("attaching a mesh");
  }

  void Build(const WorldState& state) {
    const std::vector<Iso3> X_WL = LinkPoses(*world, state);
    if (obstacles) rtcReleaseScene(obstacles);
    if (rois) rtcReleaseScene(rois);
    obstacles = rtcNewScene(device);
    rois = rtcNewScene(device);
    Check("rtcNewScene");
    for (const Geometry& g : world->geometries) {
      if (!g.visual) continue;
      Attach(obstacles, world->meshes[size_t(g.mesh)], X_WL[size_t(g.link)], -1, nullptr);
    }
    roi_W.assign(world->rois.size(), {});
    for (size_t r = 0; r < world->rois.size(); ++r) {
      const RoiSurface& roi = world->rois[r];
      roi_W[r].mesh = &roi.mesh;
      // An ROI without texels can count nothing (and has no texel to clamp to): not attached.
      if (roi.texture_width <= 0 || roi.texture_height <= 0 || roi.texel_mask.empty()) continue;
      Attach(rois, roi.mesh, X_WL[size_t(roi.link)], int(r), &roi_W[r].p_W);
    }
    rtcCommitScene(obstacles);
    rtcCommitScene(rois);
    Check("rtcCommitScene");
  }

  void SetCoverage(const CoverageState& coverage) {
    coverage.CheckShape(*world);
    for (size_t r = 0; r < world->rois.size(); ++r) {
      const RoiSurface& roi = world->rois[r];
      for (size_t k = 0; k < roi.texel_mask.size(); ++k) {
        blocked[roi_offset[r] + k] = !roi.texel_mask[k] || coverage.observed[r][k];
      }
    }
  }

  // Global texel ids counted from X_WC (with repeats; rows [j0, j1)).
  void CastRows(const Iso3& X_WC, int j0, int j1, std::vector<uint32_t>& hits) const {
    const int W = params.width_px, H = params.height_px;
    const double tan_h = std::tan(0.5 * params.fov_h_rad);
    const double tan_v = std::tan(0.5 * params.fov_v_rad);
    const Eigen::Matrix3d R = X_WC.linear();
    const Vec3 c = X_WC.translation();
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    for (int j = j0; j < j1; ++j) {
      const double y_ndc = 1.0 - 2.0 * (j + 0.5) / H;
      for (int i = 0; i < W; ++i) {
        const double x_ndc = 2.0 * (i + 0.5) / W - 1.0;
        // Camera frame: +X forward (depth 1 per unit of t), +Y left, +Z up.
        const Vec3 d = R * Vec3(1.0, -x_ndc * tan_h, y_ndc * tan_v);
        const double d_len = d.norm();
        RTCRayHit rh;
        rh.ray.org_x = float(c.x());
        rh.ray.org_y = float(c.y());
        rh.ray.org_z = float(c.z());
        rh.ray.dir_x = float(d.x());
        rh.ray.dir_y = float(d.y());
        rh.ray.dir_z = float(d.z());
        rh.ray.tnear = float(params.near_m);
        rh.ray.tfar = float(params.far_m * 1.01);
        rh.ray.mask = ~0u;
        rh.ray.flags = 0;
        rh.ray.time = 0.0f;
        rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
        rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
        rtcIntersect1(rois, &context, &rh);
        if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) continue;
        const size_t r = rh.hit.geomID;
        const WorldMesh& m = roi_W[r];
        const uint32_t* tri = &m.mesh->indices[3 * size_t(rh.hit.primID)];
        const Vec3& p0 = m.p_W[tri[0]];
        const Vec3& p1 = m.p_W[tri[1]];
        const Vec3& p2 = m.p_W[tri[2]];
        if ((p1 - p0).cross(p2 - p0).dot(d) >= 0.0) continue;  // back face (or edge-on)
        const double t = rh.ray.tfar;
        const double dist = t * d_len;
        if (dist > params.far_m) continue;
        // Visual geometry nearer than the ROI hit (less the tie tolerance) hides it.
        const double t_max = t - (eps_m + 1e-6 * dist) / d_len;
        if (t_max > params.near_m) {
          RTCRay ray = rh.ray;
          ray.tnear = float(params.near_m);
          ray.tfar = float(t_max);
          rtcOccluded1(obstacles, &context, &ray);
          if (ray.tfar == -std::numeric_limits<float>::infinity()) continue;
        }
        const RoiSurface& roi = world->rois[r];
        const double u = rh.hit.u, v = rh.hit.v;
        const Vec2f& a = m.mesh->uvs[tri[0]];
        const Vec2f& b = m.mesh->uvs[tri[1]];
        const Vec2f& e = m.mesh->uvs[tri[2]];
        const double uv_x = (1.0 - u - v) * a.x() + u * b.x() + v * e.x();
        const double uv_y = (1.0 - u - v) * a.y() + u * b.y() + v * e.y();
        const int tx =
            std::clamp(int(std::floor(uv_x * roi.texture_width)), 0, roi.texture_width - 1);
        const int ty =
            std::clamp(int(std::floor(uv_y * roi.texture_height)), 0, roi.texture_height - 1);
        const uint32_t id =
            roi_offset[r] + uint32_t(ty) * uint32_t(roi.texture_width) + uint32_t(tx);
        if (!blocked[id]) hits.push_back(id);
      }
    }
  }

  // The distinct texels counted from X_WC.
  std::vector<uint32_t> Visible(const Iso3& X_WC) {
    const int H = params.height_px;
    const int n = std::max(1, std::min(threads, H));
    std::vector<std::vector<uint32_t>> hits(static_cast<size_t>(n));
    std::vector<std::exception_ptr> errors(static_cast<size_t>(n));
    std::vector<std::thread> pool;
    auto share = [&](int t) {
      try {
        CastRows(X_WC, int(int64_t(H) * t / n), int(int64_t(H) * (t + 1) / n), hits[size_t(t)]);
      } catch (...) {
        errors[size_t(t)] = std::current_exception();
      }
    };
    for (int t = 1; t < n; ++t) pool.emplace_back(share, t);
    share(0);
    for (auto& th : pool) th.join();
    for (const auto& e : errors) {
      if (e) std::rethrow_exception(e);
    }
    if (++generation == 0) {  // wrapped: no stamp may equal a future generation
      std::fill(stamp.begin(), stamp.end(), 0u);
      generation = 1;
    }
    std::vector<uint32_t> out;
    for (const auto& h : hits) {
      for (uint32_t id : h) {
        if (stamp[id] == generation) continue;
        stamp[id] = generation;
        out.push_back(id);
      }
    }
    return out;
  }
};

EmbreeInfoGain::EmbreeInfoGain(const World& world, const gpu::InfoGainParams& params,
                               double occlusion_epsilon_m, int threads)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.world = &world;
  m.params = params.Resolve(world);
  m.eps_m = occlusion_epsilon_m;
  const unsigned hw = std::thread::hardware_concurrency();
  m.threads = threads > 0 ? threads : int(std::clamp<unsigned>(hw == 0 ? 1 : hw, 1, 8));
  size_t total = 0;
  for (const RoiSurface& r : world.rois) {
    if (r.mesh.uvs.size() != r.mesh.positions.size()) {
      throw InputError("", "rois/" + r.name, "needs one uv per vertex for ray casting");
    }
    m.roi_offset.push_back(uint32_t(total));
    total += r.texel_mask.size();
  }
  if (total >= size_t(std::numeric_limits<uint32_t>::max())) {
    throw InputError("", "rois", std::to_string(total) + " ROI texels do not fit 32-bit ids");
  }
  m.blocked.assign(total, 1);
  m.stamp.assign(total, 0u);
  m.device = rtcNewDevice(nullptr);
  if (m.device == nullptr) {
    throw EnvironmentError("Embree: rtcNewDevice failed: " + DeviceError(nullptr));
  }
  m.SetCoverage(CoverageState::Empty(world));
  m.Build(WorldState::Initial(world));
}

void EmbreeInfoGain::SetState(const WorldState& state) { impl_->Build(state); }

void EmbreeInfoGain::SetCoverage(const CoverageState& coverage) { impl_->SetCoverage(coverage); }

CoverageState EmbreeInfoGain::Coverage() const {
  const Impl& m = *impl_;
  CoverageState c = CoverageState::Empty(*m.world);
  for (size_t r = 0; r < m.world->rois.size(); ++r) {
    const RoiSurface& roi = m.world->rois[r];
    for (size_t k = 0; k < roi.texel_mask.size(); ++k) {
      c.observed[r][k] = roi.texel_mask[k] && m.blocked[m.roi_offset[r] + k] ? 1 : 0;
    }
  }
  return c;
}

std::vector<int64_t> EmbreeInfoGain::EvaluateBatch(const std::vector<Iso3>& X_WC) {
  std::vector<int64_t> out;
  out.reserve(X_WC.size());
  for (const Iso3& X : X_WC) out.push_back(int64_t(impl_->Visible(X).size()));
  return out;
}

int64_t EmbreeInfoGain::Commit(const Iso3& X_WC) {
  const std::vector<uint32_t> seen = impl_->Visible(X_WC);
  for (uint32_t id : seen) impl_->blocked[id] = 1;
  return int64_t(seen.size());
}

#else  // !ARTICOVER_HAVE_EMBREE

bool EmbreeInfoGainAvailable() { return false; }
std::string EmbreeVersion() { return ""; }

struct EmbreeInfoGain::Impl {
  gpu::InfoGainParams params;
  int threads = 0;
};

EmbreeInfoGain::EmbreeInfoGain(const World&, const gpu::InfoGainParams&, double, int) {
  throw EnvironmentError(
      "embree-raycast: this build has no Embree (scripts/setup.sh installs libembree-dev; "
      "cmake/ExternalBaselines.cmake finds it)");
}
void EmbreeInfoGain::SetState(const WorldState&) {}
void EmbreeInfoGain::SetCoverage(const CoverageState&) {}
CoverageState EmbreeInfoGain::Coverage() const { return {}; }
std::vector<int64_t> EmbreeInfoGain::EvaluateBatch(const std::vector<Iso3>&) { return {}; }
int64_t EmbreeInfoGain::Commit(const Iso3&) { return 0; }

#endif

EmbreeInfoGain::~EmbreeInfoGain() = default;
const gpu::InfoGainParams& EmbreeInfoGain::params() const { return impl_->params; }
int EmbreeInfoGain::threads() const { return impl_->threads; }

}  // namespace articover::experiments
