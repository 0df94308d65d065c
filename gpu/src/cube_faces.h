#pragma once
// Cube-map face geometry shared by the panorama renderer (Alg. 5) and the orientation scorer:
// the OpenGL ES 3.2 face selection table as a basis per face, the clip matrix of a face around
// a centre, and a conservative test whether a world box can land on a face (for culling draws:
// most of a room lies outside any one 90 degree face).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "articover/core/world.h"

namespace articover::gpu::detail {

/// Face basis of the table "Selection of cube map images": sc = S . r, tc = T . r, ma = A . r
/// for faces 0..5 = +X -X +Y -Y +Z -Z. S, T, A are orthonormal.
struct FaceBasis {
  Vec3 S, T, A;
};

inline FaceBasis CubeFaceBasis(int face) {
  switch (face) {
    case 0:
      return {Vec3(0, 0, -1), Vec3(0, -1, 0), Vec3(1, 0, 0)};  // +X
    case 1:
      return {Vec3(0, 0, 1), Vec3(0, -1, 0), Vec3(-1, 0, 0)};  // -X
    case 2:
      return {Vec3(1, 0, 0), Vec3(0, 0, 1), Vec3(0, 1, 0)};  // +Y
    case 3:
      return {Vec3(1, 0, 0), Vec3(0, 0, -1), Vec3(0, -1, 0)};  // -Y
    case 4:
      return {Vec3(1, 0, 0), Vec3(0, -1, 0), Vec3(0, 0, 1)};  // +Z
    default:
      return {Vec3(-1, 0, 0), Vec3(0, -1, 0), Vec3(0, 0, -1)};  // -Z
  }
}

/// Clip matrix of face `face` around c: rows from the selection table applied to p_W - c,
/// perspective depth between near_m and far_m along the face axis.
inline Eigen::Matrix4f CubeFaceClip(int face, const Vec3& c, double near_m, double far_m) {
  const FaceBasis b = CubeFaceBasis(face);
  const double za = (far_m + near_m) / (far_m - near_m),
               zb = -2.0 * far_m * near_m / (far_m - near_m);
  Eigen::Matrix4d M = Eigen::Matrix4d::Zero();
  M.block<1, 3>(0, 0) = b.S.transpose();
  M(0, 3) = -b.S.dot(c);
  M.block<1, 3>(1, 0) = b.T.transpose();
  M(1, 3) = -b.T.dot(c);
  M.block<1, 3>(3, 0) = b.A.transpose();
  M(3, 3) = -b.A.dot(c);
  M.row(2) = za * M.row(3);
  M(2, 3) += zb;
  return M.cast<float>();
}

/// False when nothing of `box` can land on face `face` around c: the box is farther than far_m
/// or entirely behind one of the face's four side planes (the planes through c and the face's
/// edges). Conservative: a kept box may still miss; a dropped one never covers a pixel.
inline bool CubeFaceMayCover(int face, const Vec3& c, const AlignedBox3& box, double far_m) {
  if (box.isEmpty()) return false;
  if (box.squaredExteriorDistance(c) > far_m * far_m) return false;
  const FaceBasis b = CubeFaceBasis(face);
  const Vec3 centre = box.center() - c, half = 0.5 * box.sizes();
  for (const Vec3& m : {Vec3(b.A - b.S), Vec3(b.A + b.S), Vec3(b.A - b.T), Vec3(b.A + b.T)}) {
    if (m.dot(centre) + m.cwiseAbs().dot(half) < 0.0) return false;  // max of m . r over the box
  }
  return true;
}

/// The world box of a link-frame box under X_WL (empty stays empty).
inline AlignedBox3 WorldBox(const AlignedBox3& b_L, const Iso3& X_WL) {
  AlignedBox3 b;
  if (b_L.isEmpty()) return b;
  for (int k = 0; k < 8; ++k) b.extend(X_WL * b_L.corner(AlignedBox3::CornerType(k)));
  return b;
}

/// The cube faces (bit f for face f) around c whose draws may differ between link poses X_a
/// and X_b: those that a box of a link posed differently (link_boxes_L[l], link frame) may
/// cover (CubeFaceMayCover with far_m, the test that culls draws) in either pose. Every other
/// face gets the same draws at both poses, hence the same pixels.
inline uint8_t CubeFacesChanged(const Vec3& c,
                                const std::vector<std::vector<AlignedBox3>>& link_boxes_L,
                                const std::vector<Iso3>& X_a, const std::vector<Iso3>& X_b,
                                double far_m) {
  uint8_t faces = 0;
  for (size_t l = 0; l < X_a.size() && faces != 0x3f; ++l) {
    if (X_a[l].matrix() == X_b[l].matrix()) continue;
    for (const AlignedBox3& box_L : link_boxes_L[l]) {
      for (const Iso3* X : {&X_a[l], &X_b[l]}) {
        const AlignedBox3 box_W = WorldBox(box_L, *X);
        for (int face = 0; face < 6; ++face) {
          if (CubeFaceMayCover(face, c, box_W, far_m)) faces |= uint8_t(1u << face);
        }
      }
    }
  }
  return faces;
}

}  // namespace articover::gpu::detail
