// The default start and floor of a bare generated cabinet, and the start repair on the CPU:
// synthetic costmaps (inside an obstacle, off the map, an enclosed pocket, no free cell) and a
// world whose configured start is inside the cabinet.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "../common/cli_util.h"
#include "articover/core/error.h"
#include "articover/core/pricing.h"
#include "articover/gpu/start_repair.h"
#include "articover/sim/loader.h"
#include "cabinet.h"

namespace articover {
namespace {

namespace fs = std::filesystem;

using gpu::FindStartRepair;
using gpu::Grid;
using gpu::GridGeometry;
using testing::FreshDir;
using testing::WriteText;

Grid<uint8_t> FreeGrid(int w, int h) {
  GridGeometry g;
  g.width = w, g.height = h, g.resolution_m = 0.1;
  return Grid<uint8_t>(g, 0);
}

void Fill(Grid<uint8_t>& grid, int x0, int y0, int x1, int y1, uint8_t v) {
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) grid.at(x, y) = v;
  }
}

TEST(StartRepair, FreeStartIsKept) {
  Grid<uint8_t> g = FreeGrid(10, 10);
  g.at(5, 5) = kMaxFreeCost;  // free, however costly
  EXPECT_FALSE(FindStartRepair(g, {0.55, 0.55}).has_value());
}

TEST(StartRepair, StartInsideAnObstacleMovesToTheNearestFreeCell) {
  Grid<uint8_t> g = FreeGrid(20, 10);
  Fill(g, 0, 0, 8, 10, kLethalCost);  // x < 0.8 m blocked
  Fill(g, 8, 0, 10, 10, 253);         // its inscribed band
  const auto r = FindStartRepair(g, {0.15, 0.55});
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->reason, "inside an obstacle");
  EXPECT_NEAR(r->to_m.x(), 1.05, 1e-9);
  EXPECT_NEAR(r->to_m.y(), 0.55, 1e-9);
  EXPECT_NE(r->Line().find("nearest free reachable cell"), std::string::npos) << r->Line();
  const auto inscribed = FindStartRepair(g, {0.85, 0.55});
  ASSERT_TRUE(inscribed.has_value());
  EXPECT_EQ(inscribed->reason, "within the inscribed radius of an obstacle");
}

TEST(StartRepair, TiesGoToTheLowestCellIndex) {
  Grid<uint8_t> g = FreeGrid(11, 11);
  Fill(g, 1, 1, 10, 10, kLethalCost);  // a free ring around a block
  // From the centre, the four ring midpoints are equally near: the lowest index is (5, 0).
  const auto r = FindStartRepair(g, {0.55, 0.55});
  ASSERT_TRUE(r.has_value());
  EXPECT_NEAR(r->to_m.x(), 0.55, 1e-9);
  EXPECT_NEAR(r->to_m.y(), 0.05, 1e-9);
}

TEST(StartRepair, OffTheMapAndEnclosedPocketsAreRepaired) {
  Grid<uint8_t> g = FreeGrid(20, 20);
  Fill(g, 2, 2, 7, 7, kLethalCost);
  g.at(4, 4) = 0;  // a one-cell pocket inside the block
  const auto pocket = FindStartRepair(g, {0.45, 0.45});
  ASSERT_TRUE(pocket.has_value());
  EXPECT_NE(pocket->reason.find("enclosed"), std::string::npos) << pocket->reason;
  const auto off = FindStartRepair(g, {-3.0, 0.55});
  ASSERT_TRUE(off.has_value());
  EXPECT_NE(off->reason.find("off the map"), std::string::npos);
  EXPECT_NEAR(off->to_m.x(), 0.05, 1e-9);
  EXPECT_NEAR(off->to_m.y(), 0.55, 1e-9);
}

TEST(StartRepair, NoFreeCellIsAnInputError) {
  Grid<uint8_t> g = FreeGrid(5, 5);
  Fill(g, 0, 0, 5, 5, 253);
  const std::string msg = testing::ErrorOf([&] { FindStartRepair(g, {0.25, 0.25}); });
  EXPECT_NE(msg.find("no free reachable cell"), std::string::npos) << msg;
  EXPECT_EQ(msg.find('\n'), std::string::npos);
}

