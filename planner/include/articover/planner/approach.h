#pragma once
// The base route of moves the planner did not plan a path for: the approach to a manipulation
// pose and the drive to the viewpoint after articulating. The closed loop executes these; the
// planner asks the same question before it plans a closing, so that it never plans a motion
// the loop cannot approach.
#include <optional>
#include <vector>

#include "articover/core/world.h"

namespace articover::planner {

/// How far a start or goal cell may be moved to the nearest passable (goal: also reachable and
/// clear) cell.
constexpr double kSnapRadiusM = 0.6;

struct GridRoute {
  std::vector<Vec2> path;  // collinear runs collapsed; starts at `from`, ends at `goal`
  Vec2 goal = Vec2::Zero();
  double start_snap_m = 0.0;
  double goal_snap_m = 0.0;
};

/// The grid shortest path (Eq. 1's dist, CPU backends: exact and deterministic) in the costmap
/// of `state` from `from` to `to`. An impassable start or goal cell (a manipulation pose closer
/// to the object than the inscribed radius) is replaced by the nearest passable (and, for the
/// goal, reachable) cell within kSnapRadiusM; `goal` then says where the path really ends.
/// `goal_states` (may be empty): the goal must also be clear in each of these states, with one
/// cell of extra margin over the footprint (the grid rasterises thin geometry up to half a cell
/// off), so that the base does not stand in the path of a sliding or swinging door. nullopt
/// when there is no such route.
std::optional<GridRoute> GridPath(const World& world, const WorldState& state, const Vec2& from,
                                  const Vec2& to, const std::vector<WorldState>& goal_states = {});

/// The states an object passes from state's position to `target`, sampled at `samples` steps
/// (the start excluded): where the base must not stand while moving it.
std::vector<WorldState> MotionSweep(const WorldState& state, int object, double target,
                                    int samples = 8);

}  // namespace articover::planner
