#pragma once
// The base route of moves the planner did not plan a path for: the approach to a manipulation
// pose and the drive to the viewpoint after articulating. The closed loop executes these; the
// planner asks the same question before it plans a closing, so that it never plans a motion
// the loop cannot approach.
#include <cstdint>
#include <memory>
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

/// GridPath's work that depends on the state and the start only (costmap, path field), kept for
/// many goals and goal constraints; GridPath(...) == GridRoutes(world, state, from).To(to,
/// ClearIn(goal_states)).
class GridRoutes {
 public:
  GridRoutes(const World& world, const WorldState& state, const Vec2& from);
  ~GridRoutes();
  GridRoutes(GridRoutes&&) noexcept;
  GridRoutes& operator=(GridRoutes&&) noexcept;

  /// Per cell, 1 where the footprint with one cell of margin is clear in this state and in each
  /// of `states` (see GridPath); depends on neither the start nor a goal. With `moving` (a
  /// MovingPart of the world: what differs between this state and `states`), only its geometry
  /// is rasterised in `states`: the same mask, at a fraction of the work.
  std::vector<uint8_t> ClearIn(const std::vector<WorldState>& states,
                               const World* moving = nullptr) const;
  /// How many cells the start reaches (0 when the start has no passable cell near it).
  int64_t ReachableCells() const;
  /// The route to `to`; with a `goal_clear` mask (ClearIn), the goal must also be clear there.
  std::optional<GridRoute> To(const Vec2& to, const std::vector<uint8_t>* goal_clear) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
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

/// The first of `poses` (ManipulationPoses: the order to try them in) that `routes` reaches
/// with its goal clear in `goal_clear` (may be null): the pose's index and its route. nullopt
/// when `routes` reaches none of them. The closed loop approaches an object this way, and the
/// planner asks it before it plans a closing.
struct PoseRoute {
  size_t pose = 0;
  GridRoute route;
};
std::optional<PoseRoute> FirstReachable(const GridRoutes& routes, const std::vector<Pose2>& poses,
                                        const std::vector<uint8_t>* goal_clear);

/// The world with only the geometry that moves with `object` (the links below its joint): for
/// GridRoutes::ClearIn of that object's motion.
World MovingPart(const World& world, int object);

/// The states an object passes from state's position to `target`, sampled at `samples` steps
/// (the start excluded): where the base must not stand while moving it.
std::vector<WorldState> MotionSweep(const WorldState& state, int object, double target,
                                    int samples = 8);

}  // namespace articover::planner
