// The planner with the GLES IG backend (llvmpipe in CI): must FAIL without a context.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "articover/gpu/context.h"
#include "articover/gpu/info_gain.h"
#include "articover/planner/approach.h"
#include "articover/planner/planner.h"
#include "articover/sim/loader.h"
#include "articover/sim/physics.h"
#include "planner_worlds.h"

namespace articover::planner {
namespace {

// 30-degree orientation steps, 6 cells, one camera height: the planner tests' small worlds.
PlannerParams CoarseGlesParams() {
  PlannerParams p;
  p.yaw_step_deg = 30.0;
  p.pitch_step_deg = 30.0;
  p.top_cells = 6;
  p.height_samples = 1;
  p.ig_backend = "gles";
  return p;
}

TEST(PlannerGl, OpensTheDoorWithGlesInfoGain) {
  auto ctx = gpu::GlContext::Create();  // throws (test fails) without a context
  World w = testing::PlannerWorld();
  const int door = testing::AddCupboard(w, +1.0, "cupboard", 40.0);
  PlannerParams p;
  p.yaw_step_deg = 45.0;
  p.pitch_step_deg = 30.0;
  p.exhaustive_stride_cells = 2;
  p.top_cells = 6;
  p.height_samples = 1;
  p.ig_backend = "gles";
  p.ig_width_px = 160;
  p.ig_height_px = 120;
  auto planner = MakePlanner("greedy-panorama", w, ctx.get(), p);
  const StepPlan s = planner->Plan(WorldState::Initial(w), CoverageState::Empty(w));
  ASSERT_FALSE(s.stop) << s.stop_reason;
  EXPECT_EQ(s.chosen.objects, std::vector<int>{door});
  EXPECT_GT(s.chosen.ig_confirmed, 0);
  EXPECT_EQ(s.ompl_status, "Exact solution");
  // With a context the candidates come from Alg. 6 utility maps (utility.h), one per config.
  int maps = 0;
  for (const std::string& e : s.events) maps += e.rfind("utility map ", 0) == 0;
  EXPECT_EQ(maps, 2) << "none + cupboard";
  EXPECT_GT(s.chosen.ig_estimated, 0.0);
  for (const std::string& e : s.events) std::printf("event: %s\n", e.c_str());
}

// The paper's toy scene: Alg. 6 utility maps alone (no fallback) pick the sliding door.
TEST(PlannerGl, CupboardWorldOpensTheSlidingDoorFromTheUtilityMap) {
  auto ctx = gpu::GlContext::Create();
  const World w = LoadWorld(std::string(ARTICOVER_SOURCE_DIR) + "/worlds/cupboard/cupboard.yaml");
  PlannerParams p;
  p.top_cells = 5;
  auto planner = MakePlanner("greedy-panorama", w, ctx.get(), p);
  const StepPlan s = planner->Plan(WorldState::Initial(w), CoverageState::Empty(w));
  ASSERT_FALSE(s.stop) << s.stop_reason;
  ASSERT_EQ(s.chosen.objects, std::vector<int>{w.FindObject("sliding_door")});
  EXPECT_GT(s.chosen.ig_confirmed, 0);
  EXPECT_GT(s.chosen.utility, 0.0);
  for (const std::string& e : s.events) EXPECT_EQ(e.find("falling back"), std::string::npos) << e;
  EXPECT_GE(s.path_length_m, 0.0);
  EXPECT_GT(s.grid_path_length_m, 0.0);
}

std::string Decision(const World& w, const StepPlan& s) {
  if (s.stop) return "stop";
  std::string d = s.chosen.mode;
  for (int j : s.chosen.objects) d += " " + w.objects[size_t(j)].name;
  return d;
}

// With a horizon of one step and views priced from the base, lookahead is the greedy rule: on
// the cupboard world and on three cupboards along a wall, the last too expensive to open, both
// planners plan each step from the state greedy-panorama's steps led to (executed exactly, each
// view observed by the GLES Alg. 4 at the planner's resolution), and lookahead makes greedy's
// decision with a view that shows no less, or, where greedy stops for a negative utility, stops
// too or takes a view of higher utility than greedy's best (its plain view also searches cells
// where its map shows little: on the cupboard it finds what greedy's candidates miss).
TEST(PlannerGl, LookaheadWithHorizonOneMakesGreedyPanoramasDecisions) {
  auto ctx = gpu::GlContext::Create();
  World wall = testing::PlannerWorld();
  wall.robot.initial_pose = Pose2{0.3, -1.6, 0.0};
  testing::AddCupboard(wall, +1.0, "a", 20.0, true, -1.0, -1.0);
  testing::AddCupboard(wall, +1.0, "b", 20.0, true, 0.0, 1.0);
  testing::AddCupboard(wall, +1.0, "c", 20.0, true, 1.4, 1.0);
  wall.objects[0].cost.fixed = 0.3;
  wall.objects[1].cost.fixed = 0.1;
  wall.objects[2].cost.fixed = 100.0;
  const World cupboard =
      LoadWorld(std::string(ARTICOVER_SOURCE_DIR) + "/worlds/cupboard/cupboard.yaml");
  for (const World* w : std::vector<const World*>{&cupboard, &wall}) {
    SCOPED_TRACE(w->name);
    PlannerParams p = CoarseGlesParams();
    auto greedy = MakePlanner("greedy-panorama", *w, ctx.get(), p);
    p.lookahead_route = "base";
    p.lookahead_horizon = 1;
    auto lookahead = MakePlanner("lookahead", *w, ctx.get(), p);
    gpu::InfoGainParams ig;
    ig.width_px = p.ig_width_px;
    ig.height_px = p.ig_height_px;
    gpu::InfoGain observe(*ctx, *w, ig);
    WorldState state = WorldState::Initial(*w);
    int steps = 0;
    bool looks_on = false;  // lookahead takes a view where greedy stops
    for (; steps < 6; ++steps) {
      const StepPlan g = greedy->Plan(state, observe.Coverage());
      const StepPlan l = lookahead->Plan(state, observe.Coverage());
      SCOPED_TRACE("step " + std::to_string(steps) + ": greedy " + Decision(*w, g) + ", U " +
                   std::to_string(g.chosen.utility) + "; lookahead " + Decision(*w, l) + ", U " +
                   std::to_string(l.chosen.utility));
      if (g.stop) {
        EXPECT_EQ(g.stop_reason, "utility below zero");
        looks_on = !l.stop;
        if (looks_on) {
          EXPECT_GT(l.chosen.utility, g.chosen.utility);
        }
        break;
      }
      EXPECT_EQ(Decision(*w, l), Decision(*w, g));
      // Its view is confirmed from as many cells of the configuration's map as greedy's.
      EXPECT_GE(l.chosen.ig_confirmed, g.chosen.ig_confirmed);
      state.articulation = g.chosen.articulation;
      state.base = g.chosen.base;
      state.camera_height_m = g.chosen.camera_height_m;
      state.camera_pan_rad = g.chosen.camera_yaw_rad - g.chosen.base.yaw;
      state.camera_tilt_rad = g.chosen.camera_pitch_rad;
      observe.SetState(state);
      observe.Commit(CameraPose(state));
    }
    EXPECT_GE(steps, 1) << "greedy opens something";
    EXPECT_LT(steps, 6) << "greedy stops";
    // Only on the cupboard is something left that a plain view shows (without the search of
    // the cells lookahead stops as greedy does).
    EXPECT_EQ(looks_on, w == &cupboard);
  }
}

// Beyond the paper: pairs. Two cupboards side by side, both visible from one viewpoint, doors
// sliding apart: opening both in one step saves a drive and wins (mode "pair"). Doors sliding
// towards each other (into the gap between the cupboards, 0.8 m wide, so that either alone
// opens freely) collide: the pair is skipped (an event) and one door is opened.
TEST(PlannerGl, OpensAPairWhenBothAreSeenFromOneViewAndTheirMotionsDoNotCollide) {
  auto ctx = gpu::GlContext::Create();
  for (const bool apart : {true, false}) {
    SCOPED_TRACE(apart ? "doors slide apart" : "doors slide towards each other");
    World w = testing::PlannerWorld();
    w.robot.initial_pose = Pose2{-0.6, 0.0, 0.0};
    const double y = apart ? 0.31 : 0.7;
    const int a = testing::AddCupboard(w, +1.0, "left", 40.0, true, -y, apart ? -1.0 : 1.0);
    const int b = testing::AddCupboard(w, +1.0, "right", 40.0, true, y, apart ? 1.0 : -1.0);
    PlannerParams p = CoarseGlesParams();
    for (const bool pairs : {false, true}) {
      SCOPED_TRACE(pairs ? "pairs" : "singles only");
      p.consider_pairs = pairs;
      auto planner = MakePlanner("greedy-panorama", w, ctx.get(), p);
      const StepPlan s = planner->Plan(WorldState::Initial(w), CoverageState::Empty(w));
      ASSERT_FALSE(s.stop) << s.stop_reason;
      int pair_maps = 0, skipped = 0;
      for (const std::string& e : s.events) {
        pair_maps += e.rfind("utility map left+right", 0) == 0;
        skipped += e == "pair left+right skipped: their motions collide" ||
                   e == "pair right+left skipped: their motions collide";
      }
      if (pairs && apart) {
        EXPECT_EQ(pair_maps, 1);
        EXPECT_EQ(s.chosen.mode, "pair");
        EXPECT_EQ(s.chosen.objects, (std::vector<int>{a, b}));
        EXPECT_NEAR(s.chosen.cost.articulation,
                    w.objects[a].cost(0.0, 1.0) + w.objects[b].cost(0.0, 1.0), 1e-12);
      } else {
        EXPECT_EQ(pair_maps, 0);
        EXPECT_EQ(skipped, pairs ? 1 : 0);
        EXPECT_EQ(s.chosen.mode, "single");
        EXPECT_EQ(s.chosen.objects.size(), 1u);
      }
    }
  }
}

// The step closes `closer` (open at p = 1) and opens `opener` (closed) in one step, closing
// first, and pays both articulations.
void ExpectClosesThenOpens(const StepPlan& step, const World& w, int closer, int opener) {
  EXPECT_EQ(step.chosen.mode, "single+close");
  EXPECT_EQ(step.chosen.objects, (std::vector<int>{closer, opener}));
  EXPECT_DOUBLE_EQ(step.chosen.articulation[size_t(closer)], 0.0);
  EXPECT_DOUBLE_EQ(step.chosen.articulation[size_t(opener)], 1.0);
  EXPECT_GT(step.chosen.ig_confirmed, 0);
  EXPECT_NEAR(step.chosen.cost.articulation,
              w.objects[size_t(closer)].cost(1.0, 0.0) + w.objects[size_t(opener)].cost(0.0, 1.0),
              1e-12);
}

// Beyond the paper: an open object that walls the robot in. A panel slides into the only gap
// of a wall between the robot and a closed cupboard; with the panel in the gap nothing can be
// seen or reached, so the planner closes the panel and opens the cupboard in one step
// ("single+close", the closing object first).
TEST(PlannerGl, ClosesAnOpenObjectThatBlocksTheWay) {
  auto ctx = gpu::GlContext::Create();
  World w = testing::PlannerWorld();
  w.robot.initial_pose = Pose2{-1.0, 0.0, 0.0};
  const int cupboard = testing::AddCupboard(w, +1.0, "cupboard", 40.0);
  // Wall at x in [0.55, 0.6] with a gap at |y| < 0.5; the panel (p = 1) fills the gap.
  testing::AddObstacle(w, testing::Box(Vec3(0.55, -2.0, 0.0), Vec3(0.6, -0.5, 1.8)), 0);
  testing::AddObstacle(w, testing::Box(Vec3(0.55, 0.5, 0.0), Vec3(0.6, 2.0, 1.8)), 0);
  const int link = testing::AddSlider(w, "panel", -Vec3::UnitY(), 1.0);
  testing::AddObstacle(w, testing::Box(Vec3(0.55, 0.5, 0.0), Vec3(0.6, 1.5, 1.8)), link);
  const int panel = int(w.objects.size()) - 1;
  WorldState s = WorldState::Initial(w);
  s.articulation[size_t(panel)] = 1.0;
  PlannerParams p;
  p.yaw_step_deg = 30.0;
  p.pitch_step_deg = 30.0;
  p.height_samples = 1;
  p.ig_backend = "gles";
  auto planner = MakePlanner("greedy-panorama", w, ctx.get(), p);
  const StepPlan step = planner->Plan(s, CoverageState::Empty(w));
  ASSERT_FALSE(step.stop) << step.stop_reason;
  int blocking = 0;
  for (const std::string& e : step.events) blocking += e.rfind("open panel blocks the way", 0) == 0;
  EXPECT_EQ(blocking, 1);
  ExpectClosesThenOpens(step, w, panel, cupboard);
}

// Beyond the paper: an open object in the swing of another. The left cupboard's door stands
// open in the gap between the two cupboards, where the right one's door slides when it opens;
// the left interior is seen already. Opening the right door as it is would stop at the left
// door (the simulation would block it and the confirmed view would never be taken): both
// planners close the left door first, in the same step ("single+close", the closing first),
// rather than open the right one as far as it goes.
TEST(PlannerGl, ClosesAnOpenObjectInTheWayOfAnOpening) {
  auto ctx = gpu::GlContext::Create();
  World w = testing::PlannerWorld();
  w.robot.initial_pose = Pose2{-0.6, 0.0, 0.0};
  const int left = testing::AddCupboard(w, +1.0, "left", 40.0, true, -0.7, 1.0);
  const int right = testing::AddCupboard(w, +1.0, "right", 40.0, true, 0.7, -1.0);
  WorldState s = WorldState::Initial(w);
  s.articulation[size_t(left)] = 1.0;
  CoverageState seen = CoverageState::Empty(w);
  for (size_t r = 0; r < w.rois.size(); ++r) {
    if (w.rois[r].name == "left_back")
      std::fill(seen.observed[r].begin(), seen.observed[r].end(), 1);
  }
  ASSERT_GT(seen.ObservedTexels(), 0);
  const PlannerParams p = CoarseGlesParams();
  for (const std::string name : {"greedy-panorama", "lookahead"}) {
    SCOPED_TRACE(name);
    auto planner = MakePlanner(name, w, ctx.get(), p);
    const StepPlan step = planner->Plan(s, seen);
    ASSERT_FALSE(step.stop) << step.stop_reason;
    // Also considered, and worth less: the right door opened only as far as it goes.
    int closed_first = 0, partial = 0;
    for (const std::string& e : step.events) {
      closed_first += e == "right (closing left): the opening would run into left, closed first";
      partial += e.rfind("right: its motion runs into left; opened to 0.", 0) == 0;
    }
    EXPECT_EQ(closed_first, 1);
    EXPECT_EQ(partial, 1);
    ExpectClosesThenOpens(step, w, left, right);
  }
}

// Beyond the paper: an open object in the way of an approach. The cupboard's door slides
// along -Y; every pose to slide it from, clear of its motion and within the approach's reach,
// lies on one of the two low boxes of an open sliding panel, on either side of the door's
// track (the door's motion does not touch them). Closing the panel only moves its boxes
// elsewhere: it neither "blocks the way" nor is it a sibling of the door. Opening the cupboard
// as it is would leave the robot at the raw handle pose, in the door's track. lookahead
// closes the panel first ("single+close", the closing first).
TEST(PlannerGl, LookaheadClosesAnOpenObjectInTheWayOfAnApproach) {
  auto ctx = gpu::GlContext::Create();
  World w = testing::PlannerWorld();
  w.reachable[0].region = AlignedBox2(Vec2(-3, -3), Vec2(3, 3));
  w.robot.initial_pose = Pose2{-1.0, 1.0, 0.0};
  const int cupboard = testing::AddCupboard(w, +1.0, "cupboard", 40.0, true, 0.0, -1.0);
  Joint fixed;
  fixed.name = "frame_joint";
  fixed.type = JointType::kFixed;
  fixed.parent_link = 0;
  fixed.child_link = int(w.links.size());
  w.joints.push_back(fixed);
  Link frame;
  frame.name = "frame";
  frame.parent_joint = int(w.joints.size()) - 1;
  w.links.push_back(frame);
  // Open (p = 1): x in [0.3, 0.9] and [1.05, 1.7], y in [-1.3, -0.35]; closed 1.8 m along -X.
  const int link = testing::AddSlider(w, "panel", Vec3::UnitX(), 1.8);
  w.joints.back().parent_link = fixed.child_link;
  testing::AddObstacle(w, testing::Box(Vec3(-1.5, -1.3, 0.0), Vec3(-0.9, -0.35, 0.2)), link);
  testing::AddObstacle(w, testing::Box(Vec3(-0.75, -1.3, 0.0), Vec3(-0.1, -0.35, 0.2)), link);
  const int panel = int(w.objects.size()) - 1;
  WorldState s = WorldState::Initial(w);
  s.articulation[size_t(panel)] = 1.0;
  auto planner = MakePlanner("lookahead", w, ctx.get(), CoarseGlesParams());
  const StepPlan step = planner->Plan(s, CoverageState::Empty(w));
  ASSERT_FALSE(step.stop) << step.stop_reason;
  int cut = 0, blocks = 0;
  for (const std::string& e : step.events) {
    cut += e == "cupboard: no approach clear of its motion while panel is open; closing it first";
    blocks += e.rfind("open panel blocks the way", 0) == 0;
  }
  EXPECT_EQ(cut, 1);
  EXPECT_EQ(blocks, 0);
  ExpectClosesThenOpens(step, w, panel, cupboard);
  // The route goes on from where the approach to the cupboard ends once the panel is closed,
  // not from the panel's pose (which lies beyond the cupboard).
  WorldState closed = s;
  closed.articulation[size_t(panel)] = 0.0;
  const std::optional<Pose2> pose = ManipulationPose(w, closed, cupboard);
  ASSERT_TRUE(pose);
  double nearest = 1e9;
  for (const Vec2& v : step.path_m)
    nearest = std::min(nearest, (v - Vec2(pose->x, pose->y)).norm());
  EXPECT_LT(nearest, kSnapRadiusM);
}

// lookahead's event naming the best sequence of a step.
std::string PredictedSequence(const StepPlan& step) {
  for (const std::string& e : step.events) {
    if (e.find(", predicted U ") != std::string::npos) return e;
  }
  return "";
}

// Two sliding doors that collide when both are open (as above), both closed: a sequence that
// opens one and then the other would plan the second opening in full, where the simulation
// stops it at the first door and its view is never taken. lookahead plans no such sequence.
TEST(PlannerGl, LookaheadPlansNoOpeningThatAnEarlierStepBlocks) {
  auto ctx = gpu::GlContext::Create();
  World w = testing::PlannerWorld();
  w.robot.initial_pose = Pose2{-0.6, 0.0, 0.0};
  testing::AddCupboard(w, +1.0, "left", 40.0, true, -0.7, 1.0);
  testing::AddCupboard(w, +1.0, "right", 40.0, true, 0.7, -1.0);
  PlannerParams p = CoarseGlesParams();
  p.lookahead_horizon = 2;
  auto planner = MakePlanner("lookahead", w, ctx.get(), p);
  const StepPlan step = planner->Plan(WorldState::Initial(w), CoverageState::Empty(w));
  ASSERT_FALSE(step.stop) << step.stop_reason;
  const std::string sequence = PredictedSequence(step);
  ASSERT_FALSE(sequence.empty());
  const bool both =
      sequence.find("left (") != std::string::npos && sequence.find("right (") != std::string::npos;
  EXPECT_FALSE(both) << sequence;
}

// Beyond the paper: a view the robot cannot leave. The kitchen's fridge door, opened, cuts
// off the cells in front of the fridge, where the views into it are; from there the door
// cannot be closed (every pose is in its swing). lookahead, which reaches views through the
// handle as the loop does, marks such a site a pocket and leaves it for last.
// Everything but the fridge and the sink (and, with `sink_seen`, the sink too) already seen; the
// robot at the fridge's handle.
StepPlan PlanAtTheFridge(const World& w, gpu::GlContext* ctx, bool sink_seen) {
  CoverageState seen = CoverageState::Empty(w);
  for (size_t r = 0; r < w.rois.size(); ++r) {
    const std::string& name = w.rois[r].name;
    if (name.rfind("fridge", 0) != 0 && (sink_seen || name.rfind("sink", 0) != 0)) {
      seen.observed[r] = w.rois[r].texel_mask;
    }
  }
  WorldState at_fridge = WorldState::Initial(w);
  const std::vector<Pose2> handle = ManipulationPoses(w, at_fridge, w.FindObject("fridge_door"));
  if (!handle.empty()) at_fridge.base = handle[0];
  auto planner = MakePlanner("lookahead", w, ctx, PlannerParams{});
  return planner->Plan(at_fridge, seen);
}

// The open fridge door walls the robot into a pocket from which it cannot close the door: the
// sink is seen first (no sequence goes through the pocket while another pays), the fridge when
// nothing else is left. Without the pocket rule the fridge, at the robot's feet, came first.
TEST(PlannerGl, LookaheadLeavesAPocketForLast) {
  auto ctx = gpu::GlContext::Create();
  const World w = LoadWorld(std::string(ARTICOVER_SOURCE_DIR) + "/worlds/kitchen/kitchen.yaml");
  const int fridge = w.FindObject("fridge_door");
  ASSERT_GE(fridge, 0);
  ASSERT_FALSE(ManipulationPoses(w, WorldState::Initial(w), fridge).empty());
  const StepPlan step = PlanAtTheFridge(w, ctx.get(), false);
  ASSERT_FALSE(step.stop) << step.stop_reason;
  bool fridge_pocket = false;
  const std::string pocket = "lookahead: the view of fridge_door leaves the robot in a pocket";
  for (const std::string& e : step.events) fridge_pocket |= e.rfind(pocket, 0) == 0;
  EXPECT_TRUE(fridge_pocket);
  const std::string sequence = PredictedSequence(step);
  ASSERT_FALSE(sequence.empty());
  EXPECT_EQ(sequence.find("fridge_door ("), std::string::npos) << sequence;
  EXPECT_NE(sequence.find(": sink_door_"), std::string::npos) << sequence;
  EXPECT_NE(step.chosen.objects, std::vector<int>{fridge}) << "the fridge is no first step";

  const StepPlan last = PlanAtTheFridge(w, ctx.get(), true);
  ASSERT_FALSE(last.stop) << last.stop_reason;
  EXPECT_EQ(PredictedSequence(last).rfind("lookahead: fridge_door (", 0), 0u)
      << PredictedSequence(last);
  EXPECT_EQ(last.chosen.objects, std::vector<int>{fridge});
}

}  // namespace
}  // namespace articover::planner
