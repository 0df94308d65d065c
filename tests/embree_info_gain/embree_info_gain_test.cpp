// experiments/embree_info_gain.h: Embree's per-pixel ray casting must count what the GLES
// backend counts (both sample the pixel centres): exactly on the analytic scenes of
// tests/info_gain (every silhouette on a pixel border), within a stated tolerance on the
// cupboard (texels on silhouettes and on coplanar ties).
#include "articover/experiments/embree_info_gain.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include "../common/gl_suite.h"
#include "../info_gain/test_worlds.h"
#include "articover/core/error.h"
#include "articover/gpu/context.h"
#include "articover/sim/loader.h"

namespace articover::experiments {
namespace {

using articover::testing::AddObstacle;
using articover::testing::AddRoi;
using articover::testing::AddSlider;
using articover::testing::Box;
using articover::testing::EmptyWorld;
using articover::testing::FacingMinusX;
using articover::testing::QuadWorld;

constexpr double kDeg = M_PI / 180.0;

gpu::InfoGainParams Params640() {
  gpu::InfoGainParams p;
  p.width_px = 640;
  p.height_px = 480;
  return p;
}

Iso3 At(const Vec3& p, double yaw_deg = 0.0, double pitch_deg = 0.0) {
  return gpu::CameraPoseYawPitch(p, yaw_deg * kDeg, pitch_deg * kDeg);
}

class EmbreeInfoGainTest : public articover::testing::GlSuite {};

#if defined(ARTICOVER_HAVE_EMBREE)

TEST_F(EmbreeInfoGainTest, AnalyticScenesCountExactly) {
  EXPECT_TRUE(EmbreeInfoGainAvailable());
  EXPECT_FALSE(EmbreeVersion().empty());
  World w = QuadWorld();
  {
    EmbreeInfoGain ig(w, Params640());
    EXPECT_EQ(ig.name(), "embree-raycast");
    EXPECT_EQ(ig.Evaluate(At(Vec3::Zero())), 10000);
    EXPECT_EQ(ig.Evaluate(At(Vec3::Zero(), 180.0)), 0);   // looking away
    EXPECT_EQ(ig.Evaluate(At(Vec3(4, 0, 0), 180.0)), 0);  // its back side
  }
  {
    gpu::InfoGainParams p = Params640();
    p.far_m = 1.9;
    EmbreeInfoGain ig(w, p);
    EXPECT_EQ(ig.Evaluate(At(Vec3::Zero())), 0);  // beyond the sensing range
  }
  // Half hidden by a box whose edge lies in a plane through the camera centre.
  World half = QuadWorld();
  AddObstacle(half, Box(Vec3(1.0, 0.0, -1.0), Vec3(1.2, 1.0, 1.0)));
  EXPECT_EQ(EmbreeInfoGain(half, Params640()).Evaluate(At(Vec3::Zero())), 5000);
  // An ROI hides the half of another ROI behind it; only the front one's texels count there.
  World two = QuadWorld();
  AddRoi(two, FacingMinusX(1.0, 0.0, 0.25, -0.25, 0.25), 100.0, "front");
  EXPECT_EQ(EmbreeInfoGain(two, Params640()).Evaluate(At(Vec3::Zero())), 5000 + 1250);
}

TEST_F(EmbreeInfoGainTest, SensingRangeIsEuclideanLikeTheGlesBackend) {
  World w = QuadWorld();
  gpu::InfoGainParams p = Params640();
  p.far_m = 2.1;
  p.mode = gpu::IgMode::kPixels;  // Embree samples pixel centres, as the paper's counting
  gpu::InfoGain gles(*ctx_, w, p);
  EmbreeInfoGain ig(w, p);
  // Same pixel centres: only texels whose pixels straddle the range circle may differ.
  EXPECT_NEAR(ig.Evaluate(At(Vec3::Zero())), gles.Evaluate(At(Vec3::Zero())), 20);
}

TEST_F(EmbreeInfoGainTest, EvaluateCommitCoverageAndArticulation) {
  World w = QuadWorld();
  const int slider = AddSlider(w, "slider", Vec3::UnitY(), 2.0);
  AddObstacle(w, Box(Vec3(1.0, 0.0, -1.0), Vec3(1.2, 1.0, 1.0)), slider);
  EmbreeInfoGain ig(w, Params640(), 1e-4, 3);
  EXPECT_EQ(ig.threads(), 3);
  WorldState closed = WorldState::Initial(w), open = closed;
  open.articulation[0] = 1.0;
  const Iso3 X = At(Vec3::Zero());
  ig.SetState(open);
  EXPECT_EQ(ig.Evaluate(X), 10000);
  EXPECT_EQ(ig.Coverage().ObservedTexels(), 0);
  ig.SetState(closed);
  EXPECT_EQ(ig.Commit(X), 5000);
  EXPECT_EQ(ig.Coverage().ObservedTexels(), 5000);
  ig.SetState(open);
  EXPECT_EQ(ig.Evaluate(X), 5000);
  EXPECT_EQ(ig.EvaluateBatch({X, X, At(Vec3::Zero(), 180.0)}),
            (std::vector<int64_t>{5000, 5000, 0}));
  ig.SetCoverage(CoverageState::Empty(w));
  EXPECT_EQ(ig.Evaluate(X), 10000);
  CoverageState bad;
  EXPECT_THROW(ig.SetCoverage(bad), InputError);
}

TEST_F(EmbreeInfoGainTest, AgreesWithTheGlesBackendOnTheCupboard) {
  const World world =
      LoadWorld(std::string(ARTICOVER_SOURCE_DIR) + "/worlds/cupboard/cupboard.yaml");
  gpu::InfoGainParams p;
  p.width_px = 160;
  p.height_px = 120;
  p.mode = gpu::IgMode::kPixels;  // Embree samples pixel centres, as the paper's counting
  gpu::InfoGain gles(*ctx_, world, p);
  EmbreeInfoGain ig(world, p);
  const gpu::OrientationSamples samples = gpu::OrientationSamples::ForRobot(world.robot);
  for (const double door : {0.0, 1.0}) {
    WorldState s = WorldState::Initial(world);
    if (!s.articulation.empty()) s.articulation[0] = door;
    gles.SetState(s);
    ig.SetState(s);
    const Vec3 at(s.base.x, s.base.y, s.camera_height_m);
    std::vector<Iso3> poses;
    for (double yaw : samples.Yaws())
      for (double pitch : samples.Pitches())
        poses.push_back(gpu::CameraPoseYawPitch(at, yaw, pitch));
    const std::vector<int64_t> a = gles.EvaluateBatch(poses), b = ig.EvaluateBatch(poses);
    int64_t sum_a = 0, sum_b = 0;
    for (size_t k = 0; k < poses.size(); ++k) {
      SCOPED_TRACE(::testing::Message() << "door " << door << ", pose " << k);
      sum_a += a[k];
      sum_b += b[k];
      // Per view: texels on silhouettes and coplanar ties, 2 % of the view's gain + 3.
      EXPECT_LE(std::abs(a[k] - b[k]), 0.02 * double(a[k]) + 3.0) << a[k] << " vs " << b[k];
    }
    // Closed, the cupboard hides its ROIs; open, some views must see them.
    if (door == 1.0) {
      EXPECT_GT(sum_a, 1000) << "the open cupboard's ROIs must be in some view";
    }
    EXPECT_LE(std::abs(sum_a - sum_b), 0.005 * double(sum_a) + 3.0) << sum_a << " vs " << sum_b;
  }
}

#else  // !ARTICOVER_HAVE_EMBREE

TEST_F(EmbreeInfoGainTest, WithoutEmbreeTheBaselineSaysSo) {
  EXPECT_FALSE(EmbreeInfoGainAvailable());
  EXPECT_THROW(EmbreeInfoGain(QuadWorld(), Params640()), EnvironmentError);
}

#endif

}  // namespace
}  // namespace articover::experiments
