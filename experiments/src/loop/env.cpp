// A closed-loop run driven one step at a time by the caller (env.h, docs/python.md).
#include "articover/experiments/env.h"

#include <algorithm>
#include <cmath>

#include "articover/core/error.h"
#include "articover/experiments/auto_world.h"
#include "articover/experiments/bound.h"
#include "articover/experiments/overrides.h"
#include "articover/experiments/run_options.h"
#include "articover/gpu/context.h"
#include "articover/sim/loader.h"

namespace articover::experiments {

struct Env::Impl {
  EnvOptions eo;
  World world;
  std::unique_ptr<gpu::GlContext> gl;
  planner::PlannerParams params;
  ClosedLoopOptions opt;
  std::unique_ptr<planner::Toolkit> toolkit;
  std::unique_ptr<ClosedLoopSession> session;
  std::map<std::string, std::unique_ptr<planner::Planner>> planners;
  CoverageState none;
  // The last proposal of a built-in planner, executed verbatim when stepped unchanged.
  int64_t proposal_id = 0;
  planner::StepPlan proposal_plan;
  EnvAction proposal_action;
  std::string planner_stop;  // why the last Plan call stopped ("" when it proposed a step)

  explicit Impl(const EnvOptions& o) : eo(o), world(LoadWorld(o.world)) {}

