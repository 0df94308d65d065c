#pragma once
// OMPL validation of a base path over a nav2 costmap (OMPL stays a private dependency).
//
// State space: R^2 (the base is a disc, so its heading does not change what it collides with),
// bounded by the grid. A state is valid iff its cell is on the grid and passable
// (nav2 <= 252: neither lethal nor inscribed); clearance() is the metric distance of that
// cell to the nearest obstacle (DistanceField::distance_m). Motions are checked by an EXACT
// cell traversal (every cell the segment touches, corners included) instead of OMPL's default
// discrete checker: at half a cell the default checker can clip the corner of an inscribed
// cell between two samples, which the dense cell-by-cell test would catch.
// Planner: RRTConnect, then PathSimplifier::simplifyMax (shortcutting + B-spline smoothing is
// not used: it may leave the validated region; reduceVertices/shortcut re-validate motions).
// Determinism: every OMPL RNG involved (state sampler, RRTConnect, PathSimplifier) gets a local
// seed derived from `seed`; ompl::RNG::setSeed is never called, so the global seed sequence of
// the process does not matter and two calls with the same inputs give the same path. The
// planner is stopped by an iteration-independent condition (exact solution found) or the time
// budget; only the latter depends on the machine, and only when no path is found in time.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "articover/gpu/costmap.h"

namespace articover::planner {

struct BasePathParams {
  double time_s = 0.5;           // RRTConnect budget
  uint64_t seed = 1;             // local seed of every OMPL RNG used
  double escape_radius_m = 0.3;  // an invalid start may escape to a valid cell this close
  double goal_tolerance_m = 1e-6;
};

struct BasePath {
  bool solved = false;                  // an exact, validated path from start to goal
  std::string status;                   // ompl::base::PlannerStatus as text (or why not run)
  std::vector<Eigen::Vector2d> path_m;  // start first, goal last (escape point included)
  double length_m = 0.0;
  bool escaped = false;  // the start was invalid: path_m[0]->path_m[1] escapes
  std::vector<std::string> events;
};

/// Plans and validates a base path from start to goal on `costmap` (its nav2 and distance
/// grids). Never throws for an unreachable goal: solved=false with a status.
BasePath PlanBasePath(const gpu::Costmap& costmap, const Eigen::Vector2d& start_m,
                      const Eigen::Vector2d& goal_m, const BasePathParams& params);

/// True when the segment a->b touches only passable cells (the exact traversal used above).
bool SegmentValid(const gpu::Grid<uint8_t>& nav2, const Eigen::Vector2d& a_m,
                  const Eigen::Vector2d& b_m);

/// Euclidean length of a polyline.
double PolylineLength(const std::vector<Eigen::Vector2d>& path_m);

}  // namespace articover::planner
