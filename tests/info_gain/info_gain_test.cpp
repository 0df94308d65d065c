// Alg. 4 (information gain): the GLES backend against closed-form answers and against the CPU
// ray-casting oracle, plus the evaluate/commit/batch contract.
//
// Resolution ratio of the analytic cases: fov_h 60 deg at 640x480 puts 2.77 pixels on each 1 cm
// texel of a surface 2 m away (5.5 at 1 m), so every texel that is entirely visible contains
// several pixel centres and every texel that is entirely hidden contains none. The analytic
// scenes put every silhouette exactly on a texel border (occluder edges lie in a plane through
// the camera centre; it projects onto a pixel border, between two pixel centres), so the
// rasterised count must equal the closed form EXACTLY, and it does. Only the curved range limit
// (SensingRangeIsEuclidean) gets a tolerance: the texels its arc crosses.
#include "articover/gpu/info_gain.h"
#include "../common/gl_suite.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>

#include "articover/core/error.h"
#include "articover/gpu/context.h"
#include "articover/sim/loader.h"
#include "test_worlds.h"

namespace articover::gpu {
namespace {

using articover::testing::AddObstacle;
using articover::testing::AddRoi;
using articover::testing::AddSlider;
using articover::testing::Box;
using articover::testing::EmptyWorld;
using articover::testing::FacingMinusX;
using articover::testing::QuadWorld;

constexpr double kDeg = M_PI / 180.0;

class InfoGainTest : public articover::testing::GlSuite {
 protected:
  static InfoGainParams Params640() {
    InfoGainParams p;
    p.width_px = 640;
    p.height_px = 480;
    return p;
  }
};

Iso3 At(const Vec3& p, double yaw_deg = 0.0, double pitch_deg = 0.0) {
  return CameraPoseYawPitch(p, yaw_deg * kDeg, pitch_deg * kDeg);
}

TEST_F(InfoGainTest, FullyVisibleQuadCountsEveryTexel) {
  World w = QuadWorld();
  ASSERT_EQ(w.rois[0].texel_count, 10000);
  InfoGain ig(*ctx_, w, Params640());
  InfoGainRaycast cpu(w, Params640());
  EXPECT_EQ(ig.Evaluate(At(Vec3::Zero())), 10000);
  EXPECT_EQ(cpu.Evaluate(At(Vec3::Zero())), 10000);
}

TEST_F(InfoGainTest, HalfOccludedByABox) {
  World w = QuadWorld();
  // A box in front of the left half (+Y is the camera's left); its right edge y = 0 lies in a
  // plane through the camera centre, so it hides exactly the texel columns y in [0, 0.5].
  AddObstacle(w, Box(Vec3(1.0, 0.0, -1.0), Vec3(1.2, 1.0, 1.0)));
  InfoGain ig(*ctx_, w, Params640());
  InfoGainRaycast cpu(w, Params640());
  EXPECT_EQ(cpu.Evaluate(At(Vec3::Zero())), 5000);
  EXPECT_EQ(ig.Evaluate(At(Vec3::Zero())), 5000);
}

TEST_F(InfoGainTest, BehindTheCameraBackFaceAndOutOfRangeCountNothing) {
  World w = QuadWorld();
  InfoGain ig(*ctx_, w, Params640());
  InfoGainRaycast cpu(w, Params640());
  // Looking away from it.
  EXPECT_EQ(ig.Evaluate(At(Vec3::Zero(), 180.0)), 0);
  EXPECT_EQ(cpu.Evaluate(At(Vec3::Zero(), 180.0)), 0);
  // Its back side, fully in view from x = 4 looking -X.
  EXPECT_EQ(ig.Evaluate(At(Vec3(4, 0, 0), 180.0)), 0);
  EXPECT_EQ(cpu.Evaluate(At(Vec3(4, 0, 0), 180.0)), 0);
  // Beyond the sensing range.
  InfoGainParams p = Params640();
  p.far_m = 1.9;
  InfoGain ig_near(*ctx_, w, p);
  InfoGainRaycast cpu_near(w, p);
  EXPECT_EQ(ig_near.Evaluate(At(Vec3::Zero())), 0);
  EXPECT_EQ(cpu_near.Evaluate(At(Vec3::Zero())), 0);
}

TEST_F(InfoGainTest, SensingRangeIsEuclidean) {
  // far_m = 2.1: only texels with y^2 + z^2 <= 2.1^2 - 2^2 = 0.41 are in range (a disc of
  // radius 0.64 m clipping the quad's corners), not the whole quad (as a depth-only far plane
  // at 2.1 would give).
  World w = QuadWorld();
  InfoGainParams p = Params640();
  p.far_m = 2.1;
  int64_t expected = 0;
  for (int j = 0; j < 100; ++j) {
    for (int i = 0; i < 100; ++i) {
      const double y = -0.5 + (i + 0.5) / 100.0, z = -0.5 + (j + 0.5) / 100.0;
      expected += (4.0 + y * y + z * z <= 2.1 * 2.1) ? 1 : 0;
    }
  }
  ASSERT_GT(expected, 5000);
  ASSERT_LT(expected, 10000);
  InfoGain ig(*ctx_, w, p);
  InfoGainRaycast cpu(w, p);
  EXPECT_EQ(cpu.Evaluate(At(Vec3::Zero())), expected);
  // Pixel centres vs texel centres on the range circle: at most the texels the circle crosses
  // inside the quad (its arc length, about 4 x 0.47 m, in 1 cm texels) differ.
  EXPECT_NEAR(ig.Evaluate(At(Vec3::Zero())), expected, 200);
}

TEST_F(InfoGainTest, RoiOccludesAnotherRoiOnlyTheFrontOneCounts) {
  World w = QuadWorld();
  // A small ROI at x = 1 (25 x 50 texels) whose shadow on the back wall is exactly its left
  // half (y in [0, 0.5]; edge y = 0 in a plane through the camera).
  AddRoi(w, FacingMinusX(1.0, 0.0, 0.25, -0.25, 0.25), 100.0, "front");
  ASSERT_EQ(w.rois[1].texel_count, 1250);
  InfoGain ig(*ctx_, w, Params640());
  InfoGainRaycast cpu(w, Params640());
  EXPECT_EQ(cpu.Evaluate(At(Vec3::Zero())), 5000 + 1250);
  // The original implementation's bug (hidden ROI fragments marked) would give 11250.
  EXPECT_EQ(ig.Evaluate(At(Vec3::Zero())), 5000 + 1250);
  const CoverageState before = ig.Coverage();
  EXPECT_EQ(before.ObservedTexels(), 0);
  EXPECT_EQ(ig.Commit(At(Vec3::Zero())), 6250);
  const CoverageState after = ig.Coverage();
  int64_t front = 0, back = 0;
  for (uint8_t o : after.observed[0]) back += o;
  for (uint8_t o : after.observed[1]) front += o;
  EXPECT_EQ(front, 1250);
  EXPECT_EQ(back, 5000);
}

TEST_F(InfoGainTest, EvaluateLeavesCoverageAloneCommitMarks) {
  World w = QuadWorld();
  for (const std::string backend : {"gles", "cpu-raycast"}) {
    SCOPED_TRACE(backend);
    auto ig = MakeInfoGain(backend, ctx_, w, Params640());
    const Iso3 X = At(Vec3::Zero());
    EXPECT_EQ(ig->Evaluate(X), 10000);
    EXPECT_EQ(ig->Evaluate(X), 10000);
    EXPECT_EQ(ig->Coverage().ObservedTexels(), 0);
    EXPECT_EQ(ig->Commit(X), 10000);
    EXPECT_EQ(ig->Coverage().ObservedTexels(), 10000);
    EXPECT_EQ(ig->Evaluate(X), 0);
    EXPECT_EQ(ig->Commit(X), 0);
    // Coverage round trip: clearing it makes everything new again.
    ig->SetCoverage(CoverageState::Empty(w));
    EXPECT_EQ(ig->Evaluate(X), 10000);
  }
}

TEST_F(InfoGainTest, ArticulatedOccluderAndPartialCoverage) {
  World w = QuadWorld();
  // The half-occluding box slides 2 m along +Y at p = 1 (out of view).
  const int slider = AddSlider(w, "slider", Vec3::UnitY(), 2.0);
  AddObstacle(w, Box(Vec3(1.0, 0.0, -1.0), Vec3(1.2, 1.0, 1.0)), slider);
  for (const std::string backend : {"gles", "cpu-raycast"}) {
    SCOPED_TRACE(backend);
    auto ig = MakeInfoGain(backend, ctx_, w, Params640());
    WorldState closed = WorldState::Initial(w), open = closed;
    open.articulation[0] = 1.0;
    const Iso3 X = At(Vec3::Zero());
    ig->SetState(open);
    EXPECT_EQ(ig->Evaluate(X), 10000);
    ig->SetState(closed);
    const int64_t half = ig->Commit(X);
    EXPECT_EQ(half, 5000);
    ig->SetState(open);
    EXPECT_EQ(ig->Evaluate(X), 10000 - half);
    // SetCoverage with a CPU-made mask: the right half observed.
    CoverageState c = CoverageState::Empty(w);
    const RoiSurface& roi = w.rois[0];
    int64_t set = 0;
    for (int j = 0; j < roi.texture_height; ++j) {
      for (int i = 0; i < roi.texture_width / 2; ++i) {
        const size_t k = size_t(j) * roi.texture_width + i;
        if (roi.texel_mask[k]) c.observed[0][k] = 1, ++set;
      }
    }
    ig->SetCoverage(c);
    EXPECT_EQ(ig->Coverage().observed, c.observed);
    EXPECT_EQ(ig->Evaluate(X), 10000 - set);
  }
}

// One batch over poses in two articulation states (the GLES backend renders them in one batch,
// the CPU oracle through the default that sets each state in turn) equals each state's own
// EvaluateBatch, interleaved states and more than one sub-batch of 31 included.
TEST_F(InfoGainTest, BatchInStatesEqualsEachStatesBatch) {
  World w = QuadWorld();
  const int slider = AddSlider(w, "slider", Vec3::UnitY(), 2.0);
  AddObstacle(w, Box(Vec3(1.0, 0.0, -1.0), Vec3(1.2, 1.0, 1.0)), slider);
  WorldState closed = WorldState::Initial(w), open = closed;
  open.articulation[0] = 1.0;
  std::vector<Iso3> poses;
  std::vector<int> state_of;
  for (int k = 0; k < 40; ++k) {
    poses.push_back(At(Vec3(0.0, 0.02 * (k % 7) - 0.06, 0.0)));
    state_of.push_back((k / 3) % 2);
  }
  for (const std::string backend : {"gles", "cpu-raycast"}) {
    SCOPED_TRACE(backend);
    auto ig = MakeInfoGain(backend, ctx_, w, Params640());
    const std::vector<int64_t> both = ig->EvaluateBatchInStates({&closed, &open}, state_of, poses);
    ASSERT_EQ(both.size(), poses.size());
    // Left in the last state: the open slider hides nothing.
    EXPECT_EQ(ig->Evaluate(At(Vec3::Zero())), 10000);
    for (int s = 0; s < 2; ++s) {
      ig->SetState(s == 0 ? closed : open);
      const std::vector<int64_t> one = ig->EvaluateBatch(poses);
      for (size_t k = 0; k < poses.size(); ++k) {
        if (state_of[k] == s) {
          EXPECT_EQ(both[k], one[k]) << "pose " << k;
        }
      }
    }
    EXPECT_EQ(both[3], 10000);  // open, straight at the quad
    EXPECT_THROW(ig->EvaluateBatchInStates({&closed}, state_of, poses), InputError);
    EXPECT_THROW(ig->EvaluateBatchInStates({&closed, &open}, {0}, poses), InputError);
  }
}

TEST_F(InfoGainTest, BadCoverageShapeIsInputError) {
  World w = QuadWorld();
  InfoGain ig(*ctx_, w, Params640());
  CoverageState c;
  EXPECT_THROW(ig.SetCoverage(c), InputError);
  c = CoverageState::Empty(w);
  c.observed[0].pop_back();
  EXPECT_THROW(ig.SetCoverage(c), InputError);
  InfoGainParams bad;
  bad.far_m = -1.0;
  EXPECT_THROW(InfoGain(*ctx_, w, bad), InputError);
  EXPECT_THROW(MakeInfoGain("nope", ctx_, w), InputError);
}

// A cluttered room: oblique and axis-aligned ROIs, boxes, a floor, ROIs on obstacle faces.
World ClutterWorld() {
  World w = EmptyWorld(70.0);
  const double d = 50.0;  // 2 cm texels
  AddObstacle(w, Box(Vec3(-4, -4, -0.1), Vec3(4, 4, 0.0), "floor"), 0, GeometryRole::kFloor);
  AddObstacle(w, Box(Vec3(1.0, -0.6, 0.0), Vec3(1.4, -0.2, 0.9), "crate"));
  AddObstacle(w, Box(Vec3(-1.5, 1.0, 0.0), Vec3(-0.9, 1.6, 1.2), "cabinet"));
  // Walls as ROIs (inward-facing) and an ROI on the crate's top face (coplanar with it).
  AddRoi(w, FacingMinusX(3.0, -2.0, 2.0, 0.0, 2.0), d, "east_wall");
  AddRoi(w,
         testing::Quad(Vec3(-3.0, -2.0, 0.0), Vec3(-3.0, 2.0, 0.0), Vec3(-3.0, 2.0, 2.0),
                       Vec3(-3.0, -2.0, 2.0)),
         d, "west_wall");
  AddRoi(w,
         testing::Quad(Vec3(1.0, -0.6, 0.9), Vec3(1.4, -0.6, 0.9), Vec3(1.4, -0.2, 0.9),
                       Vec3(1.0, -0.2, 0.9)),
         d, "crate_top");
  // An oblique panel (45 deg about Z) with a triangle fan, in the middle of the room.
  {
    TriangleMesh m;
    const Vec3 c(0.5, 1.2, 0.8);
    const Vec3 u = Vec3(1, -1, 0).normalized(), v = Vec3::UnitZ();
    const int n = 7;
    m.positions.push_back(c.cast<float>());
    for (int k = 0; k < n; ++k) {
      const double a = 2 * M_PI * k / n;
      m.positions.push_back((c + 0.5 * (std::cos(a) * u + std::sin(a) * v)).cast<float>());
    }
    for (int k = 0; k < n; ++k) {
      // Counter-clockwise around u x v = normal pointing to -x -y (towards the room centre).
      m.indices.insert(m.indices.end(), {0u, uint32_t(1 + (k + 1) % n), uint32_t(1 + k)});
    }
    AddRoi(w, m, d, "panel");
  }
  return w;
}

std::vector<Iso3> ClutterPoses(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> xy(-2.0, 2.0), z(0.4, 1.8), yaw(-180, 180), pitch(-40, 50);
  std::vector<Iso3> poses;
  for (int k = 0; k < n; ++k)
    poses.push_back(At(Vec3(xy(rng), xy(rng), z(rng)), yaw(rng), pitch(rng)));
  return poses;
}

// Texels of ROI r on the boundary of the oracle's visible set: a visible texel with a 8-neighbour
// that is not visible (or not an ROI texel, or outside the atlas), and vice versa.
std::vector<uint8_t> BoundaryBand(const RoiSurface& roi, const std::vector<uint8_t>& visible) {
  const int W = roi.texture_width, H = roi.texture_height;
  std::vector<uint8_t> band(visible.size(), 0);
  auto vis = [&](int i, int j) {
    return i >= 0 && j >= 0 && i < W && j < H && roi.texel_mask[size_t(j) * W + i] &&
           visible[size_t(j) * W + i];
  };
  for (int j = 0; j < H; ++j) {
    for (int i = 0; i < W; ++i) {
      const bool v = vis(i, j);
      for (int dj = -1; dj <= 1 && !band[size_t(j) * W + i]; ++dj) {
        for (int di = -1; di <= 1; ++di) {
          if (vis(i + di, j + dj) != v) {
            band[size_t(j) * W + i] = 1;
            break;
          }
        }
      }
    }
  }
  return band;
}

TEST_F(InfoGainTest, PixelsModeMatchesRaycastOracleInAClutteredRoom) {
  // 640x480 at fov_h 70 deg: 2 cm texels get >= 2 pixels per texel side up to ~4.5 m facing
  // the camera. Rasterisation marks every texel some pixel centre lands on; the oracle casts a
  // ray to each texel centre. They can only disagree on texels straddling the boundary of the
  // visible set (silhouettes, occlusion edges, image border, range limit, atlas chart edges).
  // Checked per texel: at least 99.5 % of the texels where they disagree lie in the one-texel
  // band around the oracle's visible set (the rest: grazing views where a texel gets no pixel
  // centre), and the counts differ by at most the size of that band.
  World w = ClutterWorld();
  InfoGainParams p = Params640();
  p.mode = IgMode::kPixels;
  InfoGain ig(*ctx_, w, p);
  InfoGainRaycast cpu(w, p);
  const std::vector<Iso3> poses = ClutterPoses(24, 7);
  const std::vector<int64_t> g = ig.EvaluateBatch(poses);
  const std::vector<int64_t> c = cpu.EvaluateBatch(poses);
  int64_t nonzero = 0, mismatches = 0, outside_band = 0, total = 0;
  for (size_t k = 0; k < poses.size(); ++k) {
    SCOPED_TRACE("pose " + std::to_string(k));
    nonzero += c[k] > 0;
    total += c[k];
    ig.SetCoverage(CoverageState::Empty(w));
    EXPECT_EQ(ig.Commit(poses[k]), g[k]);
    const CoverageState marked = ig.Coverage();
    const std::vector<std::vector<uint8_t>> visible = cpu.VisibleTexels(poses[k]);
    int64_t band_size = 0;
    for (size_t r = 0; r < w.rois.size(); ++r) {
      const std::vector<uint8_t> band = BoundaryBand(w.rois[r], visible[r]);
      for (size_t t = 0; t < band.size(); ++t) {
        if (!w.rois[r].texel_mask[t]) continue;
        band_size += band[t];
        if (marked.observed[r][t] != visible[r][t]) {
          ++mismatches;
          outside_band += band[t] ? 0 : 1;
        }
      }
    }
    EXPECT_LE(std::abs(g[k] - c[k]), band_size);
  }
  EXPECT_GE(nonzero, 12);  // the poses see something
  EXPECT_GT(total, 50000);
  EXPECT_LE(outside_band, mismatches / 200) << mismatches << " mismatches";
  std::printf("[ info     ] oracle texels %ld, mismatching %ld (%.2f %%), outside the band %ld\n",
              long(total), long(mismatches), 100.0 * double(mismatches) / double(total),
              long(outside_band));
}

// Texels mode (the default): the same room, 160x120 and 640x480, total counts within 1 %.
TEST_F(InfoGainTest, TexelsModeMatchesRaycastOracleInAClutteredRoom) {
  World w = ClutterWorld();
  const std::vector<Iso3> poses = ClutterPoses(24, 7);
  for (auto [wp, hp] : {std::pair{160, 120}, {640, 480}}) {
    InfoGainParams p;
    p.width_px = wp;
    p.height_px = hp;
    InfoGain ig(*ctx_, w, p);
    InfoGainRaycast cpu(w, p);
    const std::vector<int64_t> g = ig.EvaluateBatch(poses), c = cpu.EvaluateBatch(poses);
    int64_t sum_g = 0, sum_c = 0;
    for (size_t k = 0; k < poses.size(); ++k) sum_g += g[k], sum_c += c[k];
    EXPECT_GT(sum_c, 50000);
    EXPECT_LE(std::abs(sum_g - sum_c), sum_c / 100) << wp << "x" << hp;
    std::printf("[ info     ] texels mode %dx%d: oracle %ld, gles %ld\n", wp, hp, long(sum_c),
                long(sum_g));
  }
}

// The culling of sample blocks never drops a texel that counts: on the kitchen, from random
// poses (near surfaces and far, level and steep, doors open), every count equals the count
// with every sample of each ROI in view tested.
TEST_F(InfoGainTest, CulledSampleBlocksGiveTheSameCounts) {
  const World w = LoadWorld(std::string(ARTICOVER_SOURCE_DIR) + "/worlds/kitchen/kitchen.yaml");
  WorldState state = WorldState::Initial(w);
  state.articulation[size_t(w.FindObject("pantry_door"))] = 1.0;
  state.articulation[size_t(w.FindObject("drawer_a2"))] = 1.0;
  InfoGainParams p;
  p.width_px = 160;
  p.height_px = 120;
  InfoGain culled(*ctx_, w, p);
  p.cull_sample_blocks = false;
  InfoGain all(*ctx_, w, p);
  culled.SetState(state);
  all.SetState(state);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> x(0.2, 3.6), y(0.2, 3.6), z(0.3, 2.0), a(-M_PI, M_PI),
      pitch(-1.4, 1.4);
  std::vector<Iso3> poses;
  for (int k = 0; k < 300; ++k) {
    poses.push_back(CameraPoseYawPitch(Vec3(x(rng), y(rng), z(rng)), a(rng), pitch(rng)));
  }
  const std::vector<int64_t> c = culled.EvaluateBatch(poses), e = all.EvaluateBatch(poses);
  int64_t sum = 0;
  for (size_t k = 0; k < poses.size(); ++k) {
    EXPECT_EQ(c[k], e[k]) << "pose " << k;
    sum += e[k];
  }
  EXPECT_GT(sum, 10000);
  // Partly observed (blocks with every texel observed are skipped): every third ROI entirely,
  // the others in a pattern of rows and single texels.
  CoverageState cov = CoverageState::Empty(w);
  for (size_t r = 0; r < w.rois.size(); ++r) {
    for (size_t k = 0; k < cov.observed[r].size(); ++k) {
      const int width = std::max(1, w.rois[r].texture_width);
      cov.observed[r][k] = r % 3 == 0 || (int(k) / width) % 16 < 9 || k % 7 == 0;
    }
  }
  culled.SetCoverage(cov);
  all.SetCoverage(cov);
  const std::vector<int64_t> c2 = culled.EvaluateBatch(poses), e2 = all.EvaluateBatch(poses);
  int64_t sum2 = 0;
  for (size_t k = 0; k < poses.size(); ++k) {
    EXPECT_EQ(c2[k], e2[k]) << "pose " << k << ", partly observed";
    sum2 += e2[k];
  }
  EXPECT_GT(sum2, 1000);
  EXPECT_LT(sum2, sum);
}

TEST_F(InfoGainTest, BatchEqualsIndividualEvaluations) {
  World w = ClutterWorld();
  InfoGain ig(*ctx_, w, Params640());
  // 100 poses: more than one sub-batch of 31 evaluations (the seen bits are cleared between).
  std::vector<Iso3> poses = ClutterPoses(100, 3);
  poses.push_back(poses.front());  // the same pose twice in one batch counts twice
  const std::vector<int64_t> batch = ig.EvaluateBatch(poses);
  ASSERT_EQ(batch.size(), poses.size());
  int64_t sum = 0;
  for (size_t k = 0; k < poses.size(); ++k) {
    EXPECT_EQ(batch[k], ig.Evaluate(poses[k])) << k;
    sum += batch[k];
  }
  EXPECT_GT(sum, 0);
  EXPECT_EQ(batch.front(), batch.back());
  EXPECT_EQ(ig.Coverage().ObservedTexels(), 0);
}

TEST_F(InfoGainTest, BestOrientationFindsTheWall) {
  World w = QuadWorld();
  w.robot.tilt_min_rad = -60 * kDeg;
  w.robot.tilt_max_rad = 60 * kDeg;
  OrientationSamples s = OrientationSamples::ForRobot(w.robot);
  EXPECT_EQ(s.yaw_samples, 18);
  EXPECT_EQ(s.pitch_samples, 8);
  EXPECT_DOUBLE_EQ(s.pitch_min_rad, -60 * kDeg);
  InfoGain ig(*ctx_, w, Params640());
  const OrientationResult r = BestOrientation(ig, Vec3::Zero(), s);
  ASSERT_EQ(r.gains.size(), 18u * 8u);
  EXPECT_NEAR(r.yaw_rad, 0.0, 1e-12);
  EXPECT_NEAR(std::abs(r.pitch_rad), 7.5 * kDeg, 1e-12);  // pitches -52.5, -37.5, ... 52.5
  EXPECT_EQ(r.gain, ig.Evaluate(r.X_WC));
  for (int64_t g : r.gains) EXPECT_LE(g, r.gain);
  EXPECT_GT(r.gain, 8000);
  // Looking away gives nothing.
  EXPECT_EQ(r.gains[9 * 8 + 3], 0);
  InfoGainRaycast cpu(w, Params640());
  const OrientationResult rc = BestOrientation(cpu, Vec3::Zero(), s);
  EXPECT_NEAR(rc.yaw_rad, 0.0, 1e-12);
}

// Timings (not a test: run with --gtest_also_run_disabled_tests --gtest_filter=*Timings*).
// Each Evaluate() ends with a readback, so it is synchronous; batches are one call.
TEST_F(InfoGainTest, DISABLED_Timings) {
  World w = ClutterWorld();
  const std::vector<Iso3> poses = ClutterPoses(100, 11);
  using Clock = std::chrono::steady_clock;
  auto ms = [](Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); };
  std::printf("renderer: %s\n", ctx_->caps().renderer.c_str());
  for (auto [wpx, hpx] : {std::pair{320, 240}, {640, 480}, {1280, 960}}) {
    InfoGainParams p;
    p.width_px = wpx;
    p.height_px = hpx;
    InfoGain ig(*ctx_, w, p);
    ig.EvaluateBatch(std::vector<Iso3>(poses.begin(), poses.begin() + 10));  // warm-up
    ctx_->Finish();
    std::vector<double> single;
    for (int k = 0; k < 30; ++k) {
      const auto t0 = Clock::now();
      ig.Evaluate(poses[size_t(k)]);
      ctx_->Finish();
      single.push_back(ms(Clock::now() - t0));
    }
    double mean = 0, sd = 0;
    for (double v : single) mean += v / single.size();
    for (double v : single) sd += (v - mean) * (v - mean) / single.size();
    std::vector<double> batch;
    for (int r = 0; r < 3; ++r) {
      const auto t0 = Clock::now();
      ig.EvaluateBatch(poses);
      ctx_->Finish();
      batch.push_back(ms(Clock::now() - t0));
    }
    std::sort(batch.begin(), batch.end());
    std::printf(
        "%4dx%-4d Evaluate %.3f +- %.3f ms/pose (30 poses); batch of 100: %.1f ms "
        "(median of 3) = %.3f ms/pose\n",
        wpx, hpx, mean, std::sqrt(sd), batch[1], batch[1] / 100.0);
  }
  InfoGainRaycast cpu(w, Params640());
  cpu.Evaluate(poses[0]);
  const auto t0 = Clock::now();
  int64_t n = 0;
  for (int k = 0; k < 30; ++k) n += cpu.Evaluate(poses[size_t(k)]);
  std::printf("cpu-raycast oracle: %.3f ms/pose (30 poses, %ld texels seen, %ld ROI texels)\n",
              ms(Clock::now() - t0) / 30.0, long(n), long(w.TotalRoiTexels()));
}

}  // namespace
}  // namespace articover::gpu
