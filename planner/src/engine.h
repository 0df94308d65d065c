#pragma once
// Internal machinery shared by every planner: per-configuration navigation maps, candidate
// evaluation (Eq. 1-2 pricing, Alg. 4 orientation search), OMPL validation of the chosen step.
#include <chrono>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "articover/gpu/info_gain.h"
#include "articover/gpu/navigation.h"
#include "articover/gpu/orientation_scorer.h"
#include "articover/gpu/utility.h"
#include "articover/planner/approach.h"
#include "articover/planner/planner.h"

namespace articover::planner::detail {

/// A target articulation vector and what it moves.
struct Configuration {
  std::vector<double> articulation;
  std::vector<int> moved;  // objects whose p differs from the current state
  double opening = -1.0;
  std::string mode;   // "static", "single", "open-all", "random", ...
  std::string label;  // "none" or the object names joined by '+'
};

/// Navigation maps of one configuration, and the travel cost of every cell from the current
/// base position (through the handle pose first when include_handle_detour is set).
struct ConfigMaps {
  Configuration config;
  WorldState state;         // the current state with config.articulation
  gpu::NavigationMaps nav;  // maps in this configuration, paths from the start
  bool ok = false;          // the start (or the handle pose) could be resolved
  std::string note;
  std::vector<double> travel_m;      // per cell, metres-equivalent; +inf unreachable
  std::vector<int> reachable;        // reachable cells inside a reachable surface region
  std::optional<Pose2> handle_pose;  // detour only: where leg 1 ends
  // Detour with closings first: the loop's route from the closing's pose to the approach of
  // the object opened, in the state the closings leave (leg 2 starts at its end).
  std::vector<Vec2> between_legs;
};

/// Eq. 1 priced in utility units by utility.h's ONE pricing function (ViewpointCost):
/// inflation = price * k(v), travel = price * max(0, path_m - k(v)), articulation = sum of c.
CostTerms PriceStep(const World& world, uint8_t nav2, double path_m, double articulation_raw);
double GainUtility(const World& world, double ig_texels);
double Utility(const World& world, double gain_utility, const CostTerms& c);

class Engine {
 public:
  Engine(const World& world, gpu::GlContext* gl, const PlannerParams& params);

  const World& world() const { return world_; }
  const PlannerParams& params() const { return params_; }
  const gpu::GridGeometry& grid() const { return nav_->geometry(); }

  /// Starts a step: coverage uploaded, caches cleared, timers reset.
  void BeginStep(const WorldState& state, const CoverageState& coverage, StepPlan* plan);
  /// Maps of a configuration (cached for the step).
  ConfigMaps& Maps(const Configuration& config);

  Configuration Current() const;  // "move nothing"
  Configuration Single(int object, double opening) const;
  Configuration Multi(const std::vector<int>& objects, double opening,
                      const std::string& mode) const;
  /// "none" + every object x every opening that changes it.
  std::vector<Configuration> GreedyConfigurations() const;

  /// Camera heights to sample (1 if fixed, else height_samples over [z_min, z_max]).
  std::vector<double> Heights() const;
  gpu::OrientationSamples Orientations() const;
  std::vector<int> StridedCells(const ConfigMaps& m, int stride) const;

  /// Full Alg. 4 orientation search at one cell (all heights): the best candidate.
  Candidate Confirm(ConfigMaps& m, int cell);
  /// Confirm for several (configuration, cell) pairs, the same candidates in the same order:
  /// with the id-cube scorer, the cells of one configuration share one Alg. 4 batch (one
  /// synchronisation instead of one per cell).
  std::vector<Candidate> ConfirmMany(const std::vector<std::pair<ConfigMaps*, int>>& items);
  /// The confirmed gain's IG, utility and base yaw (pan 0) of a candidate; counts it.
  void FinishConfirmed(Candidate* c, int64_t best_gain);
  /// Cheap ranking estimate (coarse Alg. 4: low resolution, few orientations, the middle
  /// camera height; `top`: the highest).
  double Estimate(ConfigMaps& m, int cell, bool top = false);
  /// The same ranking estimate for many cells from the id-cube scorer: the best orientation's
  /// estimate at the middle camera height (`top`: the highest), one id cube per cell (kept
  /// between calls, so a configuration ranked again costs little). Empty when there is no
  /// scorer.
  std::vector<double> EstimateMany(ConfigMaps& m, const std::vector<int>& cells, bool top = false);
  bool HasScorer() const { return scorer_ != nullptr; }
  /// A candidate for one explicit pose (random baseline), IG confirmed at that pose.
  Candidate AtPose(ConfigMaps& m, int cell, double height_m, double yaw_rad, double pitch_rad,
                   int64_t gain);
  std::vector<int64_t> EvaluatePoses(ConfigMaps& m, const std::vector<Iso3>& poses);