TEST(DefaultStart, BareCabinetStartsOutsideItFacingItsDoor) {
  const fs::path dir = FreshDir("default_start");
  WriteText(dir / "cabinet.urdf", test::CabinetUrdf());
  World w = LoadWorld(dir / "cabinet.urdf");
  ASSERT_EQ(w.objects.size(), 1u);
  ASSERT_EQ(w.rois.size(), 1u);
  const AlignedBox3 b = w.Bounds();
  // The floor reaches at least 1.5 m beyond the geometry.
  ASSERT_EQ(w.reachable.size(), 1u);
  EXPECT_LE(w.reachable[0].region.min().x(), b.min().x() - 1.5 + 1e-9);
  EXPECT_GE(w.reachable[0].region.max().y(), b.max().y() + 1.5 - 1e-9);
  // In front of the door (+x), outside the carcass by more than the footprint, facing -x.
  const Pose2 s = w.robot.initial_pose;
  EXPECT_GT(s.x, b.max().x() + w.robot.footprint_radius_m);
  EXPECT_NEAR(s.y, b.center().y(), 0.05);
  EXPECT_NEAR(std::abs(s.yaw), std::numbers::pi, 1e-9);
  // The camera's horizontal field of view spans the cabinet's 0.8 m width from there.
  const double half_fov = w.robot.camera.fov_h_rad / 2;
  EXPECT_GE((s.x - b.max().x()) * std::tan(half_fov), 0.4 - 1e-9);
  // A usable start: nothing to repair.
  WorldState st = WorldState::Initial(w);
  EXPECT_FALSE(gpu::RepairStart(w, st).has_value());
}

TEST(DefaultStart, ConfiguredStartInsideTheCabinetIsRepaired) {
  const fs::path dir = FreshDir("repair_world");
  WriteText(dir / "cabinet.urdf", test::CabinetUrdf());
  WriteText(dir / "scene.yaml",
            "objects:\n  - {name: cab, urdf: cabinet.urdf, xyz_m: [0.0, 0.0]}\n"
            "robot:\n  initial_pose: {x_m: 0.0, y_m: 0.0, yaw_deg: 0}\n");
  const World w = LoadWorld(dir / "scene.yaml");
  EXPECT_EQ(w.robot.initial_pose.x, 0.0);  // a configured start is kept by the loader
  WorldState st = WorldState::Initial(w);
  const auto r = gpu::RepairStart(w, st);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->reason, "inside an obstacle");
  EXPECT_GT(r->to_m.norm(), 0.25 + w.robot.footprint_radius_m - 0.1);  // out of the carcass
  EXPECT_EQ(st.base.x, r->to_m.x());
  EXPECT_EQ(st.base.y, r->to_m.y());
  WorldState again = st;
  EXPECT_FALSE(gpu::RepairStart(w, again).has_value());  // the repaired start is usable

  // Without a configured start, the composition gets the default one in front of the door.
  WriteText(dir / "bare.yaml",
            "objects:\n  - {name: cab, urdf: cabinet.urdf, xyz_m: [1.0, 2.0]}\n");
  const World d = LoadWorld(dir / "bare.yaml");
  EXPECT_GT(d.robot.initial_pose.x, d.Bounds().max().x());
  EXPECT_NEAR(d.robot.initial_pose.y, 2.0, 0.05);
}

TEST(DefaultStart, WorldWithoutAFreeCellIsAnInputError) {
  const fs::path dir = FreshDir("no_free_cell");
  WriteText(dir / "cabinet.urdf", test::CabinetUrdf());
  WriteText(dir / "boxed.yaml",
            "urdf: cabinet.urdf\n"
            "reachable:\n  - {name: inside, type: plane, min_m: [-0.1, -0.1], max_m: [0.1, 0.1], "
            "height_m: 1.4}\n");
  const World w = LoadWorld(dir / "boxed.yaml");
  WorldState st = WorldState::Initial(w);
  const std::string msg = testing::ErrorOf([&] { gpu::RepairStart(w, st); });
  EXPECT_NE(msg.find("no free reachable cell"), std::string::npos) << msg;
  EXPECT_NE(msg.find("boxed.yaml"), std::string::npos) << msg;
}

}  // namespace
}  // namespace articover
