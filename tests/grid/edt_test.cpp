// cpu-edt against a brute-force exact EDT (min over all obstacle cells), on hand-made and random
// fields; nearest must be an obstacle cell that reproduces the distance.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <thread>
#include <utility>
#include <vector>

#include "articover/gpu/costmap.h"
#include "cpu/cpu_backends.h"

namespace articover::gpu {
namespace {

OccupancyGrid MakeGrid(int w, int h, double res = 0.05) {
  GridGeometry g;
  g.width = w;
  g.height = h;
  g.resolution_m = res;
  g.origin_m = {-1.0, 2.0};
  return OccupancyGrid(g, 0);
}

/// A w x h grid with each cell occupied with probability p.
OccupancyGrid RandomGrid(int w, int h, double p, std::mt19937& rng) {
  OccupancyGrid occ = MakeGrid(w, h);
  std::bernoulli_distribution bit(p);
  for (auto& c : occ.data) c = bit(rng) ? 1 : 0;
  return occ;
}

std::vector<int64_t> BruteForceD2(const OccupancyGrid& occ) {
  const int w = occ.width(), h = occ.height();
  std::vector<int> obstacles;
  for (int i = 0; i < w * h; ++i) {
    if (occ.data[i]) obstacles.push_back(i);
  }
  std::vector<int64_t> d2(static_cast<size_t>(w) * h, std::numeric_limits<int64_t>::max());
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      for (int o : obstacles) {
        const int64_t dx = x - o % w, dy = y - o / w;
        d2[y * w + x] = std::min(d2[y * w + x], dx * dx + dy * dy);
      }
    }
  }
  return d2;
}

// Checks ComputeSquaredEdt and EdtDistanceTransform against brute force, cell by cell.
void ExpectExact(const OccupancyGrid& occ, int threads = 0) {
  const int w = occ.width(), h = occ.height();
  const std::vector<int64_t> want = BruteForceD2(occ);
  const cpu::SquaredEdt sq = cpu::ComputeSquaredEdt(occ, threads);
  cpu::EdtDistanceTransform edt(threads);
  const DistanceField f = edt.Compute(occ);
  ASSERT_EQ(f.distance_m.geometry, occ.geometry);
  ASSERT_EQ(f.nearest.geometry, occ.geometry);
  EXPECT_EQ(f.passes, 2);
  for (int i = 0; i < w * h; ++i) {
    SCOPED_TRACE(::testing::Message()
                 << "cell (" << i % w << ", " << i / w << ") of " << w << "x" << h);
    ASSERT_EQ(sq.d2[i], want[i]);
    ASSERT_EQ(f.nearest.data[i], sq.nearest[i]);
    if (want[i] == std::numeric_limits<int64_t>::max()) {
      ASSERT_EQ(sq.nearest[i], -1);
      ASSERT_TRUE(std::isinf(f.distance_m.data[i]));
      continue;
    }
    const int n = sq.nearest[i];
    ASSERT_GE(n, 0);
    ASSERT_LT(n, w * h);
    ASSERT_EQ(occ.data[n], 1) << "nearest is not an obstacle";
    const int64_t dx = i % w - n % w, dy = i / w - n / w;
    ASSERT_EQ(dx * dx + dy * dy, want[i]) << "nearest does not reproduce the distance";
    ASSERT_EQ(f.distance_m.data[i], static_cast<float>(std::sqrt(static_cast<double>(want[i])) *
                                                       occ.geometry.resolution_m));
  }
}

TEST(EdtTest, SingleSeed) {
  OccupancyGrid occ = MakeGrid(9, 7);
  occ.at(3, 2) = 1;
  ExpectExact(occ);
  const DistanceField f = cpu::EdtDistanceTransform().Compute(occ);
  EXPECT_EQ(f.distance_m.at(3, 2), 0.0f);
  EXPECT_FLOAT_EQ(f.distance_m.at(6, 6), static_cast<float>(5 * 0.05));  // 3-4-5 triangle
  EXPECT_EQ(f.nearest.at(8, 0), occ.geometry.Index(3, 2));
}

TEST(EdtTest, TwoSeeds) {
  OccupancyGrid occ = MakeGrid(20, 11);
  occ.at(2, 5) = 1;
  occ.at(17, 5) = 1;
  ExpectExact(occ);
  const DistanceField f = cpu::EdtDistanceTransform().Compute(occ);
  EXPECT_EQ(f.nearest.at(5, 0), occ.geometry.Index(2, 5));
  EXPECT_EQ(f.nearest.at(14, 10), occ.geometry.Index(17, 5));
}

TEST(EdtTest, Corridor) {
  OccupancyGrid occ = MakeGrid(40, 9);
  for (int x = 0; x < 40; ++x) {
    occ.at(x, 0) = 1;
    occ.at(x, 8) = 1;
  }
  ExpectExact(occ);
  const DistanceField f = cpu::EdtDistanceTransform().Compute(occ);
  for (int x = 0; x < 40; ++x) EXPECT_FLOAT_EQ(f.distance_m.at(x, 4), 4 * 0.05f);
}

