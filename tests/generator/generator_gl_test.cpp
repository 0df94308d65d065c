// Rendered check of generated kitchens (GL): with every container closed, no ROI texel inside a
// container is visible from any feasible camera position (grid over the room, 0.3 m from
// obstacles, both camera heights, eight viewing directions); with everything open, ROIs are.
// The plain-view ROIs (countertop, table top) are removed from the loaded world first, so every
// red pixel is a leak.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>

#include "articover/gpu/context.h"
#include "articover/gpu/scene_renderer.h"
#include "articover/sim/generator.h"
#include "articover/sim/loader.h"

namespace articover {
namespace {

namespace fs = std::filesystem;

int64_t RedPixels(const Image& im) {
  int64_t n = 0;
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) {
      const uint8_t* p = im.pixel(x, y);
      n += (p[0] == 255 && p[1] == 0 && p[2] == 0) ? 1 : 0;
    }
  return n;
}

// Camera positions: a 0.5 m grid over the room whose base keeps 0.3 m from every obstacle's
// bounds in the robot's height band (closed state).
std::vector<Vec2> FeasiblePositions(const World& w) {
  const WorldState s = WorldState::Initial(w);
  const std::vector<Iso3> X_WL = LinkPoses(w, s);
  std::vector<AlignedBox3> boxes;
  for (const auto& g : w.geometries) {
    if (g.role != GeometryRole::kObstacle) continue;
    AlignedBox3 b;
    for (const auto& v : w.meshes[size_t(g.mesh)].positions)
      b.extend(X_WL[size_t(g.link)] * v.cast<double>());
    if (!b.isEmpty() && b.max().z() >= 0.02 && b.min().z() <= 1.8) boxes.push_back(b);
  }
  std::vector<Vec2> out;
  const AlignedBox2& r = w.reachable[0].region;
  for (double x = r.min().x() + 0.25; x < r.max().x(); x += 0.5)
    for (double y = r.min().y() + 0.25; y < r.max().y(); y += 0.5) {
      bool ok = true;
      for (const auto& b : boxes) {
        const double dx = std::max({b.min().x() - x, 0.0, x - b.max().x()});
        const double dy = std::max({b.min().y() - y, 0.0, y - b.max().y()});
        ok = ok && dx * dx + dy * dy >= 0.09;
      }
      if (ok) out.emplace_back(x, y);
    }
  return out;
}

TEST(GeneratorGlTest, ClosedContainersHideTheirRoisInRenders) {
  auto ctx = gpu::GlContext::Create();  // throws (the test fails) without a context
  for (uint64_t seed : {0ull, 1ull, 2ull}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const GeneratedWorld g = GenerateKitchen(seed);
    const fs::path d =
        fs::temp_directory_path() /
        ("articover_generator_gl_" + std::to_string(::getpid()) + "_" + std::to_string(seed));
    WriteGeneratedWorld(g, d);
    World w = LoadWorld(d / "kitchen.yaml");
    fs::remove_all(d);
    w.rois.erase(std::remove_if(w.rois.begin(), w.rois.end(),
                                [](const RoiSurface& r) {
                                  return r.name == "countertop" || r.name == "table_top";
                                }),
                 w.rois.end());
    ASSERT_GE(w.rois.size(), 1u);
    gpu::SceneRenderer renderer(*ctx, w);
    CameraIntrinsics cam = w.robot.camera;
    cam.width = 160;
    cam.height = 120;
    const std::vector<Vec2> positions = FeasiblePositions(w);
    ASSERT_GE(positions.size(), 5u);
    WorldState closed = WorldState::Initial(w);
    WorldState open = closed;
    std::fill(open.articulation.begin(), open.articulation.end(), 1.0);
    int64_t leaked = 0, seen_open = 0;
    int renders = 0;
    for (const Vec2& p : positions) {
      for (double z : {1.2, 1.6}) {
        for (int k = 0; k < 8; ++k) {
          for (double tilt_deg : {10.0, 40.0}) {
            WorldState s = closed;
            s.base = Pose2{p.x(), p.y(), k * std::numbers::pi / 4};
            s.camera_height_m = z;
            s.camera_tilt_rad = tilt_deg * std::numbers::pi / 180.0;
            const int64_t red =
                RedPixels(renderer.Render(s, CoverageState::Empty(w), CameraPose(s), cam));
            if (red > 0) {
              ADD_FAILURE() << red << " ROI pixels visible with everything closed from (" << p.x()
                            << ", " << p.y() << ", " << z << ") yaw " << k * 45 << " tilt "
                            << tilt_deg;
            }
            leaked += red;
            WorldState o = open;
            o.base = s.base;
            o.camera_height_m = z;
            o.camera_tilt_rad = s.camera_tilt_rad;
            seen_open += RedPixels(renderer.Render(o, CoverageState::Empty(w), CameraPose(o), cam));
            ++renders;
          }
        }
      }
    }
    EXPECT_EQ(leaked, 0);
    EXPECT_GT(seen_open, 1000);
    std::printf("seed %llu: %zu positions, %d views, %lld ROI pixels with all open\n",
                static_cast<unsigned long long>(seed), positions.size(), renders,
                static_cast<long long>(seen_open));
  }
}

}  // namespace
}  // namespace articover
