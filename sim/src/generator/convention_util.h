#pragma once
// What the convention writers (conventions.h) share: URDF number lists, inertials in a rotated
// frame, the model's meshes in the object frame, and handles in a written link frame.
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "mesh_export.h"
#include "model.h"

namespace articover::gen {

/// A number list as a URDF attribute: "a b c", or Habitat's "a, b, c".
std::string Attr(const V3& v, bool commas = false);

/// The link's <inertial> on one line, in a written frame whose axes are R's columns in the
/// link's own (a vector v of the model is R^T v in the written frame).
std::string InertialXml(const MLink& link, const Eigen::Matrix3d& R, bool commas);

/// Every shape of the model at q = 0 in the object frame, moved by X.
MeshSet ModelMeshes(const Model& m, const Eigen::Affine3d& X);

/// The model's closed bounds in the object frame (shapes as triangulated).
Eigen::AlignedBox3d ModelBounds(const Model& m);

/// The handle of o in a loaded child link frame whose pose in the object frame is X_OC.
V3 HandleIn(const Model& m, const Obj& o, const Eigen::Isometry3d& X_OC);

/// The first line of every written URDF: what wrote it and in which convention.
std::string UrdfHeader(const std::string& convention);

}  // namespace articover::gen
