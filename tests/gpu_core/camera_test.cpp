// Camera math (articover/gpu/camera.h): horizontal FOV, aspect, frames, pixel convention.
#include "articover/gpu/camera.h"

#include <gtest/gtest.h>

#include <cmath>

namespace articover::gpu {
namespace {

Iso3 Camera(double x, double y, double z, double yaw, double tilt) {
  WorldState s;
  s.base = Pose2{x, y, yaw};
  s.camera_height_m = z;
  s.camera_tilt_rad = tilt;
  return CameraPose(s);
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

TEST(Camera, OpticalAxisProjectsToImageCentre) {
  const CameraIntrinsics c = Intrinsics(58, 640, 480);
  for (double yaw : {0.0, 0.7, -2.0}) {
    for (double tilt : {0.0, 0.4, -0.3}) {
      const Iso3 X_WC = Camera(1.0, -2.0, 1.4, yaw, tilt);
      const Vec3 p_W = X_WC * Vec3(3.0, 0.0, 0.0);  // 3 m along the camera's +X (forward)
      auto px = ProjectToPixel(X_WC, c, p_W);
      ASSERT_TRUE(px);
      EXPECT_NEAR(px->x(), 320.0, 1e-9);
      EXPECT_NEAR(px->y(), 240.0, 1e-9);
    }
  }
}

TEST(Camera, HorizontalFovEdgesProjectToLeftAndRightBorders) {
  // A 16:9 camera: fov_h must span the WIDTH (the original used it as the vertical FOV).
  const CameraIntrinsics c = Intrinsics(90, 320, 180);
  const Iso3 X_WC = Camera(0, 0, 1, 0.3, 0.2);
  const double half = 0.5 * c.fov_h_rad;
  // +Y is left in the camera frame.
  auto left = ProjectToPixel(X_WC, c, X_WC * Vec3(2 * std::cos(half), 2 * std::sin(half), 0));
  auto right = ProjectToPixel(X_WC, c, X_WC * Vec3(2 * std::cos(half), -2 * std::sin(half), 0));
  ASSERT_TRUE(left && right);
  EXPECT_NEAR(left->x(), 0.0, 1e-9);
  EXPECT_NEAR(left->y(), 90.0, 1e-9);
  EXPECT_NEAR(right->x(), 320.0, 1e-9);
  EXPECT_NEAR(right->y(), 90.0, 1e-9);
  // The vertical FOV follows from the aspect ratio: its edge is the top border (+Z up).
  const double half_v = 0.5 * c.fov_v_rad();
  auto top = ProjectToPixel(X_WC, c, X_WC * Vec3(std::cos(half_v), 0, std::sin(half_v)));
  ASSERT_TRUE(top);
  EXPECT_NEAR(top->x(), 160.0, 1e-9);
  EXPECT_NEAR(top->y(), 0.0, 1e-9);
}

TEST(Camera, PositiveTiltLooksDown) {
  const CameraIntrinsics c = Intrinsics(60, 100, 100);
  const Iso3 X_WC = Camera(0, 0, 1.5, 0, 0.3);
  // A point straight ahead at camera height is above the optical axis: upper half of the image.
  auto px = ProjectToPixel(X_WC, c, Vec3(3, 0, 1.5));
  ASSERT_TRUE(px);
  EXPECT_LT(px->y(), 50.0);
}

TEST(Camera, DepthRangeMapsToNdc) {
  const CameraIntrinsics c = Intrinsics(60, 100, 80);
  const Iso3 X_WC = Camera(0, 0, 0, 0, 0);
  const Eigen::Matrix4d VP = ViewProjection(X_WC, c);
  const Eigen::Vector4d n = VP * Eigen::Vector4d(c.near_m, 0, 0, 1);
  const Eigen::Vector4d f = VP * Eigen::Vector4d(c.far_m, 0, 0, 1);
  EXPECT_NEAR(n.z() / n.w(), -1.0, 1e-9);
  EXPECT_NEAR(f.z() / f.w(), 1.0, 1e-9);
  EXPECT_FALSE(ProjectToPixel(X_WC, c, Vec3(-1, 0, 0)));  // behind the camera
}

TEST(Camera, OrthographicMapsBoxToNdcCube) {
  const Eigen::Matrix4d P = Orthographic(-2, 4, -1, 3, 0.5, 10);
  const Eigen::Vector4d a = P * Eigen::Vector4d(-2, -1, -0.5, 1);
  const Eigen::Vector4d b = P * Eigen::Vector4d(4, 3, -10, 1);
  EXPECT_TRUE(a.head<3>().isApprox(Eigen::Vector3d(-1, -1, -1)));
  EXPECT_TRUE(b.head<3>().isApprox(Eigen::Vector3d(1, 1, 1)));
}

}  // namespace
}  // namespace articover::gpu
