#pragma once
// One closed-loop run driven by a caller's planner, one step at a time: what the Python
// module's `articover.Env` is (docs/python.md). The run is the one `articover run` makes (same
// options, simulation, observation, logs); the caller's actions are priced, confirmed and
// validated by planner::Toolkit, and built-in planners can be asked for their proposal.
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "articover/experiments/closed_loop.h"
#include "articover/gpu/grid.h"
#include "articover/planner/toolkit.h"

namespace articover::experiments {

struct EnvOptions {
  std::string world;    // world YAML / URDF / Collada path
  uint64_t seed = 1;    // the run's seed (start pose with variation "start", OMPL seeds)
  std::string out_dir;  // empty: no files
  std::string planner_name = "python";  // the manifest's planner name
  int max_steps = 20;
  int max_no_gain_steps = 2;
  double min_gain_fraction = 0.001;
  std::string stop = "gain";  // the run's stop rule (utility needs a planner that reports U)
  std::string variation = "none";
  bool bound = true;  // compute (or load) the coverable bound: coverage_of_coverable
  int obs_width_px = 0, obs_height_px = 0;  // 0: the robot camera's own resolution
  std::vector<std::string> set;             // KEY=VALUE overrides, as `articover run --set`
  bool progress = false;                    // the run's progress lines on stdout
};

/// An action of a caller: target openings by object name (objects not named keep their p) and
/// the viewpoint. `proposal`: the id Env::Plan gave the action; when the action is unchanged,
/// the built-in planner's own plan is executed, so a loop over Plan/Step logs what `articover
/// run` with that planner logs.
struct EnvAction {
  std::map<std::string, double> articulation;
  planner::Viewpoint viewpoint;
  int64_t proposal = 0;
};

class Env {
 public:
  /// Loads the world, creates the GL context (EnvironmentError without one), checks every
  /// option (InputError), and computes the bound when asked. Reset starts the run.
  explicit Env(const EnvOptions& options);
  ~Env();
  Env(const Env&) = delete;
  Env& operator=(const Env&) = delete;

  /// Starts the run (step 0: the initial observation); a run already started is closed first
  /// ("reset") and its folder is written over.
  void Reset();
  /// Ends the run ("finished") with this reason; empty: the stop reason of the last Plan call
  /// if it stopped, else the rules' reason, else "closed by the caller". Idempotent. Logs are
  /// complete after it.
  void Close(const std::string& reason = "");
  bool running() const;

  const World& world() const;
  const gpu::GridGeometry& grid() const;
  const ClosedLoopOptions& options() const;
  WorldState State() const;  // the simulation's, or the start state before Reset
  const CoverageState& Coverage() const;
  const ClosedLoopResult& Result() const;  // InputError before Reset
  /// Why the run's rules end it before the next step ("" while it may go on).
  std::string StopReason();

  /// Executes one action (InputError for a bad one, before anything moves).
  const StepRecord& Step(const EnvAction& action);
  /// The built-in planner's proposal for the current state (its own stop rule), or nullopt
  /// with *stop_reason when it stops.
  std::optional<EnvAction> Plan(const std::string& planner, std::string* stop_reason);

  /// Articulation by name over the current state, for the queries below.
  std::vector<double> Articulation(const std::map<std::string, double>& targets) const;
  gpu::Grid<uint8_t> Costmap(const std::map<std::string, double>& targets = {});
  gpu::Grid<float> PathCost(const std::map<std::string, double>& targets = {});
  gpu::Grid<float> UtilityMap(const std::map<std::string, double>& targets = {});
  std::vector<int64_t> InfoGain(const std::vector<planner::Viewpoint>& poses,
                                const std::map<std::string, double>& targets = {});

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace articover::experiments
