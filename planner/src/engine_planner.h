#pragma once
// The base of the planners that run on the shared Engine: Plan() around a Candidates() hook,
// and the candidate generators the strategies combine (Alg. 6 ranking, coarse Alg. 4 ranking,
// exhaustive Alg. 4, closing configurations).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "articover/core/error.h"
#include "articover/planner/planner.h"
#include "articover/sim/collision.h"
#include "engine.h"

namespace articover::planner::detail {

using Clock = std::chrono::steady_clock;

/// Grid routes from the base, by articulation; masks of cells clear of an object's motion, by
/// (articulation, object, target): they depend on neither the base nor a goal.
using RouteCache = std::map<std::vector<double>, GridRoutes>;
using MaskCache = std::map<std::vector<double>, std::vector<uint8_t>>;

constexpr double kInfD = std::numeric_limits<double>::infinity();

class EnginePlanner : public Planner {
 public:
  EnginePlanner(std::string name, const World& world, gpu::GlContext* gl, const PlannerParams& p)
      : name_(std::move(name)), engine_(world, gl, p) {}
  std::string name() const override { return name_; }
  // The engine's only cross-call state is its step counter (per-step caches are cleared).
  void SetStepIndex(int next) override { engine_.SetStepIndex(next); }

  StepPlan Plan(const WorldState& state, const CoverageState& coverage) override {
    const auto t0 = Clock::now();
    StepPlan plan;
    plan.planner = name_;
    engine_.BeginStep(state, coverage, &plan);
    must_step_ = false;
    std::vector<Candidate> candidates = Candidates(state, &plan);
    engine_.Finish(std::move(candidates), &plan, must_step_);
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

  /// Confirms with the full orientation search of Alg. 4 the first top_cells entries of
  /// `ranked` (sorted best first) and, per configuration, its first cells_per_config entries
  /// (each cell once).
  std::vector<Candidate> ConfirmTop(const std::vector<Ranked>& ranked) {
    std::vector<Candidate> out;
    const int top = engine_.params().top_cells;
    const int per = engine_.params().cells_per_config;
    std::map<const ConfigMaps*, int> taken;
    std::vector<std::pair<ConfigMaps*, int>> items;
    std::vector<double> estimated;
    for (size_t i = 0; i < ranked.size(); ++i) {
      int& n = taken[ranked[i].m];
      if (int(i) >= top && n >= per) continue;
      ++n;
      items.emplace_back(ranked[i].m, ranked[i].cell);
      estimated.push_back(ranked[i].ig);
    }
    out = engine_.ConfirmMany(items);
    for (size_t i = 0; i < out.size(); ++i) out[i].ig_estimated = estimated[i];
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
      if (engine_.params().consider_pairs) {
        plan->events.push_back(
            "pairs not considered: they are ranked by Alg. 6 utility maps, which need a GL "
            "context");
      }
      return RankAndConfirm(configs, engine_.params().exhaustive_stride_cells, plan);
    }
    std::vector<Ranked> ranked;
    // Best estimated utility of each single-object configuration (for the pairs).
    std::vector<std::pair<double, const Configuration*>> singles;
    auto estimate = [&](const Configuration& c) -> double {
      ConfigMaps& m = engine_.Maps(c);
      if (!m.ok) return -kInfD;
      const auto t0 = Clock::now();
      gpu::UtilityMap um;
      try {
        um = engine_.UtilityMapOf(m);
      } catch (const InputError& e) {
        plan->events.push_back("utility map of " + c.label + " skipped: " + e.what());
        engine_.AddTiming("plan/utility/" + c.label, engine_.Ms(t0));
        return -kInfD;
      }
      for (const auto& [stage, ms] : um.timings_ms)
        engine_.AddTiming("plan/utility-stage/" + stage, ms);
      int positive = 0;
      double best_u = -kInfD, best_ig = 0.0;
      for (int cell : m.reachable) {
        const float u = um.utility.data[size_t(cell)];
        if (!std::isfinite(u)) continue;
        float& comb = plan->utility_map[size_t(cell)];
        comb = std::max(comb, u);
        const float ig = um.ig_texels.data[size_t(cell)];
        if (ig > 0.0f) {
          ranked.push_back({double(u), double(ig), &m, cell});
          ++positive;
          if (u > best_u) best_u = u, best_ig = ig;
        }
      }
      char best[96] = "no cell with an estimated gain";
      if (positive > 0) std::snprintf(best, sizeof best, "best U %.3f (IG %.0f)", best_u, best_ig);
      plan->events.push_back(
          "utility map " + c.label + ": " + std::to_string(um.anchors.size()) +
          " anchors, integrator " + um.integrator + ", " + std::to_string(positive) + " of " +
          std::to_string(m.reachable.size()) + " reachable cells with gain, " + best);
      engine_.AddTiming("plan/utility/" + c.label, engine_.Ms(t0));
      return best_u;
    };
    for (const Configuration& c : configs) {
      const double u = estimate(c);
      if (c.moved.size() == 1 && std::isfinite(u)) singles.emplace_back(u, &c);
    }
    const PlannerParams& pp = engine_.params();
    if (pp.consider_pairs && singles.size() >= 2) {
      const auto t0 = Clock::now();
      std::stable_sort(singles.begin(), singles.end(),
                       [](const auto& a, const auto& b) { return a.first > b.first; });
      singles.resize(std::min(singles.size(), size_t(pp.pair_candidates)));
      std::vector<Configuration> pairs;
      for (size_t i = 0; i < singles.size(); ++i) {
        for (size_t j = i + 1; j < singles.size(); ++j) {
          const Configuration& a = *singles[i].second;
          const Configuration& b = *singles[j].second;
          const int oa = a.moved.front(), ob = b.moved.front();
          if (oa == ob) continue;  // the same object at two openings
          const double pa = a.articulation[oa], pb = b.articulation[ob];
          if (Collisions().Collide(engine_.state(), oa, pa, ob, pb)) {
            plan->events.push_back("pair " + a.label + "+" + b.label +
                                   " skipped: their motions collide");
            continue;
          }
          Configuration c = engine_.Multi({oa}, pa, "pair");
          c.articulation[ob] = pb;
          c.moved.push_back(ob);
          c.label += "+" + b.label;
          c.opening = std::max(pa, pb);
          pairs.push_back(c);
        }
      }
      engine_.AddTiming("plan/pairs", engine_.Ms(t0));
      for (const Configuration& c : pairs) estimate(c);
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

  /// Open objects can wall the robot in (an open fridge door and the pantry make a pocket): a
  /// greedy step that only opens would then never leave it. For each open object whose closing
  /// alone makes at least 10 % more cells reachable, also consider closing it ("close") and
  /// closing it before opening each closed object ("single+close"; the closing object moves
  /// first). The original closed every other object at each step; we close only what is in the
  /// way, because closing costs and shows nothing by itself.
  void AddClosingConfigurations(std::vector<Configuration>* configs, StepPlan* plan) {
    const PlannerParams& p = engine_.params();
    const ConfigMaps& now = engine_.Maps(engine_.Current());
    const double reachable_now = now.ok ? double(now.reachable.size()) : 0.0;
    const size_t n = configs->size();
    for (int j = 0; j < int(engine_.state().articulation.size()); ++j) {
      if (engine_.state().articulation[size_t(j)] <= p.opening_tolerance) continue;
      const Configuration closed = engine_.Multi({j}, 0.0, "close");
      if (closed.moved.empty()) continue;
      const ConfigMaps& m = engine_.Maps(closed);
      if (!m.ok || double(m.reachable.size()) < 1.1 * reachable_now) continue;
      plan->events.push_back("open " + closed.label + " blocks the way: closing it makes " +
                             std::to_string(m.reachable.size()) + " cells reachable (now " +
                             std::to_string(int64_t(reachable_now)) +
                             "); closing configurations considered");
      configs->push_back(closed);
      for (size_t i = 0; i < n; ++i) {
        const Configuration& single = (*configs)[i];
        if (single.mode != "single") continue;
        Configuration c = closed;
        c.mode = "single+close";
        const int k = single.moved.front();
        c.articulation[size_t(k)] = single.articulation[size_t(k)];
        c.moved.push_back(k);
        c.opening = single.opening;
        c.label = single.label + " (closing " + closed.label + ")";
        configs->push_back(c);
      }
    }
  }

  /// An opening whose motion runs into another object cannot be executed as planned: the
  /// simulation stops it short and the confirmed view is never taken (an open drawer in the
  /// swing of a fridge door). Each configuration is checked (sim/collision.h) for every object
  /// it opens against every object it does not move. A blocked one is replaced by the object
  /// opened as far as it goes (single openings) and, when every blocker is open, by the
  /// blockers closed first (mode "single+close"); closings the robot cannot approach clear of
  /// their motion (approach.h) drop the configuration. Equal configurations are kept once.
  void CloseWhatBlocksOpenings(std::vector<Configuration>* configs, StepPlan* plan);
  const std::vector<int>& CachedBlockers(const Configuration& c);
  /// An opening the robot cannot approach clear of its motion (approach.h) cannot be executed
  /// as planned: the loop falls back to the raw handle pose, where the opened object then
  /// stands (an open cupboard door cuts the way to every pose clear of a dishwasher's door).
  /// For each such single opening, each open object whose closing alone gives the approach
  /// adds "X (closing K)" (mode "single+close", K closed first), once per articulation.
  void CloseWhatBlocksApproaches(std::vector<Configuration>* configs, StepPlan* plan);
  std::optional<Configuration> OpenedAsFarAsItGoes(const Configuration& c,
                                                   const std::vector<int>& blockers,
                                                   const std::string& names, StepPlan* plan);

  /// The pair collision check, built on first use (sim/collision.h).
  const ObjectCollisionChecker& Collisions() {
    if (!collisions_) collisions_ = std::make_unique<ObjectCollisionChecker>(engine_.world());
    return *collisions_;
  }

  std::string name_;
  Engine engine_;
  std::unique_ptr<ObjectCollisionChecker> collisions_;
  bool must_step_ = false;  // set by Candidates: Engine::Finish's must_step for this step
  // CloseWhatBlocksOpenings: where the base may stand to close an object, by (articulation,
  // object, target); pure functions of the key, so kept across steps.
  MaskCache clear_masks_;
  std::map<std::vector<double>, std::vector<int>> blockers_;  // CachedBlockers
};

/// "lookahead" (lookahead.cpp).
std::unique_ptr<Planner> MakeLookahead(const std::string& name, const World& world,
                                       gpu::GlContext* gl, const PlannerParams& params);

}  // namespace articover::planner::detail
