#pragma once
// The planner's machinery for planners written outside articover (the Python module, the
// `exec:` protocol): the maps of a configuration (costmap, path costs, Alg. 6 utility map),
// Alg. 4 information gain of explicit camera poses, and an action (articulation targets and a
// viewpoint) priced by Eq. 1 and validated by OMPL into the StepPlan the closed loop executes.
// Every number comes from the code the built-in planners use, so an external planner is judged
// by the same costs and the same observation model.
#include <memory>
#include <string>
#include <vector>

#include "articover/gpu/grid.h"
#include "articover/planner/planner.h"

namespace articover::planner {

/// A camera pose: base position on the floor, camera height, world yaw and pitch (positive
/// looks down), the convention of Candidate.
struct Viewpoint {
  double x_m = 0.0, y_m = 0.0, z_m = 0.0;
  double yaw_rad = 0.0, pitch_rad = 0.0;
};

/// What an external planner asks the robot to do in one step: move objects to target openings
/// (a full vector, one p per World::objects entry; entries equal to the current p move
/// nothing), then drive to the viewpoint and look.
struct Action {
  std::vector<double> articulation;
  Viewpoint viewpoint;
};

class Toolkit {
 public:
  /// `gl` may be null: costmaps, path costs and the CPU IG backend work without it; utility
  /// maps need it.
  Toolkit(const World& world, gpu::GlContext* gl, const PlannerParams& params);
  ~Toolkit();
  Toolkit(const Toolkit&) = delete;
  Toolkit& operator=(const Toolkit&) = delete;

  const gpu::GridGeometry& grid() const;

  /// nav2 costmap (0..254, docs/costmap.md) of `state` with `articulation` (empty: the state's).
  gpu::Grid<uint8_t> Costmap(const WorldState& state, const std::vector<double>& articulation);
  /// Path cost (metres-equivalent, Alg. 2) from the base's cell to every cell in that
  /// configuration, +inf where unreachable. InputError when the base is on no passable cell.
  gpu::Grid<float> PathCost(const WorldState& state, const std::vector<double>& articulation);
  /// Alg. 6 utility (utility units) of that configuration: -inf where unreachable or not
  /// estimated. Needs a GL context (std::runtime_error without one).
  gpu::Grid<float> UtilityMap(const WorldState& state, const CoverageState& coverage,
                              const std::vector<double>& articulation);
  /// Alg. 4 with the planner's camera: the unobserved ROI texels each pose would observe in
  /// that configuration.
  std::vector<int64_t> InfoGain(const WorldState& state, const CoverageState& coverage,
                                const std::vector<double>& articulation,
                                const std::vector<Viewpoint>& poses);
  /// The action as the step the loop executes: objects whose target differs from the state by
  /// more than PlannerParams::opening_tolerance are moved, the viewpoint's cost priced by Eq. 1
  /// at its cell, its gain confirmed by Alg. 4, the base path validated by OMPL. Mode
  /// "external". InputError when the action has the wrong length, a p outside [0, 1], a camera
  /// height the mast does not reach, or a viewpoint off the grid, unreachable or without an
  /// OMPL path in that configuration.
  /// `step_index` seeds OMPL as the built-in planners' step counter does.
  StepPlan PlanAction(const WorldState& state, const CoverageState& coverage, const Action& action,
                      int step_index);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace articover::planner
