// "lookahead": a non-myopic planner over sequences of steps (docs/planner.md, "lookahead").
//
// A site is a configuration (one object opened, or closed, or opened after closing what
// blocks it, as greedy-panorama considers them; or "move nothing") with its best view confirmed
// by Alg. 4. Each step the planner searches, with a beam, the sequences of up to
// lookahead_horizon sites that maximise the predicted sum of gain utility minus Eq. 1 cost, and
// takes the first step of the best one. Why sequences: an object whose own view is worth less
// than what reaching it costs can still pay off with its neighbours, and closing what blocks the
// way shows nothing by itself.
//
// Evaluating a site (Alg. 6 ranking plus Alg. 4 confirmation) is the expensive part, so sites
// are evaluated lazily: the gain a site was confirmed with stays its bound in later steps (what
// is observed only grows, so a view gains no more later), and every site of the best sequence
// must have been confirmed this step; a stale one is re-evaluated and the search repeated. A
// site no step has evaluated yet has no bound and gets one first: its confirmed view where its
// utility map promises one, else the id-cube estimate of its fallback cells, which is confirmed
// only once the site is part of the best sequence.
#include <algorithm>
#include <array>
#include <map>
#include <memory>
#include <numeric>
#include <optional>
#include <set>

#include "articover/planner/approach.h"
#include "articover/sim/physics.h"
#include "engine_planner.h"

namespace articover::planner::detail {
namespace {

/// A site's best view as last confirmed, kept across steps.
struct SiteMemo {
  bool evaluated = false;
  bool reached = false;              // its configuration had reachable cells then
  bool traps = false;                // after its view the robot cannot go on (Traps)
  Candidate best;                    // ig_confirmed <= 0: nothing to see
  std::vector<double> articulation;  // of the configuration it was evaluated in
};

/// A site of this step: its configuration and what the search needs of it.
struct Site {
  std::string key;
  Configuration config;
  SiteMemo* memo = nullptr;
  bool fresh = false;  // confirmed in this step
  double first_value = -kInfD;
  // Of this step's evaluation, for the confirmation that may follow it: the utility map
  // promised nothing, and the fallback's cells with their id-cube estimates.
  bool map_empty = false;
  std::vector<int> fallback_cells;
  std::vector<double> quick;
  std::vector<std::pair<double, int>> ranked;  // the cells its best view was confirmed from
};

struct Sequence {
  std::vector<int> sites;
  std::map<int, double> targets;  // object -> where some step of the sequence moved it
  double value = 0.0;             // the sum of its steps' U
  double score = 0.0;             // the sum of its steps' U, step k weighted lookahead_discount^k
  double weight = 1.0;            // lookahead_discount^(steps)
  double gain_texels = 0.0;
  double cost = 0.0;
};

constexpr int kConfirmPerSite = 3;          // cells of a site confirmed by the full Alg. 4 search
constexpr double kNearObjectM = 2.0;        // coarse fallback: cells this close to the object
constexpr double kMinLookFraction = 0.005;  // of the ROI texels: the least a plain view shows
constexpr int kPreselectCells = 24;         // coarse fallback: cells the id cubes pick for it
constexpr double kTrapFraction = 0.6;       // of the cells reachable now: less is a pocket
constexpr int kFallbackStrideFactor = 2;    // with id cubes: fallback cells this much sparser

class Lookahead : public EnginePlanner {
 public:
  using EnginePlanner::EnginePlanner;

  StepPlan Plan(const WorldState& state, const CoverageState& coverage) override {
    stop_reason_.clear();
    StepPlan plan = EnginePlanner::Plan(state, coverage);
    if (!stop_reason_.empty()) {
      plan.stop = true;
      plan.stop_reason = stop_reason_;
    }
    return plan;
  }
  // The memo changes which sites a step evaluates, hence what it chooses: a resumed run plans
  // its finished steps again to rebuild it (SetStepIndex alone starts with no bounds).
  bool ReplansOnResume() const override { return true; }
  void SetStepIndex(int next) override {
    memo_.clear();
    memo_evaluated_ = 0;
    EnginePlanner::SetStepIndex(next);
  }

 protected:
  std::vector<Candidate> Candidates(const WorldState& state, StepPlan* plan) override;

