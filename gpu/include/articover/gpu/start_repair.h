#pragma once
// Start repair: a run must begin on a cell the robot can stand on and drive from. A start pose
// that a world file or a default put inside an obstacle, off the map or in an enclosed pocket
// is moved once, before the run, to the nearest free cell of the reachable floor. The planner's
// own snapping (SourceMode::kSnap, within the footprint radius) only absorbs the small
// displacements physics causes; this repair handles a start far inside an obstacle.
#include <Eigen/Core>
#include <optional>
#include <string>

#include "articover/core/world.h"
#include "articover/gpu/grid.h"

namespace articover::gpu {

struct StartRepair {
  Eigen::Vector2d from_m = Eigen::Vector2d::Zero();  // the configured or default start
  Eigen::Vector2d to_m = Eigen::Vector2d::Zero();    // the centre of the cell the run starts on
  std::string reason;  // "inside an obstacle", "off the map", ... (why `from` was not usable)

  /// One line for logs, e.g. "start (0.000, 0.000) m is inside an obstacle; starting from the
  /// nearest free reachable cell (1.025, 0.025) m, 1.025 m away".
  std::string Line() const;
};

/// The repair of from_m on a nav2 costmap, nullopt when from_m is usable as it is. "Free" is
/// nav2 <= kMaxFreeCost; the reachable floor is the largest 8-connected set of free cells
/// (found by BFS; ties by the lowest cell index), because the shortest paths are 8-connected
/// and a smaller free pocket (e.g. the inside of a carcass) leads nowhere. A start is usable
/// when its cell lies on the map, is free and belongs to that set; otherwise the run starts
/// from the cell of that set nearest to from_m (Euclidean distance between cell centres, ties
/// by the lowest cell index). Throws InputError when the costmap has no free cell at all.
std::optional<StartRepair> FindStartRepair(const Grid<uint8_t>& nav2,
                                           const Eigen::Vector2d& from_m);

/// FindStartRepair on the costmap of `state` (computed on the CPU at the world's resolution),
/// applied to state.base (x, y; the yaw stays). InputError names the world file when the world
/// has no free reachable cell.
std::optional<StartRepair> RepairStart(const World& world, WorldState& state);

}  // namespace articover::gpu
