// Alg. 5 (semantic spherical panorama): the projection math against closed forms, and a
// rendered panorama of an analytic box room against a CPU reference that casts, for every
// panorama pixel, the ray through the centre of the cube-map texel the GL lookup selects.
#include "articover/gpu/panorama.h"
#include "../common/gl_suite.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <optional>

#include "../info_gain/test_worlds.h"
#include "articover/core/error.h"
#include "articover/gpu/context.h"
#include "articover/gpu/occupancy.h"

namespace articover::gpu {
namespace {

using articover::testing::AddObstacle;
using articover::testing::AddRoi;
using articover::testing::Box;
using articover::testing::EmptyWorld;
using articover::testing::FacingMinusX;

TEST(PanoramaMath, DirectionAndPixelAreInverse) {
  const int W = 512, H = 256;
  // Centre column looks along +X, column 0's left edge along -X, the top row up.
  EXPECT_NEAR((PanoramaDirection(W / 2, H / 2, W, H) - Eigen::Vector3d::UnitX()).norm(), 0, 1e-12);
  EXPECT_NEAR((PanoramaDirection(0, H / 2, W, H) + Eigen::Vector3d::UnitX()).norm(), 0, 1e-12);
  EXPECT_NEAR((PanoramaDirection(W / 4, H / 2, W, H) - Eigen::Vector3d::UnitY()).norm(), 0, 1e-12);
  EXPECT_NEAR(PanoramaDirection(10, 0, W, H).z(), 1.0, 1e-12);
  for (double c : {0.5, 100.25, 300.0, 511.5}) {
    for (double r : {0.5, 64.0, 200.75}) {
      const Eigen::Vector2d p = PanoramaPixel(PanoramaDirection(c, r, W, H), W, H);
      EXPECT_NEAR(p.x(), c, 1e-9);
      EXPECT_NEAR(p.y(), r, 1e-9);
    }
  }
}

TEST(PanoramaMath, CubeFaceLookupFollowsTheGlTable) {
  // Face centres and the orientation of s, t on two faces (ES 3.2 table 8.19).
  const Eigen::Vector3d axes[6] = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                   {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
  for (int f = 0; f < 6; ++f) {
    const CubeTexel t = CubeFaceLookup(axes[f]);
    EXPECT_EQ(t.face, f);
    EXPECT_NEAR(t.s, 0.5, 1e-12);
    EXPECT_NEAR(t.t, 0.5, 1e-12);
  }
  // +X: sc = -rz, tc = -ry.
  CubeTexel t = CubeFaceLookup({1.0, 0.5, 0.25});
  EXPECT_EQ(t.face, 0);
  EXPECT_NEAR(t.s, 0.5 * (-0.25 + 1), 1e-12);
  EXPECT_NEAR(t.t, 0.5 * (-0.5 + 1), 1e-12);
  // +Y: sc = rx, tc = rz.
  t = CubeFaceLookup({0.5, 1.0, 0.25});
  EXPECT_EQ(t.face, 2);
  EXPECT_NEAR(t.s, 0.75, 1e-12);
  EXPECT_NEAR(t.t, 0.625, 1e-12);
  // Texel centre directions invert the lookup on every face.
  for (int f = 0; f < 6; ++f) {
    for (int i : {0, 7, 15}) {
      for (int j : {0, 3, 15}) {
        const CubeTexel c = CubeFaceLookup(CubeTexelDirection(f, i, j, 16));
        EXPECT_EQ(c.face, f);
        EXPECT_NEAR(c.s * 16, i + 0.5, 1e-9);
        EXPECT_NEAR(c.t * 16, j + 0.5, 1e-9);
      }
    }
  }
}

// A 4 x 4 x 3 m room (walls, floor, ceiling as thin boxes), an ROI on the east wall facing
// the centre, and the reachable plane over [-1.5, 1.5]^2 at z = 0.5.
World Room() {
  World w = EmptyWorld();
  AddObstacle(w, Box(Vec3(-2, -2, -0.1), Vec3(2, 2, 0.0), "floor"), 0, GeometryRole::kFloor);
  AddObstacle(w, Box(Vec3(-2, -2, 3.0), Vec3(2, 2, 3.1), "ceiling"));
  AddObstacle(w, Box(Vec3(2.0, -2, 0), Vec3(2.1, 2, 3), "east"));
  AddObstacle(w, Box(Vec3(-2.1, -2, 0), Vec3(-2.0, 2, 3), "west"));
  AddObstacle(w, Box(Vec3(-2, 2.0, 0), Vec3(2, 2.1, 3), "north"));
  AddObstacle(w, Box(Vec3(-2, -2.1, 0), Vec3(2, -2.0, 3), "south"));
  AddRoi(w, FacingMinusX(2.0, -0.5, 0.5, 1.0, 2.0), 50.0, "east_roi");
  w.reachable[0].region = AlignedBox2(Vec2(-1.5, -1.5), Vec2(1.5, 1.5));
  w.reachable[0].z_min = w.reachable[0].z_max = 0.5;
  return w;
}

struct Expected {
  PanoramaClass cls;
  int32_t cell;
};

// Analytic ray cast in Room(): the nearest of the ROI rectangle (front side only counts as
// ROI), the reachable plane, and the room's inner walls.
Expected CastRoom(const Eigen::Vector3d& c, const Eigen::Vector3d& d, const GridGeometry& grid) {
  double t_wall = 1e30;
  for (int k = 0; k < 3; ++k) {
    const double lo = k == 2 ? 0.0 : -2.0, hi = k == 2 ? 3.0 : 2.0;
    if (d[k] > 0) t_wall = std::min(t_wall, (hi - c[k]) / d[k]);
    if (d[k] < 0) t_wall = std::min(t_wall, (lo - c[k]) / d[k]);
  }
  Expected e{PanoramaClass::kBackground, -1};
  double best = t_wall;
  if (d.z() != 0) {
    const double t = (0.5 - c.z()) / d.z();
    const Eigen::Vector3d p = c + t * d;
    if (t > 0 && t < best && std::abs(p.x()) <= 1.5 && std::abs(p.y()) <= 1.5) {
      best = t;
      const Eigen::Vector2i cell = grid.CellOf(p.head<2>());
      e = {PanoramaClass::kReachable,
           grid.Contains(cell.x(), cell.y()) ? grid.Index(cell.x(), cell.y()) : -1};
    }
  }
  if (d.x() > 0) {
    const double t = (2.0 - c.x()) / d.x();
    const Eigen::Vector3d p = c + t * d;
    if (t > 0 && t <= best + 1e-9 && std::abs(p.y()) <= 0.5 && p.z() >= 1.0 && p.z() <= 2.0) {
      e = {PanoramaClass::kRoiUnobserved, -1};
    }
  }
  return e;
}

class PanoramaTest : public articover::testing::GlSuite {};

TEST_F(PanoramaTest, BoxRoomMatchesTheCpuReference) {
  const World w = Room();
  const GridGeometry grid = MakeGridGeometry(w, 0.1);
  ASSERT_EQ(grid.width, 30);
  PanoramaParams params;
  params.width_px = 256;
  params.face_px = 128;
  PanoramaRenderer renderer(*ctx_, w, grid, params);
  const Eigen::Vector3d c(0.0, 0.0, 1.5);
  const Panorama p = renderer.Render(c);
  ASSERT_EQ(p.width, 256);
  ASSERT_EQ(p.height, 128);
  int64_t class_mismatch = 0, cell_mismatch = 0, roi = 0, reach = 0;
  for (int r = 0; r < p.height; ++r) {
    for (int col = 0; col < p.width; ++col) {
      // The GL lookup of the pixel's direction selects a texel; the reference casts the ray
      // through that texel's centre (what the cube face rasterised there).
      const CubeTexel t = CubeFaceLookup(PanoramaDirection(col + 0.5, r + 0.5, p.width, p.height));
      const int i = std::min(params.face_px - 1, int(std::floor(t.s * params.face_px)));
      const int j = std::min(params.face_px - 1, int(std::floor(t.t * params.face_px)));
      const Expected e = CastRoom(c, CubeTexelDirection(t.face, i, j, params.face_px), grid);
      if (e.cls != p.ClassAt(col, r)) ++class_mismatch;
      if (e.cls == PanoramaClass::kReachable && p.ClassAt(col, r) == PanoramaClass::kReachable &&
          e.cell != p.CellAt(col, r)) {
        ++cell_mismatch;
      }
      roi += p.ClassAt(col, r) == PanoramaClass::kRoiUnobserved;
      reach += p.ClassAt(col, r) == PanoramaClass::kReachable;
    }
  }
  std::printf("[ info     ] %ld of %ld pixels differ in class, %ld of %ld reachable in cell\n",
              long(class_mismatch), long(p.width * p.height), long(cell_mismatch), long(reach));
  // Only pixels whose texel centre ray grazes a boundary (ROI edge, plane edge, a cell border)
  // may differ through float rounding: well under 0.5 % of the pixels.
  EXPECT_LE(class_mismatch, p.width * p.height / 200) << class_mismatch;
  EXPECT_LE(cell_mismatch, reach / 100) << cell_mismatch << " of " << reach;
  EXPECT_GT(roi, 100);
  EXPECT_GT(reach, 1000);
  // The ROI is where the geometry says: straight ahead (+X) at latitude atan(0 / 2) = 0 is
  // its centre (z = 1.5); its corners at lon +-atan(0.5 / 2), lat +-atan(0.5 / 2.06).
  const Eigen::Vector2d centre = PanoramaPixel(Eigen::Vector3d(2.0, 0.0, 0.0), p.width, p.height);
  EXPECT_EQ(p.ClassAt(int(centre.x()), int(centre.y())), PanoramaClass::kRoiUnobserved);
  const Eigen::Vector2d beside =
      PanoramaPixel(Eigen::Vector3d(2.0, 0.7, 0.0), p.width, p.height);  // left of it
  EXPECT_EQ(p.ClassAt(int(beside.x()), int(beside.y())), PanoramaClass::kBackground);
  // Straight down: the reachable cell under the camera. The bottom-row pixel at the centre
  // column looks a hair towards +X, -Y (its centre is half a pixel off both axes), so it sees
  // cell (15, 14) just beside the origin.
  const Eigen::Vector3d down =
      PanoramaDirection(p.width / 2 + 0.5, p.height - 0.5, p.width, p.height);
  ASSERT_GT(down.x(), 0);
  ASSERT_LT(down.y(), 0);
  EXPECT_EQ(p.ClassAt(p.width / 2, p.height - 1), PanoramaClass::kReachable);
  EXPECT_EQ(p.CellAt(p.width / 2, p.height - 1), grid.Index(15, 14));
  // A pixel looking at the plane point (1.05, 0.55, 0.5), the centre of cell (25, 20).
  const Eigen::Vector2d q_px = PanoramaPixel(Eigen::Vector3d(1.05, 0.55, -1.0), p.width, p.height);
  EXPECT_EQ(p.CellAt(int(q_px.x()), int(q_px.y())), grid.Index(25, 20));
  // Observed texels turn class 2.
  CoverageState all = CoverageState::Empty(w);
  for (size_t k = 0; k < all.observed[0].size(); ++k) all.observed[0][k] = w.rois[0].texel_mask[k];
  renderer.SetCoverage(all);
  const Panorama q = renderer.Render(c);
  EXPECT_EQ(q.ClassAt(int(centre.x()), int(centre.y())), PanoramaClass::kRoiObserved);
  // From inside the east wall (x = 2.05), looking -X the first surface is the ROI's BACK
  // (it wins the tie with the wall face it lies on): class 0, never ROI.
  const Panorama back = renderer.Render(Eigen::Vector3d(2.05, 0.0, 1.5));
  // Rendering into a panorama that holds another view (its buffers reused) gives every field
  // of the fresh render.
  Panorama reused = q;
  renderer.Render(Eigen::Vector3d(2.05, 0.0, 1.5), &reused);
  EXPECT_EQ(reused.width, back.width);
  EXPECT_EQ(reused.height, back.height);
  EXPECT_EQ(reused.classes, back.classes);
  EXPECT_EQ(reused.cells, back.cells);
  EXPECT_EQ(reused.texels, back.texels);
  EXPECT_EQ(reused.links_seen, back.links_seen);
  EXPECT_NE(reused.classes, q.classes);  // the two views differ, so the check can fail
  const Eigen::Vector2d west =
      PanoramaPixel(Eigen::Vector3d(-1.0, 0.0, 0.0), back.width, back.height);
  EXPECT_NE(back.ClassAt(int(west.x()), int(west.y())), PanoramaClass::kRoiObserved);
  EXPECT_NE(back.ClassAt(int(west.x()), int(west.y())), PanoramaClass::kRoiUnobserved);
}

TEST_F(PanoramaTest, BadParamsAreInputErrors) {
  PanoramaParams p;
  p.width_px = 301;
  EXPECT_THROW(p.Validate(), InputError);
  p.width_px = 256;
  p.near_m = 0;
  EXPECT_THROW(p.Validate(), InputError);
}

// A panorama too big for the context is rejected before allocation, naming the limit. The
// real limits of llvmpipe are above what PanoramaParams accepts, so the test lowers the limit
// the size checks use (ARTICOVER_GL_MAX_TEXTURE_SIZE).
TEST(PanoramaLimits, TooBigForTheContextIsRejectedWithTheLimitNamed) {
  ::setenv("ARTICOVER_GL_MAX_TEXTURE_SIZE", "64", 1);
  std::unique_ptr<GlContext> ctx;
  try {
    ctx = GlContext::Create();
  } catch (...) {
    ::unsetenv("ARTICOVER_GL_MAX_TEXTURE_SIZE");
    throw;
  }
  ::unsetenv("ARTICOVER_GL_MAX_TEXTURE_SIZE");
  EXPECT_EQ(ctx->caps().max_texture_size, 64);
  const World w = EmptyWorld();
  const GridGeometry g = MakeGridGeometry(w, 0.5);
  PanoramaParams p;
  p.width_px = 256;  // faces of 128 > 64
  try {
    PanoramaRenderer r(*ctx, w, g, p);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("GL_MAX_TEXTURE_SIZE 64"), std::string::npos) << e.what();
  }
  p.width_px = 64;  // faces of 32, a 64 x 32 panorama: fits
  EXPECT_NO_THROW(PanoramaRenderer(*ctx, w, g, p));
}

// A pixel packs its ROI texel or grid cell with the class into one int (value * 4 + class): a
// grid of 2^29 cells or more is rejected up front, naming the grid, instead of wrapping ids.
TEST(PanoramaLimits, GridTooLargeForPackedCellIdsIsAnInputError) {
  auto ctx = GlContext::Create();
  const World w = EmptyWorld();
  GridGeometry g = MakeGridGeometry(w, 0.5);
  g.width = 30000;
  g.height = 20000;  // 6e8 cells > 2^29 - 1
  PanoramaParams p;
  p.width_px = 64;
  try {
    PanoramaRenderer r(*ctx, w, g, p);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("600000000 grid cells"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("2^29"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace articover::gpu
