// The planner with the GLES IG backend (llvmpipe in CI): must FAIL without a context.
#include <gtest/gtest.h>

#include <cstdio>

#include "articover/gpu/context.h"
#include "articover/planner/planner.h"
#include "articover/sim/loader.h"
#include "planner_worlds.h"

namespace articover::planner {
namespace {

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

}  // namespace
}  // namespace articover::planner
