// The CPU oracle of Alg. 4 (see articover/gpu/info_gain.h): one ray per unobserved ROI texel
// centre against every visual triangle of the scene (ROIs included), through a small BVH.
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>

#include "articover/gpu/info_gain.h"
#include "articover/sim/error.h"
#include "raycast_bvh.h"

namespace articover::gpu {

namespace {

using detail::Bvh;
using detail::Triangle;

double Edge2(const Vec2& a, const Vec2& b, const Vec2& p) {
  return (b.x() - a.x()) * (p.y() - a.y()) - (b.y() - a.y()) * (p.x() - a.x());
}

// One ROI texel centre mapped back to the surface (link frame).
struct TexelSample {
  int32_t texel = 0;  // j * W + i
  Vec3 p_L;
  Vec3 n_L;  // geometric normal of its triangle (from the winding), unit
};

// Texel centres of every ROI texel, through the triangle that contains them in uv space (the
// same inclusive rule as RasterizeRoiMask). A mask texel whose centre lies in no triangle (a
// hand-painted mask) has no sample and is never counted by this backend.
std::vector<TexelSample> SampleRoi(const RoiSurface& roi) {
  const int W = roi.texture_width, H = roi.texture_height;
  std::vector<uint8_t> done(static_cast<size_t>(W) * H, 0);
  std::vector<TexelSample> out;
  const TriangleMesh& m = roi.mesh;
  if (m.uvs.size() != m.positions.size()) return out;
  for (size_t t = 0; t + 2 < m.indices.size(); t += 3) {
    Vec2 p[3];
    Vec3 P[3];
    for (int k = 0; k < 3; ++k) {
      const uint32_t v = m.indices[t + k];
      p[k] = Vec2(double(m.uvs[v].x()) * W, double(m.uvs[v].y()) * H);
      P[k] = m.positions[v].cast<double>();
    }
    const double area = Edge2(p[0], p[1], p[2]);
    const Vec3 n = (P[1] - P[0]).cross(P[2] - P[0]);
    if (area == 0.0 || n.norm() == 0.0) continue;
    const Vec3 n_L = n.normalized();
    const double eps = 1e-9 * std::abs(area);
    const int i0 = std::max(0, int(std::floor(std::min({p[0].x(), p[1].x(), p[2].x()}))));
    const int i1 = std::min(W - 1, int(std::ceil(std::max({p[0].x(), p[1].x(), p[2].x()}))));
    const int j0 = std::max(0, int(std::floor(std::min({p[0].y(), p[1].y(), p[2].y()}))));
    const int j1 = std::min(H - 1, int(std::ceil(std::max({p[0].y(), p[1].y(), p[2].y()}))));
    for (int j = j0; j <= j1; ++j) {
      for (int i = i0; i <= i1; ++i) {
        const size_t idx = size_t(j) * W + i;
        if (done[idx] || !roi.texel_mask[idx]) continue;
        const Vec2 c(i + 0.5, j + 0.5);
        // Barycentrics (signed areas / total), inclusive edges.
        const double w0 = Edge2(p[1], p[2], c) / area;
        const double w1 = Edge2(p[2], p[0], c) / area;
        const double w2 = Edge2(p[0], p[1], c) / area;
        const double e = eps / std::abs(area);
        if (w0 < -e || w1 < -e || w2 < -e) continue;
        done[idx] = 1;
        out.push_back({static_cast<int32_t>(idx), w0 * P[0] + w1 * P[1] + w2 * P[2], n_L});
      }
    }
  }
  return out;
}

void AppendTriangles(const TriangleMesh& mesh, const Iso3& X_WL, std::vector<Triangle>& out) {
  for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    const Vec3 a = X_WL * mesh.positions[mesh.indices[t]].cast<double>();
    const Vec3 b = X_WL * mesh.positions[mesh.indices[t + 1]].cast<double>();
    const Vec3 c = X_WL * mesh.positions[mesh.indices[t + 2]].cast<double>();
    if ((b - a).cross(c - a).squaredNorm() == 0.0) continue;
    out.push_back({a, b - a, c - a});
  }
}

}  // namespace

struct InfoGainRaycast::Impl {
  const World* world = nullptr;
  InfoGainParams params;
  double eps_m = 1e-4;
  std::vector<std::vector<TexelSample>> samples;  // per ROI (link frame)
  std::vector<Iso3> X_WL;
  Bvh bvh;
  CoverageState coverage;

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
        if ((X.linear() * s.n_L).dot(to_cam) <= 0.0) continue;  // back face (or edge-on)
        const double dist = to_cam.norm();
        if (dist > params.far_m) continue;
        const Vec3 p_C = X_CW * p_W;
        if (p_C.x() < params.near_m) continue;
        if (std::abs(p_C.y()) > p_C.x() * tan_h || std::abs(p_C.z()) > p_C.x() * tan_v) continue;
        const double s_max = 1.0 - (eps_m + 1e-6 * dist) / dist;  // in units of the segment
        if (s_max > 0.0 && bvh.Occluded(c_W, p_W - c_W, s_max)) continue;
        f(r, s.texel);
      }
    }
  }
};

InfoGainRaycast::InfoGainRaycast(const World& world, const InfoGainParams& params,
                                 double occlusion_epsilon_m)
    : impl_(std::make_unique<Impl>()) {
  impl_->world = &world;
  impl_->params = params.Resolve(world);
  impl_->eps_m = occlusion_epsilon_m;
  for (const RoiSurface& r : world.rois) impl_->samples.push_back(SampleRoi(r));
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

std::vector<std::vector<uint8_t>> InfoGainRaycast::VisibleTexels(const Iso3& X_WC) const {
  std::vector<std::vector<uint8_t>> out;
  for (const RoiSurface& r : impl_->world->rois) out.emplace_back(r.texel_mask.size(), 0);
  impl_->ForVisible(X_WC, [&](size_t r, int32_t t) { out[r][t] = 1; });
  return out;
}

}  // namespace articover::gpu
