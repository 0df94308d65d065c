// EnginePlanner::CloseWhatBlocksOpenings: configurations whose openings the simulation would
// stop short are opened as far as they go, their blockers closed first, or dropped; and
// CloseWhatBlocksApproaches: openings the robot cannot approach until an open object is closed
// (engine_planner.h, docs/planner.md).
#include <cstdio>
#include <map>
#include <memory>
#include <optional>
#include <set>

#include "articover/planner/approach.h"
#include "articover/sim/physics.h"
#include "engine_planner.h"

namespace articover::planner::detail {
namespace {

/// Objects that do not move in `c` and that the motion of some object `c` opens (from `base`,
/// where c's closings are done) runs into, each once, in index order.
std::vector<int> Blockers(const ObjectCollisionChecker& check, const WorldState& base,
                          const Configuration& c) {
  std::set<int> out;
  const std::set<int> moved(c.moved.begin(), c.moved.end());
  for (int j : c.moved) {
    const double target = c.articulation[size_t(j)];
    if (target <= base.articulation[size_t(j)]) continue;  // closes: back towards the rest
    for (int k = 0; k < int(base.articulation.size()); ++k) {
      if (k == j || moved.count(k) || out.count(k)) continue;
      if (check.Collide(base, j, target, k, base.articulation[size_t(k)])) out.insert(k);
    }
  }
  return {out.begin(), out.end()};
}

/// How far object j opens from `base` towards `target` before it runs into one of `blockers`
/// (the motion check is monotone in the target: a longer motion contains the shorter), to
/// 1/256 of the way: the simulation stops the motion at the contact, so this is the opening
/// the robot really gets.
double FreeOpening(const ObjectCollisionChecker& check, const WorldState& base, int j,
                   double target, const std::vector<int>& blockers) {
  double lo = base.articulation[size_t(j)], hi = target;
  for (int it = 0; it < 8; ++it) {
    const double mid = 0.5 * (lo + hi);
    bool hit = false;
    for (int k : blockers) {
      hit = hit || check.Collide(base, j, mid, k, base.articulation[size_t(k)]);
    }
    (hit ? hi : lo) = mid;
  }
  return lo;
}

/// The state from which c's openings start: its closings done (they move first).
WorldState AfterClosings(const WorldState& now, const Configuration& c) {
  WorldState s = now;
  for (int j : c.moved) {
    const double target = c.articulation[size_t(j)];
    if (target < now.articulation[size_t(j)]) s.articulation[size_t(j)] = target;
  }
  return s;
}

/// The routes from s's base in s, kept in `routes`.
GridRoutes& RoutesIn(const World& world, const WorldState& s, RouteCache* routes) {
  auto r = routes->find(s.articulation);
  if (r == routes->end()) {
    r = routes->emplace(s.articulation, GridRoutes(world, s, Vec2(s.base.x, s.base.y))).first;
  }
  return r->second;
}

/// The cells where the base stands clear of object j's motion from s to `target`.
const std::vector<uint8_t>& MotionClear(Engine& engine, const GridRoutes& routes,
                                        const WorldState& s, int j, double target,
                                        MaskCache* clear) {
  std::vector<double> key = s.articulation;
  key.insert(key.end(), {double(j), target});
  auto m = clear->find(key);
  if (m == clear->end()) {
    m = clear
            ->emplace(std::move(key),
                      routes.ClearIn(MotionSweep(s, j, target), &engine.MovingPartOf(j)))
            .first;
  }
  return m->second;
}

/// Whether the robot at s's base can approach object j as the closed loop does (approach.h):
/// some manipulation pose clear of j's motion to `target`, reached on the grid.
bool Approachable(Engine& engine, const WorldState& s, int j, double target, RouteCache* routes,
                  MaskCache* clear) {
  const std::vector<Pose2> poses = ManipulationPoses(engine.world(), s, j);
  if (poses.empty()) return true;  // nothing to approach: the loop moves it from where it is
  const GridRoutes& r = RoutesIn(engine.world(), s, routes);
  return FirstReachable(r, poses, &MotionClear(engine, r, s, j, target, clear)).has_value();
}

/// The first object that `c` closes and the robot cannot approach (each closing from the state
/// the earlier ones left); -1 when it can close them all.
int UnapproachableClosing(Engine& engine, const WorldState& now, const Configuration& c,
                          RouteCache* routes, MaskCache* clear) {
  WorldState s = now;
  for (int j : c.moved) {
    const double target = c.articulation[size_t(j)];
    if (target >= now.articulation[size_t(j)]) continue;
    if (!Approachable(engine, s, j, target, routes, clear)) return j;
    s.articulation[size_t(j)] = target;
  }
  return -1;
}

}  // namespace

// Blockers of c from the current state, kept across steps: the motion check depends on the
// articulation only (not on the base), and most steps articulate nothing.
const std::vector<int>& EnginePlanner::CachedBlockers(const Configuration& c) {
  const WorldState base = AfterClosings(engine_.state(), c);
  std::vector<double> key = base.articulation;
  key.insert(key.end(), c.articulation.begin(), c.articulation.end());
  for (int j : c.moved) key.push_back(double(j));
  auto it = blockers_.find(key);
  if (it == blockers_.end()) it = blockers_.emplace(key, Blockers(Collisions(), base, c)).first;
  return it->second;
}

// The single opening c, to where its motion first touches a blocker (as far as it goes);
// nullopt when that is within opening_tolerance of where it is.
std::optional<Configuration> EnginePlanner::OpenedAsFarAsItGoes(const Configuration& c,
                                                                const std::vector<int>& blockers,
                                                                const std::string& names,
                                                                StepPlan* plan) {
  const int j = c.moved.front();
  const WorldState& now = engine_.state();
  const double p = FreeOpening(Collisions(), now, j, c.articulation[size_t(j)], blockers);
  char to[32];
  std::snprintf(to, sizeof to, "%.3f", p);
  if (p - now.articulation[size_t(j)] <= engine_.params().opening_tolerance) {
    plan->events.push_back(c.label + ": its motion runs into " + names + " at once");
    return std::nullopt;
  }
  Configuration partial = engine_.Multi({j}, p, "single");
  partial.label += std::string(" (to ") + to + ": stops at " + names + ")";
  plan->events.push_back(c.label + ": its motion runs into " + names + "; opened to " + to +
                         " instead");
  return partial;
}

void EnginePlanner::CloseWhatBlocksOpenings(std::vector<Configuration>* configs, StepPlan* plan) {
  const auto t0 = Clock::now();
  const World& w = engine_.world();
  const WorldState& now = engine_.state();
  const double tol = engine_.params().opening_tolerance;
  std::vector<Configuration> out;
  std::set<std::vector<double>> seen;
  RouteCache routes;
  auto keep = [&](Configuration c) {
    const auto ta = Clock::now();
    const int k = UnapproachableClosing(engine_, now, c, &routes, &clear_masks_);
    engine_.AddTiming("plan/blocked-openings/approach", engine_.Ms(ta));
    if (k >= 0) {
      plan->events.push_back(c.label + " skipped: no pose to close " + w.objects[size_t(k)].name +
                             " from that stays clear of its motion");
    } else if (seen.insert(c.articulation).second) {
      out.push_back(std::move(c));
    }
  };
  for (const Configuration& c : *configs) {
    const std::vector<int> blockers = CachedBlockers(c);
    if (blockers.empty()) {
      keep(c);
      continue;
    }
    std::string names;
    bool all_open = true;
    for (int k : blockers) {
      names += (names.empty() ? "" : ", ") + w.objects[size_t(k)].name;
      all_open = all_open && now.articulation[size_t(k)] > tol;
    }
    if (c.mode == "single") {
      if (auto partial = OpenedAsFarAsItGoes(c, blockers, names, plan)) keep(*partial);
    }
    if (!all_open) {
      plan->events.push_back(c.label + ": its motion runs into " + names +
                             ", not all of them open: not closed first");
      continue;
    }
    // Close the blockers first, then what c moves, in c's order.
    Configuration closing = c;
    closing.moved = blockers;
    closing.moved.insert(closing.moved.end(), c.moved.begin(), c.moved.end());
    for (int k : blockers) closing.articulation[size_t(k)] = 0.0;
    if (closing.mode == "single") closing.mode = "single+close";
    if (closing.mode.find("close") == std::string::npos) closing.mode += "+close";
    closing.label += " (closing " + names + ")";
    if (!CachedBlockers(closing).empty()) {
      plan->events.push_back(closing.label + " skipped: still blocked after the closing");
      continue;
    }
    plan->events.push_back(closing.label + ": the opening would run into " + names +
                           ", closed first");
    keep(std::move(closing));
  }
  *configs = std::move(out);
  engine_.AddTiming("plan/blocked-openings", engine_.Ms(t0));
}

void EnginePlanner::CloseWhatBlocksApproaches(std::vector<Configuration>* configs, StepPlan* plan) {
  const auto t0 = Clock::now();
  const World& w = engine_.world();
  const WorldState& now = engine_.state();
  const double tol = engine_.params().opening_tolerance;
  RouteCache routes;
  std::set<std::vector<double>> seen;
  for (const Configuration& c : *configs) seen.insert(c.articulation);
  const size_t n = configs->size();
  for (size_t i = 0; i < n; ++i) {
    const Configuration single = (*configs)[i];  // a copy: configs grows below
    if (single.mode != "single") continue;
    const int j = single.moved.front();
    const double target = single.articulation[size_t(j)];
    if (target <= now.articulation[size_t(j)]) continue;
    if (Approachable(engine_, now, j, target, &routes, &clear_masks_)) continue;
    for (int k = 0; k < int(w.objects.size()); ++k) {
      if (k == j || now.articulation[size_t(k)] <= tol) continue;
      WorldState closed = now;
      closed.articulation[size_t(k)] = 0.0;
      if (!Approachable(engine_, closed, j, target, &routes, &clear_masks_)) continue;
      Configuration c = single;
      c.moved = {k, j};
      c.articulation[size_t(k)] = 0.0;
      c.mode = "single+close";
      c.label += " (closing " + w.objects[size_t(k)].name + ")";
      if (!seen.insert(c.articulation).second) continue;
      plan->events.push_back(single.label + ": no approach clear of its motion while " +
                             w.objects[size_t(k)].name + " is open; closing it first");
      configs->push_back(std::move(c));
    }
  }
  engine_.AddTiming("plan/blocked-approaches", engine_.Ms(t0));
}

}  // namespace articover::planner::detail
