#pragma once
// The closed loop of the paper's Sec. V-C: plan -> execute in the Bullet simulation -> observe ->
// log, until the planner stops, a step limit, a wall-time limit or a stop request (SIGINT /
// SIGTERM). See docs/closed_loop.md for the loop, the files it writes and their columns, and the
// crash-safety guarantees.
//
// Who decides what:
//  - the planner chooses the step from the state the SIMULATION reports (never from the plan);
//  - the simulation decides what happens (a door may stop early, the base may be blocked);
//  - only the observation (InfoGain::Commit from the achieved camera pose, Alg. 4) updates the
//    coverage; the planner's IG estimate is logged next to the achieved gain.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "articover/core/world.h"
#include "articover/experiments/run_options.h"
#include "articover/gpu/info_gain.h"
#include "articover/planner/planner.h"
#include "articover/sim/physics.h"

namespace articover::gpu {
class GlContext;
}

namespace articover::experiments {

/// What a run does and records. Everything here is written into manifest.json.
struct ClosedLoopOptions {
  std::filesystem::path out_dir;  // empty: no files (in-process use, tests)
  int max_steps = 20;             // planned steps (the initial observation is step 0, extra)
  double max_wall_s = 0.0;        // 0 = no limit; checked before each planning call
  bool observe_initial = true;    // step 0: commit what the camera sees before moving
  /// Stop ("no progress") after this many consecutive planned steps whose observation added no
  /// texel, or fewer than min_gain_fraction of the coverable texels (0 = never): a planner whose
  /// estimate keeps promising texels that the observation camera does not see would otherwise
  /// repeat the same step until max_steps.
  int max_no_gain_steps = 2;
  /// A step's observed gain below this fraction of coverable_texels (of the total ROI texels
  /// when that is unknown) counts as no gain for max_no_gain_steps.
  double min_gain_fraction = 0.001;
  /// When the run ends besides the planner's own stops (docs/closed_loop.md, "Stop rules"): any
  /// rule but "utility" needs a planner made with PlannerParams::stop_on_negative_utility off,
  /// and planner_params must say so (InputError otherwise).
  StopRule stop;
  /// The ROI texels that can be observed at all (an upper bound computed elsewhere); -1 =
  /// unknown. Logged as coverable_texels / coverage_of_coverable, and the base of coverage:F and
  /// of min_gain_fraction; unknown (or 0), those use the total ROI texels.
  int64_t coverable_texels = -1;
  /// Per ROI, 1 = coverable (Bound::mask, experiments/bound.h); empty = not known. When set,
  /// coverable_texels must be its count, and coverage_of_coverable counts only the observed
  /// texels inside it: the bound samples camera poses on a lattice, so a run can observe a
  /// texel the bound missed; those are logged as outside_bound_texels, never as coverage above 1.
  CoverageState coverable_mask;
  /// Where coverable_texels came from (the bound's cache key and parameters), for the manifest.
  nlohmann::json bound;
  /// What the seed varies besides the planner's own draws: "none", "start" (the start pose,
  /// DrawStartPose) or "noise" (sim replaced by WithNoise(sim, seed)).
  std::string variation = "none";
  bool snapshots = false;  // PNGs per step (camera view + top view) and a final top view
  int snapshot_width_px = 640;
  int snapshot_height_px = 480;
  /// The observation camera (Alg. 4 commit). Zero optics = the robot camera; the default
  /// resolution is the robot camera's own (width_px/height_px 0 are replaced by it).
  gpu::InfoGainParams observation{0, 0};
  SimulationParams sim;
  ManipulationParams manipulation;
  bool progress = true;  // a progress line per step (in place on a terminal)
  std::FILE* progress_stream = stdout;
  std::function<bool()> stop_requested;  // polled after every step; true ends the run
  /// Continue the run in out_dir that was killed: its finished steps (the rows of steps.csv)
  /// are re-executed from their logged plans and verified against the log, the planner's step
  /// counter is restored, a half-written tail is dropped, then the loop goes on. Every option
  /// that decides the outcome must equal the manifest's (InputError otherwise).
  bool resume = false;

