// Planner strategies on tiny analytic worlds, CPU ray-cast IG (no GL needed).
#include <gtest/gtest.h>

#include <set>

#include "articover/core/error.h"
#include "articover/planner/plan_json.h"
#include "articover/planner/planner.h"
#include "planner_worlds.h"

namespace articover::planner {
namespace {

using testing::AddCupboard;
using testing::PlannerWorld;

PlannerParams FastParams() {
  PlannerParams p;
  p.yaw_step_deg = 45.0;
  p.pitch_step_deg = 30.0;
  p.exhaustive_stride_cells = 2;
  p.top_cells = 6;
  p.height_samples = 1;
  p.ig_backend = "cpu-raycast";
  p.random_samples = 300;
  return p;
}

StepPlan PlanOnce(const World& w, const std::string& name, const PlannerParams& p) {
  auto planner = MakePlanner(name, w, nullptr, p);
  return planner->Plan(WorldState::Initial(w), CoverageState::Empty(w));
}

nlohmann::json WithoutTimings(const StepPlan& s, const World& w) {
  nlohmann::json j = ToJson(s, w);
  j.erase("timings_ms");
  return j;
}

TEST(Planner, OpensTheDoorWhenTheRoiIsOnlyVisibleBehindIt) {
  World w = PlannerWorld();
  const int door = AddCupboard(w, +1.0, "cupboard");
  for (const std::string name : {"greedy-panorama", "greedy-exhaustive"}) {
    SCOPED_TRACE(name);
    const StepPlan s = PlanOnce(w, name, FastParams());
    ASSERT_FALSE(s.stop) << s.stop_reason;
    ASSERT_EQ(s.chosen.objects, std::vector<int>{door});
    EXPECT_EQ(s.chosen.mode, "single");
    EXPECT_DOUBLE_EQ(s.chosen.articulation[door], 1.0);
    EXPECT_GT(s.chosen.ig_confirmed, 0);
    EXPECT_GT(s.chosen.cost.articulation, 0.0);
    EXPECT_NEAR(s.chosen.cost.articulation, w.objects[door].cost(0.0, 1.0), 1e-12);
    EXPECT_GT(s.chosen.utility, 0.0);
    EXPECT_EQ(s.ompl_status, "Exact solution");
    EXPECT_GE(s.path_m.size(), 2u);
    EXPECT_NEAR(s.path_m.back().x(), s.chosen.base.x, 1e-9);
  }
  // Static cannot see anything: it stops.
  const StepPlan st = PlanOnce(w, "static", FastParams());
  EXPECT_TRUE(st.stop);
  EXPECT_EQ(st.stop_reason, "nothing unobserved reachable");
}

TEST(Planner, RoiInPlainViewPaysNoArticulationCost) {
  World w = PlannerWorld();
  AddCupboard(w, +1.0, "open_shelf", 20.0, /*with_door=*/false);
  // An unrelated sliding door far away (articulating it gains nothing).
  const int link = testing::AddSlider(w, "far_door", Vec3::UnitY(), 0.5);
  testing::AddObstacle(w, testing::Box(Vec3(-1.6, -1.8, 0.0), Vec3(-1.5, -1.3, 1.0)), link);
  for (const std::string name : {"greedy-panorama", "static", "greedy-exhaustive"}) {
    SCOPED_TRACE(name);
    const StepPlan s = PlanOnce(w, name, FastParams());
    ASSERT_FALSE(s.stop) << s.stop_reason;
    EXPECT_TRUE(s.chosen.objects.empty());
    EXPECT_EQ(s.chosen.cost.articulation, 0.0);
    EXPECT_GT(s.chosen.ig_confirmed, 0);
  }
}

TEST(Planner, StopsWhenOpeningCostsMoreThanItGains) {
  World w = PlannerWorld();
  const int door = AddCupboard(w, +1.0, "cupboard");
  w.objects[door].cost.fixed = 100.0;
  const StepPlan s = PlanOnce(w, "greedy-panorama", FastParams());
  EXPECT_TRUE(s.stop);
  EXPECT_EQ(s.stop_reason, "utility below zero");
  EXPECT_LT(s.chosen.utility, 0.0);
  EXPECT_EQ(s.ompl_attempts, 0);
}

TEST(Planner, OfTwoEqualCandidatesTheCheaperPathWins) {
  World w = PlannerWorld();
  const int near = AddCupboard(w, +1.0, "near");
  const int far = AddCupboard(w, -1.0, "far");
  ASSERT_NE(near, far);
  // Short sensing range: each ROI is seen only from its own side of the room, so the two
  // configurations gain the same but the far one needs a longer drive.
  w.robot.camera.far_m = 1.6;
  const StepPlan s = PlanOnce(w, "greedy-panorama", FastParams());
  ASSERT_FALSE(s.stop) << s.stop_reason;
  ASSERT_EQ(s.chosen.objects, std::vector<int>{near}) << ToJson(s, w).dump(1);
  // The mirrored alternative exists and has (about) the same gain but a longer path.
  bool saw_far = false;
  for (const Candidate& c : s.alternatives) {
    if (c.objects == std::vector<int>{far}) {
      saw_far = true;
      EXPECT_GT(c.cost.travel, s.chosen.cost.travel);
    }
  }
  EXPECT_TRUE(saw_far);
}

TEST(Planner, SameSeedGivesIdenticalSteps) {
  World w = PlannerWorld();
  AddCupboard(w, +1.0, "near");
  AddCupboard(w, -1.0, "far");
  for (const std::string name : {"greedy-panorama", "random", "open-all-first", "lookahead"}) {
    SCOPED_TRACE(name);
    PlannerParams p = FastParams();
    p.seed = 7;
    const nlohmann::json a = WithoutTimings(PlanOnce(w, name, p), w);
    const nlohmann::json b = WithoutTimings(PlanOnce(w, name, p), w);
    EXPECT_EQ(a.dump(), b.dump());
  }
}

// Three cupboards along the wall x = 1..1.4 at y = -1, 0, +1, the robot in the corner at
// y = -1.6: whatever view a step ends at, the next closed cupboard along the wall is the nearest.
// Opening any of them costs far more than it shows.
World ThreeExpensiveCupboards() {
  World w = PlannerWorld();
  w.robot.initial_pose = Pose2{0.3, -1.6, 0.0};
  AddCupboard(w, +1.0, "a", 20.0, true, -1.0, -1.0);
  AddCupboard(w, +1.0, "b", 20.0, true, 0.0, 1.0);
  AddCupboard(w, +1.0, "c", 20.0, true, 1.0, 1.0);
  for (ArticulatedObject& o : w.objects) o.cost.fixed = 100.0;
  return w;
}

// The planner's steps executed exactly (no physics): the next state has the chosen articulation
// and the base at the chosen viewpoint.
WorldState After(const WorldState& s, const StepPlan& plan) {
  WorldState next = s;
  next.articulation = plan.chosen.articulation;
  next.base = plan.chosen.base;
  return next;
}

TEST(Planner, OpenAllFirstOpensTheNearestObjectFirstWhateverItCosts) {
  const World w = ThreeExpensiveCupboards();
  // The paper's greedy rule would not open any of them.
  const StepPlan greedy = PlanOnce(w, "greedy-panorama", FastParams());
  EXPECT_TRUE(greedy.stop);
  EXPECT_EQ(greedy.stop_reason, "utility below zero");

  auto planner = MakePlanner("open-all-first", w, nullptr, FastParams());
  WorldState state = WorldState::Initial(w);
  const CoverageState none = CoverageState::Empty(w);
  std::vector<int> order;
  for (int step = 0; step < 3; ++step) {
    SCOPED_TRACE("step " + std::to_string(step));
    const StepPlan s = planner->Plan(state, none);
    ASSERT_FALSE(s.stop) << s.stop_reason;
    ASSERT_EQ(s.chosen.objects.size(), 1u);
    EXPECT_EQ(s.chosen.mode, "open-nearest");
    EXPECT_LT(s.chosen.utility, 0.0) << "the cost must not stop it";
    EXPECT_NEAR(s.chosen.cost.articulation, w.objects[s.chosen.objects[0]].cost(0.0, 1.0), 1e-12);
    EXPECT_GT(s.chosen.ig_confirmed, 0);
    EXPECT_FALSE(s.counts_for_no_progress) << "an opening step is not a step without progress";
    order.push_back(s.chosen.objects[0]);
    state = After(state, s);
  }
  EXPECT_EQ(order, (std::vector<int>{0, 1, 2})) << "nearest first along the wall";
  // Everything open: views only (or a stop when there is nothing left to gain).
  const StepPlan view = planner->Plan(state, none);
  EXPECT_TRUE(view.chosen.objects.empty()) << ToJson(view, w).dump(1);
  EXPECT_TRUE(view.counts_for_no_progress);
}

TEST(Planner, OpenAllFirstReplayedStepsAreNotOpenedAgain) {
  const World w = ThreeExpensiveCupboards();
  auto first = MakePlanner("open-all-first", w, nullptr, FastParams());
  const WorldState s0 = WorldState::Initial(w);
  const CoverageState none = CoverageState::Empty(w);
  const StepPlan p0 = first->Plan(s0, none);
  ASSERT_FALSE(p0.stop) << p0.stop_reason;
  // The object physics stopped before it moved at all: still at p = 0, but tried.
  WorldState s1 = After(s0, p0);
  s1.articulation[size_t(p0.chosen.objects[0])] = 0.0;
  const StepPlan p1 = first->Plan(s1, none);
  ASSERT_FALSE(p1.stop) << p1.stop_reason;
  EXPECT_NE(p1.chosen.objects, p0.chosen.objects) << "an object is tried once";
  // A resumed planner that replays the first step plans the same second step.
  auto resumed = MakePlanner("open-all-first", w, nullptr, FastParams());
  resumed->Replay(p0);
  resumed->SetStepIndex(1);
  EXPECT_EQ(WithoutTimings(resumed->Plan(s1, none), w).dump(), WithoutTimings(p1, w).dump());
}

// Three cupboards along the wall x = 1..1.4 at y = -1, 0, +1.4 (b's door slides towards c and
// would run into it at +1) and the robot far away in the opposite corner, with travel priced so
// that reaching the first one costs more than its view is worth beyond its opening cost, while
// each further one, about a metre along the wall, pays. The
// opening cost is set from the greedy planner's own pricing of the first step.
World FarCupboards(double* first_u) {
  World w = PlannerWorld();
  w.robot.initial_pose = Pose2{-1.7, -1.7, 0.0};
  w.robot.camera.far_m = 1.2;  // each ROI is seen only from in front of its cupboard
  w.costs.travel_cost_per_m = 1.0;
  AddCupboard(w, +1.0, "a", 20.0, true, -1.0, -1.0);
  AddCupboard(w, +1.0, "b", 20.0, true, 0.0, 1.0);
  AddCupboard(w, +1.0, "c", 20.0, true, 1.4, 1.0);
  for (ArticulatedObject& o : w.objects) o.cost = {0.0, 0.0};
  PlannerParams probe = FastParams();
  probe.stop_on_negative_utility = false;
  const StepPlan free = PlanOnce(w, "greedy-panorama", probe);
  EXPECT_FALSE(free.stop) << free.stop_reason;
  const Candidate& c = free.chosen;
  const double travel = c.cost.travel + c.cost.inflation;
  EXPECT_GT(travel, 2.0) << "the first view must be far: " << ToJson(free, w).dump(1);
  const double fixed = c.gain_utility - (travel + 1.0) / 2.0;
  for (ArticulatedObject& o : w.objects) o.cost = {fixed, 0.0};
  *first_u = c.gain_utility - travel - fixed;
  return w;
}

TEST(Planner, LookaheadOpensWhatPaysOffOnlyWithItsNeighbours) {
  double first_u = 0.0;
  const World w = FarCupboards(&first_u);
  ASSERT_LT(first_u, 0.0);
  const StepPlan greedy = PlanOnce(w, "greedy-panorama", FastParams());
  EXPECT_TRUE(greedy.stop);
  EXPECT_EQ(greedy.stop_reason, "utility below zero");
  // The costs are set from greedy's pricing (travel from the base): lookahead prices the same.
  PlannerParams base_route = FastParams();
  base_route.lookahead_route = "base";
  // With a horizon of one step the lookahead is the greedy rule and stops too.
  PlannerParams one = base_route;
  one.lookahead_horizon = 1;
  const StepPlan myopic = PlanOnce(w, "lookahead", one);
  EXPECT_TRUE(myopic.stop);
  EXPECT_EQ(myopic.stop_reason, "predicted utility of every sequence below zero");

  auto planner = MakePlanner("lookahead", w, nullptr, base_route);
  WorldState state = WorldState::Initial(w);
  CoverageState seen = CoverageState::Empty(w);
  std::set<int> opened;
  for (int step = 0; step < 3; ++step) {
    SCOPED_TRACE("step " + std::to_string(step));
    const StepPlan s = planner->Plan(state, seen);
    ASSERT_FALSE(s.stop) << s.stop_reason << "\n" << ToJson(s, w).dump(1);
    // One cupboard opened a step; another may be closed on the way (at the third step, the
    // open b lengthens the way to c: closing it pays).
    const WorldState next = After(state, s);
    std::vector<int> opening;
    for (int j : s.chosen.objects) {
      if (next.articulation[size_t(j)] > state.articulation[size_t(j)]) opening.push_back(j);
    }
    ASSERT_EQ(opening.size(), 1u) << ToJson(s, w).dump(1);
    EXPECT_GT(s.chosen.ig_confirmed, 0);
    // No sequence opens an object twice ("c -> c (closing b)" would count c's view twice).
    for (const std::string& e : s.events) {
      if (e.find(", predicted U ") == std::string::npos) continue;
      std::set<std::string> first_words;
      size_t at = e.find(": ") + 2;
      int sites = 0;
      for (;;) {
        first_words.insert(e.substr(at, e.find(' ', at) - at));
        ++sites;
        const size_t arrow = e.find(" -> ", at);
        if (arrow == std::string::npos) break;
        at = arrow + 4;
      }
      EXPECT_EQ(int(first_words.size()), sites) << e;
    }
    if (step == 0) {
      EXPECT_LT(s.chosen.utility, 0.0) << "the first step alone does not pay";
      bool sequence = false;
      for (const std::string& e : s.events) sequence |= e.find(" -> ") != std::string::npos;
      EXPECT_TRUE(sequence) << ToJson(s, w).dump(1);
    }
    opened.insert(opening[0]);
    state = next;
    // The view saw the opened cupboard's back wall (cupboard i holds ROI i).
    seen.observed[size_t(opening[0])] = w.rois[size_t(opening[0])].texel_mask;
  }
  EXPECT_EQ(opened.size(), 3u) << "every cupboard opened, each once";
  // Everything seen: nothing is left to gain.
  EXPECT_TRUE(planner->Plan(state, seen).stop);
}

// An open panel walls off the half of the room with two cupboards: closing it shows nothing
// by itself and costs more than either cupboard's view is worth beyond its own opening, so
// greedy stops; together the two pay for it. The cupboards differ in their distance from the
// robot so that no tie decides the order.
World PanelInFrontOfTwoCupboards(int* panel) {
  World w = PlannerWorld();
  w.robot.initial_pose = Pose2{-0.4, -0.3, 0.0};
  AddCupboard(w, +1.0, "a", 20.0, true, -0.6, -1.0);
  AddCupboard(w, +1.0, "b", 20.0, true, 0.6, 1.0);
  // The panel: x in [0.55, 0.6], full height; closed it lies beyond the room's -Y wall.
  const int link = testing::AddSlider(w, "panel", Vec3::UnitY(), 4.5);
  testing::AddObstacle(w, testing::Box(Vec3(0.55, -6.6, 0.0), Vec3(0.6, -2.1, 2.0)), link);
  *panel = int(w.objects.size()) - 1;
  for (ArticulatedObject& o : w.objects) o.cost = {1.5, 0.0};
  w.objects[size_t(*panel)].cost = {3.0, 0.0};
  return w;
}

TEST(Planner, LookaheadClosesWhatBlocksTwoCupboardsThatPayOnlyTogether) {
  int panel = -1;
  const World w = PanelInFrontOfTwoCupboards(&panel);
  WorldState start = WorldState::Initial(w);
  start.articulation[size_t(panel)] = 1.0;  // in place: the cupboards are walled off
  const CoverageState none = CoverageState::Empty(w);
  {
    auto greedy = MakePlanner("greedy-panorama", w, nullptr, FastParams());
    const StepPlan g = greedy->Plan(start, none);
    EXPECT_TRUE(g.stop) << ToJson(g, w).dump(1);
    EXPECT_EQ(g.stop_reason, "utility below zero");
  }
  // Travel priced from the base, as greedy's (the "near" cupboard is near the robot, not near
  // the panel's handle).
  PlannerParams base_route = FastParams();
  base_route.lookahead_route = "base";
  auto planner = MakePlanner("lookahead", w, nullptr, base_route);
  WorldState state = start;
  CoverageState seen = none;
  std::vector<std::vector<int>> moved;
  std::vector<std::string> modes;
  for (int step = 0; step < 4; ++step) {
    const StepPlan s = planner->Plan(state, seen);
    if (s.stop) {
      EXPECT_EQ(s.stop_reason, "nothing unobserved reachable") << ToJson(s, w).dump(1);
      break;
    }
    moved.push_back(s.chosen.objects);
    modes.push_back(s.chosen.mode);
    if (step == 0) {
      EXPECT_LT(s.chosen.utility, 0.0) << "the first step alone does not pay";
    }
    EXPECT_GT(s.chosen.ig_confirmed, 0);
    state = After(state, s);
    for (int j : s.chosen.objects) {  // cupboard j holds ROI j; the panel holds none
      if (j != panel) seen.observed[size_t(j)] = w.rois[size_t(j)].texel_mask;
    }
  }
  // Close the panel and open the near cupboard in one step, then open the far one, then stop.
  const std::vector<std::vector<int>> expected = {{panel, 0}, {1}};
  EXPECT_EQ(moved, expected);
  EXPECT_EQ(modes, (std::vector<std::string>{"single+close", "single"}));
}

// Each planner's decisions, its steps executed exactly and each opened cupboard's ROI seen:
// the objects and mode of every step, then "stop".
std::vector<std::string> Decisions(const World& w, const std::string& name,
                                   const PlannerParams& p) {
  auto planner = MakePlanner(name, w, nullptr, p);
  WorldState state = WorldState::Initial(w);
  CoverageState seen = CoverageState::Empty(w);
  std::vector<std::string> out;
  for (int step = 0; step < 6; ++step) {
    const StepPlan s = planner->Plan(state, seen);
    if (s.stop) {
      out.push_back("stop");
      break;
    }
    std::string d = s.chosen.mode;
    for (int j : s.chosen.objects) d += " " + w.objects[size_t(j)].name;
    out.push_back(d);
    state = After(state, s);
    for (int j : s.chosen.objects) seen.observed[size_t(j)] = w.rois[size_t(j)].texel_mask;
  }
  return out;
}

// Three cupboards along a wall, the last one too expensive to open: greedy opens two and stops.
// With a horizon of one step, lookahead (priced from the base, as greedy) is the greedy rule
// over the same configurations and makes the same decisions, the stop included.
TEST(Planner, LookaheadWithHorizonOneMakesGreedyPanoramasDecisions) {
  World w = PlannerWorld();
  w.robot.initial_pose = Pose2{0.3, -1.6, 0.0};
  AddCupboard(w, +1.0, "a", 20.0, true, -1.0, -1.0);
  AddCupboard(w, +1.0, "b", 20.0, true, 0.0, 1.0);
  AddCupboard(w, +1.0, "c", 20.0, true, 1.4, 1.0);
  w.objects[0].cost.fixed = 0.3;
  w.objects[1].cost.fixed = 0.1;
  w.objects[2].cost.fixed = 100.0;
  const std::vector<std::string> greedy = Decisions(w, "greedy-panorama", FastParams());
  ASSERT_EQ(greedy.size(), 3u) << ::testing::PrintToString(greedy);
  EXPECT_EQ(greedy.back(), "stop");
  PlannerParams one = FastParams();
  one.lookahead_route = "base";
  one.lookahead_horizon = 1;
  EXPECT_EQ(Decisions(w, "lookahead", one), greedy);
}

// A cupboard with a big ROI behind a door too expensive to open, and an open shelf whose ROI is
// less than the 0.5 % of the ROI texels that a plain view must show to start a sequence. No
// sequence pays; the plain view of the shelf does by itself, and greedy takes it. So does
// lookahead, as its last step, instead of stopping with the shelf unseen.
TEST(Planner, LookaheadTakesASmallPlainViewWhenNoSequencePays) {
  World w = PlannerWorld();
  AddCupboard(w, +1.0, "big", 100.0, true);
  AddCupboard(w, -1.0, "shelf", 5.0, false);
  w.objects[0].cost.fixed = 1e6;
  ASSERT_LT(double(w.rois[1].texel_count), 0.005 * double(w.TotalRoiTexels()));
  for (const std::string name : {"greedy-panorama", "lookahead"}) {
    SCOPED_TRACE(name);
    auto planner = MakePlanner(name, w, nullptr, FastParams());
    const WorldState state = WorldState::Initial(w);
    CoverageState seen = CoverageState::Empty(w);
    const StepPlan s = planner->Plan(state, seen);
    ASSERT_FALSE(s.stop) << s.stop_reason;
    EXPECT_TRUE(s.chosen.objects.empty());
    EXPECT_GT(s.chosen.ig_confirmed, 0);
    EXPECT_LE(s.chosen.ig_confirmed, w.rois[1].texel_count);
    EXPECT_GT(s.chosen.utility, 0.0);
    seen.observed[1] = w.rois[1].texel_mask;
    const StepPlan t = planner->Plan(After(state, s), seen);
    EXPECT_TRUE(t.stop) << ToJson(t, w).dump(1);
  }
}

// An open shelf whose top (an ROI facing up) lies between the middle and the top camera
// height: from the middle height it is out of sight, from the top one it is seen. The search
// of the cells for "move nothing" ranks them at the top height, where the insides of what is
// open (shelves, drawers: surfaces facing up) are seen best; ranked at the middle height, it
// would find no view, and lookahead would stop with the shelf unseen.
TEST(Planner, LookaheadRanksPlainViewsAtTheTopCameraHeight) {
  World w = PlannerWorld();
  w.reachable[0].z_min = 0.6;
  w.reachable[0].z_max = 1.4;
  testing::AddObstacle(w, testing::Box(Vec3(1.0, -0.3, 1.05), Vec3(1.4, 0.3, 1.09)), 0);
  testing::AddRoi(w,
                  testing::Quad(Vec3(1.0, -0.3, 1.1), Vec3(1.4, -0.3, 1.1), Vec3(1.4, 0.3, 1.1),
                                Vec3(1.0, 0.3, 1.1)),
                  20.0, "shelf_top", 0);
  PlannerParams p = FastParams();
  p.height_samples = 3;
  const StepPlan s = PlanOnce(w, "lookahead", p);
  ASSERT_FALSE(s.stop) << s.stop_reason << "\n" << ToJson(s, w).dump(1);
  EXPECT_TRUE(s.chosen.objects.empty());
  EXPECT_GT(s.chosen.ig_confirmed, 0);
  EXPECT_DOUBLE_EQ(s.chosen.camera_height_m, 1.4);
}

TEST(Planner, LookaheadParametersAreValidated) {
  PlannerParams p = FastParams();
  p.lookahead_horizon = 0;
  EXPECT_THROW(p.Validate(), InputError);
  p = FastParams();
  p.lookahead_beam = 0;
  EXPECT_THROW(p.Validate(), InputError);
  p = FastParams();
  p.lookahead_stop = "never";
  EXPECT_THROW(p.Validate(), InputError);
}

TEST(Planner, WithoutTheUtilityRuleTheBestGainingCandidateIsTaken) {
  World w = PlannerWorld();
  const int door = AddCupboard(w, +1.0, "cupboard");
  w.objects[door].cost.fixed = 100.0;
  PlannerParams p = FastParams();
  p.stop_on_negative_utility = false;
  for (const std::string name : {"greedy-panorama", "random"}) {
    SCOPED_TRACE(name);
    const StepPlan s = PlanOnce(w, name, p);
    ASSERT_FALSE(s.stop) << s.stop_reason;
    EXPECT_EQ(s.chosen.objects, std::vector<int>{door});
    EXPECT_LT(s.chosen.utility, 0.0);
    EXPECT_GT(s.chosen.ig_confirmed, 0);
    bool said = false;
    for (const std::string& e : s.events) said |= e.find("stop rule is not 'utility'") != e.npos;
    EXPECT_TRUE(said);
  }
  // Still a stop when nothing unobserved is reachable at all (the static planner cannot open).
  const StepPlan st = PlanOnce(w, "static", p);
  EXPECT_TRUE(st.stop);
  EXPECT_EQ(st.stop_reason, "nothing unobserved reachable");
}

TEST(Planner, RandomFindsAPositiveStep) {
  World w = PlannerWorld();
  AddCupboard(w, +1.0, "open_shelf", 20.0, false);
  const StepPlan s = PlanOnce(w, "random", FastParams());
  ASSERT_FALSE(s.stop) << s.stop_reason;
  EXPECT_EQ(s.chosen.mode, "static");
  EXPECT_GT(s.chosen.ig_confirmed, 0);
}

TEST(Planner, UnknownNameAndBadParamsAreInputErrors) {
  World w = PlannerWorld();
  AddCupboard(w, +1.0, "c");
  EXPECT_THROW(MakePlanner("nope", w, nullptr, FastParams()), InputError);
  PlannerParams p = FastParams();
  p.openings = {1.5};
  EXPECT_THROW(MakePlanner("static", w, nullptr, p), InputError);
  // External planners are child processes of a run (experiments::MakeRunPlanner), not made here.
  try {
    MakePlanner("exec:python3 p.py", w, nullptr, FastParams());
    ADD_FAILURE() << "an exec: name was made in process";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("is an external planner"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(StopsOnNegativeUtilityByDefault("python:m:C"));
}

}  // namespace
}  // namespace articover::planner
