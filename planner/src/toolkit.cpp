// The planner machinery for external planners (toolkit.h), on the engine of the built-in ones.
#include "articover/planner/toolkit.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "articover/core/error.h"
#include "articover/gpu/info_gain.h"
#include "engine.h"

namespace articover::planner {

using detail::ConfigMaps;
using detail::Configuration;

struct Toolkit::Impl {
  Impl(const World& w, gpu::GlContext* gl, const PlannerParams& p) : world(w), engine(w, gl, p) {}
  const World& world;
  detail::Engine engine;
  StepPlan scratch;  // the plan the engine reports into for queries (not a step)
  CoverageState none;

  // Starts an engine step over (state, coverage) and returns the maps of `articulation`.
  ConfigMaps& Begin(const WorldState& state, const CoverageState& coverage,
                    const std::vector<double>& articulation, StepPlan* plan) {
    CheckArticulation(articulation, "articulation");
    engine.BeginStep(state, coverage, plan);
    return engine.Maps(ConfigurationOf(state, articulation));
  }

  void CheckArticulation(const std::vector<double>& a, const std::string& what) const {
    if (a.empty()) return;
    if (a.size() != world.objects.size()) {
      throw InputError("action", what,
                       "has " + std::to_string(a.size()) + " openings; the world has " +
                           std::to_string(world.objects.size()) + " articulated objects");
    }
    for (size_t j = 0; j < a.size(); ++j) {
      if (!(a[j] >= 0.0 && a[j] <= 1.0)) {
        throw InputError("action", what + "." + world.objects[j].name,
                         "opening " + std::to_string(a[j]) + " is not in [0, 1]");
      }
    }
  }

  // The configuration of a target vector: the objects it moves, labelled like the engine's.
  Configuration ConfigurationOf(const WorldState& state, const std::vector<double>& target) const {
    Configuration c;
    c.articulation = target.empty() ? state.articulation : target;
    c.mode = "external";
    const double tol = engine.params().opening_tolerance;
    for (size_t j = 0; j < c.articulation.size(); ++j) {
      if (std::abs(c.articulation[j] - state.articulation[j]) <= tol) {
        c.articulation[j] = state.articulation[j];
        continue;
      }
      c.moved.push_back(int(j));
      c.label += (c.label.empty() ? "" : "+") + world.objects[j].name;
      c.opening = std::max(c.opening, c.articulation[j]);
    }
    if (c.moved.empty()) c.label = "none";
    return c;
  }

  static void RequireMaps(const ConfigMaps& m) {
    if (!m.ok) throw InputError("action", "base", "no path field in that configuration: " + m.note);
  }

  int CellOf(const Viewpoint& v) const {
    const gpu::GridGeometry& g = engine.grid();
    const Eigen::Vector2i c = g.CellOf(Vec2(v.x_m, v.y_m));
    if (!g.Contains(c.x(), c.y())) {
      throw InputError("action", "viewpoint",
                       "(" + std::to_string(v.x_m) + ", " + std::to_string(v.y_m) +
                           ") is off the navigation grid");
    }
    return g.Index(c.x(), c.y());
  }
};

Toolkit::Toolkit(const World& world, gpu::GlContext* gl, const PlannerParams& params)
    : impl_(std::make_unique<Impl>(world, gl, params)) {
  impl_->none = CoverageState::Empty(world);
}

Toolkit::~Toolkit() = default;

const gpu::GridGeometry& Toolkit::grid() const { return impl_->engine.grid(); }

gpu::Grid<uint8_t> Toolkit::Costmap(const WorldState& state,
                                    const std::vector<double>& articulation) {
  ConfigMaps& m = impl_->Begin(state, impl_->none, articulation, &impl_->scratch);
  Impl::RequireMaps(m);
  return m.nav.costmap.nav2;
}

gpu::Grid<float> Toolkit::PathCost(const WorldState& state,
                                   const std::vector<double>& articulation) {
  ConfigMaps& m = impl_->Begin(state, impl_->none, articulation, &impl_->scratch);
  Impl::RequireMaps(m);
  gpu::Grid<float> out(m.nav.geometry);
  for (size_t i = 0; i < m.travel_m.size(); ++i) out.data[i] = float(m.travel_m[i]);
  return out;
}

gpu::Grid<float> Toolkit::UtilityMap(const WorldState& state, const CoverageState& coverage,
                                     const std::vector<double>& articulation) {
  ConfigMaps& m = impl_->Begin(state, coverage, articulation, &impl_->scratch);
  Impl::RequireMaps(m);
  const gpu::UtilityMap um = impl_->engine.UtilityMapOf(m);
  gpu::Grid<float> out(m.nav.geometry);
  std::fill(out.data.begin(), out.data.end(), -std::numeric_limits<float>::infinity());
  for (int cell : m.reachable) out.data[size_t(cell)] = um.utility.data[size_t(cell)];
  return out;
}

std::vector<int64_t> Toolkit::InfoGain(const WorldState& state, const CoverageState& coverage,
                                       const std::vector<double>& articulation,
                                       const std::vector<Viewpoint>& poses) {
  ConfigMaps& m = impl_->Begin(state, coverage, articulation, &impl_->scratch);
  std::vector<Iso3> isos;
  for (const Viewpoint& v : poses) {
    isos.push_back(gpu::CameraPoseYawPitch(Vec3(v.x_m, v.y_m, v.z_m), v.yaw_rad, v.pitch_rad));
  }
  return impl_->engine.EvaluatePoses(m, isos);
}

StepPlan Toolkit::PlanAction(const WorldState& state, const CoverageState& coverage,
                             const Action& action, int step_index) {
  StepPlan plan;
  plan.planner = "external";
  impl_->engine.SetStepIndex(step_index);
  ConfigMaps& m = impl_->Begin(state, coverage, action.articulation, &plan);
  Impl::RequireMaps(m);
  const Viewpoint& v = action.viewpoint;
  const std::vector<double> heights = impl_->engine.Heights();
  const auto [lo, hi] = std::minmax_element(heights.begin(), heights.end());
  if (!(v.z_m >= *lo - 1e-6 && v.z_m <= *hi + 1e-6)) {
    throw InputError("action", "viewpoint",
                     "camera height " + std::to_string(v.z_m) + " m is outside the mast's range [" +
                         std::to_string(*lo) + ", " + std::to_string(*hi) + "] m");
  }
  const int cell = impl_->CellOf(v);
  if (!std::isfinite(m.travel_m[size_t(cell)])) {
    throw InputError("action", "viewpoint",
                     "(" + std::to_string(v.x_m) + ", " + std::to_string(v.y_m) +
                         ") is not reachable from the base in that configuration");
  }
  const std::vector<int64_t> gain = impl_->engine.EvaluatePoses(
      m, {gpu::CameraPoseYawPitch(Vec3(v.x_m, v.y_m, v.z_m), v.yaw_rad, v.pitch_rad)});
  Candidate c = impl_->engine.AtPose(m, cell, v.z_m, v.yaw_rad, v.pitch_rad, gain[0]);
  c.base.x = v.x_m;  // the exact position asked for, priced at its cell
  c.base.y = v.y_m;
  impl_->engine.Finish({c}, &plan, /*must_step=*/true);
  if (plan.stop) {
    throw InputError("action", "viewpoint",
                     "(" + std::to_string(v.x_m) + ", " + std::to_string(v.y_m) +
                         "): " + plan.stop_reason + " (" + plan.ompl_status + ")");
  }
  return plan;
}

}  // namespace articover::planner
