// The planner strategies (MakePlanner) on top of the shared Engine.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <optional>
#include <random>
#include <set>

#include "articover/planner/planner.h"
#include "articover/sim/collision.h"
#include "articover/sim/error.h"
#include "articover/sim/physics.h"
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
  if (cells_per_config < 0) bad("cells_per_config", "must be >= 0");
  if (pair_candidates < 2) bad("pair_candidates", "must be >= 2");
  if (orientation_search != "panorama" && orientation_search != "exhaustive") {
    bad("orientation_search",
        "must be 'panorama' or 'exhaustive', got '" + orientation_search + "'");
  }
  if (orientation_confirm < 1) bad("orientation_confirm", "must be >= 1");
  if (orientation_face_px < 0 || orientation_face_px > 4096)
    bad("orientation_face_px", "must be in [0, 4096] (0: the default)");
  gpu::ParseIgMode(ig_mode, "planner.ig_mode");
  if (!(max_incidence_deg > 0.0 && max_incidence_deg <= 90.0))
    bad("max_incidence_deg", "must be in (0, 90]");
  if (!(opening_tolerance >= 0.0 && opening_tolerance < 0.5))
    bad("opening_tolerance", "must be in [0, 0.5)");
}

namespace {

using Clock = std::chrono::steady_clock;
constexpr double kInfD = std::numeric_limits<double>::infinity();

using detail::ConfigMaps;
using detail::Configuration;
using detail::Engine;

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

  /// The pair collision check, built on first use (sim/collision.h).
  const ObjectCollisionChecker& Collisions() {
    if (!collisions_) collisions_ = std::make_unique<ObjectCollisionChecker>(engine_.world());
    return *collisions_;
  }

  std::string name_;
  Engine engine_;
  std::unique_ptr<ObjectCollisionChecker> collisions_;
  bool must_step_ = false;  // set by Candidates: Engine::Finish's must_step for this step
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
    std::vector<Configuration> configs = articulate_
                                             ? engine_.GreedyConfigurations()
                                             : std::vector<Configuration>{engine_.Current()};
    if (articulate_) AddClosingConfigurations(&configs, plan);
    return PanoramaRankAndConfirm(configs, plan);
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

/// The baseline that opens everything first, ignoring what it costs: while objects remain to be
/// opened, each step opens the nearest one (by path distance from the base to its manipulation
/// pose) to max(openings) and takes the best view in that configuration (coarse Alg. 4 ranking,
/// confirmed), whatever its utility; afterwards it plans like "static". An object counts as
/// opened once a step has moved it (physics may stop it short: it is not tried again) or when it
/// is at max(openings) already.
class OpenAllFirst : public EnginePlanner {
 public:
  using EnginePlanner::EnginePlanner;

  StepPlan Plan(const WorldState& state, const CoverageState& coverage) override {
    StepPlan plan = EnginePlanner::Plan(state, coverage);
    if (!plan.stop) Replay(plan);
    return plan;
  }
  void Replay(const StepPlan& executed) override {
    for (int j : executed.chosen.objects) opened_.insert(j);
  }

 protected:
  std::vector<Candidate> Candidates(const WorldState& state, StepPlan* plan) override {
    const PlannerParams& p = engine_.params();
    const double open = *std::max_element(p.openings.begin(), p.openings.end());
    std::vector<std::pair<double, int>> closed;  // (path distance, object)
    for (int j = 0; j < int(state.articulation.size()); ++j) {
      if (opened_.count(j) || state.articulation[size_t(j)] >= open - p.opening_tolerance) continue;
      closed.emplace_back(PathToObject(state, j), j);
    }
    std::stable_sort(closed.begin(), closed.end());
    for (const auto& [metres, j] : closed) {
      const Configuration c = engine_.Multi({j}, open, "open-nearest");
      std::vector<Candidate> out = RankAndConfirm({c}, p.exhaustive_stride_cells, plan);
      char what[200];
      std::snprintf(what, sizeof what,
                    "open-all-first: opening %s, the nearest of %zu left to open (path %.2f m)",
                    engine_.world().objects[size_t(j)].name.c_str(), closed.size(), metres);
      if (out.empty()) {
        plan->events.push_back(std::string(what) + ": no viewpoint in that configuration");
        continue;
      }
      plan->events.push_back(what);
      plan->counts_for_no_progress = false;
      must_step_ = true;
      return out;
    }
    // Everything opened (or no opening configuration has a viewpoint): static greedy.
    return PanoramaRankAndConfirm({engine_.Current()}, plan);
  }

 private:
  /// Path length (metres-equivalent, the current configuration's path field) from the base to
  /// the object's manipulation pose: the best over the cells within kNearM of the pose of the
  /// cell's path plus the straight remainder (the pose itself may be inscribed). +inf when the
  /// object has no manipulation pose or none of those cells is reachable.
  double PathToObject(const WorldState& state, int object) {
    constexpr double kNearM = 0.6;
    const std::optional<Pose2> pose = ManipulationPose(engine_.world(), state, object);
    ConfigMaps& m = engine_.Maps(engine_.Current());
    if (!pose || !m.ok) return kInfD;
    const gpu::GridGeometry& g = m.nav.geometry;
    const Vec2 target(pose->x, pose->y);
    const Eigen::Vector2i c = g.CellOf(target);
    const int r = int(std::ceil(kNearM / g.resolution_m));
    double best = kInfD;
    for (int y = c.y() - r; y <= c.y() + r; ++y) {
      for (int x = c.x() - r; x <= c.x() + r; ++x) {
        if (!g.Contains(x, y)) continue;
        const double d = (g.CellCenter(x, y) - target).norm();
        if (d > kNearM) continue;
        best = std::min(best, m.travel_m[size_t(g.Index(x, y))] + d);
      }
    }
    return best;
  }

  std::set<int> opened_;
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

bool IsExternalPlannerName(const std::string& name) {
  return name.starts_with("exec:") || name.starts_with("python:");
}

bool StopsOnNegativeUtilityByDefault(const std::string& name) {
  return name != "random" && name != "open-all-first" && !IsExternalPlannerName(name);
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
  if (IsExternalPlannerName(name)) {
    throw InputError("", "planner",
                     "'" + name +
                         "' is an external planner: it runs as a child process of a run "
                         "(experiments::MakeRunPlanner), not in MakePlanner");
  }
  std::string known;
  for (const std::string& n : PlannerNames()) known += (known.empty() ? "" : ", ") + n;
  throw InputError("", "planner", "unknown planner '" + name + "' (known: " + known + ")");
}

}  // namespace articover::planner
