// The observation model of docs/observation.md (Alg. 4 in texels mode): closed forms that show
// the count is independent of the render resolution, the incidence limit, and the GLES backend
// against the ray-casting oracle on the shipped worlds at the planner's and the observation's
// resolutions (within 1 % of the texels).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "../common/gl_suite.h"
#include "articover/core/error.h"
#include "articover/gpu/context.h"
#include "articover/gpu/info_gain.h"
#include "articover/gpu/navigation.h"
#include "articover/sim/loader.h"
#include "test_worlds.h"

namespace articover::gpu {
namespace {

using articover::testing::AddObstacle;
using articover::testing::Box;
using articover::testing::QuadWorld;

constexpr double kDeg = M_PI / 180.0;

class ObservationTest : public articover::testing::GlSuite {};

InfoGainParams Params(int w, int h, IgMode mode = IgMode::kTexels) {
  InfoGainParams p;
  p.width_px = w;
  p.height_px = h;
  p.mode = mode;
  return p;
}

Iso3 At(const Vec3& p, double yaw_deg = 0.0, double pitch_deg = 0.0) {
  return CameraPoseYawPitch(p, yaw_deg * kDeg, pitch_deg * kDeg);
}

// The 1 m quad at x = 2 (100 x 100 texels of 1 cm) from far away: at 8 m with a 60 degree
// camera a 40 x 30 render puts one pixel on 23 cm, so the paper's pixel counting sees a few
// dozen texels; the texel centres are all in view, so texels mode counts all 10000 at every
// resolution.
TEST_F(ObservationTest, CountDoesNotDependOnTheResolutionInTheOpen) {
  World w = QuadWorld();
  w.robot.camera.far_m = 10.0;
  const Iso3 X = At(Vec3(-6.0, 0.0, 0.0));
  for (auto [wp, hp] : {std::pair{40, 30}, {160, 120}, {640, 480}}) {
    SCOPED_TRACE(std::to_string(wp) + "x" + std::to_string(hp));
    InfoGain texels(*ctx_, w, Params(wp, hp));
    InfoGainRaycast oracle(w, Params(wp, hp));
    EXPECT_EQ(texels.Evaluate(X), 10000);
    EXPECT_EQ(oracle.Evaluate(X), 10000);
  }
  InfoGain coarse_pixels(*ctx_, w, Params(40, 30, IgMode::kPixels));
  InfoGain fine_pixels(*ctx_, w, Params(640, 480, IgMode::kPixels));
  const int64_t coarse = coarse_pixels.Evaluate(X), fine = fine_pixels.Evaluate(X);
  EXPECT_LT(coarse, 100);
  EXPECT_GT(fine, 4 * coarse);
  EXPECT_LT(fine, 10000);
}

// A camera 2 m in front of the quad's plane and `lateral` to the side sees its texel centres
// at incidence atan(lateral / 2) (the quad spans 1 m, so the angles spread around that).
int64_t ClosedFormAtIncidence(double lateral_m, double max_incidence_deg) {
  int64_t n = 0;
  for (int j = 0; j < 100; ++j) {
    for (int i = 0; i < 100; ++i) {
      const double y = -0.5 + (i + 0.5) / 100.0, z = -0.5 + (j + 0.5) / 100.0;
      const Vec3 to_cam = Vec3(0.0, lateral_m, 0.0) - Vec3(2.0, y, z);
      const double cos_inc = -to_cam.x() / to_cam.norm();  // the normal is -X
      n += cos_inc > std::cos(max_incidence_deg * kDeg) ? 1 : 0;
    }
  }
  return n;
}

TEST_F(ObservationTest, IncidenceLimitIsPerTexelCentre) {
  World w = QuadWorld();
  w.robot.camera.far_m = 12.0;
  w.robot.camera.fov_h_rad = 100 * kDeg;
  // From y = 6 the texels are seen at 70-73 degrees: all count at the default 75 degree
  // limit, none at 60, part of them at 71.57.
  const double lateral = 6.0;
  const double yaw = std::atan2(-lateral, 2.0) / kDeg;
  const Iso3 X = At(Vec3(0.0, lateral, 0.0), yaw);
  for (double limit : {75.0, 71.57, 60.0}) {
    SCOPED_TRACE(limit);
    InfoGainParams p = Params(320, 240);
    p.max_incidence_deg = limit;
    InfoGain ig(*ctx_, w, p);
    InfoGainRaycast oracle(w, p);
    const int64_t expected = ClosedFormAtIncidence(lateral, limit);
    EXPECT_EQ(oracle.Evaluate(X), expected);
    EXPECT_EQ(ig.Evaluate(X), expected);
  }
  EXPECT_EQ(ClosedFormAtIncidence(lateral, 75.0), 10000);
  EXPECT_EQ(ClosedFormAtIncidence(lateral, 60.0), 0);
}

// A surface seen obliquely at a low resolution: the depth of one pixel changes by several
// centimetres across it, which a plain depth comparison with a small tolerance would take for
// occlusion of the surface by itself. The plane test counts every texel.
TEST_F(ObservationTest, ObliqueSurfaceDoesNotHideItself) {
  World w = QuadWorld();
  w.robot.camera.far_m = 12.0;
  const Iso3 X = At(Vec3(0.0, 4.5, 0.0), std::atan2(-4.5, 2.0) / kDeg);
  InfoGainParams p = Params(80, 60);
  InfoGain ig(*ctx_, w, p);
  InfoGainRaycast oracle(w, p);
  const int64_t expected = ClosedFormAtIncidence(4.5, 75.0);
  ASSERT_GT(expected, 9000);
  EXPECT_EQ(oracle.Evaluate(X), expected);
  EXPECT_EQ(ig.Evaluate(X), expected);
}

// A thin occluder (0.5 mm) 1 cm in front of the quad hides what is behind it (the tolerance is 2 mm
// + 0.2 % of the distance); one 1 mm in front (a sticker on the wall) does not.
TEST_F(ObservationTest, OcclusionTolerance) {
  for (double gap : {0.01, 0.001}) {
    SCOPED_TRACE(gap);
    World w = QuadWorld();
    AddObstacle(w, Box(Vec3(2.0 - gap - 0.0005, 0.0, -1.0), Vec3(2.0 - gap, 1.0, 1.0)));
    InfoGain ig(*ctx_, w, Params(160, 120));
    InfoGainRaycast oracle(w, Params(160, 120));
    const int64_t expected = gap > 0.005 ? 5000 : 10000;
    EXPECT_EQ(oracle.Evaluate(At(Vec3::Zero())), expected);
    EXPECT_NEAR(double(ig.Evaluate(At(Vec3::Zero()))), double(expected), 0.01 * expected);
  }
}

TEST_F(ObservationTest, BadModeAndLimitsAreInputErrors) {
  EXPECT_THROW(ParseIgMode("rays"), InputError);
  EXPECT_EQ(ParseIgMode("pixels"), IgMode::kPixels);
  EXPECT_EQ(IgModeName(ParseIgMode("texels")), "texels");
  World w = QuadWorld();
  InfoGainParams p;
  p.max_incidence_deg = 95.0;
  EXPECT_THROW(p.Resolve(w), InputError);
  p.max_incidence_deg = 75.0;
  p.occlusion_abs_m = -1.0;
  EXPECT_THROW(p.Resolve(w), InputError);
}

// Camera poses at free cells of a world's reachable surfaces (nav2 cost 0 in `state`, so never
// inside an obstacle), random heights in the camera's range, each looking at the centre of a
// random ROI (as the planner's views do) with a random offset of up to 20 degrees.
std::vector<Iso3> FreePoses(const World& w, const WorldState& state, int n, unsigned seed) {
  Navigator nav(nullptr, w);
  const NavigationMaps m = nav.ComputeCostmap(state);
  const std::vector<Iso3> X_WL = LinkPoses(w, state);
  const GridGeometry& g = m.geometry;
  std::vector<int> free;
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      if (m.costmap.nav2.data[size_t(g.Index(x, y))] != 0) continue;
      const Vec2 c = g.CellCenter(x, y);
      for (const ReachableSurface& s : w.reachable) {
        if (s.kind == ReachableSurface::Kind::kPlane && s.region.contains(c)) {
          free.push_back(g.Index(x, y));
          break;
        }
      }
    }
  }
  EXPECT_FALSE(free.empty());
  const ReachableSurface& s = w.reachable.front();
  std::mt19937 rng(seed);
  std::uniform_int_distribution<size_t> cell(0, free.size() - 1);
  std::uniform_int_distribution<size_t> roi(0, w.rois.size() - 1);
  std::uniform_real_distribution<double> z(s.z_min, s.z_max), jitter(-20, 20);
  std::vector<Iso3> poses;
  while (int(poses.size()) < n && !free.empty()) {
    const int k = free[cell(rng)];
    const Vec2 c = g.CellCenter(k % g.width, k / g.width);
    const Vec3 eye(c.x(), c.y(), z(rng));
    const RoiSurface& r = w.rois[roi(rng)];
    const Vec3 d = X_WL[size_t(r.link)] * r.mesh.bounds().center() - eye;
    const double yaw = std::atan2(d.y(), d.x()) / kDeg;
    const double pitch = std::atan2(-d.z(), d.head<2>().norm()) / kDeg;
    poses.push_back(At(eye, yaw + jitter(rng), pitch + jitter(rng)));
  }
  return poses;
}

