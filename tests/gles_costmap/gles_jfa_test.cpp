// gles-jfa / gles-jfa-bounded against the exact EDT (cpu-edt) on random and hand-made grids.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <random>
#include <string>

#include "articover/core/error.h"
#include "articover/gpu/context.h"
#include "articover/gpu/costmap.h"
#include "cpu/cpu_backends.h"
#include "gles_jfa.h"

namespace articover::gpu {
namespace {

GlContext* Ctx() {
  static std::unique_ptr<GlContext> ctx = GlContext::Create();  // throws -> the test fails
  return ctx.get();
}

OccupancyGrid MakeGrid(int w, int h, double res = 0.05) {
  GridGeometry g;
  g.width = w;
  g.height = h;
  g.resolution_m = res;
  g.origin_m = {-1.0, 2.0};
  return OccupancyGrid(g, 0);
}

OccupancyGrid RandomGrid(int w, int h, double density, uint32_t seed) {
  OccupancyGrid occ = MakeGrid(w, h);
  std::mt19937 rng(seed);
  std::bernoulli_distribution obstacle(density);
  for (auto& v : occ.data) v = obstacle(rng) ? 1 : 0;
  return occ;
}

struct ErrorStats {
  int64_t cells = 0;
  int64_t wrong = 0;           // JFA distance != exact distance
  int64_t over_one_cell = 0;   // error > 1 cell
  double max_error_cells = 0;  // max (jfa - exact) / resolution
};

// Invariants of any distance field plus its error against the exact one. Cells with an exact
// distance above `only_below_m` are skipped (bounded variant).
ErrorStats CheckField(const OccupancyGrid& occ, const DistanceField& exact,
                      const DistanceField& got,
                      double only_below_m = std::numeric_limits<double>::infinity()) {
  const GridGeometry& g = occ.geometry;
  EXPECT_EQ(got.distance_m.geometry, g);
  EXPECT_EQ(got.nearest.geometry, g);
  ErrorStats s;
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      const int i = g.Index(x, y);
      const float d = got.distance_m.data[i];
      const int32_t n = got.nearest.data[i];
      if (occ.data[i]) {  // seeds: distance 0, nearest = itself
        EXPECT_EQ(d, 0.0f) << x << "," << y;
        EXPECT_EQ(n, i) << x << "," << y;
      }
      if (n < 0) {
        EXPECT_TRUE(std::isinf(d) && d > 0) << x << "," << y;
      } else {
        // a real obstacle cell that reproduces the stored distance
        EXPECT_LT(n, g.size());
        if (n >= g.size()) continue;
        EXPECT_EQ(occ.data[n], 1) << x << "," << y;
        const double dx = x - n % g.width, dy = y - n / g.width;
        EXPECT_NEAR(d, std::sqrt(dx * dx + dy * dy) * g.resolution_m, 1e-5 * (1 + d));
      }
      const double e = exact.distance_m.data[i];
      if (!(e <= only_below_m)) continue;
      ++s.cells;
      if (std::isinf(e)) {
        EXPECT_TRUE(std::isinf(d));
        continue;
      }
      EXPECT_FALSE(std::isinf(d)) << x << "," << y << " exact " << e;
      if (std::isinf(d)) continue;
      const double err = (d - e) / g.resolution_m;
      EXPECT_GE(err, -1e-4) << "below the exact distance at " << x << "," << y;
      if (err > 1e-4) ++s.wrong;
      if (err > 1.0) ++s.over_one_cell;
      s.max_error_cells = std::max(s.max_error_cells, err);
    }
  }
  return s;
}

// Error bounds per refinement level. Measured on llvmpipe over the fields below (0.1-5 %
// random obstacles, 37x100 .. 256^2; see the report): plain JFA gets at most 0.061 % of the
// cells wrong, 2 cells in 65536 by more than one cell, max error 1.53 cells (the textbook JFA
// failure: a seed whose Voronoi cell is "cut off" by two others at the coarse steps); JFA+1
// at most 0.0031 % wrong, max 0.70 cells; JFA+2 none. The bounds leave ~5-10x margin on the
// fractions and allow 2 cells / 1 cell of error for single outliers.
struct Bound {
  double wrong_fraction;          // cells whose distance differs at all
  double over_one_cell_fraction;  // cells off by more than one cell
  double max_error_cells;
};
constexpr Bound kBounds[3] = {{0.005, 0.0005, 2.0}, {0.001, 0.0, 1.0}, {0.0005, 0.0, 1.0}};