 private:
  std::vector<Site> MakeSites(StepPlan* plan);
  void AddSiblingClosings(std::vector<Configuration>* configs) const;
  void Evaluate(Site& s, bool confirm, StepPlan* plan);
  std::vector<std::pair<double, int>> MapRanking(ConfigMaps& m, StepPlan* plan);
  std::vector<Candidate> Confirmed(ConfigMaps& m, std::vector<std::pair<double, int>>* ranked,
                                   int skip, int count);
  void KeepBest(Site& s, const std::vector<Candidate>& confirmed, bool by_utility = false) const;
  void RefineFirstStep(Site& s, bool by_utility, StepPlan* plan);
  void FallbackCells(ConfigMaps& m, Site& s);
  bool EstimatedBound(ConfigMaps& m, const Site& s, Candidate* bound);
  std::vector<std::pair<double, int>> CoarseRanking(ConfigMaps& m, const Site& s);
  double FirstStepValue(Site& s);
  bool Traps(const ConfigMaps& m, const Candidate& view, StepPlan* plan);
  double StepValue(const Site& s, const Vec2& from, double paid) const;
  Sequence Search(std::vector<Site>& sites, bool pocket_first);
  Sequence SearchPocketsLast(std::vector<Site>& sites);
  std::optional<Candidate> LastResort(std::vector<Site>& sites, StepPlan* plan);
  Candidate AsStep(const Site& s);
  bool RunsIntoEarlierSteps(const Sequence& q, const Site& s);
  std::string Describe(const Sequence& q, const std::vector<Site>& sites) const;

