#pragma once
// Options of `articover run` that decide when a run ends and what a seed varies
// (docs/closed_loop.md, "Stop rules" and "Seeds and variation"):
//  - the stop rule (`--stop`): utility (the paper's U < 0), gain (only when nothing is gained),
//    coverage:F (a fraction of the coverable texels reached), budget:C (the cumulative Eq. 1
//    cost reached);
//  - the per-seed variation (`--variation`): none, start (the start pose drawn from the seed),
//    noise (the simulation's actuation and pose noise, seeded by the run seed).
// Sweeps set them as the run-option keys `stop`, `variation` and `min_gain_fraction` of a spec's
// params: / grid: (docs/experiments.md).
#include <cstdint>
#include <string>
#include <vector>

#include "articover/core/world.h"
#include "articover/sim/physics.h"

namespace articover::experiments {

struct StopRule {
  enum class Kind { kUtility, kGain, kCoverage, kBudget };
  Kind kind = Kind::kUtility;
  double value = 0.0;  // coverage: the fraction F in (0, 1]; budget: the cost C > 0
  /// "utility", "gain", "coverage:F", "budget:C" (the form ParseStopRule reads).
  std::string ToString() const;
  /// Whether the planner stops on U < 0 under this rule (PlannerParams::stop_on_negative_utility).
  bool StopsOnNegativeUtility() const { return kind == Kind::kUtility; }
};

/// Parses "utility", "gain", "coverage:F" (0 < F <= 1) or "budget:C" (finite C > 0). Anything
/// else is an InputError("", option, ...) that quotes the text and lists the forms.
StopRule ParseStopRule(const std::string& text, const std::string& option = "--stop");
/// The rule of a planner when --stop is not given: "utility" for greedy-panorama,
/// greedy-exhaustive and static, "gain" for random, open-all-first and external planners
/// (planner::StopsOnNegativeUtilityByDefault).
StopRule DefaultStopRule(const std::string& planner_name);

/// "none", "start" or "noise"; InputError("", option, ...) otherwise.
void CheckVariation(const std::string& variation, const std::string& option = "--variation");

/// The start pose of variation "start": a cell drawn uniformly, from `seed`, among the free cells
/// of the navigation grid (not lethal, not inscribed) that are reached from the world's initial
/// pose in the initial state and lie in a plane reachable surface, at the cell's centre, with a
/// yaw drawn uniformly in [-pi, pi). CPU pipeline (cpu-edt, cpu-dial): the same for every
/// renderer. InputError when no such cell exists.
Pose2 DrawStartPose(const World& world, uint64_t seed);

/// The simulation noise of variation "noise" (docs/closed_loop.md lists the values), seeded by
/// `seed`: the other fields of `params` are kept.
SimulationParams WithNoise(SimulationParams params, uint64_t seed);

/// The run options a sweep spec may set in params: / grid: besides the parameter keys of
/// overrides.h: "stop", "variation", "min_gain_fraction", "planner_timeout_s" (passed to
/// `articover run` as --stop, --variation, --min-gain-fraction, --planner-timeout-s).
const std::vector<std::string>& RunOptionKeys();
bool IsRunOptionKey(const std::string& key);
/// The `articover run` option of a run-option key ("--stop", ...).
std::string RunOptionFlag(const std::string& key);
/// The help text of that option (std::logic_error for a key that is not a run option).
std::string RunOptionHelp(const std::string& key);
/// Validates a run option's value: InputError("", element, ...) when it is not one.
void CheckRunOption(const std::string& key, const std::string& value, const std::string& element);
/// --min-gain-fraction: a finite number in [0, 1).
void CheckMinGainFraction(double fraction, const std::string& option = "--min-gain-fraction");

}  // namespace articover::experiments
