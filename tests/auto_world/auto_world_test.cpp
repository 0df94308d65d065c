// Automatic ROIs and articulations (experiments/auto_world.h) on llvmpipe:
//  - the revealed ROIs of the cupboard and the kitchen (their hand-made ROIs stripped) recover
//    the hand-made ones: of the area in m2 (texel counts times texel area) of the hand-made ROIs'
//    texels that are hidden with everything closed and seen with something open (the same views
//    decide both), at least 90 % has an automatic ROI texel within 1 cm; the extra area (what
//    the hand-made ROIs leave out) is printed. The kitchen runs on the lattice at twice the
//    spacing and one camera height, a unit test's budget (docs/world-format.md gives the
//    figures of the full lattice);
//  - the coverable bound of a run on them is all of them;
//  - resolving is deterministic (byte for byte) and cached;
//  - the CPU backend agrees with GLES (tolerance at the test);
//  - `articulations: auto` drops a stove knob and a push button and keeps the door; an explicit
//    list wins; `visible` adds what is seen closed; a composition's ROIs carry its prefix; a
//    world that reveals nothing has no ROI.
#include "articover/experiments/auto_world.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <utility>
#include <vector>

#include <unistd.h>

#include "../common/gl_suite.h"
#include "../sim/test_util.h"
#include "articover/core/error.h"
#include "articover/sim/loader.h"
#include "fixtures.h"
#include "roi_samples.h"

namespace articover::experiments {
namespace {

namespace fs = std::filesystem;

const fs::path kWorlds = fs::path(ARTICOVER_SOURCE_DIR) / "worlds";

// A world YAML around cabinet.urdf: the floor around it (as a bare URDF gets), a start in front.
const std::string kAround =
    "urdf: cabinet.urdf\nreachable:\n  - {name: floor, type: plane, min_m: [-1.8, -2.0], "
    "max_m: [2.0, 2.0], height_m: 1.4}\nrobot:\n  initial_pose: {x_m: 1.2, y_m: 0.0, "
    "yaw_deg: 180}\n";

double Area(const RoiSurface& r, int64_t texels) {
  return double(texels) / (r.texels_per_m * r.texels_per_m);
}

double RoiArea(const World& w) {
  double a = 0.0;
  for (const RoiSurface& r : w.rois) a += Area(r, r.texel_count);
  return a;
}

// ROI texel centres in the world with everything closed, each with its area, hashed by 1 cm
// cells: Near(q) finds one within 1 cm in x, y and z.
struct Points {
  static constexpr double kR = 0.01;
  std::vector<std::pair<Vec3, double>> points;
  std::map<std::array<int64_t, 3>, std::vector<Vec3>> cells;

