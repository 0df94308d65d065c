#include "frames.h"

#include <algorithm>
#include <cmath>

namespace articover::gen {

Eigen::Matrix3d RpyMatrix(const V3& rpy) {
  return (Eigen::AngleAxisd(rpy[2], Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rpy[1], Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy[0], Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

V3 RpyAngles(const Eigen::Matrix3d& R) {
  const double sp = std::clamp(-R(2, 0), -1.0, 1.0);
  if (std::abs(sp) > 1.0 - 1e-12) {
    // Gimbal lock: only roll -/+ yaw is defined; take roll 0.
    return ToV3({0.0, std::asin(sp), std::atan2(-R(0, 1), R(1, 1))});
  }
  return ToV3({std::atan2(R(2, 1), R(2, 2)), std::asin(sp), std::atan2(R(1, 0), R(0, 0))});
}

Eigen::Isometry3d JointOrigin(const MJoint& j) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Vec(j.xyz);
  X.linear() = RpyMatrix(j.rpy);
  return X;
}

Eigen::Isometry3d ShapeFrame(const Shape& s) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Vec(s.center);
  if (s.rpy != V3{}) X.linear() = RpyMatrix(s.rpy);
  return X;
}

Eigen::Matrix3d YUpFrame() {
  Eigen::Matrix3d R;
  R << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  return R;
}

V3 ToV3(const Eigen::Vector3d& v) { return {v.x() + 0.0, v.y() + 0.0, v.z() + 0.0}; }

}  // namespace articover::gen
