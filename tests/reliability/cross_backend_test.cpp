// Cross-backend determinism on the cupboard world (docs/reliability.md): the GLES pipeline
// (raster occupancy, JFA distance transform, Bellman-Ford path solvers) and the CPU pipeline
// (CPU raster, exact EDT, Dial) give the SAME occupancy, nav2 costmap, edge weights and integer
// path costs -- the costs are integers (nav2 0..254, path costs in 1e-4 m), so "the same" means
// bit-identical -- in every articulation state of the sliding door; and the planner makes the
// same decision with its navigation on the GL context as on the CPU alone.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "articover/gpu/context.h"
#include "articover/gpu/navigation.h"
#include "articover/planner/planner.h"
#include "articover/sim/loader.h"

namespace articover {
namespace {

const std::string kCupboard = std::string(ARTICOVER_SOURCE_DIR) + "/worlds/cupboard/cupboard.yaml";

gpu::GlContext& Gl() {
  static auto gl = gpu::GlContext::Create();  // a GL test fails (never skips) without one
  return *gl;
}

TEST(CrossBackend, CostmapsAndPathCostsAreBitIdenticalOnTheCupboard) {
  const World world = LoadWorld(kCupboard);
  ASSERT_FALSE(world.objects.empty());
  gpu::NavigationParams cpu_p;
  cpu_p.distance_backend = "cpu";
  cpu_p.path_backend = "cpu-dial";
  gpu::Navigator cpu(nullptr, world, cpu_p);
  for (const double door : {0.0, 0.5, 1.0}) {
    WorldState s = WorldState::Initial(world);
    s.articulation[0] = door;
    const Eigen::Vector2d from(s.base.x, s.base.y);
    const gpu::NavigationMaps want = cpu.Compute(s, from, gpu::SourceMode::kSnap);
    EXPECT_EQ(want.distance_backend, "cpu-edt");
    for (const std::string path : {"gles-bf-flags", "gles-bf-xfb", "gles-bf-tiles"}) {
      SCOPED_TRACE("door " + std::to_string(door) + ", " + path);
      gpu::NavigationParams p;
      p.distance_backend = "gles";
      p.path_backend = path;
      gpu::Navigator gles(&Gl(), world, p);
      const gpu::NavigationMaps got = gles.Compute(s, from, gpu::SourceMode::kSnap);
      EXPECT_EQ(got.occupancy_backend, "gles-raster");
      EXPECT_EQ(got.distance_backend.rfind("gles", 0), 0u) << got.distance_backend;
      EXPECT_EQ(got.path_backend, path);
      EXPECT_EQ(got.occupancy.data, want.occupancy.data) << "occupancy";
      EXPECT_EQ(got.costmap.nav2.data, want.costmap.nav2.data) << "nav2 costmap";
      EXPECT_EQ(got.weights.cell_cost, want.weights.cell_cost) << "edge weights";
      EXPECT_EQ(got.source_cell, want.source_cell);
      EXPECT_EQ(got.paths.dist.data, want.paths.dist.data) << "path costs";
    }
  }
}

// The planner decides the same step whether its navigation runs on the GL context (GLES raster
// occupancy, "auto" distance / path backends) or on the CPU alone (no context: CPU raster,
// exact EDT, Dial). The IG backend is cpu-raycast in both so that only the navigation differs;
// "random" samples its candidates from the reachable cells, so any difference in the costmap or
// the path field would change the samples, the costs and the decision.
TEST(CrossBackend, PlannerDecisionIsTheSameWithGlesAndCpuNavigation) {
  const World world = LoadWorld(kCupboard);
  planner::PlannerParams pp;
  pp.seed = 5;
  pp.random_samples = 200;
  pp.ig_width_px = 160;
  pp.ig_height_px = 120;
  pp.ig_backend = "cpu-raycast";
  auto on_gl = planner::MakePlanner("random", world, &Gl(), pp);
  auto on_cpu = planner::MakePlanner("random", world, nullptr, pp);
  const WorldState s = WorldState::Initial(world);
  const CoverageState cov = CoverageState::Empty(world);
  const planner::StepPlan a = on_gl->Plan(s, cov);
  const planner::StepPlan b = on_cpu->Plan(s, cov);
  EXPECT_EQ(a.stop, b.stop);
  EXPECT_EQ(a.stop_reason, b.stop_reason);
  ASSERT_FALSE(a.alternatives.empty()) << "nothing to compare: " << a.stop_reason;
  EXPECT_EQ(a.chosen.objects, b.chosen.objects);
  EXPECT_EQ(a.chosen.articulation, b.chosen.articulation);
  EXPECT_EQ(a.chosen.base.x, b.chosen.base.x);
  EXPECT_EQ(a.chosen.base.y, b.chosen.base.y);
  EXPECT_EQ(a.chosen.camera_yaw_rad, b.chosen.camera_yaw_rad);
  EXPECT_EQ(a.chosen.camera_pitch_rad, b.chosen.camera_pitch_rad);
  EXPECT_EQ(a.chosen.ig_confirmed, b.chosen.ig_confirmed);
  EXPECT_EQ(a.chosen.path_cost_m, b.chosen.path_cost_m) << "integer path cost at the viewpoint";
  EXPECT_EQ(a.chosen.cost.travel, b.chosen.cost.travel);
  EXPECT_EQ(a.chosen.cost.inflation, b.chosen.cost.inflation);
  EXPECT_EQ(a.chosen.utility, b.chosen.utility);
  ASSERT_EQ(a.alternatives.size(), b.alternatives.size());
  for (size_t i = 0; i < a.alternatives.size(); ++i) {
    EXPECT_EQ(a.alternatives[i].utility, b.alternatives[i].utility) << "alternative " << i;
  }
}

}  // namespace
}  // namespace articover
