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

#include "articover/core/error.h"
#include "articover/planner/planner.h"
#include "articover/sim/collision.h"
#include "articover/sim/physics.h"
#include "engine_planner.h"

namespace articover::planner {

namespace {

using detail::Clock;
using detail::ConfigMaps;
using detail::Configuration;
using detail::EnginePlanner;
using detail::kInfD;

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
    if (articulate_) {
      AddClosingConfigurations(&configs, plan);
      CloseWhatBlocksOpenings(&configs, plan);
    }
    return PanoramaRankAndConfirm(configs, plan);
  }

  bool articulate_;
};

class GreedyExhaustive : public EnginePlanner {
 public:
  using EnginePlanner::EnginePlanner;

 protected:
  std::vector<Candidate> Candidates(const WorldState&, StepPlan* plan) override {
    std::vector<Configuration> configs = engine_.GreedyConfigurations();
    CloseWhatBlocksOpenings(&configs, plan);
    return Exhaustive(configs, engine_.params().exhaustive_stride_cells, plan);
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

/// The built-in planners: one row each, in the order PlannerNames lists them. `utility`: the
/// default stop rule is the paper's (U < 0); the baselines go on while anything is gained.
struct PlannerEntry {
  const char* name;
  bool utility;
  std::unique_ptr<Planner> (*make)(const std::string&, const World&, gpu::GlContext*,
                                   const PlannerParams&);
};

template <typename T>
std::unique_ptr<Planner> Make(const std::string& n, const World& w, gpu::GlContext* gl,
                              const PlannerParams& p) {
  return std::make_unique<T>(n, w, gl, p);
}

std::unique_ptr<Planner> MakeGreedy(const std::string& n, const World& w, gpu::GlContext* gl,
                                    const PlannerParams& p) {
  return std::make_unique<GreedyRanked>(n, true, w, gl, p);
}

std::unique_ptr<Planner> MakeStatic(const std::string& n, const World& w, gpu::GlContext* gl,
                                    const PlannerParams& p) {
  return std::make_unique<GreedyRanked>(n, false, w, gl, p);
}

const std::vector<PlannerEntry>& Registry() {
  static const std::vector<PlannerEntry> kPlanners = {
      {"greedy-panorama", true, &MakeGreedy},
      {"static", true, &MakeStatic},
      {"open-all-first", false, &Make<OpenAllFirst>},
      {"random", false, &Make<RandomPlanner>},
      {"greedy-exhaustive", true, &Make<GreedyExhaustive>},
      {"lookahead", true, &detail::MakeLookahead},
  };
  return kPlanners;
}

const PlannerEntry* Find(const std::string& name) {
  for (const PlannerEntry& e : Registry()) {
    if (name == e.name) return &e;
  }
  return nullptr;
}

}  // namespace

std::vector<std::string> PlannerNames() {
  std::vector<std::string> names;
  for (const PlannerEntry& e : Registry()) names.emplace_back(e.name);
  return names;
}

bool IsExternalPlannerName(const std::string& name) {
  return name.starts_with("exec:") || name.starts_with("python:");
}

bool StopsOnNegativeUtilityByDefault(const std::string& name) {
  const PlannerEntry* e = Find(name);
  return e ? e->utility : !IsExternalPlannerName(name);
}

std::unique_ptr<Planner> MakePlanner(const std::string& name, const World& world,
                                     gpu::GlContext* gl, const PlannerParams& params) {
  if (const PlannerEntry* e = Find(name)) return e->make(name, world, gl, params);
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