  static std::array<int64_t, 3> Cell(const Vec3& q) {
    return {int64_t(std::floor(q.x() / kR)), int64_t(std::floor(q.y() / kR)),
            int64_t(std::floor(q.z() / kR))};
  }
  void Add(const Vec3& q, double area) {
    points.emplace_back(q, area);
    cells[Cell(q)].push_back(q);
  }
  bool Near(const Vec3& q) const {
    const auto c = Cell(q);
    for (int64_t dx = -1; dx <= 1; ++dx) {
      for (int64_t dy = -1; dy <= 1; ++dy) {
        for (int64_t dz = -1; dz <= 1; ++dz) {
          auto it = cells.find({c[0] + dx, c[1] + dy, c[2] + dz});
          if (it == cells.end()) continue;
          for (const Vec3& p : it->second) {
            if ((p - q).cwiseAbs().maxCoeff() <= kR) return true;
          }
        }
      }
    }
    return false;
  }
};

// The texels of w's ROIs (only those set in `only`, when given).
Points TexelPoints(const World& w, const CoverageState* only) {
  WorldState closed = WorldState::Initial(w);
  std::fill(closed.articulation.begin(), closed.articulation.end(), 0.0);
  const std::vector<Iso3> X_WL = LinkPoses(w, closed);
  Points out;
  for (size_t r = 0; r < w.rois.size(); ++r) {
    const RoiSurface& roi = w.rois[r];
    for (const gpu::detail::TexelSample& s : gpu::detail::SampleRoi(roi)) {
      if (only && !only->observed[r][size_t(s.texel)]) continue;
      out.Add(X_WL[size_t(roi.link)] * s.p_L, Area(roi, 1));
    }
  }
  return out;
}

double Seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

class AutoWorldTest : public articover::testing::GlSuite {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("articover_auto_world_test_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    ::setenv("ARTICOVER_CACHE_DIR", (dir_ / "cache").c_str(), 1);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // The hand-made world and its stripped copy (roi: auto revealed) resolved. Recovered: the area
  // of the hand-made ROI texels hidden closed and seen open (RevealedTexels, the same views) that
  // an automatic ROI texel lies within 1 cm of (the hand-made ROIs float 3 mm above the surface
  // they mark); extra: the area of automatic ROI texels with no hand-made ROI texel that near.
  void ExpectRecovered(const fs::path& yaml, const AutoWorldParams& p, double min_recovered) {
    const World hand = LoadWorld(yaml);
    auto t0 = std::chrono::steady_clock::now();
    const CoverageState revealed = RevealedTexels(hand, ctx_, p);
    const double hand_s = Seconds(t0);
    const World stripped = LoadWorld(test::StrippedCopy(yaml, dir_, "roi: {auto: revealed}"));
    t0 = std::chrono::steady_clock::now();
    const World resolved = ResolveWorld(stripped, ctx_, p);
    const double auto_s = Seconds(t0);
    const Points auto_pts = TexelPoints(resolved, nullptr);
    const Points hand_all = TexelPoints(hand, nullptr), hand_pts = TexelPoints(hand, &revealed);
    double hand_m2 = 0, recovered_m2 = 0, auto_m2 = 0, extra_m2 = 0;
    for (const auto& [q, a] : hand_pts.points) {
      hand_m2 += a;
      recovered_m2 += auto_pts.Near(q) ? a : 0.0;
    }
    for (const auto& [q, a] : auto_pts.points) {
      auto_m2 += a;
      extra_m2 += hand_all.Near(q) ? 0.0 : a;
    }
    std::printf(
        "%s: hand-made revealed %.4f m2 (%.1f s); automatic revealed %.4f m2 in %zu ROIs "
        "(%.1f s): recovered %.4f m2 (%.1f %%), extra %.4f m2 (%.1f %% of the hand-made)\n",
        yaml.filename().c_str(), hand_m2, hand_s, auto_m2, resolved.rois.size(), auto_s,
        recovered_m2, 100.0 * recovered_m2 / hand_m2, extra_m2, 100.0 * extra_m2 / hand_m2);
    for (const RoiSurface& r : resolved.rois) {
      std::printf("  %-28s %8lld texels %.4f m2\n", r.name.c_str(),
                  static_cast<long long>(r.texel_count), Area(r, r.texel_count));
    }
    ASSERT_GT(hand_m2, 0.0);
    EXPECT_GE(recovered_m2, min_recovered * hand_m2);
  }

  fs::path dir_;
};

TEST_F(AutoWorldTest, CupboardRevealedRoisRecoverTheHandMadeOnes) {
  const AutoWorldParams defaults;
  ExpectRecovered(kWorlds / "cupboard/cupboard.yaml", defaults, 0.90);
}

// ARTICOVER_AUTO_WORLD_FULL_LATTICE=1 measures on the default lattice (the figures of
// docs/world-format.md; about 4 minutes on llvmpipe).
TEST_F(AutoWorldTest, KitchenRevealedRoisRecoverTheHandMadeOnes) {
  AutoWorldParams p;  // the lattice at twice the spacing and one height: a unit test's budget
  if (!std::getenv("ARTICOVER_AUTO_WORLD_FULL_LATTICE")) {
    p.views.spacing_m = 0.5;
    p.views.height_samples = 1;
  }
  ExpectRecovered(kWorlds / "kitchen/kitchen.yaml", p, 0.90);
}

TEST_F(AutoWorldTest, TheBoundOfAutomaticRoisIsAllOfThem) {
  const World w = ResolveWorld(LoadWorld(kWorlds / "cupboard/cupboard.urdf"), ctx_);
  ASSERT_FALSE(w.rois.empty());
  EXPECT_EQ(w.rois[0].name, "auto/cupboard");
  const Bound b = ComputeBound(w, *ctx_, BoundParams{});
  EXPECT_GE(b.coverable_texels, b.total_texels * 999 / 1000)
      << b.coverable_texels << " of " << b.total_texels;
}

TEST_F(AutoWorldTest, ResolvingIsDeterministicAndCached) {
  const World bare = LoadWorld(kWorlds / "cupboard/cupboard.urdf");
  AutoWorldParams fresh;
  fresh.use_cache = false;
  const World a = ResolveWorld(bare, ctx_, fresh);
  const World b = ResolveWorld(bare, ctx_, fresh);
  ASSERT_EQ(a.rois.size(), b.rois.size());
  for (size_t r = 0; r < a.rois.size(); ++r) {
    EXPECT_EQ(a.rois[r].texel_mask, b.rois[r].texel_mask);
    EXPECT_EQ(a.rois[r].mesh.positions, b.rois[r].mesh.positions);
    EXPECT_EQ(a.rois[r].mesh.uvs, b.rois[r].mesh.uvs);
  }
  const World c1 = ResolveWorld(bare, ctx_);
  EXPECT_FALSE(c1.auto_outcome.cached);
  const World c2 = ResolveWorld(bare, ctx_);
  EXPECT_TRUE(c2.auto_outcome.cached);
  EXPECT_EQ(c2.auto_outcome.backend, "gles");
  ASSERT_EQ(c2.rois.size(), a.rois.size());
  for (size_t r = 0; r < a.rois.size(); ++r) EXPECT_EQ(c2.rois[r].texel_mask, a.rois[r].texel_mask);
  // Resolving a resolved world changes nothing.
  EXPECT_EQ(ResolveWorld(c2, ctx_).rois.size(), c2.rois.size());
}

// The CPU ray caster decides occlusion exactly; GLES by a 256-pixel cube face's depth buffer,
// which takes a texel centre within about a pixel of an occluder's silhouette (the first row of
// texels along a wall that stands on a shelf) for hidden. So the CPU's ROIs hold the GLES ones
// and the rows along such edges: the test requires 97 % of the GLES texels in the CPU's ROIs and
// the CPU's within 10 % of the GLES count (llvmpipe: 98.5 % and +7.6 %).
TEST_F(AutoWorldTest, CpuBackendAgreesWithGles) {
  const World bare = LoadWorld(kWorlds / "cupboard/cupboard.urdf");
  AutoWorldParams cpu;
  cpu.backend = "cpu-raycast";
  const World c = ResolveWorld(bare, nullptr, cpu);
  const World g = ResolveWorld(bare, ctx_);
  EXPECT_EQ(c.auto_outcome.backend, "cpu-raycast");
  ASSERT_EQ(c.rois.size(), g.rois.size());
  int64_t both = 0;
  for (size_t r = 0; r < c.rois.size(); ++r) {
    ASSERT_EQ(c.rois[r].name, g.rois[r].name);
    ASSERT_EQ(c.rois[r].texel_mask.size(), g.rois[r].texel_mask.size());  // the same atlas
    for (size_t t = 0; t < c.rois[r].texel_mask.size(); ++t) {
      both += c.rois[r].texel_mask[t] && g.rois[r].texel_mask[t];
    }
  }
  const double tc = double(c.TotalRoiTexels()), tg = double(g.TotalRoiTexels());
  std::printf(
      "cupboard: gles %.0f texels (%.1f s), cpu-raycast %.0f texels (%.1f s), %lld in "
      "both\n",
      tg, g.auto_outcome.wall_s, tc, c.auto_outcome.wall_s, static_cast<long long>(both));
  EXPECT_GE(double(both), 0.97 * tg);
  EXPECT_NEAR(tc, tg, 0.10 * tg);
  EXPECT_EQ(c.objects.size(), g.objects.size());
}

TEST_F(AutoWorldTest, ArticulationsAutoDropsKnobsAndKeepsTheDoor) {
  test::TempDir files;
  const fs::path urdf = files.Write("cabinet.urdf", test::CabinetWithKnobsUrdf());
  const World w = ResolveWorld(LoadWorld(urdf), ctx_);
  ASSERT_EQ(w.objects.size(), 1u);
  EXPECT_EQ(w.objects[0].name, "door_hinge");
  ASSERT_EQ(w.auto_outcome.dropped_joints.size(), 2u);
  EXPECT_EQ(w.auto_outcome.dropped_joints[0].joint, "knob_spin");
  EXPECT_EQ(w.auto_outcome.dropped_joints[1].joint, "button_push");
  EXPECT_NE(w.auto_outcome.dropped_joints[0].reason.find("moves a part of 0.040 m"),
            std::string::npos)
      << w.auto_outcome.dropped_joints[0].reason;
  // The shelf and the bottom inside the carcass are revealed; nothing on the knob or button.
  ASSERT_EQ(w.rois.size(), 1u);
  EXPECT_EQ(w.rois[0].name, "auto/carcass");
  EXPECT_GT(w.rois[0].area_m2, 0.3);
  // An explicit list wins: the knob stays an object.
  const fs::path listed = files.Write(
      "listed.yaml", kAround +
                         "articulations:\n  - {name: knob, joint: knob_spin, closed: 0, "
                         "open: 3.14}\n  - {name: door, joint: door_hinge}\n");
  const World l = ResolveWorld(LoadWorld(listed), ctx_);
  EXPECT_EQ(l.objects.size(), 2u);
  EXPECT_TRUE(l.auto_outcome.dropped_joints.empty());
}

TEST_F(AutoWorldTest, VisibleAddsWhatIsSeenClosedAndFacesAllMore) {
  test::TempDir files;
  files.Write("cabinet.urdf", test::CabinetUrdf(false));
  const World revealed = ResolveWorld(LoadWorld(files.path() / "cabinet.urdf"), ctx_);
  const World visible =
      ResolveWorld(LoadWorld(files.Write("v.yaml", kAround + "roi: {auto: visible}\n")), ctx_);
  const World all = ResolveWorld(
      LoadWorld(files.Write("a.yaml", kAround + "roi: {auto: visible, faces: all}\n")), ctx_);
  // The top (0.5 x 0.8 m) is seen closed: visible, not revealed.
  EXPECT_GT(RoiArea(visible), RoiArea(revealed) + 0.3);
  EXPECT_GT(RoiArea(all), RoiArea(visible) + 0.3);  // the outer sides and the door
}

// A composition that marks nothing: the automatic ROIs carry the placed object's prefix, and the
// floor and walls of its room are no candidates (the floor role; walls do not face up).
TEST_F(AutoWorldTest, ACompositionGetsPrefixedAutomaticRois) {
  test::TempDir files;
  files.Write("cabinet.urdf", test::CabinetUrdf(false));
  const World w = ResolveWorld(
      LoadWorld(files.Write("scene.yaml",
                            "objects:\n  - {name: cab, urdf: cabinet.urdf, xyz_m: [0.0, 0.0]}\n"
                            "room: {size_m: [4.0, 4.0]}\n")),
      ctx_);
  ASSERT_EQ(w.rois.size(), 1u);
  EXPECT_EQ(w.rois[0].name, "auto/cab/carcass");
  EXPECT_GT(w.rois[0].area_m2, 0.3);
  ASSERT_EQ(w.objects.size(), 1u);
  EXPECT_EQ(w.objects[0].name, "cab/door_hinge");
}

TEST_F(AutoWorldTest, AWorldThatRevealsNothingHasNoRoi) {
  test::TempDir files;
  const World w = ResolveWorld(LoadWorld(files.Write("box.urdf", test::BoxUrdf())), ctx_);
  EXPECT_TRUE(w.rois.empty());
  EXPECT_EQ(w.TotalRoiTexels(), 0);
  try {
    RequireRoiTexels(w);
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("box.urdf: rois: the world has no ROI texel"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace articover::experiments
