#pragma once
// Internal to articover_sim (includes Bullet): conversions and collision-shape construction for
// the simulation in physics.cpp.
#include <btBulletCollisionCommon.h>

#include <memory>
#include <optional>
#include <vector>

#include "articover/core/world.h"

#ifdef BT_USE_DOUBLE_PRECISION
#error \
    "articover_sim links Debian's float32 Bullet (pkg-config bullet); do not define BT_USE_DOUBLE_PRECISION"
#endif

namespace articover::physics_detail {

inline btVector3 ToBt(const Vec3& v) {
  return btVector3(static_cast<btScalar>(v.x()), static_cast<btScalar>(v.y()),
                   static_cast<btScalar>(v.z()));
}
inline Vec3 FromBt(const btVector3& v) { return Vec3(v.x(), v.y(), v.z()); }

inline btTransform ToBt(const Iso3& X) {
  const Eigen::Quaterniond q(X.linear());
  return btTransform(btQuaternion(static_cast<btScalar>(q.x()), static_cast<btScalar>(q.y()),
                                  static_cast<btScalar>(q.z()), static_cast<btScalar>(q.w())),
                     ToBt(Vec3(X.translation())));
}
inline Iso3 FromBt(const btTransform& T) {
  const btQuaternion q = T.getRotation();
  Iso3 X = Iso3::Identity();
  X.linear() = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()).normalized().toRotationMatrix();
  X.translation() = FromBt(T.getOrigin());
  return X;
}

/// An axis-aligned box (in the mesh frame) when the mesh is exactly one: 8 distinct vertices at
/// the corners of their bounding box, positive extents, and the surface area of a closed box.
struct BoxFit {
  Vec3 center;
  Vec3 half_extents;
};
std::optional<BoxFit> DetectAxisAlignedBox(const TriangleMesh& mesh);

/// Owns every Bullet shape (and triangle-mesh storage) built for one simulation.
class ShapeStore {
 public:
  /// A static collision shape in the mesh frame plus the offset of the shape frame in the mesh
  /// frame (non-identity for boxes). nullptr for a mesh without triangles.
  btCollisionShape* StaticShape(const TriangleMesh& mesh, btTransform* X_MS);
  /// A convex shape (box or hull, with the given hull margin) in the mesh frame plus its offset.
  /// The hull of a concave mesh fills it. nullptr for a mesh without vertices.
  btCollisionShape* ConvexShape(const TriangleMesh& mesh, double margin_m, btTransform* X_MS);
  btCompoundShape* NewCompound();
  btCollisionShape* Adopt(std::unique_ptr<btCollisionShape> shape);

 private:
  std::vector<std::unique_ptr<btCollisionShape>> shapes_;
  std::vector<std::unique_ptr<btStridingMeshInterface>> meshes_;
};

}  // namespace articover::physics_detail
