#pragma once
// Triangulated primitive shapes (URDF box/cylinder/sphere, YAML ROI boxes and quads). All are
// centred at the origin of their frame, outward-facing (counter-clockwise seen from outside),
// with per-vertex normals.
#include "articover/core/world.h"

namespace articover::detail {

inline constexpr int kCylinderSegments = 24;
inline constexpr int kSphereSegments = 24;  // around the axis; half as many rings

/// Axis-aligned box of the given full size. `faces` selects faces by index
/// (+x -x +y -y +z -z = bits 0..5); a zero extent still produces the faces that are not
/// degenerate (e.g. size (a, b, 0) with faces +z gives a single quad).
TriangleMesh MakeBox(const Vec3& size_m, unsigned faces = 0x3f);
/// Cylinder along Z, centred, with caps.
TriangleMesh MakeCylinder(double radius_m, double length_m, int segments = kCylinderSegments);
/// UV sphere.
TriangleMesh MakeSphere(double radius_m, int segments = kSphereSegments);
/// Planar quad from four corners (counter-clockwise seen from the front): two triangles.
TriangleMesh MakeQuad(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

/// Applies a rigid (or scaled) transform to positions and normals in place.
void TransformMesh(TriangleMesh& mesh, const Eigen::Affine3d& X);

}  // namespace articover::detail