  std::map<std::string, SiteMemo> memo_;
  std::map<std::vector<double>, int64_t> reachable_now_;  // by articulation and base
  // RunsIntoEarlierSteps: whether object a's motion between two openings runs into object b at
  // an opening, by (a, from, to, b, at); the two objects' geometry alone decides, so kept.
  std::map<std::array<double, 5>, bool> runs_into_;
  int memo_evaluated_ = 0;
  std::string stop_reason_;
};

std::vector<Site> Lookahead::MakeSites(StepPlan* plan) {
  std::vector<Configuration> configs = engine_.GreedyConfigurations();
  AddClosingConfigurations(&configs, plan);
  AddSiblingClosings(&configs);
  CloseWhatBlocksApproaches(&configs, plan);
  CloseWhatBlocksOpenings(&configs, plan);
  std::vector<Site> sites;
  for (const Configuration& c : configs) {
    Site s;
    s.key = c.mode + ":" + c.label + ":" + std::to_string(c.opening);
    s.config = c;
    sites.push_back(s);
  }
  for (Site& s : sites) {
    s.memo = &memo_[s.key];
    // A bound holds for views of the same scene, and what is observed only grows (a site that
    // showed nothing shows nothing later). Where some object has been closed since (a way or a
    // view cleared), or the configuration had no reachable cell, it is no bound: evaluate it
    // again.
    const std::vector<double>& was = s.memo->articulation;
    if (!s.memo->evaluated || was == s.config.articulation) continue;
    bool closed = !s.memo->reached || was.size() != s.config.articulation.size();
    for (size_t j = 0; j < was.size() && !closed; ++j) closed = s.config.articulation[j] < was[j];
    if (closed) s.memo->evaluated = false;
  }
  return sites;
}

// For each single opening of an object whose siblings (objects on the same parent link: the
// drawers of one chest, the doors of one cupboard) are open, the same opening with those
// closed first: an open drawer hides the one below it, and which of them to open first is not
// known when the first is opened.
void Lookahead::AddSiblingClosings(std::vector<Configuration>* configs) const {
  const World& w = engine_.world();
  const WorldState& now = engine_.state();
  const double tol = engine_.params().opening_tolerance;
  const size_t n = configs->size();
  for (size_t i = 0; i < n; ++i) {
    const Configuration& single = (*configs)[i];
    if (single.mode != "single") continue;
    const int k = single.moved.front();
    const int parent = w.joints[size_t(w.objects[size_t(k)].joint)].parent_link;
    Configuration c = single;
    c.moved.clear();
    std::string names;
    for (int j = 0; j < int(w.objects.size()); ++j) {
      if (j == k || now.articulation[size_t(j)] <= tol) continue;
      if (w.joints[size_t(w.objects[size_t(j)].joint)].parent_link != parent) continue;
      c.moved.push_back(j);
      c.articulation[size_t(j)] = 0.0;
      names += (names.empty() ? "" : ", ") + w.objects[size_t(j)].name;
    }
    if (c.moved.empty()) continue;
    c.moved.push_back(k);
    c.mode = "single+close";
    c.label += " (closing " + names + ")";
    configs->push_back(std::move(c));
  }
}

// The best view of a site now: Alg. 6 ranking (as greedy-panorama), or where it promises
// nothing the cells near the moved object (the utility maps miss views into drawers), the best
// kConfirmPerSite cells confirmed by Alg. 4. Unless `confirm`, a site whose views come from the
// fallback gets the id-cube estimate of its best cell as its bound and is confirmed only when
// the search needs it: the estimate knows neither the incidence limit nor Alg. 4's occlusion
// tolerance, so it runs above what Alg. 4 confirms.
void Lookahead::Evaluate(Site& s, bool confirm, StepPlan* plan) {
  const auto t0 = Clock::now();
  const bool again = s.map_empty;  // this step's map and fallback cells are known
  s.memo->evaluated = true;
  s.memo->reached = false;
  s.memo->best = Candidate{};
  s.memo->traps = false;
  s.memo->articulation = s.config.articulation;
  ConfigMaps& m = engine_.Maps(s.config);
  s.fresh = true;
  if (!m.ok || m.reachable.empty()) return;
  s.memo->reached = true;
  std::vector<Candidate> confirmed;
  if (!again) {
    s.ranked = MapRanking(m, plan);
    confirmed = Confirmed(m, &s.ranked, 0, kConfirmPerSite);
    int64_t gain = 0;
    for (const Candidate& c : confirmed) gain = std::max(gain, c.ig_confirmed);
    // A site searches the cells too when its map shows less than a plain view must: the maps
    // come from panoramas at the opening edges and miss views into what is open already.
    const double min_look = kMinLookFraction * double(engine_.world().TotalRoiTexels());
    s.map_empty = gain <= 0 || double(gain) < min_look;
  }
  if (s.map_empty) {
    KeepBest(s, confirmed);  // the map's views, where they show something
    if (!again) FallbackCells(m, s);
    Candidate bound;
    if (!confirm && EstimatedBound(m, s, &bound) &&
        (s.memo->best.ig_confirmed <= 0 || bound.ig_confirmed > s.memo->best.ig_confirmed)) {
      s.memo->best = bound;
      s.fresh = false;
      engine_.AddTiming("plan/lookahead/evaluate", engine_.Ms(t0));
      return;
    }
    s.ranked = CoarseRanking(m, s);
    confirmed = Confirmed(m, &s.ranked, 0, kConfirmPerSite);
  }
  KeepBest(s, confirmed);
  if (s.memo->best.ig_confirmed > 0 && !s.config.moved.empty()) {
    s.memo->traps = Traps(m, s.memo->best, plan);
  }
  engine_.AddTiming("plan/lookahead/evaluate", engine_.Ms(t0));
}

// The reachable cells the configuration's utility map (Alg. 6) promises something at, by
// utility; none without a GL context.
std::vector<std::pair<double, int>> Lookahead::MapRanking(ConfigMaps& m, StepPlan* plan) {
  std::vector<std::pair<double, int>> ranked;
  if (!engine_.Estimator()) return ranked;
  try {
    const gpu::UtilityMap um = engine_.UtilityMapOf(m);
    for (int cell : m.reachable) {
      const float u = um.utility.data[size_t(cell)];
      if (std::isfinite(u) && um.ig_texels.data[size_t(cell)] > 0.0f) ranked.emplace_back(u, cell);
    }
  } catch (const InputError& e) {
    plan->events.push_back("lookahead: utility map of " + m.config.label + " skipped: " + e.what());
  }
  return ranked;
}

// Whether the robot, at `view` in m's configuration, stands in a pocket: it reaches less than
// kTrapFraction of the cells it reaches now, and can close none of what the configuration
// opened (approach.h, as the loop approaches a closing). The open fridge door of the kitchen
// makes one: the best views into the fridge are inside it. A sequence ends at such a site.
bool Lookahead::Traps(const ConfigMaps& m, const Candidate& view, StepPlan* plan) {
  const World& w = engine_.world();
  const WorldState& now = engine_.state();
  std::vector<double> key = now.articulation;
  key.insert(key.end(), {now.base.x, now.base.y});
  auto it = reachable_now_.find(key);
  if (it == reachable_now_.end()) {
    const GridRoutes here(w, now, Vec2(now.base.x, now.base.y));
    it = reachable_now_.emplace(key, here.ReachableCells()).first;
  }
  const GridRoutes there(w, m.state, Vec2(view.base.x, view.base.y));
  const int64_t reach = there.ReachableCells();
  if (double(reach) >= kTrapFraction * double(it->second)) return false;
  for (int j : m.config.moved) {
    if (m.config.articulation[size_t(j)] <= now.articulation[size_t(j)]) continue;
    const std::vector<Pose2> poses = ManipulationPoses(w, m.state, j);
    if (poses.empty()) return false;
    const std::vector<uint8_t> clear = there.ClearIn(
        MotionSweep(m.state, j, now.articulation[size_t(j)]), &engine_.MovingPartOf(j));
    if (FirstReachable(there, poses, &clear)) return false;
  }
  plan->events.push_back("lookahead: the view of " + m.config.label + " leaves the robot in a " +
                         "pocket (" + std::to_string(reach) + " of " + std::to_string(it->second) +
                         " cells reachable, nothing it opened can be closed from there): its " +
                         "sequences end there");
  return true;
}

// Sorts `ranked` best first and confirms its entries [skip, skip + count) by Alg. 4.
std::vector<Candidate> Lookahead::Confirmed(ConfigMaps& m,
                                            std::vector<std::pair<double, int>>* ranked, int skip,
                                            int count) {
  std::stable_sort(ranked->begin(), ranked->end(), [](const auto& a, const auto& b) {
    if (a.first != b.first) return a.first > b.first;
    return a.second < b.second;
  });
  std::vector<std::pair<ConfigMaps*, int>> items;
  const size_t end = std::min(ranked->size(), size_t(skip + count));
  for (size_t i = size_t(skip); i < end; ++i) items.emplace_back(&m, (*ranked)[i].second);
  std::vector<Candidate> out = engine_.ConfirmMany(items);
  for (size_t i = 0; i < out.size(); ++i) out[i].ig_estimated = (*ranked)[size_t(skip) + i].first;
  return out;
}

// A site's view: the one that shows most, at equal gain the one of higher utility (by_utility:
// the one of higher utility among those that gain something).
void Lookahead::KeepBest(Site& s, const std::vector<Candidate>& confirmed, bool by_utility) const {
  for (const Candidate& c : confirmed) {
    const Candidate& b = s.memo->best;
    const bool better = by_utility
                            ? c.ig_confirmed > 0 && c.utility > b.utility
                            : c.ig_confirmed > b.ig_confirmed ||
                                  (c.ig_confirmed == b.ig_confirmed && c.utility > b.utility);
    if (better) s.memo->best = c;
  }
}

// The step taken is confirmed from as many cells as greedy-panorama confirms (top_cells): the
// search ranks sites by kConfirmPerSite cells each, which orders them, but the view of the step
// taken would be poorer than greedy's in the same configuration, and its rest would cost another
// step. A better view is kept only if it leaves the robot free where the site's own view did.
// A step that must pay by itself (by_utility: the last resort, LastResort) keeps the view of
// highest utility instead.
void Lookahead::RefineFirstStep(Site& s, bool by_utility, StepPlan* plan) {
  const int top = engine_.params().top_cells;
  if (!s.fresh || top <= kConfirmPerSite || int(s.ranked.size()) <= kConfirmPerSite) return;
  ConfigMaps& m = engine_.Maps(s.config);
  const SiteMemo before = *s.memo;
  KeepBest(s, Confirmed(m, &s.ranked, kConfirmPerSite, top - kConfirmPerSite), by_utility);
  const Candidate& now = s.memo->best;
  if (now.base.x == before.best.base.x && now.base.y == before.best.base.y) return;
  // Another cell, even at equal gain, may wall the robot in where the site's own did not.
  if (!s.config.moved.empty()) {
    StepPlan scratch;  // its pocket events would be of a view perhaps not taken
    s.memo->traps = Traps(m, s.memo->best, &scratch);
    if (s.memo->traps && !before.traps) {
      *s.memo = before;
      return;
    }
  }
  if (now.ig_confirmed == before.best.ig_confirmed) return;
  plan->events.push_back("lookahead: the step's view, confirmed at the " + std::to_string(top) +
                         " best cells of " + s.config.label + ": " +
                         std::to_string(before.best.ig_confirmed) + " -> " +
                         std::to_string(s.memo->best.ig_confirmed) + " texels");
}

// The fallback's cells: every exhaustive_stride_cells-th cell (with id cubes, whose estimates
// are most of lookahead's planning time, kFallbackStrideFactor times sparser: the coarse Alg. 4
// ranking of the 24 they pick needs no more) within kNearObjectM of the moved objects'
// manipulation poses (every reachable one when nothing moves), with the id-cube estimate of
// each where there is a scorer (GLES).
void Lookahead::FallbackCells(ConfigMaps& m, Site& s) {
  std::vector<Vec2> near;
  for (int j : m.config.moved) {
    if (auto pose = ManipulationPose(engine_.world(), engine_.state(), j)) {
      near.emplace_back(pose->x, pose->y);
    }
  }
  const gpu::GridGeometry& g = m.nav.geometry;
  s.fallback_cells.clear();
  const int stride =
      (engine_.HasScorer() ? kFallbackStrideFactor : 1) * engine_.params().exhaustive_stride_cells;
  for (int cell : engine_.StridedCells(m, stride)) {
    const Vec2 c = g.CellCenter(cell % g.width, cell / g.width);
    bool close = near.empty();
    for (const Vec2& p : near) close |= (c - p).norm() <= kNearObjectM;
    if (close) s.fallback_cells.push_back(cell);
  }
  // "Move nothing" looks into what is open already, shelves and drawers facing up: best seen
  // from the top camera height (the other sites' views were measured better at the middle).
  s.quick = engine_.EstimateMany(m, s.fallback_cells, m.config.moved.empty());
}

// The site's bound from the id-cube estimates: the best utility over its fallback cells with
// the estimate as the gain. False without estimates (no scorer, or no cell): the site is
// confirmed now.
bool Lookahead::EstimatedBound(ConfigMaps& m, const Site& s, Candidate* bound) {
  if (s.quick.empty() || s.fallback_cells.empty()) return false;
  *bound = Candidate{};
  for (size_t k = 0; k < s.fallback_cells.size(); ++k) {
    if (s.quick[k] <= 0.0) continue;
    Candidate c = engine_.AtPose(m, s.fallback_cells[k], 0.0, 0.0, 0.0, int64_t(s.quick[k]));
    if (bound->ig_confirmed <= 0 || c.utility > bound->utility) *bound = c;
  }
  return true;
}

// Coarse Alg. 4 estimate minus priced cost at the fallback's cells. Where there are id-cube
// estimates, they pick the kPreselectCells most promising cells, and only those get the coarse
// Alg. 4 estimate (the id cubes know neither the incidence limit nor Alg. 4's occlusion
// tolerance, so they alone rank grazing views too high); without them, every cell gets it.
std::vector<std::pair<double, int>> Lookahead::CoarseRanking(ConfigMaps& m, const Site& s) {
  std::vector<int> cells = s.fallback_cells;
  const std::vector<double>& quick = s.quick;
  if (!quick.empty() && int(cells.size()) > kPreselectCells) {
    std::vector<size_t> order(cells.size());
    std::iota(order.begin(), order.end(), size_t(0));
    std::stable_sort(order.begin(), order.end(),
                     [&](size_t a, size_t b) { return quick[a] > quick[b]; });
    std::vector<int> kept;
    for (size_t k = 0; k < size_t(kPreselectCells) && quick[order[k]] > 0.0; ++k)
      kept.push_back(cells[order[k]]);
    std::sort(kept.begin(), kept.end());
    cells = std::move(kept);
  }
  std::vector<double> ig;
  for (int cell : cells) ig.push_back(engine_.Estimate(m, cell, m.config.moved.empty()));
  std::vector<std::pair<double, int>> ranked;
  for (size_t k = 0; k < cells.size(); ++k) {
    if (ig[k] <= 0.0) continue;
    ranked.emplace_back(engine_.AtPose(m, cells[k], 0.0, 0.0, 0.0, int64_t(ig[k])).utility,
                        cells[k]);
  }
  return ranked;
}

// U of a site's best view as the next step: its own confirmed utility (travel from the base
// along this configuration's path field).
double Lookahead::FirstStepValue(Site& s) {
  const Candidate& b = s.memo->best;
  if (b.ig_confirmed <= 0) return -kInfD;
  ConfigMaps& m = engine_.Maps(s.config);
  if (!m.ok) return -kInfD;
  const gpu::GridGeometry& g = m.nav.geometry;
  const Eigen::Vector2i c = g.CellOf(Vec2(b.base.x, b.base.y));
  if (!g.Contains(c.x(), c.y())) return -kInfD;
  const int cell = g.Index(c.x(), c.y());
  if (!std::isfinite(m.travel_m[size_t(cell)])) return -kInfD;
  // Re-priced from where the robot is now (the memo may be of an earlier step).
  Candidate now = engine_.AtPose(m, cell, b.camera_height_m, b.camera_yaw_rad, b.camera_pitch_rad,
                                 b.ig_confirmed);
  return now.utility;
}

// U of a site's best view as a later step: travel priced by the straight distance from the
// previous view (a lower bound of the path), articulation from the current state less `paid`,
// the part an earlier step of the sequence already moved (raw Eq. 1 articulation cost).
double Lookahead::StepValue(const Site& s, const Vec2& from, double paid) const {
  const Candidate& b = s.memo->best;
  if (b.ig_confirmed <= 0) return -kInfD;
  const double metres = (Vec2(b.base.x, b.base.y) - from).norm();
  const CostTerms c = PriceStep(engine_.world(), 0, metres, b.cost.articulation - paid);
  return GainUtility(engine_.world(), double(b.ig_confirmed)) -
         engine_.world().costs.beta * c.total();
}

Sequence Lookahead::Search(std::vector<Site>& sites, bool pocket_first) {
  const PlannerParams& p = engine_.params();
  const World& w = engine_.world();
  std::vector<Sequence> beam, all;
  // A view that moves nothing and shows almost nothing is no step of its own: it would only
  // precede the sequence's real steps (the closed loop counts it as no progress).
  const double min_look = kMinLookFraction * double(engine_.world().TotalRoiTexels());
  for (int i = 0; i < int(sites.size()); ++i) {
    if (!std::isfinite(sites[i].first_value)) continue;
    if (!pocket_first && sites[i].memo->traps) continue;
    if (sites[i].config.moved.empty() && double(sites[i].memo->best.ig_confirmed) < min_look) {
      continue;
    }
    Sequence q;
    q.sites = {i};
    for (int j : sites[i].config.moved) q.targets[j] = sites[i].config.articulation[size_t(j)];
    q.value = q.score = sites[i].first_value;
    q.weight = p.lookahead_discount;
    beam.push_back(q);
  }
  auto better = [](const Sequence& a, const Sequence& b) {
    if (a.score != b.score) return a.score > b.score;
    return a.sites < b.sites;
  };
  for (int depth = 1; !beam.empty(); ++depth) {
    std::stable_sort(beam.begin(), beam.end(), better);
    if (int(beam.size()) > p.lookahead_beam) beam.resize(size_t(p.lookahead_beam));
    all.insert(all.end(), beam.begin(), beam.end());
    if (depth >= p.lookahead_horizon) break;
    std::vector<Sequence> next;
    for (const Sequence& q : beam) {
      if (sites[size_t(q.sites.back())].memo->traps) continue;  // nothing follows a pocket
      const Candidate& last = sites[size_t(q.sites.back())].memo->best;
      for (int i = 0; i < int(sites.size()); ++i) {
        const Site& s = sites[size_t(i)];
        // Later steps open things: "move nothing" is a first step only, and no object moves
        // twice in a sequence. A site that moves an object where an earlier step put it (b
        // with a closed after a with a closed) stands for the rest of its moves, that object's
        // cost already paid: its view is of that configuration. It must open something the
        // sequence has not: "c (closing b)" after c would count c's view twice.
        if (s.config.moved.empty() || !std::isfinite(s.first_value)) continue;
        if (!pocket_first && s.memo->traps) continue;
        bool clash = false, opens_new = false, opens = false, closes_new = false;
        double paid = 0.0;
        for (int j : s.config.moved) {
          const double target = s.config.articulation[size_t(j)];
          const bool opening = target > engine_.state().articulation[size_t(j)];
          opens |= opening;
          const auto it = q.targets.find(j);
          if (it == q.targets.end()) {
            (opening ? opens_new : closes_new) = true;
          } else if (it->second == target) {
            paid += w.objects[size_t(j)].cost(engine_.state().articulation[size_t(j)], target);
          } else {
            clash = true;
          }
        }
        // A site that only closes (a closing that reveals a view) is new by what it closes.
        if (clash || !(opens_new || (!opens && closes_new))) continue;
        const double v = StepValue(s, Vec2(last.base.x, last.base.y), paid);
        if (!std::isfinite(v) || RunsIntoEarlierSteps(q, s)) continue;
        Sequence n = q;
        n.sites.push_back(i);
        for (int j : s.config.moved) n.targets[j] = s.config.articulation[size_t(j)];
        n.value += v;
        n.score += q.weight * v;
        n.weight = q.weight * p.lookahead_discount;
        next.push_back(std::move(n));
      }
    }
    beam = std::move(next);
  }
  if (all.empty()) return {};
  return *std::min_element(all.begin(), all.end(), better);
}

// Whether an opening of s runs into an object an earlier step of q opened (and s leaves where it
// is): a drawer opened first stops the fridge door that a later step opens in full, and that
// step's view is never taken. (s's configuration was checked against the state now only.)
bool Lookahead::RunsIntoEarlierSteps(const Sequence& q, const Site& s) {
  const WorldState& now = engine_.state();
  for (int k : s.config.moved) {
    const double from = now.articulation[size_t(k)], to = s.config.articulation[size_t(k)];
    if (to <= from) continue;
    for (const auto& [j, at] : q.targets) {
      if (at <= now.articulation[size_t(j)]) continue;
      if (std::find(s.config.moved.begin(), s.config.moved.end(), j) != s.config.moved.end()) {
        continue;
      }
      const std::array<double, 5> key{double(k), from, to, double(j), at};
      auto it = runs_into_.find(key);
      if (it == runs_into_.end()) {
        WorldState base = now;
        base.articulation[size_t(j)] = at;
        it = runs_into_.emplace(key, Collisions().Collide(base, k, to, j, at)).first;
      }
      if (it->second) return true;
    }
  }
  return false;
}

// A pocket's view cuts the robot off from every site outside it. Sequences with no pocket are
// searched first; only when none of them pays, or its first step would gain too little to count
// as progress (min_view_gain_fraction: the loop would stop before the pocket's turn), are
// pockets searched too (nothing follows one).
Sequence Lookahead::SearchPocketsLast(std::vector<Site>& sites) {
  Sequence q = Search(sites, false);
  const double least =
      engine_.params().min_view_gain_fraction * double(engine_.world().TotalRoiTexels());
  if (!q.sites.empty() && q.value >= 0.0 &&
      double(sites[size_t(q.sites.front())].memo->best.ig_confirmed) > least) {
    return q;
  }
  return Search(sites, true);
}

// Where no sequence pays (or none gains at all), a plain view is the last resort: the best of
// the "move nothing" site's (refined by utility) and greedy-panorama's own candidates for the
// current configuration, if it pays by itself (gains anything, without the utility rule). These
// are the views greedy takes once everything worth opening is open, of what earlier views saw
// only in part; most show less than a sequence may start with (kMinLookFraction), and taken
// earlier they would put off the sequences' real steps.
std::optional<Candidate> Lookahead::LastResort(std::vector<Site>& sites, StepPlan* plan) {
  std::optional<Candidate> look;
  auto consider = [&](const Candidate& c) {
    if (c.ig_confirmed > 0 && (!look || c.utility > look->utility)) look = c;
  };
  for (Site& s : sites) {
    if (!s.config.moved.empty() || s.memo->best.ig_confirmed <= 0) continue;
    RefineFirstStep(s, true, plan);
    if (std::isfinite(FirstStepValue(s))) consider(AsStep(s));
  }
  for (const Candidate& c : PanoramaRankAndConfirm({engine_.Current()}, plan)) consider(c);
  if (look && engine_.params().stop_on_negative_utility && look->utility <= 0.0) look.reset();
  return look;
}

// The site's best view as the step taken now: priced from the robot (its cell's path field).
Candidate Lookahead::AsStep(const Site& s) {
  ConfigMaps& m = engine_.Maps(s.config);
  const Candidate& b = s.memo->best;
  const Eigen::Vector2i c = m.nav.geometry.CellOf(Vec2(b.base.x, b.base.y));
  Candidate step = engine_.AtPose(m, m.nav.geometry.Index(c.x(), c.y()), b.camera_height_m,
                                  b.camera_yaw_rad, b.camera_pitch_rad, b.ig_confirmed);
  step.base = b.base;
  step.ig_estimated = b.ig_estimated;
  return step;
}

std::string Lookahead::Describe(const Sequence& q, const std::vector<Site>& sites) const {
  std::string s = "lookahead: ";
  for (size_t k = 0; k < q.sites.size(); ++k) {
    const Site& site = sites[size_t(q.sites[k])];
    s += (k ? " -> " : "") + site.config.label + " (" +
         std::to_string(site.memo->best.ig_confirmed) + " texels)";
  }
  char v[64];
  std::snprintf(v, sizeof v, ", predicted U %.4f", q.value);
  return s + v;
}

std::vector<Candidate> Lookahead::Candidates(const WorldState&, StepPlan* plan) {
  std::vector<Site> sites = MakeSites(plan);
  int evaluated = 0, fresh_new = 0;
  // Sites no step has evaluated: all of them in the first step, then at most lookahead_beam a
  // step (closing configurations appear in numbers once doors are open); the others wait.
  const bool first_step = memo_evaluated_ == 0;
  for (Site& s : sites) {
    // A view the robot no longer reaches (a door opened since stands there, or cuts the way)
    // says nothing of the site's other views: the site is evaluated again, as an unknown one.
    const bool unknown =
        !s.memo->evaluated || (s.memo->best.ig_confirmed > 0 && !std::isfinite(FirstStepValue(s)));
    if (unknown && !first_step && fresh_new >= engine_.params().lookahead_beam) continue;
    // "Move nothing" changes with every view: evaluated every step.
    if (unknown || s.config.moved.empty()) {
      Evaluate(s, false, plan);
      ++evaluated;
      fresh_new += unknown ? 1 : 0;
    }
  }
  memo_evaluated_ += evaluated;
  // Search with the bounds; re-evaluate the stale sites of the best sequence (their bound may
  // be far above what they show now) until it consists of sites confirmed in this step.
  Sequence best;
  for (size_t round = 0; round <= sites.size(); ++round) {
    for (Site& s : sites) s.first_value = FirstStepValue(s);
    best = SearchPocketsLast(sites);
    bool stale = false;
    for (int i : best.sites) {
      Site& s = sites[size_t(i)];
      if (s.fresh || !s.memo->evaluated) continue;
      Evaluate(s, true, plan);
      ++evaluated;
      stale = true;
    }
    if (!stale) break;
  }
  int confirmed = 0;
  for (const Site& s : sites) confirmed += s.fresh ? 1 : 0;
  plan->events.push_back("lookahead: " + std::to_string(evaluated) + " of " +
                         std::to_string(sites.size()) + " sites evaluated this step, " +
                         std::to_string(confirmed) + " confirmed by Alg. 4");
  if (!best.sites.empty()) plan->events.push_back(Describe(best, sites));
  const PlannerParams& p = engine_.params();
  const bool horizon = p.lookahead_stop == "horizon";
  if (best.sites.empty() || (p.stop_on_negative_utility && horizon && best.value < 0.0)) {
    if (std::optional<Candidate> look = LastResort(sites, plan)) {
      plan->events.push_back("lookahead: no sequence pays; the last resort is a plain view of " +
                             std::to_string(look->ig_confirmed) + " texels, U " +
                             std::to_string(look->utility));
      must_step_ = !p.stop_on_negative_utility;
      return {*look};
    }
  }
  if (best.sites.empty()) {
    // Nothing gains anything. Said here: without utility maps (no GL) Finish cannot tell
    // this from a world without a reachable cell.
    for (const Site& s : sites) {
      const ConfigMaps& m = engine_.Maps(s.config);
      if (m.ok && !m.reachable.empty()) stop_reason_ = "nothing unobserved reachable";
    }
    return {};
  }
  if (p.stop_on_negative_utility && horizon && best.value < 0.0) {
    stop_reason_ = "predicted utility of every sequence below zero";
    return {};
  }
  // The horizon rule decided: the first step is taken even when its own U is negative.
  must_step_ = horizon || !p.stop_on_negative_utility;
  Site& first = sites[size_t(best.sites.front())];
  RefineFirstStep(first, false, plan);
  return {AsStep(first)};
}

}  // namespace

std::unique_ptr<Planner> MakeLookahead(const std::string& name, const World& world,
                                       gpu::GlContext* gl, const PlannerParams& params) {
  PlannerParams p = params;
  if (p.lookahead_route == "approach") p.include_handle_detour = true;
  return std::make_unique<Lookahead>(name, world, gl, p);
}

}  // namespace articover::planner::detail
