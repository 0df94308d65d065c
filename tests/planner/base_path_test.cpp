// OMPL base-path validation against hand-made costmaps.
#include <gtest/gtest.h>

#include <cmath>

#include "articover/gpu/costmap.h"
#include "articover/gpu/shortest_path.h"
#include "articover/planner/base_path.h"

namespace articover::planner {
namespace {

constexpr double kRes = 0.1;

/// 60 x 40 cells (6 m x 4 m, origin 0,0), a wall across x in [2.9, 3.1) with a gap of
/// gap_m centred at y = 2.0 (the gap is free cells), robot inscribed radius 0.3 m.
gpu::Costmap WallWithDoor(double gap_m) {
  gpu::GridGeometry g;
  g.origin_m = Eigen::Vector2d(0, 0);
  g.resolution_m = kRes;
  g.width = 60;
  g.height = 40;
  gpu::OccupancyGrid occ(g, 0);
  for (int y = 0; y < g.height; ++y) {
    const double cy = g.CellCenter(0, y).y();
    if (std::abs(cy - 2.0) < 0.5 * gap_m) continue;
    occ.at(29, y) = occ.at(30, y) = 1;
  }
  gpu::InflationParams ip;
  ip.inscribed_radius_m = 0.3;
  ip.inflation_radius_m = 0.6;
  auto dt = gpu::MakeDistanceTransform("cpu-edt", nullptr);
  return gpu::MakeCostmap(dt->Compute(occ), ip, "cpu-edt");
}

BasePathParams Params() {
  BasePathParams p;
  p.time_s = 0.5;
  p.seed = 3;
  return p;
}

/// Every point sampled at 1/50 cell along every segment lies on a passable cell.
void ExpectDenselyValid(const gpu::Costmap& cm, const std::vector<Eigen::Vector2d>& path) {
  const gpu::GridGeometry& g = cm.nav2.geometry;
  for (size_t i = 0; i + 1 < path.size(); ++i) {
    const double len = (path[i + 1] - path[i]).norm();
    const int n = std::max(1, int(std::ceil(len / (kRes / 50.0))));
    for (int k = 0; k <= n; ++k) {
      const Eigen::Vector2d p = path[i] + (path[i + 1] - path[i]) * (double(k) / n);
      const Eigen::Vector2i c = g.CellOf(p);
      ASSERT_TRUE(g.Contains(c.x(), c.y()));
      ASSERT_LT(cm.nav2.at(c.x(), c.y()), kInscribedCost)
          << "segment " << i << " sample " << k << " at " << p.transpose();
    }
  }
}

TEST(BasePath, DoorwayNarrowerThanTheRobotHasNoPath) {
  const gpu::Costmap cm = WallWithDoor(0.4);  // 0.4 m gap, robot diameter 0.6 m
  const BasePath p = PlanBasePath(cm, {1.0, 2.0}, {5.0, 2.0}, Params());
  EXPECT_FALSE(p.solved);
  EXPECT_NE(p.status, "Exact solution");
  EXPECT_TRUE(p.path_m.empty());
}

TEST(BasePath, ValidatedPathThroughAWideDoorStaysInPassableCells) {
  const gpu::Costmap cm = WallWithDoor(1.2);
  const Eigen::Vector2d a(1.0, 0.6), b(5.0, 0.8);
  const BasePath p = PlanBasePath(cm, a, b, Params());
  ASSERT_TRUE(p.solved) << p.status;
  EXPECT_EQ(p.status, "Exact solution");
  ASSERT_GE(p.path_m.size(), 3u);  // the straight line crosses the wall
  EXPECT_EQ(p.path_m.front(), a);
  EXPECT_EQ(p.path_m.back(), b);
  ExpectDenselyValid(cm, p.path_m);

  // Length bound against the pure-metric grid geodesic (inflation weight 0). Each path vertex
  // v_i lies within res/sqrt(2) of its cell centre c_i; the exact validator guarantees a
  // 4-connected chain of passable cells along each segment with Manhattan(c_{i+1} - c_i) steps,
  // so L_grid <= sum Manhattan <= sqrt(2) * sum |c_{i+1} - c_i| <= sqrt(2) * (L + k sqrt(2) res)
  // for k segments, i.e. L >= L_grid / sqrt(2) - k * res.
  const gpu::EdgeWeights w = gpu::MakeEdgeWeights(cm.nav2, 0.0);
  const gpu::GridGeometry& g = cm.nav2.geometry;
  auto solver = gpu::MakeShortestPathSolver("cpu-dijkstra", nullptr);
  const Eigen::Vector2i ca = g.CellOf(a), cb = g.CellOf(b);
  const gpu::PathField f = solver->Solve(w, g.Index(ca.x(), ca.y()));
  const double grid_m = f.dist.at(cb.x(), cb.y()) / gpu::kFixedPointPerMetre;
  const double k = double(p.path_m.size() - 1);
  EXPECT_GE(p.length_m, grid_m / std::sqrt(2.0) - k * kRes);
  // And it is never longer than the grid path by more than the wiggle RRT may leave.
  EXPECT_LE(p.length_m, 1.5 * grid_m);
  RecordProperty("ompl_length_m", std::to_string(p.length_m));
  RecordProperty("grid_length_m", std::to_string(grid_m));
}

TEST(BasePath, SameSeedSamePath) {
  const gpu::Costmap cm = WallWithDoor(1.2);
  const BasePath p1 = PlanBasePath(cm, {1.0, 0.6}, {5.0, 0.8}, Params());
  const BasePath p2 = PlanBasePath(cm, {1.0, 0.6}, {5.0, 0.8}, Params());
  ASSERT_TRUE(p1.solved && p2.solved);
  EXPECT_EQ(p1.path_m, p2.path_m);
}

TEST(BasePath, InvalidStartEscapesToTheNearestPassableCell) {
  const gpu::Costmap cm = WallWithDoor(1.2);
  const Eigen::Vector2d start(2.75, 0.5);  // inscribed: 0.2 m from the wall
  {
    const Eigen::Vector2i c = cm.nav2.geometry.CellOf(start);
    ASSERT_EQ(cm.nav2.at(c.x(), c.y()), kInscribedCost);
  }
  const BasePath p = PlanBasePath(cm, start, {1.0, 1.0}, Params());
  ASSERT_TRUE(p.solved) << p.status;
  EXPECT_TRUE(p.escaped);
  EXPECT_EQ(p.path_m.front(), start);
  ExpectDenselyValid(cm, std::vector<Eigen::Vector2d>(p.path_m.begin() + 1, p.path_m.end()));
  // Deep inside the wall there is nothing within the escape radius.
  const BasePath q = PlanBasePath(cm, {3.0, 0.5}, {1.0, 1.0}, Params());
  EXPECT_FALSE(q.solved);
  EXPECT_EQ(q.status, "Invalid start state");
}

TEST(BasePath, SegmentValidCatchesCornerClips) {
  gpu::GridGeometry g;
  g.resolution_m = 1.0;
  g.width = g.height = 3;
  gpu::Grid<uint8_t> nav2(g, 0);
  nav2.at(1, 1) = kLethalCost;
  EXPECT_FALSE(SegmentValid(nav2, {0.5, 0.5}, {2.5, 2.5}));  // through the centre
  // y = 1.5 + 0.9 (x - 0.5) dips below y = 2 for x in [1, 1.056): a 0.06-cell corner clip that
  // samples every half cell miss.
  EXPECT_FALSE(SegmentValid(nav2, {0.5, 1.5}, {1.5, 2.4}));
  EXPECT_TRUE(SegmentValid(nav2, {0.5, 2.5}, {2.5, 2.5}));
}

}  // namespace
}  // namespace articover::planner
