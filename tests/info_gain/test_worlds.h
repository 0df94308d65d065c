#pragma once
// Tiny analytic worlds for the information-gain and panorama tests, built in code.
#include <Eigen/Geometry>
#include <string>

#include "articover/core/world.h"
#include "articover/sim/roi_atlas.h"

namespace articover::testing {

/// Planar quad a, b, c, d (counter-clockwise seen from the front): two triangles.
inline TriangleMesh Quad(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d,
                         const std::string& name = "quad") {
  TriangleMesh m;
  m.name = name;
  for (const Vec3& p : {a, b, c, d}) m.positions.push_back(p.cast<float>());
  m.indices = {0, 1, 2, 0, 2, 3};
  return m;
}

/// Axis-aligned box [lo, hi], faces outward (counter-clockwise seen from outside).
inline TriangleMesh Box(const Vec3& lo, const Vec3& hi, const std::string& name = "box") {
  TriangleMesh m;
  m.name = name;
  for (int k = 0; k < 8; ++k) {
    m.positions.push_back(Vec3f(float(k & 1 ? hi.x() : lo.x()), float(k & 2 ? hi.y() : lo.y()),
                                float(k & 4 ? hi.z() : lo.z())));
  }
  // Corner index = x + 2y + 4z.
  m.indices = {0, 2, 3, 0, 3, 1,   // -z
               4, 5, 7, 4, 7, 6,   // +z
               0, 1, 5, 0, 5, 4,   // -y
               2, 6, 7, 2, 7, 3,   // +y
               0, 4, 6, 0, 6, 2,   // -x
               1, 3, 7, 1, 7, 5};  // +x
  return m;
}

/// An empty world with a root link, a robot camera (fov_h, 4:3, near 0.05, far 10).
inline World EmptyWorld(double fov_h_deg = 60.0) {
  World w;
  w.name = "test";
  w.links.push_back(Link{"world"});
  w.robot.camera.fov_h_rad = fov_h_deg * M_PI / 180.0;
  w.robot.camera.width = 640;
  w.robot.camera.height = 480;
  w.robot.camera.near_m = 0.05;
  w.robot.camera.far_m = 10.0;
  ReachableSurface plane;
  plane.name = "floor_area";
  plane.region = AlignedBox2(Vec2(-3, -3), Vec2(3, 3));
  plane.z_min = plane.z_max = 1.0;
  w.reachable.push_back(plane);
  return w;
}

inline int AddObstacle(World& w, TriangleMesh mesh, int link = 0,
                       GeometryRole role = GeometryRole::kObstacle) {
  w.meshes.push_back(std::move(mesh));
  Geometry g;
  g.link = link;
  g.mesh = int(w.meshes.size()) - 1;
  g.role = role;
  w.geometries.push_back(g);
  return g.mesh;
}

inline int AddRoi(World& w, const TriangleMesh& mesh, double texels_per_m, const std::string& name,
                  int link = 0) {
  RoiSurface r = BuildRoiAtlas(mesh, texels_per_m);
  r.name = name;
  r.link = link;
  w.rois.push_back(std::move(r));
  return int(w.rois.size()) - 1;
}

/// Adds a link moved by a prismatic joint along `axis` by 0..travel_m, driven by an articulated
/// object named `name` (p = 0 at 0, p = 1 at travel_m). Returns the link index.
inline int AddSlider(World& w, const std::string& name, const Vec3& axis, double travel_m) {
  Joint j;
  j.name = name + "_joint";
  j.type = JointType::kPrismatic;
  j.parent_link = 0;
  j.child_link = int(w.links.size());
  j.axis = axis.normalized();
  j.lower = 0.0;
  j.upper = travel_m;
  w.joints.push_back(j);
  Link l;
  l.name = name;
  l.parent_joint = int(w.joints.size()) - 1;
  w.links.push_back(l);
  ArticulatedObject o;
  o.name = name;
  o.joint = int(w.joints.size()) - 1;
  o.q_closed = 0.0;
  o.q_open = travel_m;
  w.objects.push_back(o);
  return j.child_link;
}

/// The fronto-parallel ROI of the analytic cases: the plane x = x_m facing -X (towards a camera
/// at the origin looking along +X), y in [y0, y1], z in [z0, z1].
inline TriangleMesh FacingMinusX(double x_m, double y0, double y1, double z0, double z1) {
  // Counter-clockwise seen from -X (image right = -Y, image up = +Z).
  return Quad(Vec3(x_m, y1, z0), Vec3(x_m, y0, z0), Vec3(x_m, y0, z1), Vec3(x_m, y1, z1));
}

/// The analytic scene of tests/info_gain: a 1 m x 1 m ROI at x = 2 (100 x 100 texels of 1 cm)
/// facing a camera at the origin.
inline World QuadWorld() {
  World w = EmptyWorld();
  AddRoi(w, FacingMinusX(2.0, -0.5, 0.5, -0.5, 0.5), 100.0, "wall");
  return w;
}

}  // namespace articover::testing
