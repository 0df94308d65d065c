#include "articover/experiments/run_options.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>
#include <random>
#include <stdexcept>

#include "articover/core/error.h"
#include "articover/core/numbers.h"
#include "articover/experiments/external_planner.h"
#include "articover/gpu/navigation.h"
#include "articover/gpu/start_repair.h"
#include "articover/planner/planner.h"

namespace articover::experiments {
namespace {

const char* kStopForms = "utility, gain, coverage:F (0 < F <= 1) or budget:C (C > 0)";

// A finite number, the whole text consumed; nullopt otherwise.
std::optional<double> Number(const std::string& text) { return ParseFinite(text); }

// Shortest text that reads back as the same double for the values people type (0.6, 12.5).
std::string Short(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.15g", v);
  return buf;
}

}  // namespace

std::string StopRule::ToString() const {
  switch (kind) {
    case Kind::kUtility:
      return "utility";
    case Kind::kGain:
      return "gain";
    case Kind::kCoverage:
      return "coverage:" + Short(value);
    case Kind::kBudget:
      return "budget:" + Short(value);
  }
  return "utility";
}

StopRule ParseStopRule(const std::string& text, const std::string& option) {
  StopRule r;
  if (text == "utility") return r;
  if (text == "gain") {
    r.kind = StopRule::Kind::kGain;
    return r;
  }
  const size_t colon = text.find(':');
  const std::string name = text.substr(0, colon);
  if (colon == std::string::npos || (name != "coverage" && name != "budget")) {
    throw InputError("", option, "unknown stop rule '" + text + "'; known: " + kStopForms);
  }
  const std::optional<double> v = Number(text.substr(colon + 1));
  if (!v) {
    throw InputError("", option,
                     "'" + text + "': '" + text.substr(colon + 1) + "' is not a finite number");
  }
  r.value = *v;
  if (name == "coverage") {
    r.kind = StopRule::Kind::kCoverage;
    if (!(*v > 0.0 && *v <= 1.0)) {
      throw InputError("", option, "'" + text + "': the coverage fraction must be in (0, 1]");
    }
  } else {
    r.kind = StopRule::Kind::kBudget;
    if (!(*v > 0.0)) throw InputError("", option, "'" + text + "': the budget must be > 0");
  }
  return r;
}

StopRule DefaultStopRule(const std::string& planner_name) {
  StopRule r;
  if (!planner::StopsOnNegativeUtilityByDefault(planner_name)) r.kind = StopRule::Kind::kGain;
  return r;
}

void CheckVariation(const std::string& variation, const std::string& option) {
  if (variation != "none" && variation != "start" && variation != "noise") {
    throw InputError("", option,
                     "unknown variation '" + variation + "'; known: none, start, noise");
  }
}

Pose2 DrawStartPose(const World& world, uint64_t seed) {
  gpu::NavigationParams np;
  np.distance_backend = "cpu-edt";
  np.path_backend = "cpu-dial";
  gpu::Navigator nav(nullptr, world, np);
  WorldState initial = WorldState::Initial(world);
  gpu::RepairStart(world, initial);  // draw among the cells reachable from the repaired start
  const gpu::NavigationMaps m =
      nav.Compute(initial, Vec2(initial.base.x, initial.base.y), gpu::SourceMode::kSnap);
  const gpu::GridGeometry& g = m.geometry;
  std::vector<int> cells;
  for (int i = 0; i < int(g.size()); ++i) {
    if (!m.Reachable(i)) continue;
    const Vec2 c = g.CellCenter(i % g.width, i / g.width);
    for (const ReachableSurface& r : world.reachable) {
      if (r.kind == ReachableSurface::Kind::kPlane && r.region.contains(c)) {
        cells.push_back(i);
        break;
      }
    }
  }
  if (cells.empty()) {
    throw InputError(world.source.string(), "--variation start",
                     "no free cell of a reachable surface is reached from the initial pose");
  }
  // Salted, so that the start pose does not share draws with other users of the run seed.
  std::mt19937_64 rng(seed ^ 0x5354415254504f53ULL);
  const int cell = cells[std::uniform_int_distribution<size_t>(0, cells.size() - 1)(rng)];
  const double yaw =
      std::uniform_real_distribution<double>(-std::numbers::pi, std::numbers::pi)(rng);
  const Vec2 c = g.CellCenter(cell % g.width, cell / g.width);
  return Pose2{c.x(), c.y(), yaw};
}

SimulationParams WithNoise(SimulationParams params, uint64_t seed) {
  params.noise_seed = seed;
  params.base_noise_translation_fraction = 0.02;
  params.base_noise_rotation_fraction = 0.02;
  params.base_noise_yaw_rad_per_sqrt_m = 0.02;
  params.articulation_noise_p = 0.02;
  return params;
}

namespace {

// The run options of a sweep spec, each once: its key, its help (the `articover run` option's)
// and the check of its value; keys, flags, checks and help text are all read from here.
struct RunOptionEntry {
  const char* key;
  const char* help;
  void (*check)(const std::string& value, const std::string& element);
};

double FiniteOrThrow(const std::string& value, const std::string& element) {
  const std::optional<double> v = Number(value);
  if (!v) throw InputError("", element, "'" + value + "' is not a finite number");
  return *v;
}

const std::vector<RunOptionEntry>& RunOptionTable() {
  static const std::vector<RunOptionEntry> table = {
      {"stop",
       "stop rule: utility (U < 0; default of greedy-panorama, greedy-exhaustive, static), gain "
       "(only when nothing is gained; default of random, open-all-first), coverage:F, budget:C "
       "(docs/closed_loop.md)",
       [](const std::string& v, const std::string& el) { ParseStopRule(v, el); }},
      {"variation",
       "what the seed varies: none, start (the start pose), noise (actuation and pose noise)",
       [](const std::string& v, const std::string& el) { CheckVariation(v, el); }},
      {"min_gain_fraction",
       "a step observing fewer new texels than this fraction of the coverable (else total ROI) "
       "texels counts as no gain for --max-no-gain-steps",
       [](const std::string& v, const std::string& el) {
         CheckMinGainFraction(FiniteOrThrow(v, el), el);
       }},
      {"planner_timeout_s",
       "an external planner's time for each answer; past it the run ends planner_failed",
       [](const std::string& v, const std::string& el) {
         CheckPlannerTimeout(FiniteOrThrow(v, el), el);
       }},
  };
  return table;
}

const RunOptionEntry* FindRunOption(const std::string& key) {
  for (const RunOptionEntry& e : RunOptionTable()) {
    if (key == e.key) return &e;
  }
  return nullptr;
}

}  // namespace

const std::vector<std::string>& RunOptionKeys() {
  static const std::vector<std::string> keys = [] {
    std::vector<std::string> k;
    for (const RunOptionEntry& e : RunOptionTable()) k.push_back(e.key);
    return k;
  }();
  return keys;
}

bool IsRunOptionKey(const std::string& key) { return FindRunOption(key) != nullptr; }

std::string RunOptionFlag(const std::string& key) {
  std::string flag = "--" + key;
  std::replace(flag.begin(), flag.end(), '_', '-');
  return flag;
}

std::string RunOptionHelp(const std::string& key) {
  const RunOptionEntry* e = FindRunOption(key);
  if (!e) throw std::logic_error("RunOptionHelp: '" + key + "' is not a run option");
  return e->help;
}

void CheckRunOption(const std::string& key, const std::string& value, const std::string& element) {
  const RunOptionEntry* e = FindRunOption(key);
  if (!e) throw InputError("", element, "'" + key + "' is not a run option");
  e->check(value, element);
}

void CheckMinGainFraction(double fraction, const std::string& option) {
  if (!(fraction >= 0.0 && fraction < 1.0)) {
    throw InputError("", option, "must be in [0, 1), got " + Short(fraction));
  }
}

}  // namespace articover::experiments
