// Nav2Cost against nav2's computeCost at the boundaries, MakeCostmap cell by cell, and the
// backend factories' names and errors.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "articover/core/error.h"
#include "articover/gpu/costmap.h"
#include "articover/gpu/shortest_path.h"
#include "cpu/cpu_backends.h"

namespace articover::gpu {
namespace {

// nav2_costmap_2d::InflationLayer::computeCost, written out independently (distance in metres).
uint8_t Nav2Formula(double d_m, double r_ins, double r_infl, double k) {
  if (d_m == 0) return 254;
  if (d_m <= r_ins) return 253;
  if (d_m > r_infl) return 0;
  return static_cast<uint8_t>(252 * std::exp(-k * (d_m - r_ins)));
}

TEST(Nav2CostTest, DefaultsAreNav2s) {
  const InflationParams p;
  EXPECT_EQ(p.inflation_radius_m, 0.55);
  EXPECT_EQ(p.cost_scaling_factor, 10.0);
  EXPECT_EQ(kLethalCost, 254);
  EXPECT_EQ(kInscribedCost, 253);
  EXPECT_EQ(kMaxFreeCost, 252);
}

TEST(Nav2CostTest, Boundaries) {
  InflationParams p;
  p.inscribed_radius_m = 0.3;
  p.inflation_radius_m = 0.55;
  p.cost_scaling_factor = 10.0;
  EXPECT_EQ(Nav2Cost(0.0, p), 254);
  EXPECT_EQ(Nav2Cost(1e-12, p), 253);
  EXPECT_EQ(Nav2Cost(0.3, p), 253);
  // Just above the inscribed radius: 252 * exp(-tiny) = 251.99..., truncated like nav2 to 251.
  EXPECT_EQ(Nav2Cost(std::nextafter(0.3, 1.0), p), 251);
  EXPECT_EQ(Nav2Cost(0.3 + 1e-6, p), 251);
  // exp(-10 * 0.05) * 252 = 152.84 -> 152 (truncation, rounding would give 153).
  EXPECT_EQ(Nav2Cost(0.35, p), 152);
  // At the inflation radius: 252 * exp(-2.5) = 20.69 -> 20; beyond it 0.
  EXPECT_EQ(Nav2Cost(0.55, p), 20);
  EXPECT_EQ(Nav2Cost(std::nextafter(0.55, 1.0), p), 0);
  EXPECT_EQ(Nav2Cost(0.6, p), 0);
  EXPECT_EQ(Nav2Cost(std::numeric_limits<double>::infinity(), p), 0);
}

TEST(Nav2CostTest, MatchesFormulaOnASweep) {
  const double r_ins[] = {0.0, 0.1, 0.3};
  const double ks[] = {1.0, 3.0, 10.0};
  for (double ri : r_ins) {
    for (double k : ks) {
      InflationParams p;
      p.inscribed_radius_m = ri;
      p.inflation_radius_m = 0.8;
      p.cost_scaling_factor = k;
      for (int i = 0; i <= 2000; ++i) {
        const double d = i * 0.0005;
        ASSERT_EQ(Nav2Cost(d, p), Nav2Formula(d, ri, 0.8, k)) << d << " " << ri << " " << k;
      }
    }
  }
}

TEST(MakeCostmapTest, CellByCellFromTheEdt) {
  GridGeometry g;
  g.width = 45;
  g.height = 38;
  g.resolution_m = 0.05;
  OccupancyGrid occ(g, 0);
  std::mt19937 rng(99);
  std::bernoulli_distribution bit(0.01);
  for (auto& c : occ.data) c = bit(rng) ? 1 : 0;
  occ.at(20, 20) = 1;
  InflationParams p;
  p.inscribed_radius_m = 0.15;
  p.inflation_radius_m = 0.55;
  cpu::EdtDistanceTransform edt;
  const Costmap cm = MakeCostmap(edt.Compute(occ), p, "cpu-edt");
  EXPECT_EQ(cm.backend, "cpu-edt");
  ASSERT_EQ(cm.nav2.geometry, g);
  ASSERT_EQ(cm.cost.geometry, g);
  ASSERT_EQ(cm.distance.distance_m.geometry, g);
  bool saw[4] = {false, false, false, false};  // lethal, inscribed, decay, zero
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      int64_t best = std::numeric_limits<int64_t>::max();
      for (int oy = 0; oy < g.height; ++oy) {
        for (int ox = 0; ox < g.width; ++ox) {
          if (occ.at(ox, oy)) {
            best = std::min<int64_t>(best, (x - ox) * (x - ox) + (y - oy) * (y - oy));
          }
        }
      }
      // nav2: distance in cells (hypot of the cell offset) times resolution.
      const double d_m = std::sqrt(static_cast<double>(best)) * g.resolution_m;
      const uint8_t want = Nav2Formula(d_m, 0.15, 0.55, 10.0);
      ASSERT_EQ(cm.nav2.at(x, y), want) << x << "," << y;
      if (want >= 253) {
        ASSERT_TRUE(std::isinf(cm.cost.at(x, y)));
      } else {
        ASSERT_FLOAT_EQ(cm.cost.at(x, y), want / 252.0f);
        ASSERT_LE(cm.cost.at(x, y), 1.0f);
      }
      saw[want == 254 ? 0 : want == 253 ? 1 : want > 0 ? 2 : 3] = true;
    }
  }
  for (bool s : saw) EXPECT_TRUE(s);
}

