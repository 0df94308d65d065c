#pragma once
// The next-best-view planner (paper Sec. III, IV-F): from the current state (robot pose,
// articulation positions, observed texels) choose the next step s_i = (viewpoint v_i with camera
// orientation, articulation positions p_i) maximising U = alpha * IG - beta * cost (Eq. 1-2),
// or stop when the best utility is below zero (unless PlannerParams::stop_on_negative_utility is
// off) or nothing unobserved is reachable.
//
// Planners are strategies chosen by name (MakePlanner): "greedy-panorama" (the paper: utility
// maps from panoramas, Alg. 5-6), "greedy-exhaustive" (true utility from Alg. 4 at every
// reachable cell; the ground truth, slow), "random" (the original's random-search baseline),
// "static" (greedy, never articulates), "open-all-first" (open every object, nearest first,
// one per step, then plan statically). docs/planner.md states each rule. Planners outside
// articover ("exec:COMMAND", "python:MODULE:CLASS", docs/external-planners.md) are made by
// experiments/external_planner.h: they need the run's folder and a child process.
#include <cstdint>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "articover/core/world.h"
#include "articover/gpu/info_gain.h"

namespace articover::gpu {
class GlContext;
}

namespace articover::planner {

/// The cost terms of Eq. 1 for one candidate, in utility units (already multiplied by their
/// per-unit prices; cost = inflation + travel + articulation; U = alpha*gain - beta*cost).
struct CostTerms {
  double inflation = 0.0;     // inflation cost at the viewpoint
  double travel = 0.0;        // shortest-path distance from the current viewpoint (priced)
  double articulation = 0.0;  // sum of c(p_prev, p_new) over moved objects
  double total() const { return inflation + travel + articulation; }
};

/// One candidate step (the chosen one or an alternative considered).
struct Candidate {
  std::vector<int> objects;          // articulated objects moved (empty: moves nothing)
  std::vector<double> articulation;  // target p for every World::objects entry
  Pose2 base;                        // viewpoint: base pose (yaw = camera yaw - pan)
  double camera_height_m = 1.4;
  double camera_yaw_rad = 0.0;    // world yaw of the camera
  double camera_pitch_rad = 0.0;  // positive looks down
  double ig_estimated = -1.0;     // texels; estimate (Alg. 6) or -1 when not estimated
  int64_t ig_confirmed = -1;      // texels from Alg. 4, -1 when not confirmed
  CostTerms cost;
  double utility = 0.0;
  std::string mode;  // "static", "single", "pair", "random", ...
  // ---- additions (refined contract) ----
  double opening = -1.0;      // the opening p of the moved object(s), -1 when none
  double path_cost_m = 0.0;   // path-field value at the viewpoint (metres-equivalent)
  double gain_utility = 0.0;  // alpha * gain_per_texel * IG (IG = confirmed if known)
};

/// The result of one planning call.
struct StepPlan {
  bool stop = false;
  std::string stop_reason;  // "utility below zero", "nothing unobserved reachable", ...
  Candidate chosen;
  std::vector<Eigen::Vector2d> path_m;  // OMPL-validated base path, current pose first
  double path_length_m = 0.0;           // of path_m
  double grid_path_length_m = 0.0;      // the grid shortest-path geodesic to the viewpoint
  std::string ompl_status;              // ompl::base::PlannerStatus as text
  std::vector<Candidate> alternatives;  // top alternatives considered, best first
  std::vector<std::string> events;      // dropped candidates (no OMPL path), fallbacks, ...
  std::vector<std::pair<std::string, double>> timings_ms;  // "plan/utility/<object>", ...
  // ---- additions (refined contract) ----
  std::string planner;           // the planner's name
  int step_index = 0;            // the planner's call counter (0-based; seeds OMPL)
  uint64_t seed = 0;             // PlannerParams::seed
  int candidates_evaluated = 0;  // positions whose orientations were searched (Alg. 4)
  int ig_renders = 0;            // Alg. 4 evaluations this step
  int id_cubes = 0;              // id cubes rendered by the orientation scorer this step
  int ompl_attempts = 0;         // candidates handed to OMPL (dropped ones included)
  bool start_snapped = false;    // the start cell was impassable and was escaped from
  /// False for a step of a fixed schedule that ends by itself (open-all-first opening its
  /// objects, each once): the closed loop's no-progress rule does not count it, since opening
  /// an object that holds no ROI observes little by design and cannot repeat.
  bool counts_for_no_progress = true;
  /// The combined utility map of the step (max over the configurations considered, per cell,
  /// row-major on the navigation grid; -inf where nothing was estimated). Empty when the
  /// planner does not estimate one (random). For plots (Fig. 5a); not serialised.
  std::vector<float> utility_map;
  Eigen::Vector2d grid_origin_m = Eigen::Vector2d::Zero();
  double grid_resolution_m = 0.0;
  int grid_width = 0, grid_height = 0;
};

struct PlannerParams {
  std::vector<double> openings = {1.0};  // candidate openings p per object
  bool consider_pairs = false;           // also pairs of non-colliding objects
  /// With consider_pairs: pairs are formed among the pair_candidates single objects whose
  /// utility maps have the highest best estimate (all pairs of all objects would cost a utility
  /// map each: 120 on the kitchen); a pair whose motions collide (sim/collision.h) is skipped.
  int pair_candidates = 4;
  bool include_handle_detour = false;  // add the detour to the handle to the travel cost
  int top_cells = 10;                  // cells of the utility map confirmed with Alg. 4
  double yaw_step_deg = 20.0;          // orientation sampling
  double pitch_step_deg = 20.0;
  int random_samples = 200;  // "random": best of N
  double ompl_time_s = 0.5;  // OMPL budget per candidate
  uint64_t seed = 1;
  // ---- additions (refined contract) ----
  int height_samples = 3;           // camera heights sampled over [z_min, z_max] (1 if fixed)
  int exhaustive_stride_cells = 4;  // "greedy-exhaustive" (and fallbacks): every n-th cell
  int ig_width_px = 160;            // Alg. 4 render resolution for the orientation search
  int ig_height_px = 120;
  int top_alternatives = 5;         // alternatives kept in StepPlan (best first)
  int max_ompl_attempts = 10;       // candidates tried with OMPL before giving up
  std::string ig_backend = "auto";  // "auto" (gles with a context, else cpu-raycast), or a name
  /// The observation model of every Alg. 4 evaluation (docs/observation.md): "texels" (each
  /// texel centre tested; the count does not depend on ig_width_px) or "pixels" (the paper's
  /// counting of pixel centres). The closed loop's observation uses the same model.
  std::string ig_mode = "texels";
  double max_incidence_deg = 75.0;  // texels mode: steeper views of a surface observe nothing
  int panorama_width_px = 256;      // Alg. 5 equirectangular width (faces width/2) for Alg. 6
  int anchor_points_per_edge = 3;   // utility.h AnchorOptions::points_per_edge
  /// Besides the top_cells best cells over all configurations, the best cells_per_config cells
  /// of EACH configuration are confirmed with Alg. 4, so that one configuration whose estimates
  /// run high cannot crowd out every other one (docs/planner.md).
  int cells_per_config = 1;
  /// "lookahead" (docs/planner.md): sequences of up to lookahead_horizon steps over the sites
  /// (a configuration and its best confirmed view), searched with a beam of lookahead_beam.
  int lookahead_horizon = 3;
  int lookahead_beam = 16;
  /// Sequences are ranked by the sum of their steps' U, step k (from 0) weighted by
  /// lookahead_discount^k: below 1, of two orders of the same steps the one that gains first
  /// ranks first. The stop rule uses the unweighted sum.
  double lookahead_discount = 1.0;
  /// "horizon": stop when no sequence's predicted gain exceeds its cost; "utility": the paper's
  /// rule, stop when the first step's own U < 0 (with stop_on_negative_utility).
  std::string lookahead_stop = "horizon";
  /// How lookahead reaches a configuration's views: "approach" (include_handle_detour on for
  /// it: to the manipulation pose as the loop approaches it, then on in the new configuration,
  /// with sequences ending at a view the robot could not leave) or "base" (as greedy-panorama:
  /// from the base in the new configuration, the detour as include_handle_detour says).
  std::string lookahead_route = "approach";
  /// Orientation search at a confirmed cell: "panorama" (every yaw x pitch sample estimated
  /// from one id cube per camera height, gpu/orientation_scorer.h, then the best
  /// orientation_confirm samples of each height evaluated by the exact Alg. 4) or "exhaustive"
  /// (every sample by Alg. 4, as the paper). "panorama" needs a GL context; without one the
  /// search is exhaustive (an event says so).
  std::string orientation_search = "panorama";
  int orientation_confirm = 3;
  int orientation_face_px = 0;  // id cube face side; 0 = gpu::DefaultFacePx (304 at 160 px)
  /// An object whose p is within this of a candidate opening counts as being at it (physics
  /// stops a drawer at 0.99 of its travel; re-opening it to 1.0 would pay the fixed cost again).
  double opening_tolerance = 0.05;
  /// Stop when the best candidate's utility is below zero (the paper's rule, `articover run
  /// --stop utility`). Off, the best candidate with a confirmed gain > 0 is taken even at a
  /// negative utility: the run ends by a rule of the closed loop instead (coverage, budget, no
  /// progress) or when nothing unobserved is reachable (docs/closed_loop.md, "Stop rules").
  bool stop_on_negative_utility = true;
  /// Without the utility rule, a candidate whose confirmed gain is at most this fraction of the
  /// world's ROI texels is passed over like one that gains nothing. Such views sit at the edge
  /// of what is seen and gain less still from the pose the robot reaches, so the loop's
  /// no-progress rule would end the run there; passed over, a myopic planner opens the next
  /// object instead.
  double min_view_gain_fraction = 0.005;
  void Validate() const;  // throws InputError naming the field
};

/// A planner that cannot go on: an external planner that exited, crashed, did not answer in
/// time or broke its protocol. The closed loop ends the run with status "planner_failed" (the
/// finished steps stay logged) instead of "failed"; the message names the planner and says what
/// happened.
class PlannerFailed : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// What the closed loop knows before a step that Plan's arguments do not carry; planners that
/// report it (the external protocol's `plan` message) keep it.
struct LoopContext {
  int step = 0;             // the number the step gets in the logs (1 = the first planned)
  double sim_time_s = 0.0;  // simulated time so far
  /// Observed texels inside the coverable bound / coverable texels; NaN when unknown.
  double coverage_of_coverable = std::numeric_limits<double>::quiet_NaN();
};

class Planner {
 public:
  virtual ~Planner() = default;
  virtual std::string name() const = 0;
  virtual StepPlan Plan(const WorldState& state, const CoverageState& coverage) = 0;
  /// Resuming a killed run (`articover run --resume`): the next Plan call is the planner's
  /// `next`-th (0-based), as if the earlier calls had happened (StepPlan::step_index and the
  /// seeds derived from it follow). Planners that keep other state across calls cannot resume.
  virtual void SetStepIndex(int next) {
    throw std::runtime_error("planner " + name() + " cannot resume a run");
  }
  /// Resuming: the logged plan of each finished step, in order, before SetStepIndex. Planners
  /// that remember what they did (open-all-first: the objects it has opened) rebuild that memory
  /// from it; the others need nothing.
  virtual void Replay(const StepPlan& executed) { (void)executed; }
  /// Resuming: true when what the planner remembers from earlier calls is more than Replay can
  /// rebuild from the logged plans (lookahead: the confirmed bound of every site). The closed
  /// loop then plans every replayed step again, in its state and coverage, and requires each
  /// plan to equal the logged one; the planner is left exactly as after those calls, and
  /// neither Replay nor SetStepIndex is called.
  virtual bool ReplansOnResume() const { return false; }
  /// Called by the closed loop before every Plan call.
  virtual void BeforePlan(const LoopContext& context) { (void)context; }
  /// Called once when the run has ended, with its status ("finished", "interrupted", "failed",
  /// "planner_failed") and stop reason or error; an external planner is told and closed. Must
  /// not throw.
  virtual void OnRunEnd(const std::string& status, const std::string& reason) {
    (void)status, (void)reason;
  }
};

/// The Alg. 4 parameters of the observation model the params choose (ig_mode,
/// max_incidence_deg; optics and resolution left at their defaults).
gpu::InfoGainParams ObservationModel(const PlannerParams& params);

/// Throws InputError for an unknown name (listing the known ones) and for an external planner's
/// name (IsExternalPlannerName: experiments::MakeRunPlanner makes those). `gl` may be null for
/// planners/backends that can run on the CPU alone.
std::unique_ptr<Planner> MakePlanner(const std::string& name, const World& world,
                                     gpu::GlContext* gl, const PlannerParams& params);
std::vector<std::string> PlannerNames();
/// Whether the name is one of a planner outside articover: "exec:COMMAND" or
/// "python:MODULE:CLASS" (docs/external-planners.md). Only the prefix is checked here.
bool IsExternalPlannerName(const std::string& name);
/// Whether the planner of this name stops on U < 0 by default (`articover run` without
/// --stop): true for greedy-panorama, greedy-exhaustive and static (the paper's rule), false for
/// the baselines random and open-all-first, whose rule is to go on while anything is gained,
/// and false for external planners (they decide themselves when to stop and report no U).
bool StopsOnNegativeUtilityByDefault(const std::string& name);

}  // namespace articover::planner