TEST(EdtTest, AllFreeIsInfinite) {
  const OccupancyGrid occ = MakeGrid(13, 5);
  const DistanceField f = cpu::EdtDistanceTransform().Compute(occ);
  for (size_t i = 0; i < occ.data.size(); ++i) {
    EXPECT_TRUE(std::isinf(f.distance_m.data[i]) && f.distance_m.data[i] > 0);
    EXPECT_EQ(f.nearest.data[i], -1);
  }
}

TEST(EdtTest, AllOccupiedIsZero) {
  OccupancyGrid occ = MakeGrid(6, 17);
  for (auto& c : occ.data) c = 1;
  ExpectExact(occ);
  const DistanceField f = cpu::EdtDistanceTransform().Compute(occ);
  for (size_t i = 0; i < occ.data.size(); ++i) {
    EXPECT_EQ(f.distance_m.data[i], 0.0f);
    EXPECT_EQ(f.nearest.data[i], static_cast<int>(i));
  }
}

TEST(EdtTest, DegenerateShapes) {
  OccupancyGrid row = MakeGrid(31, 1);
  row.at(7, 0) = 1;
  row.at(30, 0) = 1;
  ExpectExact(row);
  OccupancyGrid col = MakeGrid(1, 29);
  col.at(0, 28) = 1;
  ExpectExact(col);
  OccupancyGrid one = MakeGrid(1, 1);
  ExpectExact(one);
  one.at(0, 0) = 1;
  ExpectExact(one);
  const DistanceField empty = cpu::EdtDistanceTransform().Compute(MakeGrid(0, 0));
  EXPECT_TRUE(empty.distance_m.data.empty());
}

TEST(EdtTest, RandomFieldsMatchBruteForce) {
  std::mt19937 rng(12345);
  const int sizes[][2] = {{37, 53}, {53, 37}, {64, 64}, {1, 40}, {17, 3}, {100, 7}};
  const double densities[] = {0.001, 0.02, 0.2, 0.7};
  for (const auto& s : sizes) {
    for (double p : densities) {
      SCOPED_TRACE(::testing::Message() << s[0] << "x" << s[1] << " density " << p);
      ExpectExact(RandomGrid(s[0], s[1], p, rng));
    }
  }
}

TEST(EdtTest, SparseSeedsFarApart) {
  // Few seeds, long parabola envelopes with many ties (equidistant cells).
  OccupancyGrid occ = MakeGrid(61, 45);
  occ.at(0, 0) = 1;
  occ.at(60, 44) = 1;
  occ.at(30, 22) = 1;
  occ.at(60, 0) = 1;
  ExpectExact(occ);
}

TEST(EdtTest, SidesPastThe32BitRangeMatchBruteForce) {
  // Up to 32767 cells a side the transform runs in int32, beyond in int64: both sides of the
  // switch, with squared distances up to ~1.6e9 (threaded: these grids have > 128^2 cells).
  for (const auto& [w, h] :
       {std::pair{32767, 1}, std::pair{32768, 1}, std::pair{40000, 3}, std::pair{3, 40000}}) {
    SCOPED_TRACE(::testing::Message() << w << "x" << h);
    OccupancyGrid occ = MakeGrid(w, h);
    occ.at(0, 0) = 1;
    if (h > 1) occ.at(w - 1, h - 1) = 1;
    ExpectExact(occ);
    ExpectExact(occ, 2);
  }
}

TEST(EdtTest, ConcurrentCallersGetTheSameResults) {
  // The helper threads serve one transform at a time; a caller that finds them busy starts its
  // own threads. Four callers at once, each threaded, must all get the single-threaded result.
  std::mt19937 rng(11);
  const OccupancyGrid occ = RandomGrid(181, 160, 0.02, rng);
  const cpu::SquaredEdt want = cpu::ComputeSquaredEdt(occ, 1);
  std::vector<int> mismatches(4, 0);
  std::vector<std::thread> callers;
  for (int c = 0; c < 4; ++c) {
    callers.emplace_back([&, c] {
      cpu::EdtDistanceTransform edt(2);
      DistanceField f;
      for (int k = 0; k < 20; ++k) {
        const cpu::SquaredEdt got = cpu::ComputeSquaredEdt(occ, 2 + c % 2);
        mismatches[c] += got.d2 != want.d2 || got.nearest != want.nearest;
        edt.ComputeInto(occ, f);
        mismatches[c] += f.nearest.data != want.nearest;
      }
    });
  }
  for (auto& t : callers) t.join();
  EXPECT_EQ(mismatches, std::vector<int>(4, 0));
}

TEST(EdtTest, ThreadCountDoesNotChangeResults) {
  std::mt19937 rng(7);
  const OccupancyGrid occ = RandomGrid(203, 150, 0.01, rng);
  const cpu::SquaredEdt one = cpu::ComputeSquaredEdt(occ, 1);
  for (int threads : {2, 3, 4, 7}) {
    const cpu::SquaredEdt many = cpu::ComputeSquaredEdt(occ, threads);
    EXPECT_EQ(many.d2, one.d2) << threads << " threads";
    EXPECT_EQ(many.nearest, one.nearest) << threads << " threads";
  }
  ExpectExact(occ, 3);
}

}  // namespace
}  // namespace articover::gpu
