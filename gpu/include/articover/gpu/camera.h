#pragma once
// Pinhole camera math shared by every renderer (GL-free, header-only, Eigen).
//
// Frames: the camera frame C of world.h (+X forward, +Y left, +Z up; CameraPose gives X_WC) and
// OpenGL's eye frame E (+X right, +Y up, looking down -Z). Clip space is OpenGL's (NDC z in
// [-1,1]). CameraIntrinsics::fov_h_rad is the HORIZONTAL field of view (the original used it as
// vertical); aspect = width / height, so tan(fov_v/2) = tan(fov_h/2) / aspect.
// Pixels: x to the right, y DOWN from the top row of the picture, continuous coordinates where
// pixel (i, j) covers [i, i+1) x [j, j+1) (its centre is (i + 0.5, j + 0.5)).
#include <Eigen/Geometry>
#include <cmath>
#include <optional>

#include "articover/core/world.h"

namespace articover::gpu {

/// Rotation taking eye-frame vectors to camera-frame vectors (columns: eye x, y, z in C).
inline Eigen::Matrix3d R_CE() {
  Eigen::Matrix3d R;
  R << 0, 0, -1,  //
      -1, 0, 0,   //
      0, 1, 0;
  return R;
}

/// World -> eye transform (the OpenGL view matrix) of a camera at X_WC.
inline Eigen::Matrix4d ViewMatrix(const Iso3& X_WC) {
  Iso3 X_WE = X_WC;
  X_WE.linear() = X_WC.linear() * R_CE();
  return X_WE.inverse(Eigen::Isometry).matrix();
}

/// Perspective projection (eye -> clip) with the horizontal FOV, aspect width/height and the
/// near_m..far_m depth range.
inline Eigen::Matrix4d Projection(const CameraIntrinsics& c) {
  const double aspect = double(c.width) / double(c.height);
  const double fx = 1.0 / std::tan(0.5 * c.fov_h_rad);
  const double fy = fx * aspect;
  const double n = c.near_m, f = c.far_m;
  Eigen::Matrix4d P = Eigen::Matrix4d::Zero();
  P(0, 0) = fx;
  P(1, 1) = fy;
  P(2, 2) = -(f + n) / (f - n);
  P(2, 3) = -2.0 * f * n / (f - n);
  P(3, 2) = -1.0;
  return P;
}

/// Orthographic projection (eye -> clip) of the box [l,r] x [b,t] x [-far,-near] (glOrtho).
inline Eigen::Matrix4d Orthographic(double l, double r, double b, double t, double near_m,
                                    double far_m) {
  Eigen::Matrix4d P = Eigen::Matrix4d::Identity();
  P(0, 0) = 2.0 / (r - l);
  P(1, 1) = 2.0 / (t - b);
  P(2, 2) = -2.0 / (far_m - near_m);
  P(0, 3) = -(r + l) / (r - l);
  P(1, 3) = -(t + b) / (t - b);
  P(2, 3) = -(far_m + near_m) / (far_m - near_m);
  return P;
}

/// Projection * View.
inline Eigen::Matrix4d ViewProjection(const Iso3& X_WC, const CameraIntrinsics& c) {
  return Projection(c) * ViewMatrix(X_WC);
}

/// Pixel coordinates (see the header comment) of a world point, or nullopt when the point is
/// not in front of the camera (behind, or closer than near_m). Points outside the image give
/// coordinates outside [0,width] x [0,height].
inline std::optional<Eigen::Vector2d> ProjectToPixel(const Iso3& X_WC, const CameraIntrinsics& c,
                                                     const Vec3& p_W) {
  const Eigen::Vector4d clip = ViewProjection(X_WC, c) * p_W.homogeneous();
  if (clip.w() < c.near_m) return std::nullopt;
  const double x_ndc = clip.x() / clip.w(), y_ndc = clip.y() / clip.w();
  return Eigen::Vector2d(0.5 * (x_ndc + 1.0) * c.width, 0.5 * (1.0 - y_ndc) * c.height);
}

}  // namespace articover::gpu
