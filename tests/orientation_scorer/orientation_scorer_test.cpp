// Orientation scoring from one id cube (gpu/include/articover/gpu/orientation_scorer.h):
//  - analytic worlds (the 1 m ROI quad of tests/info_gain at 2 m): the best yaw points at it and
//    its count equals Alg. 4's; behind the camera, observed, out of range, back faces: 0;
//  - the counting step against a plain per-pixel reference (exact: integers);
//  - the GL id cube against the CPU ray-casting id cube (tolerance: silhouette pixels);
//  - on worlds/cupboard, the scorer's top k confirmed with Alg. 4 against brute-force Alg. 4.
//
// Resolution of the analytic cases: the quad's 1 cm texels at 2 m span 0.005 in face tangent
// units; a 512 px face has a pixel pitch of 2/512 = 0.0039 < 0.005, so every texel holds at
// least one pixel centre and a fully visible quad counts exactly 10000. Alg. 4 at 640 x 480
// (2.77 px per texel) counts 10000 too.
#include "articover/gpu/orientation_scorer.h"
#include "../common/gl_suite.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>

#include "../info_gain/test_worlds.h"
#include "articover/core/error.h"
#include "articover/gpu/context.h"
#include "articover/gpu/panorama.h"
#include "articover/sim/loader.h"

