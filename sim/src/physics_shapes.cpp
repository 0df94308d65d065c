#include "physics_shapes.h"

#include <BulletCollision/CollisionShapes/btShapeHull.h>

#include <algorithm>
#include <array>
#include <cmath>

namespace articover::physics_detail {

namespace {

std::vector<Vec3f> UniquePositions(const TriangleMesh& mesh) {
  std::vector<Vec3f> p = mesh.positions;
  auto less = [](const Vec3f& a, const Vec3f& b) {
    if (a.x() != b.x()) return a.x() < b.x();
    if (a.y() != b.y()) return a.y() < b.y();
    return a.z() < b.z();
  };
  std::sort(p.begin(), p.end(), less);
  p.erase(std::unique(p.begin(), p.end(), [](const Vec3f& a, const Vec3f& b) { return a == b; }),
          p.end());
  return p;
}

// btBoxShape keeps its outer extents under setMargin; the default 0.04 m margin would exceed
// the half thickness of a door panel, so it is reduced.
std::unique_ptr<btCollisionShape> MakeBox(const Vec3& half_extents, double margin_m) {
  auto box = std::make_unique<btBoxShape>(ToBt(half_extents));
  box->setMargin(static_cast<btScalar>(std::min(margin_m, 0.5 * half_extents.minCoeff())));
  return box;
}

}  // namespace

std::optional<BoxFit> DetectAxisAlignedBox(const TriangleMesh& mesh) {
  if (mesh.triangle_count() < 12) return std::nullopt;
  const std::vector<Vec3f> unique = UniquePositions(mesh);
  if (unique.size() != 8) return std::nullopt;
  const AlignedBox3 box = mesh.bounds();
  const Vec3 size = box.sizes();
  if (size.minCoeff() <= 0.0) return std::nullopt;
  const double eps = 1e-6 * std::max(1.0, size.maxCoeff());
  std::array<int, 8> seen{};
  for (const Vec3f& pf : unique) {
    const Vec3 p = pf.cast<double>();
    int corner = 0;
    for (int a = 0; a < 3; ++a) {
      if (std::abs(p[a] - box.min()[a]) <= eps) {
        // low side
      } else if (std::abs(p[a] - box.max()[a]) <= eps) {
        corner |= 1 << a;
      } else {
        return std::nullopt;
      }
    }
    if (seen[corner]++) return std::nullopt;
  }
  // A closed box: the mesh area equals the box surface (an open box or a partial mesh differs).
  const double box_area = 2.0 * (size.x() * size.y() + size.y() * size.z() + size.z() * size.x());
  if (std::abs(mesh.area_m2() - box_area) > 1e-4 * box_area) return std::nullopt;
  return BoxFit{box.center(), 0.5 * size};
}

btCollisionShape* ShapeStore::Adopt(std::unique_ptr<btCollisionShape> shape) {
  shapes_.push_back(std::move(shape));
  return shapes_.back().get();
}

btCompoundShape* ShapeStore::NewCompound() {
  auto c = std::make_unique<btCompoundShape>(/*enableDynamicAabbTree=*/true);
  btCompoundShape* raw = c.get();
  shapes_.push_back(std::move(c));
  return raw;
}

btCollisionShape* ShapeStore::StaticShape(const TriangleMesh& mesh, btTransform* X_MS) {
  X_MS->setIdentity();
  if (mesh.triangle_count() == 0) return nullptr;
  if (const std::optional<BoxFit> box = DetectAxisAlignedBox(mesh)) {
    X_MS->setOrigin(ToBt(box->center));
    return Adopt(MakeBox(box->half_extents, 0.002));
  }
  auto tri =
      std::make_unique<btTriangleMesh>(/*use32bitIndices=*/true, /*use4componentVertices=*/true);
  int added = 0;
  for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    const Vec3f& a = mesh.positions[mesh.indices[t]];
    const Vec3f& b = mesh.positions[mesh.indices[t + 1]];
    const Vec3f& c = mesh.positions[mesh.indices[t + 2]];
    if ((b - a).cross(c - a).squaredNorm() <= 0.0f) continue;  // degenerate
    tri->addTriangle(btVector3(a.x(), a.y(), a.z()), btVector3(b.x(), b.y(), b.z()),
                     btVector3(c.x(), c.y(), c.z()), /*removeDuplicateVertices=*/false);
    ++added;
  }
  if (added == 0) return nullptr;
  auto shape =
      std::make_unique<btBvhTriangleMeshShape>(tri.get(), /*useQuantizedAabbCompression=*/true);
  meshes_.push_back(std::move(tri));
  return Adopt(std::move(shape));
}

btCollisionShape* ShapeStore::ConvexShape(const TriangleMesh& mesh, double margin_m,
                                          btTransform* X_MS) {
  X_MS->setIdentity();
  if (mesh.positions.empty()) return nullptr;
  if (const std::optional<BoxFit> box = DetectAxisAlignedBox(mesh)) {
    X_MS->setOrigin(ToBt(box->center));
    return Adopt(MakeBox(box->half_extents, margin_m));
  }
  const std::vector<Vec3f> unique = UniquePositions(mesh);
  auto hull = std::make_unique<btConvexHullShape>();
  for (const Vec3f& p : unique) hull->addPoint(btVector3(p.x(), p.y(), p.z()), false);
  hull->recalcLocalAabb();
  hull->setMargin(static_cast<btScalar>(margin_m));
  if (unique.size() > 64) {
    // Support-mapping cost is linear in the point count: reduce to the hull's vertices.
    btShapeHull reducer(hull.get());
    if (reducer.buildHull(static_cast<btScalar>(margin_m)) && reducer.numVertices() >= 4) {
      auto reduced = std::make_unique<btConvexHullShape>(&reducer.getVertexPointer()->getX(),
                                                         reducer.numVertices(), sizeof(btVector3));
      reduced->setMargin(static_cast<btScalar>(margin_m));
      hull = std::move(reduced);
    }
  }
  return Adopt(std::move(hull));
}

}  // namespace articover::physics_detail
