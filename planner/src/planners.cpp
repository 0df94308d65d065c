// The planner strategies (MakePlanner) on top of the shared Engine.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <random>

#include "articover/planner/planner.h"
#include "articover/sim/error.h"
#include "engine.h"

namespace articover::planner {

void PlannerParams::Validate() const {
  auto bad = [](const std::string& field, const std::string& why) {
    throw InputError("", "planner." + field, why);
  };
  if (openings.empty()) bad("openings", "needs at least one opening p");
  for (double o : openings) {
    if (!(o >= 0.0 && o <= 1.0))
      bad("openings", "every opening must be in [0, 1], got " + std::to_string(o));
  }
  if (top_cells < 1) bad("top_cells", "must be >= 1, got " + std::to_string(top_cells));
  if (!(yaw_step_deg > 0.0 && yaw_step_deg <= 360.0)) bad("yaw_step_deg", "must be in (0, 360]");
  if (!(pitch_step_deg > 0.0 && pitch_step_deg <= 180.0))
    bad("pitch_step_deg", "must be in (0, 180]");
  if (random_samples < 1) bad("random_samples", "must be >= 1");
  if (!(ompl_time_s > 0.0)) bad("ompl_time_s", "must be > 0");
  if (height_samples < 1) bad("height_samples", "must be >= 1");
  if (exhaustive_stride_cells < 1) bad("exhaustive_stride_cells", "must be >= 1");
  if (ig_width_px < 2 || ig_height_px < 2) bad("ig_width_px", "IG resolution must be >= 2x2");
  if (top_alternatives < 0) bad("top_alternatives", "must be >= 0");
  if (max_ompl_attempts < 1) bad("max_ompl_attempts", "must be >= 1");
  if (panorama_width_px < 4 || panorama_width_px % 4 != 0) {
    bad("panorama_width_px",
        "must be a positive multiple of 4, got " + std::to_string(panorama_width_px));
  }
  if (anchor_points_per_edge < 1) bad("anchor_points_per_edge", "must be >= 1");
}

namespace {

using Clock = std::chrono::steady_clock;

using detail::ConfigMaps;
using detail::Configuration;
using detail::Engine;

class EnginePlanner : public Planner {
 public:
  EnginePlanner(std::string name, const World& world, gpu::GlContext* gl, const PlannerParams& p)
      : name_(std::move(name)), engine_(world, gl, p) {}
  std::string name() const override { return name_; }

  StepPlan Plan(const WorldState& state, const CoverageState& coverage) override {
    const auto t0 = Clock::now();
    StepPlan plan;
    plan.planner = name_;
    engine_.BeginStep(state, coverage, &plan);
    std::vector<Candidate> candidates = Candidates(state, &plan);
    engine_.Finish(std::move(candidates), &plan);
    plan.timings_ms.emplace_back("plan/total", engine_.Ms(t0));
    return plan;
  }

 protected:
  virtual std::vector<Candidate> Candidates(const WorldState& state, StepPlan* plan) = 0;

  /// A cell of a configuration with its estimated utility and gain, before confirmation.
  struct Ranked {
    double u;
    double ig;
    ConfigMaps* m;
    int cell;
  };

  /// Confirms the first top_cells entries of `ranked` (already sorted best first) with the full
  /// orientation search of Alg. 4.
  std::vector<Candidate> ConfirmTop(const std::vector<Ranked>& ranked) {
    std::vector<Candidate> out;
    const int top = engine_.params().top_cells;
    for (size_t i = 0; i < ranked.size() && int(i) < top; ++i) {
      Candidate c = engine_.Confirm(*ranked[i].m, ranked[i].cell);
      c.ig_estimated = ranked[i].ig;
      out.push_back(c);
    }
    return out;
  }

  /// Ranks cells of each configuration (coarse Alg. 4 estimate minus priced cost), confirms
  /// the top_cells (over all configurations) with the full orientation search.
  std::vector<Candidate> RankAndConfirm(const std::vector<Configuration>& configs, int stride,
                                        StepPlan* plan) {
    std::vector<Ranked> ranked;
    for (const Configuration& c : configs) {
      ConfigMaps& m = engine_.Maps(c);
      if (!m.ok) continue;
      const auto t0 = Clock::now();
      for (int cell : engine_.StridedCells(m, stride)) {
        const double ig = engine_.Estimate(m, cell);
        // Estimated utility: the estimate priced like a confirmed candidate (same Eq. 1 terms).
        const Candidate cand = engine_.AtPose(m, cell, 0.0, 0.0, 0.0, int64_t(ig));
        float& um = plan->utility_map[size_t(cell)];
        um = std::max(um, float(cand.utility));
        if (ig <= 0.0) continue;
        ranked.push_back({cand.utility, ig, &m, cell});
      }
      engine_.AddTiming("plan/utility/" + c.label, engine_.Ms(t0));
    }
    std::stable_sort(ranked.begin(), ranked.end(),
                     [](const Ranked& a, const Ranked& b) { return a.u > b.u; });
    return ConfirmTop(ranked);
  }

