// cpu-dijkstra, cpu-dial (default and unit bucket width) and a brute-force Bellman-Ford must
// agree exactly on mazes, rooms with doors, open fields, unreachable pockets and border sources;
// path extraction, weights, the metres view and input errors.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "articover/core/error.h"
#include "articover/gpu/costmap.h"
#include "articover/gpu/shortest_path.h"
#include "cpu/cpu_backends.h"

namespace articover::gpu {
namespace {

GridGeometry Geometry(int w, int h, double res = 0.05) {
  GridGeometry g;
  g.width = w;
  g.height = h;
  g.resolution_m = res;
  return g;
}

// Occupancy -> EDT -> nav2 costs -> weights, as the pipeline does.
EdgeWeights WeightsFromOccupancy(const OccupancyGrid& occ, double inscribed_m = 0.0,
                                 double inflation_weight = 1.0) {
  InflationParams p;
  p.inscribed_radius_m = inscribed_m;
  p.inflation_radius_m = 0.3;
  p.cost_scaling_factor = 5.0;
  const Costmap cm = MakeCostmap(cpu::EdtDistanceTransform().Compute(occ), p, "cpu-edt");
  return MakeEdgeWeights(cm.nav2, inflation_weight);
}

// A perfect maze (randomised DFS) on a (2k+1) x (2k+1) lattice: walls 1 cell thick.
OccupancyGrid Maze(int kx, int ky, uint32_t seed) {
  const int w = 2 * kx + 1, h = 2 * ky + 1;
  OccupancyGrid occ(Geometry(w, h), 1);
  std::mt19937 rng(seed);
  std::vector<uint8_t> seen(static_cast<size_t>(kx) * ky, 0);
  std::vector<int> stack = {0};
  seen[0] = 1;
  occ.at(1, 1) = 0;
  while (!stack.empty()) {
    const int c = stack.back();
    const int cx = c % kx, cy = c / kx;
    int options[4], n = 0;
    const int d[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
    for (int k = 0; k < 4; ++k) {
      const int nx = cx + d[k][0], ny = cy + d[k][1];
      if (nx >= 0 && ny >= 0 && nx < kx && ny < ky && !seen[ny * kx + nx]) options[n++] = k;
    }
    if (n == 0) {
      stack.pop_back();
      continue;
    }
    const int k = options[rng() % n];
    const int nx = cx + d[k][0], ny = cy + d[k][1];
    occ.at(2 * cx + 1 + d[k][0], 2 * cy + 1 + d[k][1]) = 0;
    occ.at(2 * nx + 1, 2 * ny + 1) = 0;
    seen[ny * kx + nx] = 1;
    stack.push_back(ny * kx + nx);
  }
  return occ;
}

// rooms x rooms rooms of `room` cells with walls and one door per inner wall segment.
OccupancyGrid Rooms(int rooms, int room, int door, uint32_t seed) {
  const int n = rooms * (room + 1) + 1;
  OccupancyGrid occ(Geometry(n, n), 0);
  std::mt19937 rng(seed);
  for (int i = 0; i < n; ++i) {
    for (int r = 0; r <= rooms; ++r) {
      occ.at(i, r * (room + 1)) = 1;
      occ.at(r * (room + 1), i) = 1;
    }
  }
  for (int r = 1; r < rooms; ++r) {
    for (int s = 0; s < rooms; ++s) {
      const int a = s * (room + 1) + 1 + static_cast<int>(rng() % (room - door + 1));
      const int b = s * (room + 1) + 1 + static_cast<int>(rng() % (room - door + 1));
      for (int k = 0; k < door; ++k) {
        occ.at(r * (room + 1), a + k) = 0;  // door in a vertical wall
        occ.at(b + k, r * (room + 1)) = 0;  // door in a horizontal wall
      }
    }
  }
  return occ;
}

std::vector<std::unique_ptr<ShortestPathSolver>> Solvers() {
  std::vector<std::unique_ptr<ShortestPathSolver>> s;
  s.push_back(std::make_unique<cpu::DijkstraSolver>());
  s.push_back(std::make_unique<cpu::DialSolver>());    // bucket width = min edge weight
  s.push_back(std::make_unique<cpu::DialSolver>(1));   // classic Dial
  s.push_back(std::make_unique<cpu::DialSolver>(97));  // any width <= min edge is exact
  s.push_back(MakeShortestPathSolver("cpu-dial", nullptr));
  return s;
}

int Passable(const EdgeWeights& w, int i) { return w.cell_cost[i] >= 0; }

// Checks an extracted path: source..target, 8-adjacent passable steps, dist strictly decreasing
// from target to source, and the edge weights along it summing to dist(target).
void ExpectValidPath(const PathField& f, const EdgeWeights& w, int target) {
  const std::vector<int> path = ExtractPath(f, w, target);
  if (f.dist.data[target] == kUnreachable) {
    EXPECT_TRUE(path.empty());
    return;
  }
  ASSERT_FALSE(path.empty());
  ASSERT_EQ(path.front(), f.source);
  ASSERT_EQ(path.back(), target);
  const int gw = w.geometry.width;
  int64_t sum = 0;
  for (size_t i = 1; i < path.size(); ++i) {
    const int a = path[i - 1], b = path[i];
    const int dx = std::abs(a % gw - b % gw), dy = std::abs(a / gw - b / gw);
    ASSERT_TRUE(dx <= 1 && dy <= 1 && dx + dy > 0) << "not a grid step: " << a << " -> " << b;
    ASSERT_TRUE(Passable(w, b));
    ASSERT_LT(f.dist.data[a], f.dist.data[b]);
    sum += (dx + dy == 2 ? w.diagonal : w.straight) + w.cell_cost[b];
  }
  EXPECT_EQ(sum, f.dist.data[target]);
}

// All solvers equal Bellman-Ford exactly; a few paths are valid.
void ExpectAllAgree(const EdgeWeights& w, int source, bool check_paths = true) {
  SCOPED_TRACE(::testing::Message() << "source " << source);
  int sweeps = 0;
  const PathField want = cpu::SolveBellmanFordReference(w, source, &sweeps);
  EXPECT_GT(sweeps, 0);
  EXPECT_EQ(want.dist.data[source], 0);
  for (auto& solver : Solvers()) {
    const PathField got = solver->Solve(w, source);
    EXPECT_EQ(got.source, source);
    ASSERT_EQ(got.dist.geometry, w.geometry);
    ASSERT_EQ(got.dist.data, want.dist.data) << solver->name();
  }
  // Impassable cells are never reached.
  for (size_t i = 0; i < w.cell_cost.size(); ++i) {
    if (!Passable(w, static_cast<int>(i))) {
      EXPECT_EQ(want.dist.data[i], kUnreachable);
    }
  }
  if (!check_paths) return;
  std::mt19937 rng(source);
  const int n = static_cast<int>(w.geometry.size());
  for (int k = 0; k < 25; ++k) ExpectValidPath(want, w, static_cast<int>(rng() % n));
  // The farthest reachable cell.
  int far = source;
  for (int i = 0; i < n; ++i) {
    if (want.dist.data[i] != kUnreachable && want.dist.data[i] > want.dist.data[far]) far = i;
  }
  ExpectValidPath(want, w, far);
}

TEST(EdgeWeightsTest, FixedPointAsDocumented) {
  Grid<uint8_t> nav2(Geometry(4, 1, 0.05), 0);
  nav2.data = {0, 126, 253, 254};
  const EdgeWeights w = MakeEdgeWeights(nav2, 2.0);
  EXPECT_EQ(w.geometry, nav2.geometry);
  EXPECT_EQ(w.straight, 500);
  EXPECT_EQ(w.diagonal, 707);  // round(707.1)
  EXPECT_EQ(w.cell_cost, (std::vector<int32_t>{0, 10000, kImpassable, kImpassable}));
  Grid<uint8_t> one(Geometry(1, 1, 0.1), 252);
  const EdgeWeights w1 = MakeEdgeWeights(one, 0.3);
  EXPECT_EQ(w1.straight, 1000);
  EXPECT_EQ(w1.diagonal, 1414);
  EXPECT_EQ(w1.cell_cost[0], 3000);
}

TEST(EdgeWeightsTest, OverflowAndBadParametersAreInputErrors) {
  // 1000 x 1000 cells all at cost 252 with weight 1: a path could cost 1e6 * 10707 > INT32_MAX.
  Grid<uint8_t> big(Geometry(1000, 1000, 0.05), 252);
  EXPECT_THROW(MakeEdgeWeights(big, 1.0), InputError);
  EXPECT_NO_THROW(MakeEdgeWeights(big, 0.1));
  Grid<uint8_t> small(Geometry(3, 3), 0);
  EXPECT_THROW(MakeEdgeWeights(small, -1.0), InputError);
  EXPECT_THROW(MakeEdgeWeights(small, std::nan("")), InputError);
  Grid<uint8_t> bad_res(Geometry(3, 3, 0.0), 0);
  EXPECT_THROW(MakeEdgeWeights(bad_res, 1.0), InputError);
}

TEST(PathFieldTest, ToMetres) {
  PathField f;
  f.dist = Grid<int32_t>(Geometry(3, 1), 0);
  f.dist.data = {0, 12345, kUnreachable};
  const Grid<float> m = f.ToMetres();
  EXPECT_EQ(m.geometry, f.dist.geometry);
  EXPECT_EQ(m.data[0], 0.0f);
  EXPECT_FLOAT_EQ(m.data[1], 1.2345f);
  EXPECT_TRUE(std::isinf(m.data[2]));
}

TEST(ShortestPathTest, OpenFieldIsOctileDistance) {
  const OccupancyGrid occ(Geometry(23, 17), 0);
  const EdgeWeights w = WeightsFromOccupancy(occ);
  const int source = occ.geometry.Index(4, 5);
  ExpectAllAgree(w, source);
  const PathField f = cpu::DialSolver().Solve(w, source);
  for (int y = 0; y < 17; ++y) {
    for (int x = 0; x < 23; ++x) {
      const int dx = std::abs(x - 4), dy = std::abs(y - 5);
      ASSERT_EQ(f.dist.at(x, y),
                std::min(dx, dy) * 707 + (std::max(dx, dy) - std::min(dx, dy)) * 500);
    }
  }
}

TEST(ShortestPathTest, HopDepth) {
  // Open field: the fewest hops to (x, y) is the Chebyshev distance to the source.
  const OccupancyGrid open(Geometry(23, 17), 0);
  const EdgeWeights w = WeightsFromOccupancy(open);
  const PathField f = cpu::DialSolver().Solve(w, open.geometry.Index(4, 5));
  EXPECT_EQ(HopDepth(f, w), 18);  // to x = 22
  // Only the source reached: 0.
  OccupancyGrid boxed(Geometry(5, 5), 0);
  for (int i = 0; i < 5; ++i) boxed.at(i, 1) = boxed.at(1, i) = 1;
  const EdgeWeights wb = WeightsFromOccupancy(boxed, 0.0, 0.0);
  EXPECT_EQ(HopDepth(cpu::DialSolver().Solve(wb, boxed.geometry.Index(0, 0)), wb), 0);
  // A field that is not exact for the weights is refused.
  PathField bad = f;
  bad.dist.at(10, 10) += 1;
  EXPECT_THROW(HopDepth(bad, w), InputError);
}

TEST(ShortestPathTest, SourceInCornerAndOnBorder) {
  OccupancyGrid occ(Geometry(31, 19), 0);
  occ.at(15, 9) = 1;
  occ.at(16, 9) = 1;
  const EdgeWeights w = WeightsFromOccupancy(occ);
  for (int s : {occ.geometry.Index(0, 0), occ.geometry.Index(30, 18), occ.geometry.Index(30, 0),
                occ.geometry.Index(0, 18), occ.geometry.Index(12, 0), occ.geometry.Index(0, 7)}) {
    ExpectAllAgree(w, s);
  }
}

TEST(ShortestPathTest, Mazes) {
  for (uint32_t seed : {1u, 2u, 3u}) {
    const OccupancyGrid occ = Maze(17, 13, seed);
    const EdgeWeights w = WeightsFromOccupancy(occ);
    ExpectAllAgree(w, occ.geometry.Index(1, 1));
    ExpectAllAgree(w, occ.geometry.Index(33, 25), false);
  }
}

TEST(ShortestPathTest, RoomsWithDoors) {
  for (uint32_t seed : {4u, 5u}) {
    const OccupancyGrid occ = Rooms(4, 9, 2, seed);
    ExpectAllAgree(WeightsFromOccupancy(occ, 0.0, 1.0), occ.geometry.Index(5, 5));
    // Inflated costs everywhere near walls.
    ExpectAllAgree(WeightsFromOccupancy(occ, 0.0, 4.0), occ.geometry.Index(35, 3), false);
  }
}

TEST(ShortestPathTest, UnreachablePocket) {
  OccupancyGrid occ(Geometry(30, 24), 0);
  for (int i = 10; i <= 20; ++i) {  // a closed box around (11..19, 11..19)
    occ.at(i, 10) = occ.at(i, 20) = occ.at(10, i) = occ.at(20, i) = 1;
  }
  const EdgeWeights w = WeightsFromOccupancy(occ);
  ExpectAllAgree(w, occ.geometry.Index(2, 2));
  const PathField f = cpu::DijkstraSolver().Solve(w, occ.geometry.Index(2, 2));
  for (int y = 11; y < 20; ++y) {
    for (int x = 11; x < 20; ++x) EXPECT_EQ(f.dist.at(x, y), kUnreachable);
  }
  EXPECT_TRUE(ExtractPath(f, w, occ.geometry.Index(15, 15)).empty());
  EXPECT_TRUE(ExtractPath(f, w, occ.geometry.Index(10, 10)).empty());  // the wall itself
  // And from inside the pocket, the outside is unreachable.
  ExpectAllAgree(w, occ.geometry.Index(15, 15));
}

TEST(ShortestPathTest, RandomCostFields) {
  std::mt19937 rng(2024);
  for (int trial = 0; trial < 6; ++trial) {
    Grid<uint8_t> nav2(Geometry(29 + trial, 21, 0.05 + 0.01 * trial), 0);
    std::uniform_int_distribution<int> cost(0, 254);
    std::bernoulli_distribution wall(0.15);
    for (auto& c : nav2.data) c = wall(rng) ? 254 : static_cast<uint8_t>(cost(rng) % 253);
    nav2.data[0] = 0;
    const EdgeWeights w = MakeEdgeWeights(nav2, 0.5 * trial);
    ExpectAllAgree(w, 0);
  }
}

TEST(ShortestPathTest, ManyRandomCostFieldsDijkstraEqualsDial) {
  // Many small random fields: bucket-queue bugs (ring too small, too wide a bucket) show up as
  // rare label-order errors, so volume matters more than size here.
  int compared = 0;
  for (uint32_t seed = 0; seed < 80; ++seed) {
    std::mt19937 rng(seed);
    Grid<uint8_t> nav2(Geometry(30 + seed % 11, 24 + seed % 5, 0.02 + 0.01 * (seed % 4)), 0);
    std::uniform_int_distribution<int> cost(0, 252);
    std::bernoulli_distribution wall(0.05 + 0.05 * (seed % 4));
    for (auto& c : nav2.data) c = wall(rng) ? 254 : (seed % 3 ? cost(rng) : 0);
    const int source = static_cast<int>(rng() % nav2.data.size());
    nav2.data[source] = 0;
    const EdgeWeights w = MakeEdgeWeights(nav2, 0.25 * (seed % 9));
    const PathField a = cpu::DijkstraSolver().Solve(w, source);
    for (int32_t width : {0, 1, 3}) {
      ASSERT_EQ(cpu::DialSolver(width).Solve(w, source).dist.data, a.dist.data)
          << "seed " << seed << " width " << width;
    }
    ++compared;
  }
  EXPECT_EQ(compared, 80);
}

TEST(ShortestPathTest, ThinDiagonalGapsAreCrossed) {
  // No corner-cutting rule: a diagonal move between two obstacle cells is allowed.
  Grid<uint8_t> nav2(Geometry(3, 3), 0);
  nav2.at(1, 0) = 254;
  nav2.at(0, 1) = 254;
  const EdgeWeights w = MakeEdgeWeights(nav2, 1.0);
  const PathField f = cpu::DijkstraSolver().Solve(w, 0);
  EXPECT_EQ(f.dist.at(1, 1), 707);
  EXPECT_EQ(ExtractPath(f, w, nav2.geometry.Index(1, 1)),
            (std::vector<int>{0, nav2.geometry.Index(1, 1)}));
  ExpectAllAgree(w, 0);
}

TEST(ShortestPathTest, ExtractPathTiesBreakToLowestIndex) {
  // Open 3x3, source (0,0). Target (2,1) has dist 1207 with two exact predecessors: (1,0)
  // [500 + 707] and (1,1) [707 + 500]; the lower index (1,0) = cell 1 wins.
  const Grid<uint8_t> nav2(Geometry(3, 3), 0);
  const EdgeWeights w = MakeEdgeWeights(nav2, 1.0);
  const PathField f = cpu::DialSolver().Solve(w, 0);
  EXPECT_EQ(ExtractPath(f, w, 5), (std::vector<int>{0, 1, 5}));
  EXPECT_EQ(ExtractPath(f, w, 0), (std::vector<int>{0}));
  EXPECT_TRUE(ExtractPath(f, w, -1).empty());
  EXPECT_TRUE(ExtractPath(f, w, 9).empty());
}

TEST(ShortestPathTest, BadSourceIsAnInputError) {
  Grid<uint8_t> nav2(Geometry(5, 4), 0);
  nav2.at(2, 1) = 253;
  nav2.at(3, 1) = 254;
  const EdgeWeights w = MakeEdgeWeights(nav2, 1.0);
  for (auto& solver : Solvers()) {
    for (int bad : {-1, 20, 1 << 30}) {
      try {
        solver->Solve(w, bad);
        ADD_FAILURE() << solver->name() << " accepted source " << bad;
      } catch (const InputError& e) {
        EXPECT_EQ(e.element(), "source");
        EXPECT_NE(e.problem().find("cell " + std::to_string(bad)), std::string::npos) << e.what();
        EXPECT_NE(e.problem().find("off the"), std::string::npos) << e.what();
      }
    }
    for (int bad : {nav2.geometry.Index(2, 1), nav2.geometry.Index(3, 1)}) {
      try {
        solver->Solve(w, bad);
        ADD_FAILURE() << solver->name() << " accepted impassable source " << bad;
      } catch (const InputError& e) {
        EXPECT_EQ(e.element(), "source");
        EXPECT_NE(e.problem().find("cell " + std::to_string(bad)), std::string::npos) << e.what();
        EXPECT_NE(e.problem().find("impassable"), std::string::npos) << e.what();
      }
    }
  }
  EdgeWeights broken = w;
  broken.cell_cost.pop_back();
  EXPECT_THROW(cpu::DijkstraSolver().Solve(broken, 0), InputError);
}

TEST(ShortestPathTest, LargerMapDijkstraEqualsDial) {
  // Bigger than Bellman-Ford is comfortable with; the two fast solvers against each other.
  std::mt19937 rng(31337);
  OccupancyGrid occ(Geometry(160, 120), 0);
  std::bernoulli_distribution bit(0.03);
  for (auto& c : occ.data) c = bit(rng) ? 1 : 0;
  occ.at(80, 60) = 0;
  const EdgeWeights w = WeightsFromOccupancy(occ, 0.05, 2.0);
  ASSERT_GE(w.cell_cost[occ.geometry.Index(80, 60)], 0);
  const PathField a = cpu::DijkstraSolver().Solve(w, occ.geometry.Index(80, 60));
  const PathField b = cpu::DialSolver().Solve(w, occ.geometry.Index(80, 60));
  const PathField c = cpu::DialSolver(1).Solve(w, occ.geometry.Index(80, 60));
  EXPECT_EQ(a.dist.data, b.dist.data);
  EXPECT_EQ(a.dist.data, c.dist.data);
}

}  // namespace
}  // namespace articover::gpu