void ExpectJfaClose(const ErrorStats& s, const std::string& what, int refine) {
  std::printf("[ stats    ] %-40s cells %7lld wrong %5lld (%.4f %%) >1cell %lld max %.3f cells\n",
              what.c_str(), static_cast<long long>(s.cells), static_cast<long long>(s.wrong),
              s.cells ? 100.0 * s.wrong / s.cells : 0.0, static_cast<long long>(s.over_one_cell),
              s.max_error_cells);
  const Bound& b = kBounds[refine];
  EXPECT_LE(s.wrong, b.wrong_fraction * s.cells) << what;
  EXPECT_LE(s.over_one_cell, b.over_one_cell_fraction * s.cells) << what;
  EXPECT_LE(s.max_error_cells, b.max_error_cells) << what;
}

struct Case {
  int w, h;
  double density;
  uint32_t seed;
};

class JfaRandom : public ::testing::TestWithParam<Case> {};

TEST_P(JfaRandom, MatchesExactEdtWithinStatedError) {
  const Case c = GetParam();
  const OccupancyGrid occ = RandomGrid(c.w, c.h, c.density, c.seed);
  const DistanceField exact = cpu::EdtDistanceTransform().Compute(occ);
  for (int refine = 0; refine <= 2; ++refine) {
    GlesJfa jfa(Ctx(), {0.0, refine});
    const DistanceField got = jfa.Compute(occ);
    const int k = static_cast<int>(std::ceil(std::log2(std::max(c.w, c.h))));
    EXPECT_EQ(got.passes, std::max(1, k + refine));  // jumps + refinement (init, final fused)
    ExpectJfaClose(CheckField(occ, exact, got),
                   jfa.name() + " " + std::to_string(c.w) + "x" + std::to_string(c.h) +
                       " p=" + std::to_string(c.density),
                   refine);
  }
}

INSTANTIATE_TEST_SUITE_P(Fields, JfaRandom,
                         ::testing::Values(Case{64, 64, 0.01, 1}, Case{64, 64, 0.05, 2},
                                           Case{100, 37, 0.02, 3}, Case{100, 37, 0.002, 4},
                                           Case{256, 256, 0.001, 5}, Case{256, 256, 0.01, 6},
                                           Case{256, 256, 0.05, 7}, Case{37, 100, 0.01, 8}));

TEST(Jfa, SingleSeedIsExactEverywhere) {
  // One seed: every cell's nearest obstacle is the seed; the flood reaches all cells exactly.
  for (auto [w, h, sx, sy] :
       {std::tuple{64, 64, 0, 0}, std::tuple{100, 37, 71, 20}, std::tuple{256, 256, 255, 3}}) {
    OccupancyGrid occ = MakeGrid(w, h);
    occ.at(sx, sy) = 1;
    GlesJfa jfa(Ctx(), {});
    const DistanceField got = jfa.Compute(occ);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        ASSERT_EQ(got.nearest.at(x, y), occ.geometry.Index(sx, sy)) << x << "," << y;
        ASSERT_NEAR(got.distance_m.at(x, y), std::hypot(x - sx, y - sy) * 0.05, 1e-5);
      }
    }
  }
}

TEST(Jfa, TwoSeedsAndCorridor) {
  {  // two seeds: nearest is the closer one (the perpendicular bisector decides)
    OccupancyGrid occ = MakeGrid(100, 37);
    occ.at(10, 5) = 1;
    occ.at(80, 30) = 1;
    const DistanceField exact = cpu::EdtDistanceTransform().Compute(occ);
    GlesJfa jfa(Ctx(), {});
    const ErrorStats s = CheckField(occ, exact, jfa.Compute(occ));
    EXPECT_EQ(s.wrong, 0);  // two seeds: JFA is exact
  }
  {  // corridor: two walls at y = 10 and y = 30, distance = distance to the nearer wall
    OccupancyGrid occ = MakeGrid(64, 41);
    for (int x = 0; x < 64; ++x) occ.at(x, 10) = occ.at(x, 30) = 1;
    GlesJfa jfa(Ctx(), {});
    const DistanceField got = jfa.Compute(occ);
    for (int y = 0; y < 41; ++y) {
      for (int x = 0; x < 64; ++x) {
        const int d = y <= 20 ? std::abs(y - 10) : std::abs(y - 30);
        ASSERT_NEAR(got.distance_m.at(x, y), d * 0.05, 1e-5) << x << "," << y;
      }
    }
  }
}

