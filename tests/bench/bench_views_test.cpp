// The views behind the bench's floors and rasterisation bounds
// (experiments/src/bench/bench_internal.h): which triangles reach a view, which face it, and where
// their corners land in clip space, against closed-form values on one-quad and one-box worlds;
// and RasterBound on the context.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "../../experiments/src/bench/bench_internal.h"
#include "../info_gain/test_worlds.h"
#include "articover/gpu/context.h"

namespace articover::experiments::bench {
namespace {

using testing::AddObstacle;
using testing::Box;
using testing::EmptyWorld;
using testing::Quad;

// A camera at the origin looking along +x (x forward, y left, z up), 90 x 60 degrees.
CountView Camera() {
  CountView v;
  v.tan_y = 1.0;
  v.tan_z = std::tan(M_PI / 6.0);
  v.near_m = 0.1;
  v.far_m = 10.0;
  return v;
}

TEST(BenchViewsTest, QuadFacingTheCameraLandsWhereThePerspectiveSays) {
  World w = EmptyWorld();
  // At x = 2, counter-clockwise seen from the camera (from -x): a front face.
  AddObstacle(w,
              Quad(Vec3(2, 0.5, -0.5), Vec3(2, -0.5, -0.5), Vec3(2, -0.5, 0.5), Vec3(2, 0.5, 0.5)));
  const WorldState s = WorldState::Initial(w);
  std::vector<float> clip;
  EXPECT_EQ(TrianglesInView(w, s, Camera(), &clip), 2.0);
  ASSERT_EQ(clip.size(), 24u);  // 2 triangles x 3 corners x (x, y, z, w)
  EXPECT_EQ(Triangles({clip, clip}), 4.0);
  const CountView v = Camera();
  const double n = v.near_m, f = v.far_m;
  const double z_ndc = (f + n) / (f - n) - 2.0 * f * n / ((f - n) * 2.0);
  // Corner 0, (2, 0.5, -0.5): left of the axis (y > 0) is screen left, below is screen down.
  EXPECT_NEAR(clip[0] / clip[3], -0.5 / 2.0 / v.tan_y, 1e-6);
  EXPECT_NEAR(clip[1] / clip[3], -0.5 / 2.0 / v.tan_z, 1e-6);
  EXPECT_NEAR(clip[2] / clip[3], z_ndc, 1e-6);
  EXPECT_NEAR(clip[3], 2.0, 1e-6);
  // Corner 2 of the first triangle, (2, -0.5, 0.5): screen right and up.
  EXPECT_NEAR(clip[8] / clip[11], 0.5 / 2.0 / v.tan_y, 1e-6);
  EXPECT_NEAR(clip[9] / clip[11], 0.5 / 2.0 / v.tan_z, 1e-6);
}

TEST(BenchViewsTest, BackFacesCountInTheViewButNotInTheBound) {
  World w = EmptyWorld();
  // The same quad wound the other way: it reaches the view but faces away.
  AddObstacle(w,
              Quad(Vec3(2, 0.5, 0.5), Vec3(2, -0.5, 0.5), Vec3(2, -0.5, -0.5), Vec3(2, 0.5, -0.5)));
  std::vector<float> clip;
  EXPECT_EQ(TrianglesInView(w, WorldState::Initial(w), Camera(), &clip), 2.0);
  EXPECT_TRUE(clip.empty());
}

TEST(BenchViewsTest, TrianglesOutsideTheFrustumAreLeftOut) {
  World w = EmptyWorld();
  AddObstacle(w, Box(Vec3(-3, -0.2, -0.2), Vec3(-2, 0.2, 0.2)));  // behind the camera
  AddObstacle(w, Box(Vec3(11, -0.2, -0.2), Vec3(12, 0.2, 0.2)));  // beyond far
  AddObstacle(w, Box(Vec3(1, 3, -0.2), Vec3(1.5, 3.5, 0.2)));     // left of the 90-degree FOV
  std::vector<float> clip;
  EXPECT_EQ(TrianglesInView(w, WorldState::Initial(w), Camera(), &clip), 0.0);
  EXPECT_TRUE(clip.empty());
}

TEST(BenchViewsTest, CubeFacesSeeABoxOnlyThroughTheirOwnFaceAndOnlyItsNearSide) {
  World w = EmptyWorld();
  // A closed box on the -x axis: all 12 triangles inside the -x face's frustum, 2 facing the
  // centre (its +x side); the -x face view is mirrored (det R = -1), which must not flip that.
  AddObstacle(w, Box(Vec3(-3, -0.2, -0.2), Vec3(-2, 0.2, 0.2)));
  const WorldState s = WorldState::Initial(w);
  gpu::PanoramaParams p;
  p.near_m = 0.05;
  p.far_m = 10.0;
  for (int f = 0; f < 6; ++f) {
    SCOPED_TRACE(f);
    std::vector<float> clip;
    const double n = TrianglesInView(w, s, FaceView(f, Vec3::Zero(), p), &clip);
    EXPECT_EQ(n, f == 1 ? 12.0 : 0.0);
    EXPECT_EQ(clip.size() / 12, f == 1 ? 2u : 0u);
    for (size_t k = 0; k < clip.size(); k += 4) {
      EXPECT_NEAR(clip[k + 3], 2.0, 1e-6);  // the near side lies at distance 2 along the axis
      EXPECT_LE(std::abs(clip[k] / clip[k + 3]), 0.1 + 1e-6);
      EXPECT_LE(std::abs(clip[k + 1] / clip[k + 3]), 0.1 + 1e-6);
    }
  }
}

TEST(BenchViewsTest, RasterBoundMeasuresOnTheContext) {
  const auto ctx = gpu::GlContext::Create();  // a GL test: no context is a failure
  ctx->MakeCurrent();
  // Two views: a full-screen pair of triangles, and nothing.
  const std::vector<float> full = {-1, -1, 0, 1, 1, -1, 0, 1, 1,  1, 0, 1,
                                   -1, -1, 0, 1, 1, 1,  0, 1, -1, 1, 0, 1};
  RasterBound bound(64, 48, {full, {}});
  const RasterBound::Result r = bound.Measure(3, 10, 1e9);
  ASSERT_TRUE(r.ok) << r.note;
  EXPECT_GT(r.ms, 0.0);
  EXPECT_EQ(r.runs, 10);  // the budget never ran out: max_runs
  const RasterBound::Result quick = bound.Measure(3, 10, 0.0);
  ASSERT_TRUE(quick.ok) << quick.note;
  EXPECT_EQ(quick.runs, 3);  // no budget: min_runs
}

// Section "process" times whole child processes: the wall time of one that succeeds, an error
// naming the command for one that fails or cannot be started.
TEST(BenchViewsTest, ChildProcessIsTimedAndItsFailureReported) {
  EXPECT_GE(TimeChildProcess("/bin/sh", {"-c", "exit 0"}), 0.0);
  EXPECT_THROW(TimeChildProcess("/bin/sh", {"-c", "exit 3"}), std::runtime_error);
  EXPECT_THROW(TimeChildProcess("/nonexistent/articover", {"plan"}), std::runtime_error);
}

}  // namespace
}  // namespace articover::experiments::bench
