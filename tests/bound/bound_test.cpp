// The coverable bound on the cupboard: the closed cupboard hides its shelves, the open sliding
// door shows all of them; the cache is keyed by world and parameters; a world whose ROI no
// camera can observe has a bound of 0 and a message instead of a division by zero.
#include "articover/experiments/bound.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <unistd.h>

#include "../common/gl_suite.h"
#include "articover/core/error.h"
#include "articover/sim/loader.h"

namespace articover::experiments {
namespace {

namespace fs = std::filesystem;

const std::string kCupboard = std::string(ARTICOVER_SOURCE_DIR) + "/worlds/cupboard/cupboard.yaml";

class BoundTest : public articover::testing::GlSuite {
 protected:
  void SetUp() override {
    cache_ = fs::temp_directory_path() / ("articover_bound_test_" + std::to_string(::getpid()));
    fs::remove_all(cache_);
    ::setenv("ARTICOVER_CACHE_DIR", cache_.c_str(), 1);
  }
  void TearDown() override { fs::remove_all(cache_); }
  fs::path cache_;
};

TEST_F(BoundTest, CupboardIsCoverableOnlyWithTheDoorOpen) {
  const World w = LoadWorld(kCupboard);
  const Bound b = ComputeBound(w, *ctx_, BoundParams{});
  EXPECT_EQ(b.total_texels, w.TotalRoiTexels());
  ASSERT_EQ(b.configurations.size(), 2u);  // closed, sliding_door=1
  EXPECT_EQ(b.configurations[0].label, "closed");
  // Closed, the door hides the shelves but for a few texels at its edges.
  EXPECT_LT(b.configurations[0].new_texels, b.total_texels / 50);
  EXPECT_GT(b.configurations[1].new_texels, b.total_texels * 9 / 10);
  EXPECT_EQ(b.configurations[0].new_texels + b.configurations[1].new_texels, b.coverable_texels);
  EXPECT_GE(b.coverable_texels, b.total_texels * 99 / 100);
  EXPECT_LE(b.coverable_texels_coarse, b.coverable_texels);
  int64_t sum = 0;
  for (int64_t n : b.roi_coverable) sum += n;
  EXPECT_EQ(sum, b.coverable_texels);
  EXPECT_EQ(b.mask.ObservedTexels(), b.coverable_texels);
}

TEST_F(BoundTest, WrittenBoundReadsBackAndTheCacheIsKeyed) {
  const World w = LoadWorld(kCupboard);
  BoundParams p;
  p.spacing_m = 0.5;
  bool cached = true;
  const Bound a = CachedBound(w, *ctx_, p, &cached);
  EXPECT_FALSE(cached);
  const Bound again = CachedBound(w, *ctx_, p, &cached);
  EXPECT_TRUE(cached);
  EXPECT_EQ(again.coverable_texels, a.coverable_texels);
  EXPECT_EQ(again.mask.observed, a.mask.observed);
  // Other parameters, another key: computed, never the cached entry.
  BoundParams q = p;
  q.max_incidence_deg = 40.0;
  EXPECT_NE(BoundKey(w, q), BoundKey(w, p));
  const Bound steep = CachedBound(w, *ctx_, q, &cached);
  EXPECT_FALSE(cached);
  EXPECT_LT(steep.coverable_texels, a.coverable_texels);
  // Another world (a changed camera range), another key.
  World near = w;
  near.robot.camera.far_m = 1.0;
  EXPECT_NE(BoundKey(near, p), BoundKey(w, p));
  // A damaged entry is recomputed, not used.
  const fs::path entry = cache_ / "bounds" / BoundKey(w, p) / "bound.json";
  ASSERT_TRUE(fs::exists(entry));
  { std::ofstream(entry) << "{ not json"; }
  const Bound recomputed = CachedBound(w, *ctx_, p, &cached);
  EXPECT_FALSE(cached);
  EXPECT_EQ(recomputed.coverable_texels, a.coverable_texels);
  EXPECT_THROW(ReadBound(cache_ / "missing", w), InputError);
}

TEST_F(BoundTest, UncoverableWorldHasZeroAndAMessage) {
  World w = LoadWorld(kCupboard);
  w.robot.camera.near_m = 0.01;
  w.robot.camera.far_m = 0.02;  // the camera senses nothing at the cupboard
  BoundParams p;
  p.spacing_m = 0.5;
  const Bound b = ComputeBound(w, *ctx_, p);
  EXPECT_EQ(b.coverable_texels, 0);
  EXPECT_GT(b.total_texels, 0);
  EXPECT_NE(UncoverableMessage(w).find("coverage_of_coverable is undefined"), std::string::npos);
  BoundParams bad;
  bad.spacing_m = 0.0;
  EXPECT_THROW(ComputeBound(w, *ctx_, bad), InputError);
}

// An open door can cut the room in two (the kitchen's fridge door does): the robot still reaches
// the far side by going there with everything closed and opening the door from there, so the
// lattice of the open configuration keeps the cells it cuts off.
TEST_F(BoundTest, AnOpenDoorThatCutsTheRoomKeepsTheCellsBehindIt) {
  const World w = LoadWorld(std::string(ARTICOVER_SOURCE_DIR) + "/worlds/kitchen/kitchen.yaml");
  BoundParams p;
  p.spacing_m = 0.5;
  p.height_samples = 1;
  p.face_px = 32;
  const Bound b = ComputeBound(w, *ctx_, p);
  int closed = -1, fridge = -1;
  for (const BoundConfiguration& c : b.configurations) {
    if (c.label == "closed") closed = c.positions;
    if (c.label == "fridge_door=1") fridge = c.positions;
  }
  ASSERT_GT(closed, 0);
  // Reachable from the start with the door open, only the left half of the kitchen: 58 % of
  // the closed configuration's positions at 0.25 m.
  EXPECT_GE(fridge, 0.8 * closed) << "fridge_door=1 used " << fridge << " of " << closed;
}

}  // namespace
}  // namespace articover::experiments
