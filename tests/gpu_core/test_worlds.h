#pragma once
// Tiny analytic worlds built in code for the GPU core tests (no loader, no atlas builder).
#include <cmath>

#include "articover/core/world.h"

namespace articover::test {

/// Axis-aligned box mesh centred at `c` with half extents `h`: 24 vertices with face normals,
/// counter-clockwise outward faces.
inline TriangleMesh BoxMesh(const Vec3f& c, const Vec3f& h, const Vec3f& color,
                            const std::string& name = "box") {
  TriangleMesh m;
  m.name = name;
  m.material.diffuse = color;
  for (int axis = 0; axis < 3; ++axis) {
    for (int sign = -1; sign <= 1; sign += 2) {
      Vec3f n = Vec3f::Zero();
      n[axis] = float(sign);
      // Two tangents u, v with u x v = n.
      Vec3f u = Vec3f::Zero(), v = Vec3f::Zero();
      u[(axis + 1) % 3] = 1.f;
      v[(axis + 2) % 3] = 1.f;
      if (sign < 0) std::swap(u, v);
      const uint32_t base = uint32_t(m.positions.size());
      const float su[4] = {-1, 1, 1, -1}, sv[4] = {-1, -1, 1, 1};
      for (int k = 0; k < 4; ++k) {
        Vec3f d = n + su[k] * u + sv[k] * v;
        m.positions.push_back(c + d.cwiseProduct(h));
        m.normals.push_back(n);
      }
      for (uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) m.indices.push_back(base + i);
    }
  }
  return m;
}

/// A quad p0 p1 p2 p3 (counter-clockwise seen from its front side) with uvs (0,0) (1,0) (1,1)
/// (0,1), as an ROI with a W x H texture and a full mask.
inline RoiSurface QuadRoi(const std::string& name, int link, const Vec3f& p0, const Vec3f& p1,
                          const Vec3f& p2, const Vec3f& p3, int w, int h) {
  RoiSurface r;
  r.name = name;
  r.link = link;
  r.mesh.name = name;
  r.mesh.positions = {p0, p1, p2, p3};
  const Vec3f n = (p1 - p0).cross(p2 - p0).normalized();
  r.mesh.normals = {n, n, n, n};
  r.mesh.uvs = {Vec2f(0, 0), Vec2f(1, 0), Vec2f(1, 1), Vec2f(0, 1)};
  r.mesh.indices = {0, 1, 2, 0, 2, 3};
  r.texture_width = w;
  r.texture_height = h;
  r.texel_mask.assign(size_t(w) * size_t(h), 1);
  r.texel_count = int64_t(w) * h;
  r.area_m2 = r.mesh.area_m2();
  return r;
}

/// A world with only the root link.
inline World EmptyWorld(const std::string& name) {
  World w;
  w.name = name;
  w.links.push_back(Link{"world", -1});
  return w;
}

inline int AddGeometry(World& w, TriangleMesh mesh, int link, GeometryRole role) {
  w.meshes.push_back(std::move(mesh));
  Geometry g;
  g.link = link;
  g.mesh = int(w.meshes.size()) - 1;
  g.role = role;
  w.geometries.push_back(g);
  return g.mesh;
}

/// Camera at (x, y, z) looking along +X (yaw 0, no tilt).
inline Iso3 CameraAt(double x, double y, double z, double yaw_rad = 0.0, double tilt_rad = 0.0) {
  WorldState s;
  s.base = Pose2{x, y, yaw_rad};
  s.camera_height_m = z;
  s.camera_tilt_rad = tilt_rad;
  return CameraPose(s);
}

}  // namespace articover::test