  void Configure();
  planner::Planner& BuiltIn(const std::string& name);
  WorldState State() const { return session ? session->State() : WorldState::Initial(world); }
  const CoverageState& Coverage() const { return session ? session->Result().coverage : none; }
  void RequireRunning(const char* what) const {
    if (!session) throw InputError("", what, "the run has not started: call reset() first");
    if (session->closed()) throw InputError("", what, "the run is closed: call reset()");
  }
};

void Env::Impl::Configure() {
  auto context = [&] {
    try {
      gl = gpu::GlContext::Create();
    } catch (const EnvironmentError& e) {
      throw EnvironmentError(std::string("articover.Env needs an OpenGL ES 3.2 context (Mesa "
                                         "llvmpipe works without a GPU): ") +
                             e.what());
    }
  };
  // Automatic ROIs are found by rendering: the Env's context first.
  if (ResolutionRenders(world)) context();
  world = ResolveWorld(world, gl.get());
  RequireRoiTexels(world);
  if (eo.max_steps < 0) throw InputError("", "max_steps", "must be >= 0");
  if (eo.max_no_gain_steps < 0) throw InputError("", "max_no_gain_steps", "must be >= 0");
  CheckMinGainFraction(eo.min_gain_fraction, "min_gain_fraction");
  CheckVariation(eo.variation, "variation");
  const StopRule stop = ParseStopRule(eo.stop, "stop");
  params.seed = eo.seed;
  params.stop_on_negative_utility = stop.StopsOnNegativeUtility();
  std::vector<Override> overrides;
  for (const std::string& s : eo.set) overrides.push_back(ParseOverride(s, "set"));
  ApplyOverrides(overrides, world, params);
  params.stop_on_negative_utility = stop.StopsOnNegativeUtility();
  params.Validate();
  if (!gl) context();
  none = CoverageState::Empty(world);
  toolkit = std::make_unique<planner::Toolkit>(world, gl.get(), params);
  opt.out_dir = eo.out_dir;
  opt.max_steps = eo.max_steps;
  opt.max_no_gain_steps = eo.max_no_gain_steps;
  opt.min_gain_fraction = eo.min_gain_fraction;
  opt.stop = stop;
  opt.variation = eo.variation;
  opt.observation.width_px = eo.obs_width_px;
  opt.observation.height_px = eo.obs_height_px;
  opt.progress = eo.progress;
  opt.world_path = eo.world;
  opt.planner_name = eo.planner_name;
  opt.seed = eo.seed;
  opt.planner_params = params;
  opt.command_line = {"python", "articover.Env", eo.world};
  opt.sim.noise_seed = eo.seed;
  if (eo.bound) AttachCoverableBound(world, *gl, params, !eo.progress, opt);
}

planner::Planner& Env::Impl::BuiltIn(const std::string& name) {
  auto it = planners.find(name);
  if (it != planners.end()) return *it->second;
  planner::PlannerParams p = params;
  p.stop_on_negative_utility = planner::StopsOnNegativeUtilityByDefault(name);
  auto made = planner::MakePlanner(name, world, gl.get(), p);
  return *(planners[name] = std::move(made));
}

Env::Env(const EnvOptions& options) : impl_(std::make_unique<Impl>(options)) { impl_->Configure(); }

Env::~Env() = default;

void Env::Reset() {
  if (impl_->session && !impl_->session->closed()) impl_->session->Close("reset");
  impl_->session.reset();
  impl_->planners.clear();  // their step counters start again with the run
  impl_->proposal_id = 0;
  impl_->planner_stop.clear();
  impl_->session = std::make_unique<ClosedLoopSession>(impl_->world, *impl_->gl, impl_->opt);
}

void Env::Close(const std::string& reason) {
  if (!impl_->session) return;
  impl_->session->Close(reason.empty() ? impl_->planner_stop : reason);
}

bool Env::running() const { return impl_->session && !impl_->session->closed(); }
const World& Env::world() const { return impl_->world; }
const gpu::GridGeometry& Env::grid() const { return impl_->toolkit->grid(); }
const ClosedLoopOptions& Env::options() const { return impl_->opt; }
WorldState Env::State() const { return impl_->State(); }
const CoverageState& Env::Coverage() const { return impl_->Coverage(); }

const ClosedLoopResult& Env::Result() const {
  if (!impl_->session) throw InputError("", "result", "the run has not started: call reset()");
  return impl_->session->Result();
}

std::string Env::StopReason() {
  impl_->RequireRunning("stop_reason");
  return impl_->session->StopReason();
}

std::vector<double> Env::Articulation(const std::map<std::string, double>& targets) const {
  std::vector<double> a = impl_->State().articulation;
  for (const auto& target : targets) {
    // A copy, not the structured binding: C++17 lambdas cannot capture bindings.
    const std::string& name = target.first;
    const double p = target.second;
    const auto& objs = impl_->world.objects;
    auto it = std::find_if(objs.begin(), objs.end(),
                           [&](const ArticulatedObject& o) { return o.name == name; });
    if (it == objs.end()) {
      std::string known;
      for (const auto& o : objs) known += (known.empty() ? "" : ", ") + o.name;
      throw InputError(impl_->world.source.string(), "articulation." + name,
                       "no articulated object of that name (known: " +
                           (known.empty() ? std::string("none") : known) + ")");
    }
    if (!(p >= 0.0 && p <= 1.0)) {
      throw InputError("", "articulation." + name,
                       "opening " + std::to_string(p) + " is not in [0, 1]");
    }
    a[size_t(it - objs.begin())] = p;
  }
  return a;
}

const StepRecord& Env::Step(const EnvAction& action) {
  impl_->RequireRunning("step");
  Impl& m = *impl_;
  const bool unchanged = action.proposal != 0 && action.proposal == m.proposal_id &&
                         action.articulation == m.proposal_action.articulation &&
                         action.viewpoint.x_m == m.proposal_action.viewpoint.x_m &&
                         action.viewpoint.y_m == m.proposal_action.viewpoint.y_m &&
                         action.viewpoint.z_m == m.proposal_action.viewpoint.z_m &&
                         action.viewpoint.yaw_rad == m.proposal_action.viewpoint.yaw_rad &&
                         action.viewpoint.pitch_rad == m.proposal_action.viewpoint.pitch_rad;
  planner::StepPlan plan;
  if (unchanged) {
    plan = m.proposal_plan;
  } else {
    planner::Action a{Articulation(action.articulation), action.viewpoint};
    plan = m.toolkit->PlanAction(State(), Coverage(), a, m.session->NextStep() - 1);
    plan.planner = m.eo.planner_name;
  }
  m.proposal_id = 0;  // a proposal is for the state it was made in
  m.planner_stop.clear();
  return m.session->Step(std::move(plan));
}

std::optional<EnvAction> Env::Plan(const std::string& name, std::string* stop_reason) {
  impl_->RequireRunning("plan");
  Impl& m = *impl_;
  planner::Planner& p = m.BuiltIn(name);
  planner::StepPlan plan = p.Plan(State(), Coverage());
  m.planner_stop = plan.stop ? plan.stop_reason : "";
  if (plan.stop) {
    if (stop_reason) *stop_reason = plan.stop_reason;
    return std::nullopt;
  }
  EnvAction a;
  const planner::Candidate& c = plan.chosen;
  for (int j : c.objects)
    a.articulation[m.world.objects[size_t(j)].name] = c.articulation[size_t(j)];
  a.viewpoint = {c.base.x, c.base.y, c.camera_height_m, c.camera_yaw_rad, c.camera_pitch_rad};
  a.proposal = ++m.proposal_id + int64_t(m.session->NextStep()) * 1000003;
  m.proposal_id = a.proposal;
  m.proposal_plan = std::move(plan);
  m.proposal_action = a;
  return a;
}

gpu::Grid<uint8_t> Env::Costmap(const std::map<std::string, double>& targets) {
  return impl_->toolkit->Costmap(State(), Articulation(targets));
}

gpu::Grid<float> Env::PathCost(const std::map<std::string, double>& targets) {
  return impl_->toolkit->PathCost(State(), Articulation(targets));
}

gpu::Grid<float> Env::UtilityMap(const std::map<std::string, double>& targets) {
  return impl_->toolkit->UtilityMap(State(), Coverage(), Articulation(targets));
}

std::vector<int64_t> Env::InfoGain(const std::vector<planner::Viewpoint>& poses,
                                   const std::map<std::string, double>& targets) {
  return impl_->toolkit->InfoGain(State(), Coverage(), Articulation(targets), poses);
}

}  // namespace articover::experiments