  /// Alg. 5-6 per configuration (utility.h), top_cells over all of them confirmed by Alg. 4.
  /// Without a GL context (no panoramas) falls back to RankAndConfirm, with an event.
  std::vector<Candidate> PanoramaRankAndConfirm(const std::vector<Configuration>& configs,
                                                StepPlan* plan) {
    gpu::UtilityEstimator* est = engine_.Estimator();
    if (!est) {
      plan->events.push_back(
          "no GL context: utility maps estimated by the coarse Alg. 4 ranking instead of Alg. 6");
      return RankAndConfirm(configs, engine_.params().exhaustive_stride_cells, plan);
    }
    std::vector<Ranked> ranked;
    for (const Configuration& c : configs) {
      ConfigMaps& m = engine_.Maps(c);
      if (!m.ok) continue;
      const auto t0 = Clock::now();
      const int object = c.moved.empty() ? -1 : c.moved.front();
      gpu::UtilityMap um;
      try {
        um =
            est->Estimate(m.state, engine_.state().articulation, engine_.coverage(), m.nav, object);
      } catch (const InputError& e) {
        plan->events.push_back("utility map of " + c.label + " skipped: " + e.what());
        engine_.AddTiming("plan/utility/" + c.label, engine_.Ms(t0));
        continue;
      }
      for (const auto& [stage, ms] : um.timings_ms)
        engine_.AddTiming("plan/utility-stage/" + stage, ms);
      plan->events.push_back("utility map " + c.label + ": " + std::to_string(um.anchors.size()) +
                             " anchors, integrator " + um.integrator);
      for (int cell : m.reachable) {
        const float u = um.utility.data[size_t(cell)];
        if (!std::isfinite(u)) continue;
        float& comb = plan->utility_map[size_t(cell)];
        comb = std::max(comb, u);
        const float ig = um.ig_texels.data[size_t(cell)];
        if (ig > 0.0f) ranked.push_back({double(u), double(ig), &m, cell});
      }
      engine_.AddTiming("plan/utility/" + c.label, engine_.Ms(t0));
    }
    std::stable_sort(ranked.begin(), ranked.end(), [](const Ranked& a, const Ranked& b) {
      if (a.u != b.u) return a.u > b.u;
      return a.cell < b.cell;
    });
    std::vector<Candidate> out = ConfirmTop(ranked);
    // The heuristic can miss what Alg. 4 sees (anchors that do not face an ROI): the stop rule
    // "IG == 0 everywhere" must not rest on it. Fall back to the coarse Alg. 4 ranking.
    bool any_gain = false;
    for (const Candidate& c : out) any_gain |= c.ig_confirmed > 0;
    if (!any_gain) {
      plan->events.push_back(
          "utility maps gave no confirmed gain: falling back to the coarse Alg. 4 ranking");
      return RankAndConfirm(configs, engine_.params().exhaustive_stride_cells, plan);
    }
    return out;
  }

  std::vector<Candidate> Exhaustive(const std::vector<Configuration>& configs, int stride,
                                    StepPlan* plan) {
    std::vector<Candidate> out;
    for (const Configuration& c : configs) {
      ConfigMaps& m = engine_.Maps(c);
      if (!m.ok) continue;
      const auto t0 = Clock::now();
      for (int cell : engine_.StridedCells(m, stride)) {
        Candidate cand = engine_.Confirm(m, cell);
        float& um = plan->utility_map[size_t(cell)];
        um = std::max(um, float(cand.utility));
        out.push_back(cand);
      }
      engine_.AddTiming("plan/utility/" + c.label, engine_.Ms(t0));
    }
    return out;
  }

  std::string name_;
  Engine engine_;
};

/// "greedy-panorama" (the paper): Alg. 6 utility maps for "move nothing" and every object x
/// opening, top cells confirmed by Alg. 4. "static": the same over the current configuration.
class GreedyRanked : public EnginePlanner {
 public:
  GreedyRanked(std::string name, bool articulate, const World& w, gpu::GlContext* gl,
               const PlannerParams& p)
      : EnginePlanner(std::move(name), w, gl, p), articulate_(articulate) {}

 protected:
  std::vector<Candidate> Candidates(const WorldState&, StepPlan* plan) override {
    const std::vector<Configuration> configs = articulate_
                                                   ? engine_.GreedyConfigurations()
                                                   : std::vector<Configuration>{engine_.Current()};
    return PanoramaRankAndConfirm(configs, plan);
  }
  bool articulate_;
};

class GreedyExhaustive : public EnginePlanner {
 public:
  using EnginePlanner::EnginePlanner;

