// The GLES integrator of Alg. 6 against the CPU oracle (exact integers) on random synthetic
// panoramas and on a rendered analytic scene, scan == propagation, and the utility estimator
// end to end on tiny worlds (no objects / no anchors / poses that must not be scored).
// FAILS (does not skip) without a GLES context.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "../common/gl_suite.h"
#include "articover/core/error.h"
#include "articover/gpu/context.h"
#include "articover/gpu/navigation.h"
#include "articover/gpu/occupancy.h"
#include "articover/gpu/panorama.h"
#include "articover/gpu/utility.h"
#include "articover/sim/loader.h"
#include "test_worlds.h"

namespace articover::gpu {
namespace {

using namespace articover::testing;

class UtilityGles : public articover::testing::GlSuite {};

Panorama Random(int W, int H, int cells, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> cls(0, 3), cell(-1, cells - 1);
  Panorama p;
  p.width = W;
  p.height = H;
  p.classes.resize(size_t(W) * H);
  p.cells.resize(p.classes.size());
  for (size_t i = 0; i < p.classes.size(); ++i) {
    p.classes[i] = uint8_t(cls(rng));
    p.cells[i] = p.classes[i] == 3 ? cell(rng) : -1;
  }
  return p;
}

TEST_F(UtilityGles, IntegralAndGainsEqualTheCpuOracleOnRandomPanoramas) {
  auto cpu = MakePanoramaIntegrator("cpu", nullptr);
  auto gles = MakePanoramaIntegrator("gles", ctx_);
  EXPECT_EQ(gles->name(), "gles");
  int seed = 1;
  for (int W : {8, 62, 256, 1030}) {  // 1030: several entries per invocation, a ragged end
    const Panorama p = Random(W, W / 2, 37, uint32_t(seed++));
    for (const ScanSpec spec : {ScanSpec{0, +1, 0}, ScanSpec{W / 3, -1, 0}, ScanSpec{W - 1, +1, 0},
                                ScanSpec{W / 2, -1, W / 8 + 1}}) {
      int passes = 0;
      const auto scan = gles->Integral(p, spec, IntegralMethod::kScan, &passes);
      EXPECT_EQ(passes, 1);  // one workgroup per row
      EXPECT_EQ(scan, cpu->Integral(p, spec, IntegralMethod::kScan)) << "W " << W;
      EXPECT_EQ(gles->CellGains(p, spec, 37, IntegralMethod::kScan),
                cpu->CellGains(p, spec, 37, IntegralMethod::kScan))
          << "W " << W << " start " << spec.start_col;
    }
  }
}

TEST_F(UtilityGles, ScanEqualsThePropagationBaseline) {
  auto gles = MakePanoramaIntegrator("gles", ctx_);
  const Panorama p = Random(128, 64, 50, 7);
  const ScanSpec spec{40, -1, 0};
  int scan_passes = 0, prop_passes = 0;
  const auto a = gles->Integral(p, spec, IntegralMethod::kScan, &scan_passes);
  const auto b = gles->Integral(p, spec, IntegralMethod::kPropagation, &prop_passes);
  EXPECT_EQ(a, b);
  EXPECT_EQ(scan_passes, 1);
  EXPECT_EQ(prop_passes, 127);
  EXPECT_EQ(gles->CellGains(p, spec, 50, IntegralMethod::kScan),
            gles->CellGains(p, spec, 50, IntegralMethod::kPropagation));
}

// A 4 x 4 m room with an open-fronted box ("cupboard") on the north wall, an ROI on its floor,
// a sliding front panel (object "door") that slides out of the way along +x.
World CupboardRoom() {
  World w = EmptyWorld();
  w.reachable[0].region = AlignedBox2(Vec2(-1.6, -1.6), Vec2(1.6, 1.6));
  w.reachable[0].z_min = w.reachable[0].z_max = 1.0;
  w.grid.resolution_m = 0.1;
  w.costs.gain_per_texel = 1e-2;  // 800 ROI texels are worth 8, more than any path costs here
  AddObstacle(w, Box(Vec3(-2, -2, -0.1), Vec3(2, 2, 0.0), "floor"), 0, GeometryRole::kFloor);
  // Cupboard: x in [-0.4, 0.4], y in [1.0, 1.4], z in [0.3, 0.9]; sides, back, top, bottom.
  AddObstacle(w, Box(Vec3(-0.42, 1.0, 0.3), Vec3(-0.4, 1.4, 0.9), "side_l"));
  AddObstacle(w, Box(Vec3(0.4, 1.0, 0.3), Vec3(0.42, 1.4, 0.9), "side_r"));
  AddObstacle(w, Box(Vec3(-0.42, 1.4, 0.3), Vec3(0.42, 1.42, 0.9), "back"));
  AddObstacle(w, Box(Vec3(-0.42, 1.0, 0.9), Vec3(0.42, 1.42, 0.92), "top"));
  AddObstacle(w, Box(Vec3(-0.42, 1.0, 0.28), Vec3(0.42, 1.42, 0.3), "bottom"));
  AddRoi(w,
         Quad(Vec3(-0.4, 1.0, 0.301), Vec3(0.4, 1.0, 0.301), Vec3(0.4, 1.4, 0.301),
              Vec3(-0.4, 1.4, 0.301)),
         50.0, "inside");
  const int door = AddSlider(w, "door", Vec3::UnitX(), 0.85);
  AddObstacle(w, Box(Vec3(-0.42, 0.97, 0.3), Vec3(0.42, 0.99, 0.9), "panel"), door);
  return w;
}

TEST_F(UtilityGles, RenderedSceneGivesTheSameGainsOnBothBackendsAndAUsefulMap) {
  const World w = CupboardRoom();
  WorldState s = WorldState::Initial(w);
  s.articulation[0] = 1.0;
  Navigator nav(ctx_, w);
  const NavigationMaps maps = nav.Compute(s, {0.0, -1.0});
  const AnchorSet anchors = MakeUtilityAnchors(w, s, 0, {});
  ASSERT_EQ(anchors.anchors.size(), 6u);
  PanoramaParams pp;
  pp.width_px = 256;
  PanoramaRenderer renderer(*ctx_, w, nav.geometry(), pp);
  renderer.SetState(s);
  auto cpu = MakePanoramaIntegrator("cpu", nullptr);
  auto gles = MakePanoramaIntegrator("gles", ctx_);
  int nonzero = 0;
  for (const auto& a : anchors.anchors) {
    const Panorama p = renderer.Render(a.position_W);
    const ScanSpec spec = ScanSpecFor(a, p.width);
    const auto g = gles->CellGains(p, spec, int(nav.geometry().size()), IntegralMethod::kScan);
    EXPECT_EQ(g, cpu->CellGains(p, spec, int(nav.geometry().size()), IntegralMethod::kScan));
    for (int v : g) nonzero += v > 0;
  }
  EXPECT_GT(nonzero, 0);
  UtilityParams up;
  up.panorama = pp;
  for (const char* backend : {"cpu", "gles"}) {
    up.integrator = backend;
    UtilityEstimator est(*ctx_, w, nav.geometry(), up);
    const UtilityMap m =
        est.Estimate(s, WorldState::Initial(w).articulation, CoverageState::Empty(w), maps, 0);
    EXPECT_EQ(m.integrator, backend);
    const int best = m.BestCell();
    ASSERT_GE(best, 0);
    // Impassable cells are never scored; the best cell lies in front of the cupboard (y < 1).
    for (size_t c = 0; c < m.utility.data.size(); ++c) {
      if (maps.costmap.nav2.data[c] > kMaxFreeCost) {
        EXPECT_TRUE(std::isinf(m.utility.data[c]));
      }
    }
    EXPECT_LT(m.geometry.CellCenter(best % m.geometry.width, best / m.geometry.width).y(), 1.0);
    EXPECT_GT(m.ig_texels.data[size_t(best)], 0.0f);
    // Poses in an obstacle / off the map are reported, not scored.
    EXPECT_EQ(ScorePose(m, maps, {0.0, 1.2}).status, PoseStatus::kImpassable);
    EXPECT_EQ(ScorePose(m, maps, {5.0, 0.0}).status, PoseStatus::kOffMap);
    EXPECT_EQ(ScorePose(m, maps, {0.0, -1.0}).status, PoseStatus::kOk);
  }
}

TEST_F(UtilityGles, PanoramaTexelIdsReclassifyExactlyAndTheCacheEqualsFreshRenders) {
  const World w = CupboardRoom();
  WorldState s = WorldState::Initial(w);
  s.articulation[0] = 1.0;
  Navigator nav(ctx_, w);
  const NavigationMaps maps = nav.Compute(s, {0.0, -1.0});
  PanoramaParams pp;
  pp.width_px = 256;
  PanoramaRenderer renderer(*ctx_, w, nav.geometry(), pp);
  renderer.SetState(s);
  // Observe every other texel of every ROI: a render with that coverage and a reclassified
  // render with none give identical classes.
  CoverageState half = CoverageState::Empty(w);
  for (auto& obs : half.observed)
    for (size_t k = 0; k < obs.size(); k += 2) obs[k] = 1;
  const AnchorSet anchors = MakeUtilityAnchors(w, s, 0, {});
  int roi_pixels = 0;
  for (const auto& a : anchors.anchors) {
    renderer.SetCoverage(half);
    const Panorama truth = renderer.Render(a.position_W);
    renderer.SetCoverage(CoverageState::Empty(w));
    Panorama p = renderer.Render(a.position_W);
    Reclassify(w, half, &p);
    EXPECT_EQ(p.classes, truth.classes);
    EXPECT_EQ(p.cells, truth.cells);
    for (size_t k = 0; k < p.classes.size(); ++k) {
      const bool roi = p.classes[k] == 1 || p.classes[k] == 2;
      EXPECT_EQ(roi, p.texels[k] >= 0) << k;
      roi_pixels += roi;
    }
  }
  EXPECT_GT(roi_pixels, 0);
  // The estimator with and without its cache, over a sequence of coverages (the cache is
  // filled by the first call, reused by the next).
  UtilityParams cached, fresh;
  cached.panorama = fresh.panorama = pp;
  fresh.panorama_cache_entries = 0;
  UtilityEstimator a(*ctx_, w, nav.geometry(), cached), b(*ctx_, w, nav.geometry(), fresh);
  const auto p0 = WorldState::Initial(w).articulation;
  for (const CoverageState& cov : {CoverageState::Empty(w), half, CoverageState::Empty(w)}) {
    const UtilityMap ma = a.Estimate(s, p0, cov, maps, 0), mb = b.Estimate(s, p0, cov, maps, 0);
    EXPECT_EQ(ma.ig_texels.data, mb.ig_texels.data);
    EXPECT_EQ(ma.utility.data, mb.utility.data);
  }
  EXPECT_THROW(UtilityEstimator(*ctx_, w, nav.geometry(),
                                [] {
                                  UtilityParams bad;
                                  bad.panorama_cache_entries = -1;
                                  return bad;
                                }()),
               InputError);
}

// Panorama::links_seen and the estimator's reuse of enclosed anchors: on the kitchen, a
// sequence of configurations like a planner step's (nothing moved, each of a few objects
// opened, one left open and another opened) gives exactly the maps of an estimator without a
// cache, while many of the "move nothing" map's ROI-corner anchors (inside closed furniture)
// are not rendered again once some object elsewhere is opened.
TEST_F(UtilityGles, EnclosedAnchorsReusedWhenOnlyUnseenLinksMoveGiveTheFreshMaps) {
  const World w = LoadWorld(std::string(ARTICOVER_SOURCE_DIR) + "/worlds/kitchen/kitchen.yaml");
  auto object = [&](const std::string& name) {
    for (size_t i = 0; i < w.objects.size(); ++i)
      if (w.objects[i].name == name) return int(i);
    ADD_FAILURE() << "no object " << name;
    return 0;
  };
  auto roi_link = [&](const std::string& name) {
    for (const RoiSurface& r : w.rois)
      if (r.name == name) return r.link;
    ADD_FAILURE() << "no ROI " << name;
    return 0;
  };
  Navigator nav(ctx_, w);
  UtilityParams cached, fresh;
  cached.panorama.width_px = fresh.panorama.width_px = 128;
  fresh.panorama_cache_entries = 0;
  UtilityEstimator a(*ctx_, w, nav.geometry(), cached), b(*ctx_, w, nav.geometry(), fresh);
  const WorldState s0 = WorldState::Initial(w);
  const CoverageState cov = CoverageState::Empty(w);
  std::vector<WorldState> states{s0};
  for (const char* name : {"fridge_door", "pantry_door", "drawer_a1"}) {
    WorldState s = s0;
    s.articulation[size_t(object(name))] = 1.0;
    states.push_back(s);
  }
  WorldState both = states[1];
  both.articulation[size_t(object("pantry_door"))] = 1.0;
  states.push_back(both);
  states.push_back(s0);  // back to the start: plain cache hits
  int derived = 0;
  for (const WorldState& s : states) {
    const NavigationMaps maps = nav.Compute(s, {1.3, 0.8});
    const AnchorSet anchors = MakeUtilityAnchors(w, s, -1, {});
    const UtilityMap ma = a.EstimateWithAnchors(s, s0.articulation, cov, maps, anchors);
    const UtilityMap mb = b.EstimateWithAnchors(s, s0.articulation, cov, maps, anchors);
    EXPECT_EQ(ma.ig_texels.data, mb.ig_texels.data);
    EXPECT_EQ(ma.utility.data, mb.utility.data);
    for (const std::string& note : ma.notes) {
      int rendered = 0, from_cache = 0, enclosed = 0;
      if (std::sscanf(note.c_str(), "panoramas: %d rendered, %d from the cache, %d enclosed",
                      &rendered, &from_cache, &enclosed) == 3)
        derived += enclosed;
    }
  }
  std::printf("[ stats    ] %d anchor panoramas derived as enclosed\n", derived);
  EXPECT_GT(derived, 50);
  // links_seen: from inside the closed fridge the panorama shows the fridge (its shelves) and
  // its door, nothing of the pantry or of its door.
  PanoramaRenderer r(*ctx_, w, nav.geometry(), cached.panorama);
  r.SetState(s0);
  r.SetCoverage(cov);
  const RoiSurface* shelf = nullptr;
  for (const RoiSurface& roi : w.rois)
    if (roi.name == "fridge_shelf_1") shelf = &roi;
  ASSERT_NE(shelf, nullptr);
  const std::vector<Iso3> X_WL = LinkPoses(w, s0);
  const Vec3 inside = X_WL[size_t(shelf->link)] * shelf->mesh.bounds().center() + Vec3(0, 0, 0.1);
  const Panorama p = r.Render(inside);
  ASSERT_EQ(p.links_seen.size(), w.links.size());
  const int fridge_door =
      w.joints[size_t(w.objects[size_t(object("fridge_door"))].joint)].child_link;
  const int pantry_door =
      w.joints[size_t(w.objects[size_t(object("pantry_door"))].joint)].child_link;
  EXPECT_EQ(p.links_seen[size_t(roi_link("fridge_shelf_1"))], 1);
  EXPECT_EQ(p.links_seen[size_t(fridge_door)], 1);
  EXPECT_EQ(p.links_seen[size_t(pantry_door)], 0);
  EXPECT_EQ(p.links_seen[size_t(roi_link("pantry_shelf_0"))], 0);
}

// PanoramaRenderer::RenderUpdate: on the kitchen, from every "move nothing" anchor, a panorama
// of the initial state updated to one with the fridge door and a drawer opened (only the faces
// FacesChangedBetween names drawn again) equals a fresh render in every field; a mask that
// leaves out a changed face does not, so the comparison can fail.
TEST_F(UtilityGles, PanoramaUpdatedFromAnotherStateEqualsAFreshRender) {
  const World w = LoadWorld(std::string(ARTICOVER_SOURCE_DIR) + "/worlds/kitchen/kitchen.yaml");
  Navigator nav(ctx_, w);
  PanoramaParams pp;
  pp.width_px = 128;
  PanoramaRenderer r(*ctx_, w, nav.geometry(), pp);
  const WorldState s0 = WorldState::Initial(w);
  WorldState s1 = s0;
  for (size_t i = 0; i < w.objects.size(); ++i)
    if (w.objects[i].name == "fridge_door" || w.objects[i].name == "drawer_a1")
      s1.articulation[i] = 1.0;
  ASSERT_NE(s1.articulation, s0.articulation);
  const std::vector<Iso3> X0 = LinkPoses(w, s0), X1 = LinkPoses(w, s1);
  CoverageState cov = CoverageState::Empty(w);
  for (size_t k = 0; k < cov.observed[0].size(); k += 3) cov.observed[0][k] = 1;
  r.SetCoverage(cov);
  const AnchorSet anchors = MakeUtilityAnchors(w, s0, -1, {});
  ASSERT_GT(anchors.anchors.size(), 20u);
  int partial = 0, changed_pixels = 0, wrong_mask_differs = 0;
  for (const UtilityAnchor& a : anchors.anchors) {
    r.SetState(s0);
    const Panorama before = r.Render(a.position_W);
    r.SetState(s1);
    const Panorama fresh = r.Render(a.position_W);
    const uint8_t faces = r.FacesChangedBetween(a.position_W, X0, X1);
    EXPECT_EQ(faces, r.FacesChangedBetween(a.position_W, X1, X0));
    partial += faces != kAllCubeFaces;
    Panorama updated;
    r.RenderUpdate(a.position_W, before, faces, &updated);
    EXPECT_EQ(updated.width, fresh.width);
    EXPECT_EQ(updated.height, fresh.height);
    EXPECT_EQ(updated.classes, fresh.classes);
    EXPECT_EQ(updated.cells, fresh.cells);
    EXPECT_EQ(updated.texels, fresh.texels);
    EXPECT_EQ(updated.links, fresh.links);
    EXPECT_EQ(updated.links_seen, fresh.links_seen);
    for (size_t k = 0; k < fresh.classes.size(); ++k)
      changed_pixels += fresh.classes[k] != before.classes[k] || fresh.links[k] != before.links[k];
    if (fresh.classes != before.classes && faces != 0) {
      Panorama wrong;
      r.RenderUpdate(a.position_W, before, uint8_t(faces & (faces - 1)), &wrong);  // one fewer
      wrong_mask_differs += wrong.classes != fresh.classes || wrong.links != fresh.links;
    }
  }
  std::printf("[ stats    ] %zu anchors, %d with fewer than six faces to draw, %d pixels changed\n",
              anchors.anchors.size(), partial, changed_pixels);
  EXPECT_GT(partial, int(anchors.anchors.size()) / 2);
  EXPECT_GT(changed_pixels, 1000);
  EXPECT_GT(wrong_mask_differs, 0);
}

TEST_F(UtilityGles, WorldsWithoutObjectsOrAnchors) {
  // ROI but no objects: ROI-corner anchors, a finite map.
  World w = CupboardRoom();
  w.objects.clear();
  Navigator nav(ctx_, w);
  const NavigationMaps maps = nav.Compute(WorldState::Initial(w), {0.0, -1.0});
  UtilityParams up;
  up.panorama.width_px = 128;
  UtilityEstimator est(*ctx_, w, nav.geometry(), up);
  const UtilityMap m = est.Estimate(WorldState::Initial(w), {}, CoverageState::Empty(w), maps, -1);
  EXPECT_EQ(m.anchors.size(), 4u);
  EXPECT_GE(m.BestCell(), 0);
  // Neither ROI nor anchors: utility = -cost, with a note saying why.
  World bare = EmptyWorld();
  bare.grid.resolution_m = 0.2;
  Navigator nav2(ctx_, bare);
  const NavigationMaps m2 = nav2.Compute(WorldState::Initial(bare), {0.0, 0.0});
  UtilityEstimator est2(*ctx_, bare, nav2.geometry(), up);
  const UtilityMap u2 =
      est2.Estimate(WorldState::Initial(bare), {}, CoverageState::Empty(bare), m2, -1);
  EXPECT_TRUE(u2.anchors.empty());
  ASSERT_FALSE(u2.notes.empty());
  EXPECT_NE(u2.notes.back().find("no anchors"), std::string::npos);
  const int c = m2.paths.source;
  EXPECT_FLOAT_EQ(u2.utility.data[size_t(c)], -float(bare.costs.beta * u2.cost.data[size_t(c)]));
}

}  // namespace
}  // namespace articover::gpu