  // Metadata, recorded in the manifest (the seed also draws the variation; planner_params is
  // checked against the stop rule).
  std::string world_path;
  std::string planner_name;
  /// An external planner (docs/external-planners.md): its --planner text, the shell command it
  /// runs and the protocol, recorded as the manifest's planner.external; null for built-ins.
  nlohmann::json planner_external;
  uint64_t seed = 0;
  planner::PlannerParams planner_params;
  std::vector<std::string> command_line;
  int gpu_device = -1;
};

/// One articulated object moved within a step.
struct ObjectMove {
  int object = -1;
  std::string name;
  double p_before = 0.0;
  double p_target = 0.0;
  double p_achieved = 0.0;
  bool reached = false;
  bool blocked = false;  // the simulation stopped it early (contact / limit)
  std::string blocked_by;
  bool has_manipulation_pose = false;
  Pose2 manipulation_pose;
  std::string approach_path;  // "grid" (shortest path) or "straight" (fallback)
  bool approach_reached = false;
  double approach_driven_m = 0.0;
  double approach_sim_s = 0.0;
  double articulate_sim_s = 0.0;
};

/// One row of steps.csv (and, with the plan and execution results, one line of steps.jsonl).
struct StepRecord {
  int step = 0;
  bool initial = false;  // step 0: observation from the initial pose, no plan
  planner::StepPlan plan;
  std::vector<ObjectMove> moves;
  std::string path_source;  // "planner", "grid" (replanned after articulating), "straight"
  std::vector<Vec2> path_executed_m;
  double path_planned_m = 0.0;  // the planner's path_length_m
  double path_driven_m = 0.0;   // driven toward the viewpoint (manipulation approaches apart)
  double approach_driven_m = 0.0;
  bool drive_reached = false;
  bool drive_blocked = false;
  std::string drive_blocked_by;
  WorldState achieved;          // after the step (camera height included)
  double camera_yaw_rad = 0.0;  // world yaw of the achieved camera
  // Simulated time.
  double sim_time_s = 0.0;  // cumulative at the end of the step
  double sim_approach_s = 0.0, sim_articulate_s = 0.0, sim_drive_s = 0.0, sim_camera_s = 0.0;
  // Observation.
  int64_t ig_achieved = 0;  // texels newly observed by this step's commit
  int64_t observed_texels = 0;
  double coverage = 0.0;          // observed_texels / World::TotalRoiTexels()
  int64_t coverable_texels = -1;  // ClosedLoopOptions::coverable_texels (-1: unknown)
  double coverage_of_coverable = std::numeric_limits<double>::quiet_NaN();  // NaN: unknown
  int64_t outside_bound_texels = -1;  // observed but not in coverable_mask (-1: no mask)
  // Cumulative planned cost terms of the chosen candidates (utility units, Eq. 1).
  double cum_travel_cost = 0.0, cum_articulation_cost = 0.0, cum_inflation_cost = 0.0;
  double cum_driven_m = 0.0;  // every metre the base drove so far (approaches included)
  // What the simulation executed, at Eq. 1's prices, the same for every planner (a planner's
  // terms above price its own idea of the route): travel_cost_per_m per metre driven in this
  // step (approaches included) plus each moved object's articulation cost from p_before to
  // p_achieved; no inflation term (that prices the planned viewpoint's clearance).
  double cost_spent = 0.0;
  double cum_spent_cost = 0.0;  // the sum of cost_spent so far
  bool blocked = false;         // anything in the step was blocked
  std::vector<std::string> events;
  // Wall clock (timings.csv / steps.jsonl only; never in steps.csv).
  double plan_wall_ms = 0.0, execute_wall_ms = 0.0, observe_wall_ms = 0.0, snapshot_wall_ms = 0.0,
         step_wall_ms = 0.0;
};

struct ClosedLoopResult {
  std::string status;       // "finished", "interrupted" (a stop request), "planner_failed"
                            // (planner::PlannerFailed: stop_reason is its message)
  std::string stop_reason;  // the planner's, "max steps", "wall-time limit", "no progress ...",
                            // "stop requested"
  std::vector<StepRecord> steps;  // plan.utility_map is not kept (memory of long runs)
  CoverageState coverage;
  double coverage_fraction = 0.0;
  double sim_time_s = 0.0;
  double wall_s = 0.0;
};

/// Runs the loop. `planner` must have been made for `world` (and `gl`). Writes the files of
/// docs/closed_loop.md when options.out_dir is set (created if missing). A planner::PlannerFailed
/// from the planner ends the run "planner_failed" like a normal end (masks, logs of every
/// finished step, the manifest with `error`) and is not rethrown. Other exceptions from the
/// planner, simulation or GPU propagate after the manifest was rewritten with status "failed".
/// The planner's OnRunEnd is called with the final status in every case.
ClosedLoopResult RunClosedLoop(const World& world, gpu::GlContext& gl, planner::Planner& planner,
                               const ClosedLoopOptions& options);

/// Sets options.coverable_texels, coverable_mask and bound from the coverable bound of the
/// planner's observation model (experiments/bound.h: from the cache, or computed once). A world
/// with nothing coverable gets coverable_texels 0 and UncoverableMessage on stderr.
void AttachCoverableBound(const World& world, gpu::GlContext& gl,
                          const planner::PlannerParams& params, bool quiet,
                          ClosedLoopOptions& options);

/// The closed loop driven from outside, one step at a time (the Python module's Env): the
/// same manifest, logs, simulation and observation as RunClosedLoop, with plans that the caller
/// makes (planner::Toolkit::PlanAction, or a built-in planner's Plan). The constructor starts
/// the run (step 0, the initial observation); Close ends it. A session destroyed unclosed
/// leaves its manifest "interrupted". options.resume is refused (InputError).
class ClosedLoopSession {
 public:
  ClosedLoopSession(const World& world, gpu::GlContext& gl, const ClosedLoopOptions& options);
  ~ClosedLoopSession();
  ClosedLoopSession(const ClosedLoopSession&) = delete;
  ClosedLoopSession& operator=(const ClosedLoopSession&) = delete;

  /// What the simulation reports now (the mast height included), as a planner sees it.
  WorldState State() const;
  const ClosedLoopResult& Result() const;
  /// The number the next step gets (1 after the initial observation).
  int NextStep() const;
  /// Why the loop's rules (stop rule, max_steps, no progress, wall time, a stop request) end
  /// the run before the next step; empty while it may go on.
  std::string StopReason();
  /// Executes, observes and logs one plan (plan.stop must be false): the new record.
  /// InputError after Close; any other error marks the run failed and propagates.
  const StepRecord& Step(planner::StepPlan plan);
  /// Ends the run "finished" with this reason (empty: the rules' reason, or "closed by the
  /// caller"). Idempotent.
  const ClosedLoopResult& Close(const std::string& reason = "");
  bool closed() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The header of steps.csv (docs/closed_loop.md lists the meaning of every column).
const std::vector<std::string>& StepsCsvColumns();
/// The header of timings.csv.
const std::vector<std::string>& TimingsCsvColumns();

/// SIGINT/SIGTERM set a flag that StopSignalReceived() reports; the second signal restores the
/// default action (a second Ctrl-C kills at once).
void InstallStopSignalHandlers();
bool StopSignalReceived();
/// The signal number that requested the stop (0 if none).
int StopSignalNumber();

}  // namespace articover::experiments