namespace articover::gpu {
namespace {

using articover::testing::AddObstacle;
using articover::testing::AddRoi;
using articover::testing::Box;
using articover::testing::EmptyWorld;
using articover::testing::FacingMinusX;
using articover::testing::Quad;
using articover::testing::QuadWorld;

constexpr double kDeg = M_PI / 180.0;

class OrientationScorerTest : public articover::testing::GlSuite {};

InfoGainParams Params640() {
  InfoGainParams p;
  p.width_px = 640;
  p.height_px = 480;
  return p;
}

OrientationScorerParams Face(int n, OrientationEstimate e = OrientationEstimate::kDistinct) {
  OrientationScorerParams s;
  s.face_px = n;
  s.estimate = e;
  return s;
}

// 18 yaws (20 degree steps), pitch 0 only.
OrientationSamples LevelYaws() {
  OrientationSamples s;
  s.yaw_samples = 18;
  s.pitch_samples = 1;
  s.pitch_min_rad = s.pitch_max_rad = 0.0;
  return s;
}

size_t ArgMax(const std::vector<int64_t>& v) {
  return size_t(std::max_element(v.begin(), v.end()) - v.begin());
}

TEST_F(OrientationScorerTest, DefaultFaceSizeMatchesTheAlg4Pixel) {
  InfoGainParams p;
  p.width_px = 160;
  p.height_px = 120;
  p.fov_h_rad = 58.0 * kDeg;
  // 160 / tan(29 deg) = 288.6 -> 289 -> 304 (multiple of 16).
  EXPECT_EQ(DefaultFacePx(p), 304);
  p.fov_h_rad = 90.0 * kDeg;
  EXPECT_EQ(DefaultFacePx(p), 160);
  EXPECT_THROW(Face(-1).Validate(), InputError);
  OrientationScorerParams bad;
  bad.tile_px = 0;
  EXPECT_THROW(bad.Validate(), InputError);
}

TEST_F(OrientationScorerTest, TopOrientationsBreaksTiesByIndex) {
  EXPECT_EQ(TopOrientations({5, 9, 9, 1, 7}, 3), (std::vector<int>{1, 2, 4}));
  EXPECT_EQ(TopOrientations({0, 0, 0}, 2), (std::vector<int>{0, 1}));
  EXPECT_EQ(TopOrientations({3, 4}, 10), (std::vector<int>{1, 0}));
  EXPECT_EQ(TopOrientations({3, 4}, 0), (std::vector<int>{1}));
}

TEST_F(OrientationScorerTest, QuadInFrontBestYawPointsAtItAndMatchesAlg4) {
  const World w = QuadWorld();
  const OrientationSamples s = LevelYaws();
  InfoGain ig(*ctx_, w, Params640());
  for (const char* backend : {"gles", "cpu-raycast"}) {
    SCOPED_TRACE(backend);
    auto scorer = MakeOrientationScorer(backend, ctx_, w, Params640(), Face(512));
    const std::vector<int64_t> est = scorer->Score(Vec3::Zero(), s);
    ASSERT_EQ(est.size(), 18u);
    EXPECT_EQ(ArgMax(est), 0u);
    EXPECT_EQ(est[0], 10000);
    EXPECT_EQ(est[0], ig.Evaluate(CameraPoseYawPitch(Vec3::Zero(), 0.0, 0.0)));
    // The quad spans azimuths +-14.04 deg; the camera +-29 deg around its yaw. Yaw 20 and 340
    // see part of it: the scorer and Alg. 4 may differ by the texel column the frustum edge
    // cuts (100 texels) on each side of the cut.
    const OrientationResult brute = BestOrientation(ig, Vec3::Zero(), s);
    for (size_t k = 0; k < est.size(); ++k) {
      EXPECT_NEAR(double(est[k]), double(brute.gains[k]), 200.0) << "yaw " << 20 * k;
    }
    // Yaws 60..300 do not see it at all.
    for (size_t k = 3; k <= 15; ++k) EXPECT_EQ(est[k], 0) << "yaw " << 20 * k;
  }
}

TEST_F(OrientationScorerTest, SampledEstimateFollowsACoarseAlg4) {
  const World w = QuadWorld();
  const OrientationSamples s = LevelYaws();
  // At 640 x 480 every texel holds several Alg. 4 pixel centres: both estimates count all.
  auto fine =
      MakeOrientationScorer("gles", ctx_, w, Params640(), Face(512, OrientationEstimate::kSampled));
  EXPECT_EQ(fine->Score(Vec3::Zero(), s)[0], 10000);
  // At 64 x 48 the quad covers about 27.6 x 27.7 Alg. 4 pixels (tan 14.04 deg / tan 30 deg of
  // 64, tan 14.04 deg / tan 23.41 deg of 48): Alg. 4 counts one texel per pixel, about 765;
  // the distinct estimate still counts 10000, the sampled one the expected Alg. 4 count.
  InfoGainParams coarse;
  coarse.width_px = 64;
  coarse.height_px = 48;
  coarse.mode = IgMode::kPixels;  // the sampled estimate models the paper's pixel counting
  InfoGain ig(*ctx_, w, coarse);
  const int64_t alg4 = ig.Evaluate(CameraPoseYawPitch(Vec3::Zero(), 0.0, 0.0));
  EXPECT_NEAR(double(alg4), 765.0, 60.0);
  auto distinct =
      MakeOrientationScorer("gles", ctx_, w, coarse, Face(512, OrientationEstimate::kDistinct));
  EXPECT_EQ(distinct->Score(Vec3::Zero(), s)[0], 10000);
  auto sampled =
      MakeOrientationScorer("gles", ctx_, w, coarse, Face(512, OrientationEstimate::kSampled));
  EXPECT_NEAR(double(sampled->Score(Vec3::Zero(), s)[0]), double(alg4), 0.05 * double(alg4));
}

TEST_F(OrientationScorerTest, QuadBehindScoresZeroForTheOppositeYaw) {
  World w = EmptyWorld();
  // At x = -2 facing +X (counter-clockwise seen from +X... i.e. from the origin).
  AddRoi(w,
         Quad(Vec3(-2.0, -0.5, -0.5), Vec3(-2.0, 0.5, -0.5), Vec3(-2.0, 0.5, 0.5),
              Vec3(-2.0, -0.5, 0.5)),
         100.0, "behind");
  for (const char* backend : {"gles", "cpu-raycast"}) {
    SCOPED_TRACE(backend);
    auto scorer = MakeOrientationScorer(backend, ctx_, w, Params640(), Face(512));
    const std::vector<int64_t> est = scorer->Score(Vec3::Zero(), LevelYaws());
    EXPECT_EQ(est[0], 0);      // yaw 0 looks away from it
    EXPECT_EQ(est[9], 10000);  // yaw 180 looks at it
    EXPECT_EQ(ArgMax(est), 9u);
  }
}

TEST_F(OrientationScorerTest, ObservedTexelsScoreZero) {
  const World w = QuadWorld();
  CoverageState all = CoverageState::Empty(w);
  all.observed[0] = w.rois[0].texel_mask;
  CoverageState half = CoverageState::Empty(w);
  const int W = w.rois[0].texture_width, H = w.rois[0].texture_height;
  int64_t unobserved = 0;
  for (int j = 0; j < H; ++j) {
    for (int i = 0; i < W; ++i) {
      const size_t k = size_t(j) * W + i;
      half.observed[0][k] = (i < W / 2) ? w.rois[0].texel_mask[k] : 0;
      unobserved += w.rois[0].texel_mask[k] && !half.observed[0][k];
    }
  }
  for (const char* backend : {"gles", "cpu-raycast"}) {
    SCOPED_TRACE(backend);
    auto scorer = MakeOrientationScorer(backend, ctx_, w, Params640(), Face(512));
    scorer->SetCoverage(all);
    for (int64_t v : scorer->Score(Vec3::Zero(), LevelYaws())) EXPECT_EQ(v, 0);
    scorer->SetCoverage(half);
    EXPECT_EQ(scorer->Score(Vec3::Zero(), LevelYaws())[0], unobserved);
  }
}

TEST_F(OrientationScorerTest, TexelsBeyondTheRangeScoreZero) {
  const World w = QuadWorld();
  InfoGainParams p = Params640();
  p.far_m = 1.9;  // the quad's nearest point is 2 m away
  InfoGainParams q = Params640();
  q.far_m = 2.05;  // a disc of radius sqrt(2.05^2 - 4) = 0.45 m: about 6360 texels
  InfoGainRaycast alg4(w, q);
  const int64_t truth = alg4.Evaluate(CameraPoseYawPitch(Vec3::Zero(), 0.0, 0.0));
  for (const char* backend : {"gles", "cpu-raycast"}) {
    SCOPED_TRACE(backend);
    auto far = MakeOrientationScorer(backend, ctx_, w, p, Face(512));
    for (int64_t v : far->Score(Vec3::Zero(), LevelYaws())) EXPECT_EQ(v, 0);
    // The arc of the range limit crosses about 2 pi 0.45 m / 1 cm = 283 texels; those may be
    // decided differently (texel centre against some pixel centre inside the range).
    auto partial = MakeOrientationScorer(backend, ctx_, w, q, Face(512));
    EXPECT_NEAR(double(partial->Score(Vec3::Zero(), LevelYaws())[0]), double(truth), 283.0);
  }
}

TEST_F(OrientationScorerTest, BackFacesScoreZeroAndStillOcclude) {
  World w = EmptyWorld();
  // A quad at x = 2 facing +X (away from the origin): its back is seen.
  AddRoi(
      w,
      Quad(Vec3(2.0, -0.5, -0.5), Vec3(2.0, 0.5, -0.5), Vec3(2.0, 0.5, 0.5), Vec3(2.0, -0.5, 0.5)),
      100.0, "away");
  // A front-facing quad right behind it, entirely hidden by the back face.
  AddRoi(w, FacingMinusX(3.0, -0.6, 0.6, -0.6, 0.6), 100.0, "hidden_part");
  InfoGainRaycast alg4(w, Params640());
  for (const char* backend : {"gles", "cpu-raycast"}) {
    SCOPED_TRACE(backend);
    auto scorer = MakeOrientationScorer(backend, ctx_, w, Params640(), Face(512));
    const std::vector<int64_t> est = scorer->Score(Vec3::Zero(), LevelYaws());
    // Only the ring of the 1.2 m quad around the shadow of the 1 m back face is visible:
    // at 3 m the shadow is 1.5 m wide, wider than the 1.2 m quad, so nothing.
    EXPECT_EQ(est[0], 0);
    EXPECT_EQ(alg4.Evaluate(CameraPoseYawPitch(Vec3::Zero(), 0.0, 0.0)), 0);
  }
}

// A plain reference for the counting step: per pixel frustum test, distinct ids by std::set.
std::vector<int64_t> ReferenceCount(const IdCube& c, const OrientationSamples& s,
                                    const InfoGainParams& p) {
  const double th = std::tan(0.5 * p.fov_h_rad), tv = std::tan(0.5 * p.fov_v_rad);
  std::vector<int64_t> out;
  for (double yaw : s.Yaws()) {
    for (double pitch : s.Pitches()) {
      const Eigen::Matrix3d R = CameraPoseYawPitch(Vec3::Zero(), yaw, pitch).linear();
      std::set<uint32_t> seen;
      for (int face = 0; face < 6; ++face) {
        for (int j = 0; j < c.face_px; ++j) {
          for (int i = 0; i < c.face_px; ++i) {
            const uint32_t id = c.at(face, i, j);
            if (id == IdCube::kNone) continue;
            const Vec3 d = R.transpose() * CubeTexelDirection(face, i, j, c.face_px);
            if (std::abs(d.y()) <= d.x() * th && std::abs(d.z()) <= d.x() * tv) seen.insert(id);
          }
        }
      }
      out.push_back(int64_t(seen.size()));
    }
  }
  return out;
}

World CupboardOpen(WorldState* state) {
  World w = LoadWorld(std::string(ARTICOVER_SOURCE_DIR) + "/worlds/cupboard/cupboard.yaml");
  *state = WorldState::Initial(w);
  state->articulation[size_t(w.FindObject("sliding_door"))] = 1.0;
  return w;
}

TEST_F(OrientationScorerTest, CountingMatchesAPerPixelReferenceForEveryTileSize) {
  WorldState state;
  const World w = CupboardOpen(&state);
  InfoGainParams p;
  p.width_px = 160;
  p.height_px = 120;
  const InfoGainParams resolved = p.Resolve(w);
  PanoramaOrientationScorer scorer(*ctx_, w, p, Face(96));
  scorer.SetState(state);
  const IdCube cube = scorer.RenderIds(Vec3(0.2, -1.0, 1.2));
  ASSERT_GT(cube.Valid(), 500);
  const OrientationSamples s = OrientationSamples::ForRobot(w.robot);
  const std::vector<int64_t> ref = ReferenceCount(cube, s, resolved);
  size_t total_texels = 0;
  for (const RoiSurface& r : w.rois) total_texels += r.texel_mask.size();
  for (int tile : {1, 7, 16, 96}) {
    OrientationCounter counter(96, tile, resolved, total_texels, OrientationEstimate::kDistinct);
    EXPECT_EQ(counter.Count(cube, s), ref) << "tile " << tile;
  }
  EXPECT_GT(*std::max_element(ref.begin(), ref.end()), 0);
}

// GL id cube against the CPU id cube: they differ only where a pixel centre lies within
// rounding of a silhouette or texel border (the rasteriser's fixed-point edge tests and float
// interpolation against the ray caster's doubles).
void ExpectCubesAgree(const IdCube& gl, const IdCube& cpu, double max_fraction) {
  ASSERT_EQ(gl.ids.size(), cpu.ids.size());
  int64_t differ = 0;
  for (size_t k = 0; k < gl.ids.size(); ++k) differ += gl.ids[k] != cpu.ids[k];
  const int64_t valid = std::max(gl.Valid(), cpu.Valid());
  ASSERT_GT(valid, 0);
  EXPECT_LE(double(differ), max_fraction * double(valid))
      << differ << " of " << valid << " valid pixels differ";
  std::printf("id cubes: %lld of %lld valid pixels differ\n", (long long)differ, (long long)valid);
}

TEST_F(OrientationScorerTest, GlIdCubeMatchesRaycastIdCubeAnalytic) {
  World w = QuadWorld();
  AddObstacle(w, Box(Vec3(1.0, 0.0, -1.0), Vec3(1.2, 1.0, 1.0)));  // hides the left half
  PanoramaOrientationScorer gl(*ctx_, w, Params640(), Face(128));
  PanoramaOrientationScorerRaycast cpu(w, Params640(), Face(128));
  for (const Vec3& c : {Vec3(0, 0, 0), Vec3(0.3, -0.4, 0.2)}) {
    ExpectCubesAgree(gl.RenderIds(c), cpu.RenderIds(c), 0.01);
  }
}

TEST_F(OrientationScorerTest, GlIdCubeMatchesRaycastIdCubeOnTheCupboard) {
  WorldState state;
  const World w = CupboardOpen(&state);
  InfoGainParams p;
  p.width_px = 160;
  p.height_px = 120;
  PanoramaOrientationScorer gl(*ctx_, w, p, Face(128));
  PanoramaOrientationScorerRaycast cpu(w, p, Face(128));
  gl.SetState(state);
  cpu.SetState(state);
  // Batched GL rendering gives the same cubes as one at a time.
  const std::vector<Vec3> at = {Vec3(0.2, -1.0, 1.2), Vec3(-0.7, -1.3, 1.2), Vec3(0.9, -0.6, 1.0)};
  // A batch gives the same cubes as one position at a time (each face is rendered alone).
  const std::vector<IdCube> batch = gl.RenderIds(at);
  for (size_t k = 0; k < at.size(); ++k) {
    EXPECT_EQ(batch[k].ids, gl.RenderIds(at[k]).ids);
    ExpectCubesAgree(batch[k], cpu.RenderIds(at[k]), 0.01);
  }
}

TEST_F(OrientationScorerTest, GlIdCubeMatchesRaycastIdCubeOnTheKitchen) {
  World w = LoadWorld(std::string(ARTICOVER_SOURCE_DIR) + "/worlds/kitchen/kitchen.yaml");
  WorldState state = WorldState::Initial(w);
  state.articulation[size_t(w.FindObject("drawer_a2"))] = 1.0;
  state.articulation[size_t(w.FindObject("upper_b_door"))] = 1.0;
  InfoGainParams p;
  p.width_px = 160;
  p.height_px = 120;
  PanoramaOrientationScorer gl(*ctx_, w, p, Face(96));
  PanoramaOrientationScorerRaycast cpu(w, p, Face(96));
  gl.SetState(state);
  cpu.SetState(state);
  for (const Vec3& c : {Vec3(2.0, 1.5, 1.2), Vec3(1.3, 1.0, 1.6)}) {
    ExpectCubesAgree(gl.RenderIds(c), cpu.RenderIds(c), 0.01);
  }
}

// Faces that no ROI with an unobserved texel can reach are filled without rendering: with
// most ROIs fully observed the GL cube still agrees with the ray-cast cube, and with everything
// observed it holds no id at all.
TEST_F(OrientationScorerTest, GlIdCubeMatchesRaycastWithMostRoisObserved) {
  World w = LoadWorld(std::string(ARTICOVER_SOURCE_DIR) + "/worlds/kitchen/kitchen.yaml");
  WorldState state = WorldState::Initial(w);  // the ROIs lie inside the furniture: open two
  state.articulation[size_t(w.FindObject("drawer_a2"))] = 1.0;
  state.articulation[size_t(w.FindObject("upper_b_door"))] = 1.0;
  InfoGainParams p;
  p.width_px = 160;
  p.height_px = 120;
  PanoramaOrientationScorer gl(*ctx_, w, p, Face(96));
  PanoramaOrientationScorerRaycast cpu(w, p, Face(96));
  gl.SetState(state);
  cpu.SetState(state);
  const Vec3 at(1.3, 1.0, 1.6);
  // Coverage with only the ROIs in `live` unobserved.
  auto only = [&](const std::vector<size_t>& live) {
    CoverageState c = CoverageState::Empty(w);
    for (size_t r = 0; r < w.rois.size(); ++r) {
      if (std::find(live.begin(), live.end(), r) == live.end()) {
        std::fill(c.observed[r].begin(), c.observed[r].end(), 1);
      }
    }
    return c;
  };
  // The ROIs seen from `at`; every other one of them stays unobserved.
  std::vector<size_t> seen, live;
  for (size_t r = 0; r < w.rois.size(); ++r) {
    gl.SetCoverage(only({r}));
    if (gl.RenderIds(at).Valid() > 0) seen.push_back(r);
  }
  ASSERT_GE(seen.size(), 2u);
  for (size_t k = 0; k < seen.size(); k += 2) live.push_back(seen[k]);
  gl.SetCoverage(only(live));
  cpu.SetCoverage(only(live));
  ExpectCubesAgree(gl.RenderIds(at), cpu.RenderIds(at), 0.01);
  gl.SetCoverage(only({}));
  EXPECT_EQ(gl.RenderIds(at).Valid(), 0);
}

TEST_F(OrientationScorerTest, TopKConfirmedMatchesBruteForceOnTheCupboard) {
  WorldState state;
  const World w = CupboardOpen(&state);
  InfoGainParams p;
  p.width_px = 160;
  p.height_px = 120;
  InfoGain ig(*ctx_, w, p);
  PanoramaOrientationScorer scorer(*ctx_, w, p);  // default face size
  ig.SetState(state);
  scorer.SetState(state);
  const OrientationSamples s = OrientationSamples::ForRobot(w.robot);
  const std::vector<Vec3> at = {Vec3(0.2, -1.0, 1.2), Vec3(-0.7, -1.3, 1.2), Vec3(0.9, -0.6, 1.2),
                                Vec3(0.5, -1.4, 1.2), Vec3(0.0, -1.6, 1.2)};
  const std::vector<ConfirmedOrientation> top3 = ConfirmTopOrientations(scorer, ig, at, s, 3);
  for (size_t k = 0; k < at.size(); ++k) {
    const OrientationResult brute = BestOrientation(ig, at[k], s);
    ASSERT_GT(brute.gain, 0);
    // The confirmed gains are Alg. 4 gains of the same poses.
    for (size_t c = 0; c < top3[k].confirmed.size(); ++c) {
      EXPECT_EQ(top3[k].confirmed_gains[c], brute.gains[size_t(top3[k].confirmed[c])]);
    }
    EXPECT_GE(double(top3[k].best.gain), 0.95 * double(brute.gain)) << "position " << k;
    std::printf("position %zu: brute %lld, top-3 %lld\n", k, (long long)brute.gain,
                (long long)top3[k].best.gain);
  }
}

// Positions in several articulation states confirmed in one Alg. 4 batch give what each
// state's own ConfirmTopOrientations gives: the same estimates, samples, gains and best pose.
TEST_F(OrientationScorerTest, ConfirmInStatesEqualsConfirmPerState) {
  World w = LoadWorld(std::string(ARTICOVER_SOURCE_DIR) + "/worlds/kitchen/kitchen.yaml");
  const WorldState closed = WorldState::Initial(w);
  WorldState open = closed;
  open.articulation[size_t(w.FindObject("drawer_a2"))] = 1.0;
  open.articulation[size_t(w.FindObject("upper_b_door"))] = 1.0;
  InfoGainParams p;
  p.width_px = 160;
  p.height_px = 120;
  InfoGain ig(*ctx_, w, p);
  PanoramaOrientationScorer scorer(*ctx_, w, p, Face(96));
  const OrientationSamples s = OrientationSamples::ForRobot(w.robot);
  const std::vector<StatePositions> groups = {{&closed, {Vec3(2.0, 1.5, 1.2), Vec3(1.3, 1.0, 1.6)}},
                                              {&open, {Vec3(2.0, 1.5, 1.2), Vec3(1.3, 1.0, 1.6)}},
                                              {&closed, {Vec3(1.3, 2.4, 1.4)}}};
  const std::vector<ConfirmedOrientation> all =
      ConfirmTopOrientationsInStates(scorer, ig, groups, s, 3);
  ASSERT_EQ(all.size(), 5u);
  size_t q = 0;
  int64_t sum = 0;
  for (const StatePositions& g : groups) {
    scorer.SetState(*g.state);
    ig.SetState(*g.state);
    for (const ConfirmedOrientation& one :
         ConfirmTopOrientations(scorer, ig, g.positions_W, s, 3)) {
      const ConfirmedOrientation& c = all[q++];
      EXPECT_EQ(c.estimates, one.estimates);
      EXPECT_EQ(c.confirmed, one.confirmed);
      EXPECT_EQ(c.confirmed_gains, one.confirmed_gains);
      EXPECT_EQ(c.best.gain, one.best.gain);
      EXPECT_EQ(c.best.yaw_rad, one.best.yaw_rad);
      EXPECT_EQ(c.best.pitch_rad, one.best.pitch_rad);
      sum += c.best.gain;
    }
  }
  EXPECT_GT(sum, 0);
  // The open objects change what one of the same positions sees.
  EXPECT_TRUE(all[0].estimates != all[2].estimates || all[1].estimates != all[3].estimates);
}

// The id-cube cache: on the kitchen, a sequence of calls like a planner's (several positions in
// the initial state, with objects opened, with more coverage, back to the start, then less
// coverage) gives exactly the cubes of a scorer without a cache, while cubes are taken from
// the cache or updated face by face from one in another state.
TEST_F(OrientationScorerTest, CachedAndUpdatedIdCubesEqualFreshOnes) {
  World w = LoadWorld(std::string(ARTICOVER_SOURCE_DIR) + "/worlds/kitchen/kitchen.yaml");
  InfoGainParams p;
  p.width_px = 160;
  p.height_px = 120;
  OrientationScorerParams cached = Face(96), fresh = Face(96);
  fresh.cache_entries = 0;
  PanoramaOrientationScorer a(*ctx_, w, p, cached), b(*ctx_, w, p, fresh);
  const WorldState closed = WorldState::Initial(w);
  WorldState open = closed;
  open.articulation[size_t(w.FindObject("drawer_a2"))] = 1.0;
  open.articulation[size_t(w.FindObject("upper_b_door"))] = 1.0;
  WorldState fridge = open;
  fridge.articulation[size_t(w.FindObject("fridge_door"))] = 1.0;
  const CoverageState none = CoverageState::Empty(w);
  CoverageState some = none;
  for (size_t r = 0; r < some.observed.size(); ++r)
    for (size_t k = 0; k < some.observed[r].size(); k += 2) some.observed[r][k] = 1;
  struct Call {
    const WorldState* state;
    const CoverageState* coverage;
  };
  WorldState pantry = closed;  // first met with coverage, then without
  pantry.articulation[size_t(w.FindObject("pantry_door"))] = 1.0;
  const std::vector<Call> calls = {
      {&closed, &none}, {&open, &none},   {&fridge, &none}, {&open, &some},   {&closed, &some},
      {&fridge, &some}, {&pantry, &some}, {&closed, &none}, {&pantry, &none}, {&fridge, &none}};
  const std::vector<Vec3> positions = {Vec3(2.0, 1.5, 1.2), Vec3(1.3, 1.0, 1.6),
                                       Vec3(1.3, 2.4, 1.4), Vec3(2.6, 2.0, 1.0)};
  int64_t ids_seen = 0;
  std::set<std::vector<uint32_t>> distinct;
  for (const Call& c : calls) {
    for (PanoramaOrientationScorer* s : {&a, &b}) {
      s->SetState(*c.state);
      s->SetCoverage(*c.coverage);
    }
    for (const Vec3& x : positions) {
      const IdCube ca = a.RenderIds(x), cb = b.RenderIds(x);
      ASSERT_EQ(ca.face_px, cb.face_px);
      EXPECT_EQ(ca.position_W, cb.position_W);
      EXPECT_EQ(ca.ids, cb.ids);
      ids_seen += cb.Valid();
      distinct.insert(cb.ids);
    }
  }
  EXPECT_GT(ids_seen, 1000);
  // States and coverages change the cubes, so equal cubes are no accident.
  EXPECT_GT(distinct.size(), 3 * positions.size());
  OrientationScorerParams bad;
  bad.cache_entries = -1;
  EXPECT_THROW(bad.Validate(), InputError);
}

}  // namespace
}  // namespace articover::gpu
