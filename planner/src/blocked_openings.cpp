// EnginePlanner::CloseWhatBlocksOpenings: configurations whose openings the simulation would
// stop short are closed first or dropped (engine_planner.h).
#include <map>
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

/// The state from which c's openings start: its closings done (they move first).
WorldState AfterClosings(const WorldState& now, const Configuration& c) {
  WorldState s = now;
  for (int j : c.moved) {
    const double target = c.articulation[size_t(j)];
    if (target < now.articulation[size_t(j)]) s.articulation[size_t(j)] = target;
  }
  return s;
}

/// The first object that `c` closes and the robot cannot approach, as the closed loop does it
/// (approach.h: a manipulation pose clear of the closing motion, reached on the grid from the
/// base, each closing from the state the earlier ones left); -1 when it can close them all.
/// `approachable` caches the answers by (articulation, object, target, base).
int UnapproachableClosing(const World& w, const WorldState& now, const Configuration& c,
                          std::map<std::vector<double>, bool>* approachable) {
  WorldState s = now;
  for (int j : c.moved) {
    const double target = c.articulation[size_t(j)];
    if (target >= now.articulation[size_t(j)]) continue;
    std::vector<double> key = s.articulation;
    key.insert(key.end(), {double(j), target, s.base.x, s.base.y});
    auto it = approachable->find(key);
    if (it == approachable->end()) {
      const std::optional<Pose2> pose = ManipulationPose(w, s, j);
      const bool ok = !pose || GridPath(w, s, Vec2(s.base.x, s.base.y), Vec2(pose->x, pose->y),
                                        MotionSweep(s, j, target));
      it = approachable->emplace(std::move(key), ok).first;
    }
    if (!it->second) return j;
    s.articulation[size_t(j)] = target;
  }
  return -1;
}

}  // namespace

void EnginePlanner::CloseWhatBlocksOpenings(std::vector<Configuration>* configs, StepPlan* plan) {
  const auto t0 = Clock::now();
  const World& w = engine_.world();
  const WorldState& now = engine_.state();
  const double tol = engine_.params().opening_tolerance;
  std::vector<Configuration> out;
  std::set<std::vector<double>> seen;
  for (Configuration c : *configs) {
    std::vector<int> blockers = Blockers(Collisions(), AfterClosings(now, c), c);
    if (!blockers.empty()) {
      std::string names, closed;
      for (int k : blockers) {
        names += (names.empty() ? "" : ", ") + w.objects[size_t(k)].name;
        if (now.articulation[size_t(k)] <= tol) closed = w.objects[size_t(k)].name;
      }
      if (!closed.empty()) {
        plan->events.push_back(c.label + " skipped: its motion runs into " + closed);
        continue;
      }
      // Close the blockers first, then what c moves, in c's order.
      std::vector<int> moved = blockers;
      moved.insert(moved.end(), c.moved.begin(), c.moved.end());
      for (int k : blockers) c.articulation[size_t(k)] = 0.0;
      c.moved = moved;
      if (c.mode == "single") c.mode = "single+close";
      if (c.mode.find("close") == std::string::npos) c.mode += "+close";
      c.label += " (closing " + names + ")";
      if (!Blockers(Collisions(), AfterClosings(now, c), c).empty()) {
        plan->events.push_back(c.label + " skipped: still blocked after the closing");
        continue;
      }
      plan->events.push_back(c.label + ": the opening would run into " + names + ", closed first");
    }
    if (const int k = UnapproachableClosing(w, now, c, &approachable_); k >= 0) {
      plan->events.push_back(c.label + " skipped: no pose to close " + w.objects[size_t(k)].name +
                             " from that stays clear of its motion");
      continue;
    }
    if (seen.insert(c.articulation).second) out.push_back(std::move(c));
  }
  *configs = std::move(out);
  engine_.AddTiming("plan/blocked-openings", engine_.Ms(t0));
}

}  // namespace articover::planner::detail
