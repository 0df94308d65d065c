// The views of the floors and rasterisation bounds of `articover bench` (bench_internal.h).
#include <cmath>
#include <cstdint>
#include <vector>

#include "bench_internal.h"

namespace articover::experiments::bench {

double TrianglesInView(const World& world, const WorldState& state, const CountView& v,
                       std::vector<float>* clip) {
  const std::vector<Iso3> X_WL = LinkPoses(world, state);
  int64_t n = 0;
  auto count = [&](const TriangleMesh& m, const Iso3& X) {
    std::vector<Vec3> q(m.positions.size());
    for (size_t k = 0; k < q.size(); ++k)
      q[k] = v.R * (X * m.positions[k].cast<double>() - v.origin);
    auto out = [&](const Vec3& p) {
      uint32_t c = 0;
      c |= (p.x() < v.near_m) << 0;
      c |= (p.x() > v.far_m) << 1;
      c |= (p.y() > p.x() * v.tan_y) << 2;
      c |= (p.y() < -p.x() * v.tan_y) << 3;
      c |= (p.z() > p.x() * v.tan_z) << 4;
      c |= (p.z() < -p.x() * v.tan_z) << 5;
      return c;
    };
    const double a = (v.far_m + v.near_m) / (v.far_m - v.near_m);
    const double b = -2.0 * v.far_m * v.near_m / (v.far_m - v.near_m);
    const double handedness = v.R.determinant();  // -1 for the mirrored cube faces
    for (size_t t = 0; t + 2 < m.indices.size(); t += 3) {
      const Vec3 &q0 = q[m.indices[t]], &q1 = q[m.indices[t + 1]], &q2 = q[m.indices[t + 2]];
      const bool in = (out(q0) & out(q1) & out(q2)) == 0;
      n += in;
      if (!in || clip == nullptr) continue;
      if (handedness * q0.dot((q1 - q0).cross(q2 - q0)) >= 0.0) continue;  // faces away
      for (size_t c = 0; c < 3; ++c) {
        const Vec3& p = q[m.indices[t + c]];
        for (double x : {-p.y() / v.tan_y, p.z() / v.tan_z, a * p.x() + b, p.x()})
          clip->push_back(float(x));
      }
    }
  };
  for (const Geometry& g : world.geometries) {
    if (g.visual) count(world.meshes[size_t(g.mesh)], X_WL[size_t(g.link)]);
  }
  for (const RoiSurface& r : world.rois) count(r.mesh, X_WL[size_t(r.link)]);
  return double(n);
}

double Triangles(const std::vector<std::vector<float>>& clip) {
  size_t floats = 0;
  for (const std::vector<float>& v : clip) floats += v.size();
  return double(floats / 12);
}

CountView IgView(const gpu::InfoGainParams& resolved, const Iso3& X_WC) {
  CountView v;
  v.R = X_WC.linear().transpose();
  v.origin = X_WC.translation();
  v.tan_y = std::tan(0.5 * resolved.fov_h_rad);
  v.tan_z = std::tan(0.5 * resolved.fov_v_rad);
  v.near_m = resolved.near_m;
  v.far_m = resolved.far_m;
  return v;
}

CountView FaceView(int f, const Vec3& c, const gpu::PanoramaParams& p) {
  CountView v;
  const int a = f / 2;
  const double sign = f % 2 == 0 ? 1.0 : -1.0;
  v.R.setZero();
  v.R(0, a) = sign;
  v.R(1, (a + 1) % 3) = 1.0;
  v.R(2, (a + 2) % 3) = 1.0;
  v.origin = c;
  v.near_m = p.near_m;
  v.far_m = p.far_m;
  return v;
}

}  // namespace articover::experiments::bench
