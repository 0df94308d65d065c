// Texel centres of an ROI on its surface (see roi_samples.h).
#include "roi_samples.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace articover::gpu::detail {
namespace {

double Edge2(const Vec2& a, const Vec2& b, const Vec2& p) {
  return (b.x() - a.x()) * (p.y() - a.y()) - (b.y() - a.y()) * (p.x() - a.x());
}

// One atlas triangle: its corners in texel units and on the surface.
struct AtlasTriangle {
  Vec2 p[3];
  Vec3 P[3];
  Vec3 n_L;
  double area = 0.0;  // signed, in texel units
};

std::vector<AtlasTriangle> Triangles(const RoiSurface& roi) {
  std::vector<AtlasTriangle> out;
  const TriangleMesh& m = roi.mesh;
  if (m.uvs.size() != m.positions.size()) return out;
  for (size_t t = 0; t + 2 < m.indices.size(); t += 3) {
    AtlasTriangle a;
    for (int k = 0; k < 3; ++k) {
      const uint32_t v = m.indices[t + k];
      a.p[k] =
          Vec2(double(m.uvs[v].x()) * roi.texture_width, double(m.uvs[v].y()) * roi.texture_height);
      a.P[k] = m.positions[v].cast<double>();
    }
    a.area = Edge2(a.p[0], a.p[1], a.p[2]);
    const Vec3 n = (a.P[1] - a.P[0]).cross(a.P[2] - a.P[0]);
    if (a.area == 0.0 || n.norm() == 0.0) continue;
    a.n_L = n.normalized();
    out.push_back(a);
  }
  return out;
}

// Barycentrics of c in a (inclusive edges); false when c lies outside.
bool Inside(const AtlasTriangle& a, const Vec2& c, double w[3]) {
  w[0] = Edge2(a.p[1], a.p[2], c) / a.area;
  w[1] = Edge2(a.p[2], a.p[0], c) / a.area;
  w[2] = Edge2(a.p[0], a.p[1], c) / a.area;
  const double e = 1e-9;
  return w[0] >= -e && w[1] >= -e && w[2] >= -e;
}

Vec2 ClosestOnSegment(const Vec2& a, const Vec2& b, const Vec2& p) {
  const Vec2 d = b - a;
  const double l2 = d.squaredNorm();
  const double t = l2 > 0.0 ? std::clamp((p - a).dot(d) / l2, 0.0, 1.0) : 0.0;
  return a + t * d;
}

// The nearest point of `a` to c in atlas space (c itself when inside).
Vec2 ClosestInTriangle(const AtlasTriangle& a, const Vec2& c) {
  double w[3];
  if (Inside(a, c, w)) return c;
  Vec2 best = a.p[0];
  for (int k = 0; k < 3; ++k) {
    const Vec2 q = ClosestOnSegment(a.p[k], a.p[(k + 1) % 3], c);
    if ((q - c).squaredNorm() < (best - c).squaredNorm()) best = q;
  }
  return best;
}

TexelSample At(const AtlasTriangle& a, const Vec2& c, int32_t texel) {
  double w[3];
  Inside(a, c, w);
  return {texel, w[0] * a.P[0] + w[1] * a.P[1] + w[2] * a.P[2], a.n_L};
}

}  // namespace

std::vector<TexelSample> SampleRoi(const RoiSurface& roi) {
  const int W = roi.texture_width, H = roi.texture_height;
  const std::vector<AtlasTriangle> tris = Triangles(roi);
  std::vector<uint8_t> done(size_t(W) * size_t(H), 0);
  std::vector<TexelSample> out;
  for (const AtlasTriangle& a : tris) {
    const double xs[3] = {a.p[0].x(), a.p[1].x(), a.p[2].x()};
    const double ys[3] = {a.p[0].y(), a.p[1].y(), a.p[2].y()};
    const int i0 = std::max(0, int(std::floor(*std::min_element(xs, xs + 3))));
    const int i1 = std::min(W - 1, int(std::ceil(*std::max_element(xs, xs + 3))));
    const int j0 = std::max(0, int(std::floor(*std::min_element(ys, ys + 3))));
    const int j1 = std::min(H - 1, int(std::ceil(*std::max_element(ys, ys + 3))));
    for (int j = j0; j <= j1; ++j) {
      for (int i = i0; i <= i1; ++i) {
        const size_t idx = size_t(j) * W + i;
        if (done[idx] || !roi.texel_mask[idx]) continue;
        const Vec2 c(i + 0.5, j + 0.5);
        double w[3];
        if (!Inside(a, c, w)) continue;
        done[idx] = 1;
        out.push_back(At(a, c, int32_t(idx)));
      }
    }
  }
  for (size_t idx = 0; idx < done.size() && !tris.empty(); ++idx) {
    if (!roi.texel_mask[idx] || done[idx]) continue;
    const Vec2 c(double(idx % size_t(W)) + 0.5, double(idx / size_t(W)) + 0.5);
    double best_d2 = std::numeric_limits<double>::infinity();
    TexelSample best;
    for (const AtlasTriangle& a : tris) {
      const Vec2 q = ClosestInTriangle(a, c);
      const double d2 = (q - c).squaredNorm();
      if (d2 < best_d2) best_d2 = d2, best = At(a, q, int32_t(idx));
    }
    out.push_back(best);
  }
  std::sort(out.begin(), out.end(),
            [](const TexelSample& a, const TexelSample& b) { return a.texel < b.texel; });
  return out;
}

}  // namespace articover::gpu::detail
