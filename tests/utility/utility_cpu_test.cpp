// CPU parts of Alg. 6 and the navigation pipeline: the integral / antipodal lookup oracle on
// hand-made panoramas, Eq. 1 pricing, anchors of a door / drawer / sliding door built in code,
// start-cell snapping, the comparison metrics, and the Navigator on the CPU.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "articover/core/error.h"
#include "articover/gpu/navigation.h"
#include "articover/gpu/utility.h"
#include "test_worlds.h"

namespace articover::gpu {
namespace {

using namespace articover::testing;

Panorama Blank(int W, int H) {
  Panorama p;
  p.width = W;
  p.height = H;
  p.classes.assign(size_t(W) * H, 0);
  p.cells.assign(size_t(W) * H, -1);
  return p;
}
void Set(Panorama& p, int col, int row, PanoramaClass c, int cell = -1) {
  p.classes[size_t(row) * p.width + col] = uint8_t(c);
  p.cells[size_t(row) * p.width + col] = cell;
}

TEST(UtilityOracle, IntegralWalksFromTheStartInEitherDirection) {
  Panorama p = Blank(8, 2);
  for (int c : {0, 1, 2}) Set(p, c, 0, PanoramaClass::kRoiUnobserved);
  Set(p, 5, 0, PanoramaClass::kRoiObserved);  // observed: does not count
  auto cpu = MakePanoramaIntegrator("cpu", nullptr);
  int passes = 0;
  const auto fwd = cpu->Integral(p, {6, +1, 0}, IntegralMethod::kScan, &passes);
  EXPECT_EQ(passes, 1);  // one scan pass
  // Walk 6,7,0,1,2,3,4,5.
  const std::vector<int32_t> want_fwd = {1, 2, 3, 3, 3, 3, 0, 0};
  EXPECT_EQ(std::vector<int32_t>(fwd.begin(), fwd.begin() + 8), want_fwd);
  const auto back = cpu->Integral(p, {1, -1, 0}, IntegralMethod::kPropagation, &passes);
  EXPECT_EQ(passes, 7);
  // Walk 1,0,7,6,5,4,3,2.
  const std::vector<int32_t> want_back = {2, 1, 3, 2, 2, 2, 2, 2};
  EXPECT_EQ(std::vector<int32_t>(back.begin(), back.begin() + 8), want_back);
  for (int c = 0; c < 8; ++c) EXPECT_EQ(back[8 + c], 0);
}

TEST(UtilityOracle, AntipodalLookupOnAHandMadePanorama) {
  Panorama p = Blank(8, 4);
  for (int c : {0, 1, 2}) Set(p, c, 1, PanoramaClass::kRoiUnobserved);
  // Reachable pixel at (5, 2): antipode (1, 1), integral 2 of 3 ROI pixels in that row.
  Set(p, 5, 2, PanoramaClass::kReachable, 7);
  auto cpu = MakePanoramaIntegrator("cpu", nullptr);
  auto g = cpu->CellGains(p, {0, +1, 0}, 10, IntegralMethod::kScan);
  ASSERT_EQ(g.size(), 10u);
  EXPECT_EQ(g[7], 2 * kUtilityGainOne / 3);
  EXPECT_EQ(g[3], -1);
  // A second pixel of the same cell whose antipode (2, 1) sees all 3: max.
  Set(p, 6, 2, PanoramaClass::kReachable, 7);
  g = cpu->CellGains(p, {0, +1, 0}, 10, IntegralMethod::kScan);
  EXPECT_EQ(g[7], kUtilityGainOne);
  // Walking backwards from column 2: at column 1 two pixels (2, 1) are behind; at column 2 one.
  g = cpu->CellGains(p, {2, -1, 0}, 10, IntegralMethod::kScan);
  EXPECT_EQ(g[7], 2 * kUtilityGainOne / 3);
  // Window of +-1 around the antipodes (1 -> cols 0..2 = 3; 2 -> cols 1..3 = 2): max 3 of 3.
  g = cpu->CellGains(p, {0, +1, 1}, 10, IntegralMethod::kScan);
  EXPECT_EQ(g[7], kUtilityGainOne);
  // A cell index outside the grid is an input error, not a silent write.
  EXPECT_THROW(cpu->CellGains(p, {0, +1, 0}, 5, IntegralMethod::kScan), InputError);
  EXPECT_THROW(cpu->CellGains(p, {9, +1, 0}, 10, IntegralMethod::kScan), InputError);
}

TEST(UtilityPricing, ViewpointCostFollowsEq1) {
  CostParams c;
  c.travel_cost_per_m = 0.1;
  c.inflation_weight = 2.0;
  c.alpha = 1.0;
  c.beta = 2.0;
  c.gain_per_texel = 1e-3;
  // nav2 126 -> k = 2 * 126 / 252 = 1 metre-equivalent.
  ViewpointCostTerms t = ViewpointCost(c, 126, 3.0, 1.5);
  EXPECT_DOUBLE_EQ(t.inflation, 0.1);
  EXPECT_DOUBLE_EQ(t.travel, 0.2);
  EXPECT_DOUBLE_EQ(t.articulation, 1.5);
  EXPECT_DOUBLE_EQ(t.total(), 1.8);
  EXPECT_DOUBLE_EQ(ViewpointUtility(c, 2000.0, t), 2.0 - 2.0 * 1.8);
  // The source cell (path 0) pays its inflation only.
  t = ViewpointCost(c, 126, 0.0, 0.0);
  EXPECT_DOUBLE_EQ(t.total(), 0.1);
  EXPECT_TRUE(std::isinf(ViewpointCost(c, kInscribedCost, 1.0, 0.0).total()));
  EXPECT_TRUE(std::isinf(ViewpointCost(c, kLethalCost, 1.0, 0.0).total()));
  EXPECT_TRUE(std::isinf(ViewpointCost(c, 0, std::numeric_limits<double>::infinity(), 0).total()));
  World w = EmptyWorld();
  AddSlider(w, "a", Vec3::UnitX(), 0.5);
  AddSlider(w, "b", Vec3::UnitX(), 0.5);
  EXPECT_DOUBLE_EQ(ArticulationCostBetween(w, {0.0, 0.0}, {1.0, 0.0}), 0.5 + 1.0);
  EXPECT_DOUBLE_EQ(ArticulationCostBetween(w, {0.0, 0.2}, {0.0, 0.2}), 0.0);
}

// A cabinet-like fixture: the panel (child link) in the plane y in [y0, y0 + 0.02].
World WithPanel(JointType type, const Vec3& axis, double travel, const Vec3& lo, const Vec3& hi,
                const Vec3& joint_origin = Vec3::Zero()) {
  World w = EmptyWorld();
  const int link = AddSlider(w, "obj", axis, travel);
  w.joints.back().type = type;
  w.joints.back().X_PJ.translation() = joint_origin;
  AddObstacle(w, Box(lo - joint_origin, hi - joint_origin, "panel"), link);
  return w;
}

const UtilityAnchor* Find(const AnchorSet& s, const std::string& prefix) {
  for (const auto& a : s.anchors) {
    if (a.name.rfind(prefix, 0) == 0) return &a;
  }
  return nullptr;
}

TEST(UtilityAnchors, DoorAnchorsAtBothVerticalEdges) {
  // Door panel x in [0, 0.6], y in [1.0, 1.02], z in [0, 0.8], hinged at x = 0 about z,
  // swinging towards -y (the robot's side) by -90 degrees.
  World w = WithPanel(JointType::kRevolute, Vec3::UnitZ(), -M_PI / 2, Vec3(0, 1.0, 0),
                      Vec3(0.6, 1.02, 0.8), Vec3(0, 1.0, 0));
  WorldState s = WorldState::Initial(w);
  s.articulation[0] = 1.0;
  AnchorOptions o;
  const AnchorSet set = MakeUtilityAnchors(w, s, 0, o);
  ASSERT_EQ(set.anchors.size(), 6u);
  const UtilityAnchor* hinge = Find(set, "obj/hinge_edge/1");
  const UtilityAnchor* free_edge = Find(set, "obj/free_edge/1");
  ASSERT_NE(hinge, nullptr);
  ASSERT_NE(free_edge, nullptr);
  EXPECT_NEAR(hinge->position_W.x(), 0.04, 1e-6);
  EXPECT_NEAR(free_edge->position_W.x(), 0.56, 1e-6);
  EXPECT_NEAR(hinge->position_W.y(), 1.0 - 0.05, 1e-6);
  EXPECT_NEAR(hinge->position_W.z(), 0.4, 1e-6);
  EXPECT_NEAR(Find(set, "obj/hinge_edge/0")->position_W.z(), 0.2, 1e-6);
  EXPECT_NEAR(hinge->start_azimuth_rad, M_PI / 2, 1e-9);  // the occluder: inwards (+y)
  EXPECT_EQ(hinge->direction, -1);  // ROI sector clockwise of +y: walk counter-clockwise
  EXPECT_EQ(free_edge->direction, +1);
  EXPECT_NEAR(hinge->weight, 1.0 / 3.0, 1e-12);
  // Closed door: no opening.
  s.articulation[0] = 0.0;
  EXPECT_THROW(MakeUtilityAnchors(w, s, 0, o), InputError);
}

TEST(UtilityAnchors, DrawerAnchorsAtTheCabinetFrontAboveTheOpenDrawer) {
  // Drawer x in [0, 0.5], y in [1.0, 1.5], z in [0.3, 0.5], pulled out 0.4 m towards -y.
  World w =
      WithPanel(JointType::kPrismatic, -Vec3::UnitY(), 0.4, Vec3(0, 1.0, 0.3), Vec3(0.5, 1.5, 0.5));
  WorldState s = WorldState::Initial(w);
  s.articulation[0] = 1.0;
  const AnchorSet set = MakeUtilityAnchors(w, s, 0, {});
  ASSERT_EQ(set.anchors.size(), 2u);
  for (const auto& a : set.anchors) {
    EXPECT_NEAR(a.position_W.y(), 1.0 - 0.05, 1e-6);
    EXPECT_NEAR(a.position_W.z(), 0.52, 1e-6);
  }
  EXPECT_NEAR(set.anchors[0].position_W.x(), 0.04, 1e-6);
  EXPECT_NEAR(set.anchors[1].position_W.x(), 0.46, 1e-6);
  EXPECT_NE(set.notes[0].find("drawer"), std::string::npos);
}

TEST(UtilityAnchors, SlidingDoorAnchorsAtTheUncoveredOpening) {
  // Panel x in [0, 0.6], y in [1.0, 1.02], z in [0, 1], sliding 0.6 m along +x.
  World w =
      WithPanel(JointType::kPrismatic, Vec3::UnitX(), 0.6, Vec3(0, 1.0, 0), Vec3(0.6, 1.02, 1.0));
  WorldState s = WorldState::Initial(w);
  s.articulation[0] = 1.0;
  const AnchorSet set = MakeUtilityAnchors(w, s, 0, {});
  ASSERT_EQ(set.anchors.size(), 6u);
  EXPECT_NE(set.notes[0].find("sliding_door"), std::string::npos);
  EXPECT_NEAR(Find(set, "obj/edge_lo/0")->position_W.x(), 0.04, 1e-6);
  EXPECT_NEAR(Find(set, "obj/edge_hi/2")->position_W.x(), 0.56, 1e-6);
  EXPECT_NEAR(Find(set, "obj/edge_hi/2")->position_W.z(), 0.75, 1e-6);
  EXPECT_NEAR(Find(set, "obj/edge_lo/0")->position_W.y(), 0.95, 1e-6);
  // Half open: only [0, 0.3] is uncovered.
  s.articulation[0] = 0.5;
  const AnchorSet half = MakeUtilityAnchors(w, s, 0, {});
  EXPECT_NEAR(Find(half, "obj/edge_hi/0")->position_W.x(), 0.26, 1e-6);
}

TEST(UtilityAnchors, WorldWithoutObjectsUsesRoiCornersOrSaysWhy) {
  World w = EmptyWorld();
  AddRoi(w, FacingMinusX(2.0, -0.5, 0.5, 1.0, 2.0), 50.0, "roi");
  const AnchorSet set = MakeUtilityAnchors(w, WorldState::Initial(w), -1, {});
  EXPECT_EQ(set.anchors.size(), 4u);
  ASSERT_FALSE(set.notes.empty());
  World empty = EmptyWorld();
  const AnchorSet none = MakeUtilityAnchors(empty, WorldState::Initial(empty), -1, {});
  EXPECT_TRUE(none.anchors.empty());
  ASSERT_FALSE(none.notes.empty());
  EXPECT_NE(none.notes.back().find("no anchors"), std::string::npos);
  EXPECT_THROW(MakeUtilityAnchors(empty, WorldState::Initial(empty), 3, {}), InputError);
}

TEST(Navigation, SourceCellStrictAndSnapped) {
  GridGeometry g;
  g.width = 10;
  g.height = 10;
  g.resolution_m = 0.1;
  Grid<uint8_t> nav2(g, 0);
  for (int y = 0; y < 10; ++y) {
    for (int x = 0; x < 5; ++x) nav2.at(x, y) = x < 3 ? kLethalCost : kInscribedCost;
  }
  std::string note;
  EXPECT_EQ(ResolveSourceCell(nav2, {0.75, 0.55}, SourceMode::kStrict, 0.3, &note),
            Eigen::Vector2i(7, 5));
  EXPECT_THROW(ResolveSourceCell(nav2, {0.45, 0.55}, SourceMode::kStrict, 0.3, &note), InputError);
  EXPECT_EQ(ResolveSourceCell(nav2, {0.45, 0.55}, SourceMode::kSnap, 0.3, &note),
            Eigen::Vector2i(5, 5));
  EXPECT_NE(note.find("snapped"), std::string::npos);
  EXPECT_THROW(ResolveSourceCell(nav2, {0.05, 0.55}, SourceMode::kSnap, 0.3, &note), InputError);
  EXPECT_THROW(ResolveSourceCell(nav2, {5.0, 0.5}, SourceMode::kSnap, 0.3, &note), InputError);
}

TEST(Navigation, CpuNavigatorMatchesTheManualPipeline) {
  World w = EmptyWorld();
  w.reachable[0].region = AlignedBox2(Vec2(-1, -1), Vec2(1, 1));
  AddObstacle(w, Box(Vec3(-0.1, -0.1, 0), Vec3(0.1, 0.1, 1), "pillar"));
  w.grid.resolution_m = 0.1;
  Navigator nav(nullptr, w);
  const NavigationMaps m = nav.Compute(WorldState::Initial(w), {-0.55, -0.55});
  EXPECT_EQ(m.distance_backend, "cpu-edt");
  EXPECT_EQ(m.path_backend, "cpu-dial");
  EXPECT_FALSE(m.snapped);
  const OccupancyGrid occ =
      ComputeOccupancyCpu(w, WorldState::Initial(w), nav.geometry(), RobotHeightBand(w));
  EXPECT_EQ(m.occupancy.data, occ.data);
  auto dij = MakeShortestPathSolver("cpu-dijkstra", nullptr);
  const PathField ref = dij->Solve(m.weights, m.paths.source);
  EXPECT_EQ(m.paths.dist.data, ref.dist.data);
  // The pillar's cell is lethal: strict fails, snapping is refused (no free cell in 0.3 m).
  EXPECT_THROW(nav.Compute(WorldState::Initial(w), {0.05, 0.05}), InputError);
  EXPECT_THROW(nav.Compute(WorldState::Initial(w), {0.05, 0.05}, SourceMode::kSnap), InputError);
  // An inscribed start 0.35 m from the pillar centre snaps.
  const NavigationMaps s = nav.Compute(WorldState::Initial(w), {0.35, 0.05}, SourceMode::kSnap);
  EXPECT_TRUE(s.snapped);
  EXPECT_TRUE(s.Reachable(s.paths.source));
}

// A wall just outside the floor is never rasterised (the grid covers the floor only): the
// grid's edge stands in for it, so no cell within the footprint of the edge is passable.
TEST(Navigation, TheFootprintStaysOnTheReachableRegion) {
  World w = EmptyWorld();
  w.reachable[0].region = AlignedBox2(Vec2(-1, -1), Vec2(1, 1));
  AddObstacle(w, Box(Vec3(1.02, -1.1, 0), Vec3(1.12, 1.1, 2), "wall_east"));
  w.grid.resolution_m = 0.05;
  w.grid.inscribed_radius_m = 0.3;
  Navigator nav(nullptr, w);
  const NavigationMaps m = nav.Compute(WorldState::Initial(w), {0.0, 0.0});
  const GridGeometry& g = m.geometry;
  ASSERT_EQ(g.width, 40);
  for (int x = 0; x < 40; ++x) EXPECT_EQ(m.occupancy.at(x, 20), 0) << x;  // wall not seen
  for (int x = 0; x < 40; ++x) {
    const int k = std::min(x + 1, 40 - x);  // cells to the ring outside
    const bool passable = m.weights.cell_cost[size_t(g.Index(x, 20))] != kImpassable;
    EXPECT_EQ(passable, k >= 6) << x;  // 6 cells: 0.30000000000000004 m > 0.3 m
    EXPECT_EQ(m.Reachable(g.Index(x, 20)), k >= 6) << x;
  }
  // A start against the wall snaps inward, past the footprint's reach of the edge.
  const NavigationMaps s = nav.Compute(WorldState::Initial(w), {0.97, 0.0}, SourceMode::kSnap);
  EXPECT_TRUE(s.snapped);
  EXPECT_EQ(s.source_cell.x(), 34);
  EXPECT_THROW(nav.Compute(WorldState::Initial(w), {0.97, 0.0}), InputError);
}

TEST(UtilityComparisonTest, MetricsOnKnownMaps) {
  GridGeometry g;
  g.width = 20;
  g.height = 1;
  Grid<float> a(g), b(g), r(g);
  for (int x = 0; x < 20; ++x) {
    a.at(x, 0) = float(x);
    b.at(x, 0) = float(x * x);  // monotone: Spearman 1, Pearson < 1
    r.at(x, 0) = float(-x);
  }
  a.at(0, 0) = -std::numeric_limits<float>::infinity();  // ignored
  UtilityComparison c = CompareUtility(a, b);
  EXPECT_EQ(c.cells, 19);
  EXPECT_NEAR(c.spearman, 1.0, 1e-12);
  EXPECT_LT(c.pearson, 0.999);
  EXPECT_DOUBLE_EQ(c.top10_overlap, 1.0);
  EXPECT_DOUBLE_EQ(c.regret, 0.0);
  c = CompareUtility(r, b);
  EXPECT_NEAR(c.spearman, -1.0, 1e-12);
  EXPECT_DOUBLE_EQ(c.top10_overlap, 0.0);
  EXPECT_DOUBLE_EQ(c.regret, 19.0 * 19.0 - 0.0);
}

}  // namespace
}  // namespace articover::gpu
