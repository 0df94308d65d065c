// SceneRenderer + SceneGpu on tiny analytic worlds: pinhole-predicted ROI pixel areas,
// one-sided ROIs, polygon offset over the supporting surface, observed texels green, link poses
// from articulations, a golden image, and the PNG round trip.
#include "articover/gpu/scene_renderer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "articover/core/error.h"
#include "articover/gpu/camera.h"
#include "scene_gpu.h"
#include "test_worlds.h"

namespace articover::gpu {
namespace {

using test::AddGeometry;
using test::BoxMesh;
using test::CameraAt;
using test::EmptyWorld;
using test::QuadRoi;

bool IsRed(const Image& im, int x, int y) {
  auto p = im.At(x, y);
  return p[0] == 255 && p[1] == 0 && p[2] == 0;
}
bool IsGreen(const Image& im, int x, int y) {
  auto p = im.At(x, y);
  return p[0] == 0 && p[1] == 255 && p[2] == 0;
}
struct Count {
  int n = 0, x0 = 1 << 30, x1 = -1, y0 = 1 << 30, y1 = -1;  // bbox inclusive
};
template <class Pred>
Count CountPixels(const Image& im, Pred pred) {
  Count c;
  for (int y = 0; y < im.height; ++y) {
    for (int x = 0; x < im.width; ++x) {
      if (!pred(im, x, y)) continue;
      ++c.n;
      c.x0 = std::min(c.x0, x);
      c.x1 = std::max(c.x1, x);
      c.y0 = std::min(c.y0, y);
      c.y1 = std::max(c.y1, y);
    }
  }
  return c;
}

CameraIntrinsics Intrinsics(double fov_h_deg, int w, int h) {
  CameraIntrinsics c;
  c.fov_h_rad = fov_h_deg * M_PI / 180.0;
  c.width = w;
  c.height = h;
  c.near_m = 0.05;
  c.far_m = 10.0;
  return c;
}

// An ROI quad at x = d facing the camera (normal -X), spanning y in [-a, a] (+Y is left in the
// camera frame) and z in [z_c - b, z_c + b], lying ON the front face of a grey box behind it
// (so the polygon offset is exercised in every head-on test).
World HeadOnWorld(double d, double a, double b, double z_c, bool flip_roi = false) {
  World w = EmptyWorld("head_on");
  const float df = float(d), af = float(a), bf = float(b), zc = float(z_c);
  AddGeometry(w, BoxMesh(Vec3f(df + 0.5f, 0, zc), Vec3f(0.5f, 2.f, 2.f), Vec3f(0.6f, 0.6f, 0.6f)),
              0, GeometryRole::kObstacle);
  Vec3f lb(df, af, zc - bf), rb(df, -af, zc - bf), rt(df, -af, zc + bf), lt(df, af, zc + bf);
  if (flip_roi) {
    w.rois.push_back(QuadRoi("roi", 0, lb, lt, rt, rb, 16, 8));  // clockwise: faces away
  } else {
    w.rois.push_back(QuadRoi("roi", 0, lb, rb, rt, lt, 16, 8));
  }
  return w;
}

class SceneRendererTest : public ::testing::Test {
 protected:
  void SetUp() override { ctx_ = GlContext::Create(); }
  std::unique_ptr<GlContext> ctx_;
};

TEST_F(SceneRendererTest, HeadOnRoiCoversPinholeArea) {
  // 90 deg horizontal FOV on 160 x 120: fx = 80 px per unit of y/d, fy = 80 px (square
  // pixels). d = 2, a = 0.5, b = 0.375 -> the ROI spans x in [60, 100) and y in [45, 75)
  // exactly: its edges lie on pixel BOUNDARIES, half a pixel from every pixel centre, so the
  // rasteriser (sub-pixel precision >= 4 bits in any GLES implementation) has no ties and the
  // count must be exactly 40 x 30. The 2-pixel slack only absorbs float rounding of the
  // matrices at the two triangles' shared diagonal; a wrong FOV convention (vertical instead of
  // horizontal) or a wrong aspect changes the count by hundreds.
  const double d = 2.0, a = 0.5, b = 0.375;
  World w = HeadOnWorld(d, a, b, 1.0);
  SceneRenderer r(*ctx_, w);
  const CameraIntrinsics c = Intrinsics(90, 160, 120);
  const Iso3 X_WC = CameraAt(0, 0, 1.0);
  // The analytic prediction, from the same camera.h that the renderer uses and by hand.
  auto lt = ProjectToPixel(X_WC, c, Vec3(d, a, 1.0 + b));
  auto rb = ProjectToPixel(X_WC, c, Vec3(d, -a, 1.0 - b));
  ASSERT_TRUE(lt && rb);
  EXPECT_NEAR(lt->x(), 80.0 - 80.0 * a / d, 1e-9);
  EXPECT_NEAR(lt->y(), 60.0 - 80.0 * b / d, 1e-9);
  EXPECT_NEAR(rb->x(), 100.0, 1e-9);
  EXPECT_NEAR(rb->y(), 75.0, 1e-9);

  Image im = r.Render(WorldState::Initial(w), CoverageState::Empty(w), X_WC, c);
  ASSERT_EQ(im.width, 160);
  ASSERT_EQ(im.height, 120);
  Count red = CountPixels(im, IsRed);
  EXPECT_NEAR(red.n, 40 * 30, 2);
  EXPECT_EQ(red.x0, 60);
  EXPECT_EQ(red.x1, 99);
  EXPECT_EQ(red.y0, 45);  // row 0 is the top: the ROI's top edge z = 1 + b is at row 45
  EXPECT_EQ(red.y1, 74);
  // Around the ROI: the box face (grey), never red.
  auto grey = im.At(50, 60);
  EXPECT_EQ(grey[0], grey[1]);
  EXPECT_GT(grey[0], 60);
}

TEST_F(SceneRendererTest, OffGridRoiAreaWithinOnePixelPerEdge) {
  // Edges at arbitrary sub-pixel positions, a 16:9 camera, the ROI off-centre and below the
  // optical axis: the number of pixel centres inside an axis-aligned rectangle of w x h pixels
  // differs from w * h by less than w + h + 1 (at most one column and one row), which bounds
  // the count; the bounding box must match the projected corners to within one pixel.
  const double d = 1.7, a = 0.23, b = 0.31, z_c = 0.8;
  World w = HeadOnWorld(d, a, b, z_c);
  // Move the ROI sideways by shifting the camera instead: camera at y = 0.2.
  SceneRenderer r(*ctx_, w);
  const CameraIntrinsics c = Intrinsics(70, 192, 108);
  const Iso3 X_WC = CameraAt(0, 0.2, 1.0);
  auto lt = ProjectToPixel(X_WC, c, Vec3(d, a, z_c + b));
  auto rb = ProjectToPixel(X_WC, c, Vec3(d, -a, z_c - b));
  ASSERT_TRUE(lt && rb);
  const double wpx = rb->x() - lt->x(), hpx = rb->y() - lt->y();
  Image im = r.Render(WorldState::Initial(w), CoverageState::Empty(w), X_WC, c);
  Count red = CountPixels(im, IsRed);
  EXPECT_LE(std::abs(red.n - wpx * hpx), wpx + hpx + 1) << red.n << " vs " << wpx * hpx;
  EXPECT_NEAR(red.x0, lt->x(), 1.0);
  EXPECT_NEAR(red.x1 + 1, rb->x(), 1.0);
  EXPECT_NEAR(red.y0, lt->y(), 1.0);
  EXPECT_NEAR(red.y1 + 1, rb->y(), 1.0);
}

TEST_F(SceneRendererTest, RoiBackFaceIsNotDrawn) {
  World w = HeadOnWorld(2.0, 0.5, 0.375, 1.0, /*flip_roi=*/true);
  SceneRenderer r(*ctx_, w);
  Image im = r.Render(WorldState::Initial(w), CoverageState::Empty(w), CameraAt(0, 0, 1.0),
                      Intrinsics(90, 160, 120));
  EXPECT_EQ(CountPixels(im, IsRed).n, 0);
  EXPECT_EQ(CountPixels(im, IsGreen).n, 0);
  // The box behind it is still drawn where the ROI would be.
  auto p = im.At(80, 60);
  EXPECT_EQ(p[0], p[1]);
  EXPECT_GT(p[0], 60);
}

TEST_F(SceneRendererTest, ObservedTexelsRenderGreen) {
  World w = HeadOnWorld(2.0, 0.5, 0.375, 1.0);
  SceneRenderer r(*ctx_, w);
  const CameraIntrinsics c = Intrinsics(90, 160, 120);
  CoverageState cov = CoverageState::Empty(w);
  std::fill(cov.observed[0].begin(), cov.observed[0].end(), uint8_t{1});
  Image all = r.Render(WorldState::Initial(w), cov, CameraAt(0, 0, 1.0), c);
  EXPECT_EQ(CountPixels(all, IsRed).n, 0);
  EXPECT_NEAR(CountPixels(all, IsGreen).n, 1200, 2);

  // Observe the texels with u < 0.5 (atlas columns 0..7 of 16): u runs from the quad's left
  // edge (+Y, image left) to its right edge, so the left half of the ROI turns green.
  cov = CoverageState::Empty(w);
  for (int j = 0; j < 8; ++j) {
    for (int i = 0; i < 8; ++i) cov.observed[0][size_t(j) * 16 + i] = 1;
  }
  Image half = r.Render(WorldState::Initial(w), cov, CameraAt(0, 0, 1.0), c);
  Count g = CountPixels(half, IsGreen), red = CountPixels(half, IsRed);
  EXPECT_NEAR(g.n, 600, 2);
  EXPECT_NEAR(red.n, 600, 2);
  EXPECT_EQ(g.x0, 60);
  EXPECT_EQ(g.x1, 79);
  EXPECT_EQ(red.x0, 80);
}

TEST_F(SceneRendererTest, ArticulationMovesLinks) {
  // A door link on a revolute joint about +Z at the origin of the ROI's link: at p = 0 its ROI
  // faces the camera, at p = 1 it is turned by 180 deg and shows its back (culled).
  World w = EmptyWorld("door");
  w.links.push_back(Link{"door", 0});
  Joint j;
  j.name = "hinge";
  j.type = JointType::kRevolute;
  j.parent_link = 0;
  j.child_link = 1;
  j.X_PJ = Iso3(Eigen::Translation3d(2.0, 0.0, 1.0));
  j.axis = Vec3::UnitZ();
  j.lower = 0;
  j.upper = M_PI;
  w.joints.push_back(j);
  w.links[1].parent_joint = 0;
  ArticulatedObject o;
  o.name = "door";
  o.joint = 0;
  o.q_closed = 0;
  o.q_open = M_PI;
  w.objects.push_back(o);
  w.rois.push_back(QuadRoi("door_roi", 1, Vec3f(0, 0.5f, -0.375f), Vec3f(0, -0.5f, -0.375f),
                           Vec3f(0, -0.5f, 0.375f), Vec3f(0, 0.5f, 0.375f), 4, 4));
  SceneRenderer r(*ctx_, w);
  const CameraIntrinsics c = Intrinsics(90, 160, 120);
  WorldState s = WorldState::Initial(w);
  s.articulation = {0.0};
  EXPECT_NEAR(CountPixels(r.Render(s, CoverageState::Empty(w), CameraAt(0, 0, 1), c), IsRed).n,
              1200, 2);
  s.articulation = {1.0};
  EXPECT_EQ(CountPixels(r.Render(s, CoverageState::Empty(w), CameraAt(0, 0, 1), c), IsRed).n, 0);
}

TEST_F(SceneRendererTest, SceneGpuCoverageRoundTrip) {
  World w = HeadOnWorld(2.0, 0.5, 0.375, 1.0);
  SceneGpu scene(w);
  CoverageState cov = CoverageState::Empty(w);
  for (size_t k = 0; k < cov.observed[0].size(); k += 3) cov.observed[0][k] = 1;
  scene.UploadCoverage(cov);
  EXPECT_EQ(scene.DownloadCoverage().observed, cov.observed);
  scene.ClearCoverage();
  EXPECT_EQ(scene.DownloadCoverage().ObservedTexels(), 0);
}

// ---- Golden image -------------------------------------------------------------------------

World GoldenWorld() {
  World w = EmptyWorld("golden");
  AddGeometry(
      w, BoxMesh(Vec3f(1.5f, 0, -0.01f), Vec3f(3.f, 3.f, 0.01f), Vec3f(0.5f, 0.5f, 0.5f), "floor"),
      0, GeometryRole::kFloor);
  AddGeometry(
      w,
      BoxMesh(Vec3f(2.5f, 0.4f, 0.5f), Vec3f(0.4f, 0.4f, 0.5f), Vec3f(0.8f, 0.5f, 0.2f), "cabinet"),
      0, GeometryRole::kObstacle);
  AddGeometry(
      w,
      BoxMesh(Vec3f(2.0f, -0.7f, 0.3f), Vec3f(0.2f, 0.3f, 0.3f), Vec3f(0.3f, 0.4f, 0.8f), "crate"),
      0, GeometryRole::kObstacle);
  // An ROI on the cabinet's front face (x = 2.1), half observed.
  w.rois.push_back(QuadRoi("front", 0, Vec3f(2.1f, 0.7f, 0.2f), Vec3f(2.1f, 0.1f, 0.2f),
                           Vec3f(2.1f, 0.1f, 0.8f), Vec3f(2.1f, 0.7f, 0.8f), 8, 8));
  // An ROI on the cabinet's top, seen from above at a grazing angle.
  w.rois.push_back(QuadRoi("top", 0, Vec3f(2.2f, 0.1f, 1.0f), Vec3f(2.8f, 0.1f, 1.0f),
                           Vec3f(2.8f, 0.7f, 1.0f), Vec3f(2.2f, 0.7f, 1.0f), 8, 8));
  return w;
}

TEST_F(SceneRendererTest, GoldenImage) {
  World w = GoldenWorld();
  SceneRenderer r(*ctx_, w);
  CoverageState cov = CoverageState::Empty(w);
  for (int j = 0; j < 8; ++j) {
    for (int i = 0; i < 4; ++i) cov.observed[0][size_t(j) * 8 + i] = 1;
  }
  CameraIntrinsics c = Intrinsics(70, 96, 72);
  c.far_m = 8.0;
  const Iso3 X_WC = CameraAt(0.0, 0.1, 1.4, 0.0, 0.35);
  Image actual = r.Render(WorldState::Initial(w), cov, X_WC, c);

  const std::filesystem::path golden = std::filesystem::path(ARTICOVER_GOLDEN_DIR) / "scene.png";
  if (std::getenv("ARTICOVER_UPDATE_GOLDEN")) {
    WritePng(golden, actual);
    GTEST_SKIP() << "golden image rewritten: " << golden;
  }
  const Image expected = ReadPng(golden);
  ASSERT_EQ(expected.width, actual.width);
  ASSERT_EQ(expected.height, actual.height);
  // Tolerances. Per pixel: 8/255 per channel absorbs shading differences between GPUs (float
  // precision of the Lambert term and the implementation-defined rounding of the 8-bit
  // conversion). Fraction: at most 2% of the 6912 pixels (138) may exceed it: pixels whose
  // centre lies within a rasteriser's sub-pixel snapping of a triangle edge may fall on either
  // side on another GPU; the scene has roughly 400 edge pixels and only a small part of them is
  // that close to an edge. A wrong camera, colour, culling or offset change moves far more
  // (the ROIs alone are about 700 pixels).
  int differing = 0;
  for (int y = 0; y < actual.height; ++y) {
    for (int x = 0; x < actual.width; ++x) {
      for (int k = 0; k < 4; ++k) {
        if (std::abs(int(actual.pixel(x, y)[k]) - int(expected.pixel(x, y)[k])) > 8) {
          ++differing;
          break;
        }
      }
    }
  }
  const double fraction = double(differing) / (actual.width * actual.height);
  if (fraction > 0.02) {
    const std::filesystem::path out = std::filesystem::current_path() / "scene.actual.png";
    WritePng(out, actual);
    ADD_FAILURE() << differing << " pixels (" << 100 * fraction
                  << "%) differ from the golden image by more than 8/255; actual image: " << out
                  << " (ARTICOVER_UPDATE_GOLDEN=1 rewrites the golden after a deliberate change)";
  }
  // Sanity independent of the golden: both colours and the shaded geometry are present.
  EXPECT_GT(CountPixels(actual, IsRed).n, 20);
  EXPECT_GT(CountPixels(actual, IsGreen).n, 20);
}

TEST(Png, RoundTripAndUnwritablePath) {
  Image im(5, 3);
  for (int y = 0; y < 3; ++y) {
    for (int x = 0; x < 5; ++x) {
      uint8_t* p = im.pixel(x, y);
      p[0] = uint8_t(x * 50);
      p[1] = uint8_t(y * 100);
      p[2] = 7;
      p[3] = 255;
    }
  }
  const auto path = std::filesystem::temp_directory_path() / "articover_png_roundtrip.png";
  WritePng(path, im);
  Image back = ReadPng(path);
  EXPECT_EQ(back.width, 5);
  EXPECT_EQ(back.height, 3);
  EXPECT_EQ(back.rgba, im.rgba);
  std::filesystem::remove(path);
  try {
    WritePng("/nonexistent_dir_articover/x.png", im);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent_dir_articover/x.png"), std::string::npos);
  }
  EXPECT_THROW(ReadPng("/nonexistent_dir_articover/x.png"), InputError);
}

}  // namespace
}  // namespace articover::gpu