TEST(Jfa, NoObstacleGivesInfinityAndMinusOne) {
  OccupancyGrid occ = MakeGrid(33, 17);
  GlesJfa jfa(Ctx(), {});
  const DistanceField got = jfa.Compute(occ);
  for (size_t i = 0; i < occ.data.size(); ++i) {
    EXPECT_TRUE(std::isinf(got.distance_m.data[i]));
    EXPECT_EQ(got.nearest.data[i], -1);
  }
}

TEST(Jfa, FactoryNamesAndErrors) {
  EXPECT_EQ(MakeDistanceTransform("gles-jfa", Ctx())->name(), "gles-jfa");
  EXPECT_EQ(MakeDistanceTransform("gles-jfa+2", Ctx())->name(), "gles-jfa+2");
  EXPECT_EQ(MakeDistanceTransform("gles-jfa-bounded", Ctx(), 0.55)->name(), "gles-jfa-bounded");
  EXPECT_THROW(MakeDistanceTransform("gles-jfa-bounded", Ctx(), 0.0), InputError);
  // Larger than GL_MAX_TEXTURE_SIZE: an InputError naming the limit.
  GlesJfa jfa(Ctx(), {});
  OccupancyGrid big = MakeGrid(Ctx()->caps().max_texture_size + 1, 1);
  try {
    jfa.Compute(big);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("GL_MAX_TEXTURE_SIZE"), std::string::npos) << e.what();
  }
}

// Bounded: exact-or-JFA distances up to max_distance_m (+1 cell), +inf beyond; the nav2 costmap
// with max_distance_m = inflation radius equals the exact one up to JFA's error.
class JfaBounded : public ::testing::TestWithParam<Case> {};

TEST_P(JfaBounded, CostmapMatchesExact) {
  const Case c = GetParam();
  const OccupancyGrid occ = RandomGrid(c.w, c.h, c.density, c.seed);
  const InflationParams p;  // 0.3 / 0.55 / 10 with 5 cm cells: r = 11 cells
  const DistanceField exact = cpu::EdtDistanceTransform().Compute(occ);
  const Costmap exact_cm = MakeCostmap(exact, p, "cpu-edt");
  for (int refine = 0; refine <= 1; ++refine) {
    GlesJfa jfa(Ctx(), {p.inflation_radius_m, refine});
    const DistanceField got = jfa.Compute(occ);
    // r = ceil(0.55 / 0.05) + 1 = 12 cells -> steps 16..1 = 5 jumps (for grids of >= 32 cells)
    EXPECT_EQ(jfa.JumpPasses(occ.geometry),
              std::min(5, static_cast<int>(std::ceil(std::log2(std::max(c.w, c.h))))));
    EXPECT_EQ(got.passes, std::max(1, jfa.JumpPasses(occ.geometry) + refine));
    const double keep_m = p.inflation_radius_m + occ.geometry.resolution_m;
    ExpectJfaClose(CheckField(occ, exact, got, keep_m),
                   jfa.name() + " " + std::to_string(c.w) + "x" + std::to_string(c.h), refine);
    int64_t beyond_wrong = 0;
    for (size_t i = 0; i < occ.data.size(); ++i) {
      // beyond the kept radius: +inf, never a finite wrong value
      if (exact.distance_m.data[i] > keep_m + 1e-6 && !std::isinf(got.distance_m.data[i])) {
        ++beyond_wrong;
      }
    }
    EXPECT_EQ(beyond_wrong, 0);
    const Costmap cm = MakeCostmap(got, p, jfa.name());
    int64_t differ = 0;
    for (size_t i = 0; i < occ.data.size(); ++i) differ += cm.nav2.data[i] != exact_cm.nav2.data[i];
    std::printf("[ stats    ] %s nav2 cells differing from exact: %lld of %zu\n",
                jfa.name().c_str(), static_cast<long long>(differ), occ.data.size());
    // A nav2 value can only differ where the distance does. Measured: at most 9 of 65536
    // cells (0.014 %, plain bounded JFA at 2 % density), 1 with JFA+1. Bound: 0.1 %.
    EXPECT_LE(differ, 0.001 * static_cast<double>(occ.data.size()));
  }
}

INSTANTIATE_TEST_SUITE_P(Fields, JfaBounded,
                         ::testing::Values(Case{64, 64, 0.01, 11}, Case{100, 37, 0.005, 12},
                                           Case{256, 256, 0.002, 13}, Case{256, 256, 0.02, 14}));

}  // namespace
}  // namespace articover::gpu
