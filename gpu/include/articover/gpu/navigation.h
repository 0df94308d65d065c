#pragma once
// One reusable pipeline for "costmap + shortest paths of a WorldState" (Alg. 1-3), so that the
// CLI, the planner and the utility maps wire it the same way:
//   occupancy (OccupancyRenderer when a GL context is given, else ComputeOccupancyCpu)
//   -> distance transform (backend from ResolveDistanceBackend: "auto", "cpu", "gles", a name)
//   -> MakeCostmap (the world's GridParams)
//   -> MakeEdgeWeights (world.costs.inflation_weight)
//   -> single-source shortest paths from the robot's cell (ResolvePathBackend).
// The Navigator keeps its renderer, distance transform and solver between calls (they keep GL
// buffers), so calling Compute() once per planning step costs only the passes themselves.
// Not thread-safe; with a GL context, use it on the context's thread.
#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "articover/core/world.h"
#include "articover/gpu/costmap.h"
#include "articover/gpu/grid.h"
#include "articover/gpu/occupancy.h"
#include "articover/gpu/shortest_path.h"

namespace articover::gpu {

class GlContext;

struct NavigationParams {
  std::string distance_backend = "auto";  // as ResolveDistanceBackend
  std::string path_backend = "auto";      // as ResolvePathBackend
  double resolution_m = 0.0;              // <= 0: the world's grid.resolution_m
  /// Shortest-path solvers "auto" may choose among.
  std::vector<std::string> path_candidates = {"cpu-dial", "cpu-dijkstra", "gles-bf-flags",
                                              "gles-bf-xfb", "gles-bf-tiles"};
};

/// How the start point was turned into the source cell.
enum class SourceMode {
  kStrict,  // the cell under from_m must be passable (nav2 <= 252), else InputError
  kSnap     // else the nearest passable cell within the footprint radius (InputError if none)
};

struct NavigationMaps {
  GridGeometry geometry;
  OccupancyGrid occupancy;
  Costmap costmap;
  EdgeWeights weights;
  PathField paths;  // from source_cell; empty (source -1) when no paths were asked
  Eigen::Vector2i requested_cell{-1, -1};  // the cell under from_m
  Eigen::Vector2i source_cell{-1, -1};     // the cell the paths start from
  bool snapped = false;                    // source_cell != requested_cell
  std::string snap_note;                   // one line when snapped, e.g. for logs
  std::string occupancy_backend;           // "gles-raster" / "cpu-raster"
  std::string distance_backend, distance_reason;
  std::string path_backend, backend_reason;                // backend_reason: the path solver's
  std::vector<std::pair<std::string, double>> timings_ms;  // "occupancy", "distance", ...

  /// Path cost in metres-equivalent (dist / 1e4) at a cell, +inf where unreachable.
  double PathMetres(int cell) const;
  bool Reachable(int cell) const;  // passable and reached from the source
};

class Navigator {
 public:
  /// gl may be null: everything on the CPU ("gles" backends then throw EnvironmentError).
  /// Builds the grid geometry (MakeGridGeometry) and, with gl, the occupancy renderer; throws
  /// InputError for a bad resolution or world, EnvironmentError when a GLES backend was named
  /// and no context is given, InputError for unknown backend names.
  Navigator(GlContext* gl, const World& world, const NavigationParams& params = {});
  ~Navigator();
  Navigator(const Navigator&) = delete;
  Navigator& operator=(const Navigator&) = delete;

  const GridGeometry& geometry() const { return geometry_; }
  const InflationParams& inflation() const { return inflation_; }

  /// Occupancy, costmap and edge weights of `state` (no shortest paths).
  NavigationMaps ComputeCostmap(const WorldState& state);
  /// ComputeCostmap plus the shortest-path field from from_m's cell. kStrict: InputError if
  /// from_m is off the map or on an impassable (lethal / inscribed) cell. kSnap: an impassable
  /// start is moved to the nearest passable cell (Euclidean distance between cell centres,
  /// ties by lowest index) within world.robot.footprint_radius_m, and NavigationMaps::snapped /
  /// snap_note say so (a robot may stand on an inscribed cell after physics); InputError if
  /// none is that close or from_m is off the map.
  NavigationMaps Compute(const WorldState& state, const Eigen::Vector2d& from_m,
                         SourceMode mode = SourceMode::kStrict);

 private:
  struct Impl;
  const World* world_;
  GridGeometry geometry_;
  InflationParams inflation_;
  std::unique_ptr<Impl> impl_;
};

/// The source cell for from_m on a costmap (the rule of Navigator::Compute); exposed for
/// tests and for callers that have a costmap already. `note` receives the snap message.
Eigen::Vector2i ResolveSourceCell(const Grid<uint8_t>& nav2, const Eigen::Vector2d& from_m,
                                  SourceMode mode, double snap_radius_m, std::string* note);

}  // namespace articover::gpu