TEST(MakeCostmapTest, NoObstaclesIsAllFree) {
  GridGeometry g;
  g.width = 7;
  g.height = 5;
  const Costmap cm = MakeCostmap(cpu::EdtDistanceTransform().Compute(OccupancyGrid(g, 0)),
                                 InflationParams{}, "cpu-edt");
  for (size_t i = 0; i < cm.nav2.data.size(); ++i) {
    EXPECT_EQ(cm.nav2.data[i], 0);
    EXPECT_EQ(cm.cost.data[i], 0.0f);
  }
}

// GridEdge::kObstacle against its definition: the same grid inside a ring of occupied cells,
// computed with the edge open, then cropped.
TEST(MakeCostmapTest, TheGridEdgeIsARingOfObstaclesJustOutside) {
  GridGeometry g;
  g.width = 31;
  g.height = 17;
  g.resolution_m = 0.05;
  GridGeometry padded = g;
  padded.width += 2;
  padded.height += 2;
  OccupancyGrid occ(g, 0);
  OccupancyGrid ring(padded, 1);
  std::mt19937 rng(7);
  std::bernoulli_distribution bit(0.02);
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      occ.at(x, y) = bit(rng) ? 1 : 0;
      ring.at(x + 1, y + 1) = occ.at(x, y);
    }
  }
  InflationParams p;  // 0.3 m inscribed: 5 cells in from the edge are inscribed, not 6
  cpu::EdtDistanceTransform edt;
  const Costmap got = MakeCostmap(edt.Compute(occ), p, "cpu-edt", GridEdge::kObstacle);
  const Costmap want = MakeCostmap(edt.Compute(ring), p, "cpu-edt");
  const Costmap open = MakeCostmap(edt.Compute(occ), p, "cpu-edt");
  int edge_decided = 0;
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      ASSERT_EQ(got.nav2.at(x, y), want.nav2.at(x + 1, y + 1)) << x << "," << y;
      ASSERT_EQ(got.distance.distance_m.at(x, y), want.distance.distance_m.at(x + 1, y + 1))
          << x << "," << y;
      edge_decided += got.nav2.at(x, y) != open.nav2.at(x, y);
    }
  }
  EXPECT_GT(edge_decided, 0);
  EXPECT_EQ(CellsToGridEdge(g, 0, 8), 1);
  EXPECT_EQ(CellsToGridEdge(g, 30, 8), 1);
  EXPECT_EQ(CellsToGridEdge(g, 15, 8), 9);
}

TEST(MakeCostmapTest, WithoutObstaclesTheEdgeAloneInflates) {
  GridGeometry g;
  g.width = 30;
  g.height = 30;
  g.resolution_m = 0.05;
  const InflationParams p;  // 0.3 / 0.55 m
  const Costmap cm = MakeCostmap(cpu::EdtDistanceTransform().Compute(OccupancyGrid(g, 0)), p,
                                 "cpu-edt", GridEdge::kObstacle);
  EXPECT_EQ(cm.nav2.at(4, 15), kInscribedCost);         // 5 cells: 0.25 m <= 0.3 m
  EXPECT_EQ(cm.nav2.at(5, 15), Nav2Cost(6 * 0.05, p));  // 0.30000000000000004 > 0.3
  EXPECT_LT(cm.nav2.at(5, 15), kInscribedCost);
  EXPECT_EQ(cm.nav2.at(9, 15), Nav2Cost(10 * 0.05, p));  // inside the decay
  EXPECT_GT(cm.nav2.at(9, 15), 0);
  EXPECT_EQ(cm.nav2.at(15, 15), 0);  // 15 cells: 0.75 m > 0.55 m
  EXPECT_FLOAT_EQ(cm.distance.distance_m.at(2, 15), 0.15f);
  EXPECT_FLOAT_EQ(cm.distance.distance_m.at(15, 15), 0.75f);  // no obstacle: the edge's
}

TEST(BackendFactoryTest, CpuNames) {
  EXPECT_EQ(MakeDistanceTransform("cpu-edt", nullptr)->name(), "cpu-edt");
  EXPECT_EQ(MakeShortestPathSolver("cpu-dijkstra", nullptr)->name(), "cpu-dijkstra");
  EXPECT_EQ(MakeShortestPathSolver("cpu-dial", nullptr)->name(), "cpu-dial");
}

TEST(BackendFactoryTest, UnknownNamesThrowInputError) {
  try {
    MakeDistanceTransform("cpu-nope", nullptr);
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_EQ(e.element(), "backend");
    EXPECT_NE(e.problem().find("unknown backend 'cpu-nope'"), std::string::npos) << e.what();
    EXPECT_NE(e.problem().find("cpu-edt"), std::string::npos) << e.what();
  }
  try {
    MakeShortestPathSolver("dijkstra", nullptr);
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_EQ(e.element(), "backend");
    EXPECT_NE(e.problem().find("unknown backend 'dijkstra'"), std::string::npos) << e.what();
    EXPECT_NE(e.problem().find("cpu-dial"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace articover::gpu