  /// Sorts `candidates`, decides stop / chooses, validates with OMPL, fills *plan. `must_step`:
  /// neither a negative utility nor the lack of a confirmed gain stops the step (open-all-first
  /// while objects remain closed); only the lack of a candidate or of a base path does.
  void Finish(std::vector<Candidate> candidates, StepPlan* plan, bool must_step = false);

  /// approach.h's MovingPart of an object, built once per planner.
  const World& MovingPartOf(int object);
  /// Alg. 5-6 utility maps (null without a GL context), and the anchor options they use.
  gpu::UtilityEstimator* Estimator();
  /// The Alg. 6 utility map of a configuration: anchors at the openings of the objects it
  /// opens (or the scene's when it opens none). Needs Estimator(); InputError from the anchors.
  gpu::UtilityMap UtilityMapOf(const ConfigMaps& m);
  gpu::AnchorOptions AnchorOptions() const;
  const WorldState& state() const { return *state_; }
  const CoverageState& coverage() const { return *coverage_; }
  void AddTiming(const std::string& name, double ms);
  double Ms(std::chrono::steady_clock::time_point since) const;
  int step_index() const { return step_index_; }
  /// The next BeginStep gets step index `next` (resume).
  void SetStepIndex(int next) { step_index_ = next - 1; }

 private:
  void SetIgState(gpu::InfoGainEvaluator& ig, const ConfigMaps& m, bool* flag_state);
  /// Where the closed loop's approach to move `object` to `target` from the current state
  /// ends (approach.h: the first of its manipulation poses it reaches, or the nearest cell
  /// clear of the motion); nullopt when the loop would find no grid route (it then drives
  /// straight).
  std::optional<Vec2> ApproachGoal(int object, double target);
  /// The loop's route from `from` to the approach of the object c opens (its last moved
  /// object), in the state c's closings leave; nullopt when the grid reaches no pose of it.
  std::optional<GridRoute> ApproachAfterClosings(const Configuration& c, const Vec2& from);
  /// Leg 1 (to the first moved object's approach) and leg 2 (on in the new configuration) of
  /// m's travel; m->note says why there is none.
  void DetourLegs(ConfigMaps* m, const Vec2& start);
  Candidate MakeCandidate(const ConfigMaps& m, int cell) const;

  const World& world_;
  gpu::GlContext* gl_;
  PlannerParams params_;
  std::unique_ptr<gpu::Navigator> nav_;
  std::unique_ptr<gpu::InfoGainEvaluator> ig_, ig_coarse_;
  std::unique_ptr<gpu::OrientationScorer> scorer_;  // null: exhaustive orientation search
  std::vector<double> scorer_state_;
  std::unique_ptr<gpu::UtilityEstimator> utility_;
  const WorldState* state_ = nullptr;
  const CoverageState* coverage_ = nullptr;
  StepPlan* plan_ = nullptr;
  std::map<std::vector<double>, std::unique_ptr<ConfigMaps>> cache_;
  std::unique_ptr<GridRoutes> approach_;                // this step's, from the base
  std::map<int, std::unique_ptr<World>> moving_parts_;  // MovingPart by object
  std::vector<double> ig_state_, ig_coarse_state_;
  int step_index_ = -1;
  std::map<std::string, double> timings_;
  std::vector<std::string> timing_order_;
};

}  // namespace articover::planner::detail