 protected:
  std::vector<Candidate> Candidates(const WorldState&, StepPlan* plan) override {
    return Exhaustive(engine_.GreedyConfigurations(), engine_.params().exhaustive_stride_cells,
                      plan);
  }
};

/// First step: every object to max(openings) at once (one step; ONE viewpoint chosen in the
/// all-open configuration, cost = sum of all articulation costs). Afterwards: static.
class OpenAllFirst : public EnginePlanner {
 public:
  using EnginePlanner::EnginePlanner;

 protected:
  std::vector<Candidate> Candidates(const WorldState& state, StepPlan* plan) override {
    const double open =
        *std::max_element(engine_.params().openings.begin(), engine_.params().openings.end());
    std::vector<int> closed;
    for (int j = 0; j < int(state.articulation.size()); ++j) {
      if (state.articulation[j] < open - 1e-12) closed.push_back(j);
    }
    Configuration c = closed.empty() ? engine_.Current() : engine_.Multi(closed, open, "open-all");
    // The utility map of one object does not describe all of them open: coarse Alg. 4 ranking.
    return RankAndConfirm({c}, engine_.params().exhaustive_stride_cells, plan);
  }
};

/// The original's baseline: random articulation x random reachable pose and orientation; the
/// best of random_samples by confirmed utility. Seeded by (seed, step index).
class RandomPlanner : public EnginePlanner {
 public:
  using EnginePlanner::EnginePlanner;

 protected:
  std::vector<Candidate> Candidates(const WorldState&, StepPlan*) override {
    const PlannerParams& p = engine_.params();
    std::mt19937_64 rng(p.seed * 0x9E3779B97F4A7C15ULL + uint64_t(engine_.step_index()));
    const std::vector<Configuration> configs = engine_.GreedyConfigurations();
    const std::vector<double> hs = engine_.Heights();
    const gpu::OrientationSamples os = engine_.Orientations();
    struct Sample {
      int config, cell;
      double z, yaw, pitch;
    };
    std::vector<std::vector<Sample>> by_config(configs.size());
    for (int n = 0; n < p.random_samples; ++n) {
      const int ci = int(std::uniform_int_distribution<int>(0, int(configs.size()) - 1)(rng));
      ConfigMaps& m = engine_.Maps(configs[ci]);
      if (!m.ok || m.reachable.empty()) continue;
      Sample s;
      s.config = ci;
      s.cell = m.reachable[std::uniform_int_distribution<size_t>(0, m.reachable.size() - 1)(rng)];
      s.z = std::uniform_real_distribution<double>(hs.front(), hs.back())(rng);
      s.yaw = std::uniform_real_distribution<double>(0.0, 2.0 * M_PI)(rng);
      s.pitch = std::uniform_real_distribution<double>(os.pitch_min_rad, os.pitch_max_rad)(rng);
      by_config[ci].push_back(s);
    }
    std::vector<Candidate> out;
    const auto t0 = Clock::now();
    for (size_t ci = 0; ci < configs.size(); ++ci) {
      if (by_config[ci].empty()) continue;
      ConfigMaps& m = engine_.Maps(configs[ci]);
      const gpu::GridGeometry& g = m.nav.geometry;
      std::vector<Iso3> poses;
      for (const Sample& s : by_config[ci]) {
        const Vec2 c = g.CellCenter(s.cell % g.width, s.cell / g.width);
        poses.push_back(gpu::CameraPoseYawPitch(Vec3(c.x(), c.y(), s.z), s.yaw, s.pitch));
      }
      const std::vector<int64_t> gains = engine_.EvaluatePoses(m, poses);
      for (size_t k = 0; k < poses.size(); ++k) {
        const Sample& s = by_config[ci][k];
        out.push_back(engine_.AtPose(m, s.cell, s.z, s.yaw, s.pitch, gains[k]));
      }
    }
    engine_.AddTiming("plan/orientation", engine_.Ms(t0));
    return out;
  }
};

}  // namespace

std::vector<std::string> PlannerNames() {
  return {"greedy-panorama", "static", "open-all-first", "random", "greedy-exhaustive"};
}

std::unique_ptr<Planner> MakePlanner(const std::string& name, const World& world,
                                     gpu::GlContext* gl, const PlannerParams& params) {
  if (name == "greedy-panorama")
    return std::make_unique<GreedyRanked>(name, true, world, gl, params);
  if (name == "static") return std::make_unique<GreedyRanked>(name, false, world, gl, params);
  if (name == "open-all-first") return std::make_unique<OpenAllFirst>(name, world, gl, params);
  if (name == "random") return std::make_unique<RandomPlanner>(name, world, gl, params);
  if (name == "greedy-exhaustive")
    return std::make_unique<GreedyExhaustive>(name, world, gl, params);
  std::string known;
  for (const std::string& n : PlannerNames()) known += (known.empty() ? "" : ", ") + n;
  throw InputError("", "planner", "unknown planner '" + name + "' (known: " + known + ")");
}

}  // namespace articover::planner
