#pragma once
// Planners outside articover (docs/external-planners.md). "exec:COMMAND" runs COMMAND through
// /bin/sh -c as a child process and speaks the protocol articover-planner/1 with it: one JSON
// object per line over the child's stdin and stdout. Each step the child may ask queries that
// planner::Toolkit answers (Alg. 4 gains of poses, path costs, costmap, utility map, observed
// masks) and ends with an action, which Toolkit::PlanAction prices by Eq. 1, confirms by Alg. 4
// and validates by OMPL exactly as a built-in planner's step, or with a stop.
// "python:MODULE:CLASS" is exec: of articover's Python host (`python3 -m articover.host`).
// A child that exits, crashes, does not answer within the timeout or breaks the protocol is
// killed and Plan throws planner::PlannerFailed: the closed loop ends the run "planner_failed".
#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "articover/core/world.h"
#include "articover/planner/planner.h"

namespace articover::gpu {
class GlContext;
}

namespace articover::experiments {

/// The protocol's name, sent in hello and recorded in the manifest.
inline constexpr const char* kPlannerProtocol = "articover-planner/1";

struct ExternalPlannerOptions {
  /// The run's folder: the child's stderr goes to planner.err in it (the folder is created).
  /// Empty: the child writes to articover's stderr.
  std::filesystem::path out_dir;
  /// Seconds the child may take for each message (its hello, each query, its answer), > 0.
  double timeout_s = 600.0;
  /// The world file as the run names it (hello sends it absolute); empty: World::source.
  std::string world_path;
};

/// What an external planner's name runs.
struct ExternalCommand {
  std::string shell;                                     // the text given to /bin/sh -c
  std::vector<std::pair<std::string, std::string>> env;  // set for the child (PYTHONPATH)
};

/// The command of "exec:COMMAND" or "python:MODULE:CLASS". InputError("", element, ...) for an
/// empty command, a python: name that is not MODULE:CLASS (Python identifiers, MODULE may be
/// dotted) or a name without either prefix.
ExternalCommand ParseExternalPlanner(const std::string& name,
                                     const std::string& element = "--planner");

/// The --planner-timeout-s value: finite and > 0 (InputError naming `option` otherwise).
void CheckPlannerTimeout(double seconds, const std::string& option = "--planner-timeout-s");

class ExternalPlanner final : public planner::Planner {
 public:
  /// Starts the child and exchanges hello. InputError for a malformed name or an unwritable
  /// planner.err; planner::PlannerFailed when the child does not answer the hello properly.
  ExternalPlanner(const std::string& name, const World& world, gpu::GlContext* gl,
                  const planner::PlannerParams& params, const ExternalPlannerOptions& options);
  /// Ends the planner as OnRunEnd does if the run did not (status "interrupted").
  ~ExternalPlanner() override;
  ExternalPlanner(const ExternalPlanner&) = delete;
  ExternalPlanner& operator=(const ExternalPlanner&) = delete;

  /// The name the child gave in its hello.
  std::string name() const override;
  planner::StepPlan Plan(const WorldState& state, const CoverageState& coverage) override;
  void BeforePlan(const planner::LoopContext& context) override;
  /// Sends end (status, reason), closes the child's stdin, waits up to 5 s for it to exit, then
  /// kills it; removes the query files. Idempotent; nothing is sent after a failure.
  void OnRunEnd(const std::string& status, const std::string& reason) override;

  /// The text /bin/sh -c runs.
  const std::string& command() const;
  /// The child's process id while it runs, -1 once it was reaped.
  int pid() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// A planner of `articover run` by name: a built-in one (planner::MakePlanner) or an external
/// one (planner::IsExternalPlannerName).
std::unique_ptr<planner::Planner> MakeRunPlanner(const std::string& name, const World& world,
                                                 gpu::GlContext* gl,
                                                 const planner::PlannerParams& params,
                                                 const ExternalPlannerOptions& options);

}  // namespace articover::experiments