// Over poses that see at least 200 texels: the total within 1 % of the oracle's, every pose
// within 5 % plus 20 texels (what one view's occlusion edges can hold at 160x120: a pixel
// there spans 2-4 texels of 1 cm at 2-4 m).
// Every object closed, then every object open.
void ExpectAgreement(GlContext& ctx, const World& w, bool open, int wp, int hp, int n_poses) {
  SCOPED_TRACE(w.name + (open ? " open" : " closed") + " at " + std::to_string(wp) + "x" +
               std::to_string(hp));
  InfoGain ig(ctx, w, Params(wp, hp));
  InfoGainRaycast oracle(w, Params(wp, hp));
  WorldState state = WorldState::Initial(w);
  for (double& p : state.articulation) p = open ? 1.0 : 0.0;
  ig.SetState(state);
  oracle.SetState(state);
  const std::vector<Iso3> poses = FreePoses(w, state, n_poses, 5);
  const std::vector<int64_t> g = ig.EvaluateBatch(poses), c = oracle.EvaluateBatch(poses);
  int64_t sum_g = 0, sum_c = 0, counted = 0, worst = 0;
  for (size_t k = 0; k < poses.size(); ++k) {
    if (c[k] < 200) continue;
    ++counted;
    sum_g += g[k];
    sum_c += c[k];
    worst = std::max(worst, std::abs(g[k] - c[k]));
    EXPECT_LE(std::abs(g[k] - c[k]), 0.05 * double(c[k]) + 20) << "pose " << k;
  }
  if (open) {
    EXPECT_GE(counted, n_poses / 4);  // closed, the cupboard hides all its ROIs
  }
  EXPECT_LE(std::abs(sum_g - sum_c), 0.01 * double(sum_c));
  std::printf(
      "[ info     ] %s %s %dx%d: %ld poses, oracle %ld texels, gles %ld (%.3f %%), "
      "worst %ld\n",
      w.name.c_str(), open ? "open" : "closed", wp, hp, long(counted), long(sum_c), long(sum_g),
      100.0 * double(sum_g - sum_c) / double(std::max<int64_t>(1, sum_c)), long(worst));
}

TEST_F(ObservationTest, GlesAgreesWithTheOracleOnShippedWorlds) {
  for (const char* rel : {"worlds/cupboard/cupboard.yaml", "worlds/compat_cupboard/cupboard.dae",
                          "worlds/kitchen/kitchen.yaml"}) {
    World w = LoadWorld(std::string(ARTICOVER_SOURCE_DIR) + "/" + rel);
    w.name = rel;
    for (bool open : {false, true}) {
      ExpectAgreement(*ctx_, w, open, 160, 120, 40);
      ExpectAgreement(*ctx_, w, open, 640, 480, 40);
    }
  }
}

}  // namespace
}  // namespace articover::gpu
