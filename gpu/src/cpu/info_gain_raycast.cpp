// The CPU oracle of Alg. 4 (see articover/gpu/info_gain.h, docs/observation.md): one ray per
// unobserved ROI texel centre against every visual triangle of the scene (ROIs included),
// through a small BVH.
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>

#include "articover/core/error.h"
#include "articover/gpu/info_gain.h"
#include "raycast_bvh.h"
#include "roi_samples.h"

namespace articover::gpu {

namespace {

using detail::Bvh;
using detail::TexelSample;
using detail::Triangle;

void AppendTriangles(const TriangleMesh& mesh, const Iso3& X_WL, std::vector<Triangle>& out) {
  for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    const Vec3 a = X_WL * mesh.positions[mesh.indices[t]].cast<double>();
    const Vec3 b = X_WL * mesh.positions[mesh.indices[t + 1]].cast<double>();
    const Vec3 c = X_WL * mesh.positions[mesh.indices[t + 2]].cast<double>();
    if ((b - a).cross(c - a).squaredNorm() == 0.0) continue;
    out.push_back({a, b - a, c - a});
  }
}

// Whether the segment from a to b meets box (slab test).
bool SegmentMeetsBox(const Vec3& a, const Vec3& b, const AlignedBox3& box) {
  double t0 = 0.0, t1 = 1.0;
  const Vec3 d = b - a;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < 1e-15) {
      if (a[k] < box.min()[k] || a[k] > box.max()[k]) return false;
      continue;
    }
    double u = (box.min()[k] - a[k]) / d[k], v = (box.max()[k] - a[k]) / d[k];
    if (u > v) std::swap(u, v);
    t0 = std::max(t0, u), t1 = std::min(t1, v);
    if (t0 > t1) return false;
  }
  return true;
}

}  // namespace

struct InfoGainRaycast::Impl {
  const World* world = nullptr;
  InfoGainParams params;
  double cos_max_incidence = 0.0;                 // texels mode; 0 (90 degrees) in pixels mode
  std::vector<std::vector<TexelSample>> samples;  // per ROI (link frame)
  std::vector<Iso3> X_WL;
  Bvh bvh;
  CoverageState coverage;
  AlignedBox3 sight_box;  // empty: every texel counts

  void Rebuild() {
    std::vector<Triangle> tris;
    for (const Geometry& g : world->geometries) {
      if (!g.visual) continue;
      AppendTriangles(world->meshes[g.mesh], X_WL[g.link], tris);
    }
    for (const RoiSurface& r : world->rois) AppendTriangles(r.mesh, X_WL[r.link], tris);
    bvh.Build(std::move(tris));
  }

  // Calls f(roi, texel) for each texel counted from X_WC.
  template <class F>
  void ForVisible(const Iso3& X_WC, F&& f) const {
    const Iso3 X_CW = X_WC.inverse();
    const Vec3 c_W = X_WC.translation();
    const double tan_h = std::tan(0.5 * params.fov_h_rad);
    const double tan_v = std::tan(0.5 * params.fov_v_rad);
    for (size_t r = 0; r < samples.size(); ++r) {
      const Iso3& X = X_WL[world->rois[r].link];
      const std::vector<uint8_t>& observed = coverage.observed[r];
      for (const TexelSample& s : samples[r]) {
        if (observed[s.texel]) continue;
        const Vec3 p_W = X * s.p_L;
        const Vec3 to_cam = c_W - p_W;
        const double dist = to_cam.norm();
        // Back faces, edge-on and (texels mode) too oblique views.
        if ((X.linear() * s.n_L).dot(to_cam) <= cos_max_incidence * dist) continue;
        if (dist > params.far_m) continue;
        const Vec3 p_C = X_CW * p_W;
        if (p_C.x() < params.near_m) continue;
        if (std::abs(p_C.y()) > p_C.x() * tan_h || std::abs(p_C.z()) > p_C.x() * tan_v) continue;
        if (!sight_box.isEmpty() && !SegmentMeetsBox(c_W, p_W, sight_box)) continue;
        const double s_max = 1.0 - (params.occlusion_abs_m + params.occlusion_rel * dist) /
                                       dist;  // in units of the segment
        if (s_max > 0.0 && bvh.Occluded(c_W, p_W - c_W, s_max)) continue;
        f(r, s.texel);
      }
    }
  }
};

InfoGainRaycast::InfoGainRaycast(const World& world, const InfoGainParams& params)
    : impl_(std::make_unique<Impl>()) {
  impl_->world = &world;
  impl_->params = params.Resolve(world);
  if (impl_->params.mode == IgMode::kTexels) {
    impl_->cos_max_incidence = std::cos(impl_->params.max_incidence_deg * M_PI / 180.0);
  }
  for (const RoiSurface& r : world.rois) impl_->samples.push_back(detail::SampleRoi(r));
  impl_->coverage = CoverageState::Empty(world);
  SetState(WorldState::Initial(world));
}

InfoGainRaycast::~InfoGainRaycast() = default;

const InfoGainParams& InfoGainRaycast::params() const { return impl_->params; }

void InfoGainRaycast::SetState(const WorldState& state) {
  impl_->X_WL = LinkPoses(*impl_->world, state);
  impl_->Rebuild();
}

void InfoGainRaycast::SetCoverage(const CoverageState& coverage) {
  coverage.CheckShape(*impl_->world);
  impl_->coverage = coverage;
}

CoverageState InfoGainRaycast::Coverage() const { return impl_->coverage; }

std::vector<int64_t> InfoGainRaycast::EvaluateBatch(const std::vector<Iso3>& X_WC) {
  std::vector<int64_t> out;
  out.reserve(X_WC.size());
  for (const Iso3& X : X_WC) {
    int64_t n = 0;
    impl_->ForVisible(X, [&](size_t, int32_t) { ++n; });
    out.push_back(n);
  }
  return out;
}

int64_t InfoGainRaycast::Commit(const Iso3& X_WC) {
  std::vector<std::pair<size_t, int32_t>> seen;
  impl_->ForVisible(X_WC, [&](size_t r, int32_t t) { seen.emplace_back(r, t); });
  for (const auto& [r, t] : seen) impl_->coverage.observed[r][t] = 1;
  return static_cast<int64_t>(seen.size());
}

void InfoGainRaycast::SetSightBox(const AlignedBox3& box) {
  impl_->sight_box = box;
  if (!box.isEmpty()) {
    impl_->sight_box.min().array() -= 1e-3;
    impl_->sight_box.max().array() += 1e-3;
  }
}

std::vector<std::vector<uint8_t>> InfoGainRaycast::VisibleTexels(const Iso3& X_WC) const {
  std::vector<std::vector<uint8_t>> out;
  for (const RoiSurface& r : impl_->world->rois) out.emplace_back(r.texel_mask.size(), 0);
  impl_->ForVisible(X_WC, [&](size_t r, int32_t t) { out[r][t] = 1; });
  return out;
}

}  // namespace articover::gpu
