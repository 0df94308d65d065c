#pragma once
// Rotations and joint frames of the generator's model (URDF conventions: rpy is fixed-axis
// roll, pitch, yaw, R = Rz(y) Ry(p) Rx(r); a joint's origin is its child's frame at q = 0).
#include <Eigen/Geometry>

#include "model.h"

namespace articover::gen {

Eigen::Matrix3d RpyMatrix(const V3& rpy);

/// The rpy angles of a rotation (pitch in [-pi/2, pi/2]; at +-pi/2 the roll is taken as 0).
V3 RpyAngles(const Eigen::Matrix3d& R);

/// The joint's origin: its child link's frame in the parent's at q = 0.
Eigen::Isometry3d JointOrigin(const MJoint& j);

/// A shape's frame in its link (centre and rpy).
Eigen::Isometry3d ShapeFrame(const Shape& s);

/// A Y-up frame (glTF's, Habitat's) in a Z-up one: +90 degrees about x, so its +y is up and its
/// +z is the Z-up frame's -y (the front of the generator's furniture).
Eigen::Matrix3d YUpFrame();

inline Eigen::Vector3d Vec(const V3& v) { return {v[0], v[1], v[2]}; }

/// A V3 with negative zeros made positive (-0 would be written as "-0").
V3 ToV3(const Eigen::Vector3d& v);

}  // namespace articover::gen
