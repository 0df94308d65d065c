#pragma once
// Tiny analytic worlds for the planner tests: a 4 m x 4 m floor, 0.1 m cells, a robot of radius
// 0.2 m at the origin, cupboards made of thin boxes with a sliding front door.
#include "../info_gain/test_worlds.h"

namespace articover::testing {

inline World PlannerWorld() {
  World w = EmptyWorld(60.0);
  w.robot.footprint_radius_m = 0.2;
  w.robot.height_band_min_m = 0.02;
  w.robot.height_band_max_m = 1.8;
  w.robot.initial_pose = Pose2{0.3, 0.0, 0.0};
  w.grid.resolution_m = 0.1;
  w.grid.inscribed_radius_m = 0.2;
  w.grid.inflation_radius_m = 0.4;
  w.grid.cost_scaling_factor = 10.0;
  w.reachable[0].region = AlignedBox2(Vec2(-2, -2), Vec2(2, 2));
  w.reachable[0].z_min = w.reachable[0].z_max = 1.0;
  w.costs.alpha = 1.0;
  w.costs.gain_per_texel = 5e-2;  // 80 texels of a 20-texel/m ROI: 4.0 > opening (1.5)
  w.costs.beta = 1.0;
  w.costs.travel_cost_per_m = 0.1;
  return w;
}

/// Quad in the plane x = x_m facing +X (counter-clockwise seen from +X).
inline TriangleMesh FacingPlusX(double x_m, double y0, double y1, double z0, double z1) {
  return Quad(Vec3(x_m, y0, z0), Vec3(x_m, y1, z0), Vec3(x_m, y1, z1), Vec3(x_m, y0, z1));
}

/// A cupboard whose opening faces the origin: side s = +1 puts it at x in [1.0, 1.4], s = -1 at
/// x in [-1.4, -1.0]; y in [-0.3, 0.3] + y_offset. Its back wall carries an ROI facing the
/// opening; a sliding door (an articulated object, travel 0.7 m along slide * Y) closes the
/// front. Returns the object index.
inline int AddCupboard(World& w, double s, const std::string& name, double texels_per_m = 20.0,
                       bool with_door = true, double y_offset = 0.0, double slide = 1.0) {
  auto box = [&](double x0, double x1, double y0, double y1, double z0, double z1) {
    return Box(Vec3(std::min(s * x0, s * x1), y0 + y_offset, z0),
               Vec3(std::max(s * x0, s * x1), y1 + y_offset, z1));
  };
  AddObstacle(w, box(1.0, 1.4, -0.3, 0.3, 0.58, 0.6), 0);   // top
  AddObstacle(w, box(1.38, 1.4, -0.3, 0.3, 0.0, 0.6), 0);   // back
  AddObstacle(w, box(1.0, 1.4, -0.3, -0.28, 0.0, 0.6), 0);  // side
  AddObstacle(w, box(1.0, 1.4, 0.28, 0.3, 0.0, 0.6), 0);    // side
  const double y0 = -0.25 + y_offset, y1 = 0.25 + y_offset;
  const TriangleMesh roi =
      s > 0 ? FacingMinusX(1.37, y0, y1, 0.1, 0.5) : FacingPlusX(-1.37, y0, y1, 0.1, 0.5);
  AddRoi(w, roi, texels_per_m, name + "_back", 0);
  if (!with_door) return -1;
  const int link = AddSlider(w, name, slide * Vec3::UnitY(), 0.7);
  AddObstacle(w, box(0.96, 0.99, -0.3, 0.3, 0.0, 0.6), link);
  return int(w.objects.size()) - 1;
}

}  // namespace articover::testing
