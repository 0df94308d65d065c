#pragma once
// A bounding-volume hierarchy over world-frame triangles for CPU ray casting: the occlusion
// test of the Alg. 4 oracle (gpu/src/cpu/info_gain_raycast.cpp) and the nearest-hit query of
// the CPU id cube of the orientation scorer (gpu/src/orientation_scorer.cpp). Internal to
// articover_gpu.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <vector>

#include "articover/core/world.h"

namespace articover::gpu::detail {

struct Triangle {
  Vec3 a, e1, e2;  // a, b - a, c - a (world frame)
};

// A bounding-volume hierarchy over triangles: median split on the longest centroid axis, leaves
// of at most 4 triangles. Built per state (link poses move the triangles).
class Bvh {
 public:
  void Build(std::vector<Triangle> tris) {
    tris_ = std::move(tris);
    nodes_.clear();
    order_.resize(tris_.size());
    std::iota(order_.begin(), order_.end(), 0);
    centroids_.resize(tris_.size());
    for (size_t i = 0; i < tris_.size(); ++i) {
      centroids_[i] = tris_[i].a + (tris_[i].e1 + tris_[i].e2) / 3.0;
    }
    if (!tris_.empty()) {
      nodes_.emplace_back();
      FillNode(0, 0, static_cast<int>(tris_.size()));
    }
    std::vector<Triangle> sorted(tris_.size());
    for (size_t i = 0; i < order_.size(); ++i) sorted[i] = tris_[order_[i]];
    tris_ = std::move(sorted);
  }

  /// True if the segment origin + s * dir, s in (0, s_max) hits a triangle (either side).
  bool Occluded(const Vec3& origin, const Vec3& dir, double s_max) const {
    if (nodes_.empty()) return false;
    const Vec3 inv(1.0 / dir.x(), 1.0 / dir.y(), 1.0 / dir.z());
    int stack[128];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const Node& n = nodes_[stack[--top]];
      if (!HitsBox(n.box, origin, inv, s_max)) continue;
      if (n.count > 0) {
        for (int i = n.first; i < n.first + n.count; ++i) {
          if (HitsTriangle(tris_[i], origin, dir, s_max)) return true;
        }
      } else {
        stack[top++] = n.first;      // left child
        stack[top++] = n.first + 1;  // right child
      }
    }
    return false;
  }

  /// The nearest hit of the ray origin + s * dir, s in (0, s_max), either side, ranked by
  /// s - bias(original index) (a positive bias lets a triangle win ties against a coplanar
  /// one: ROI overlays over the surface they lie on). Returns false when nothing is hit;
  /// otherwise the original index (position in Build's input) and the true hit parameter s.
  template <class Bias>
  bool ClosestHit(const Vec3& origin, const Vec3& dir, double s_max, Bias&& bias, int* index,
                  double* s_hit) const {
    if (nodes_.empty()) return false;
    const Vec3 inv(1.0 / dir.x(), 1.0 / dir.y(), 1.0 / dir.z());
    double best_key = std::numeric_limits<double>::infinity();
    double best_s = 0.0;
    int best = -1;
    int stack[128];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const Node& n = nodes_[stack[--top]];
      // A biased triangle can win from up to its bias behind the current best: widen the box
      // test by the largest bias the caller uses (max_bias_).
      const double limit = std::min(s_max, best_key + max_bias_);
      if (!HitsBox(n.box, origin, inv, limit)) continue;
      if (n.count > 0) {
        for (int i = n.first; i < n.first + n.count; ++i) {
          double s = 0.0;
          if (!HitParameter(tris_[i], origin, dir, s_max, &s)) continue;
          const double key = s - bias(order_[i]);
          if (key < best_key) {
            best_key = key;
            best_s = s;
            best = order_[i];
          }
        }
      } else {
        stack[top++] = n.first;
        stack[top++] = n.first + 1;
      }
    }
    if (best < 0) return false;
    *index = best;
    *s_hit = best_s;
    return true;
  }
  /// The largest bias ClosestHit's callers pass (in units of s); widens its box culling.
  void SetMaxBias(double b) { max_bias_ = b; }

 private:
  struct Node {
    AlignedBox3 box;
    int first = 0;  // leaf: first triangle; inner: index of the left child (right = left + 1)
    int count = 0;  // > 0 for leaves
  };

  void BuildChildren(int parent, int begin, int mid, int end) {
    // Allocate both children first so that they are adjacent, then fill them recursively.
    const int left = static_cast<int>(nodes_.size());
    nodes_.emplace_back();
    nodes_.emplace_back();
    nodes_[parent].first = left;
    FillNode(left, begin, mid);
    FillNode(left + 1, mid, end);
  }

  void FillNode(int index, int begin, int end) {
    AlignedBox3 box, cbox;
    for (int i = begin; i < end; ++i) {
      const Triangle& t = tris_[order_[i]];
      box.extend(t.a);
      box.extend(t.a + t.e1);
      box.extend(t.a + t.e2);
      cbox.extend(centroids_[order_[i]]);
    }
    box.min().array() -= 1e-9;
    box.max().array() += 1e-9;
    nodes_[index].box = box;
    if (end - begin <= 4) {
      nodes_[index].first = begin;
      nodes_[index].count = end - begin;
      return;
    }
    int axis = 0;
    cbox.sizes().maxCoeff(&axis);
    const int mid = (begin + end) / 2;
    std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end,
                     [&](int x, int y) { return centroids_[x][axis] < centroids_[y][axis]; });
    nodes_[index].count = 0;
    BuildChildren(index, begin, mid, end);
  }

  static bool HitsBox(const AlignedBox3& b, const Vec3& o, const Vec3& inv, double s_max) {
    double t0 = 0.0, t1 = s_max;
    for (int k = 0; k < 3; ++k) {
      double ta = (b.min()[k] - o[k]) * inv[k];
      double tb = (b.max()[k] - o[k]) * inv[k];
      if (std::isnan(ta) || std::isnan(tb)) {  // dir[k] == 0 and o on a slab plane
        if (o[k] < b.min()[k] || o[k] > b.max()[k]) return false;
        continue;
      }
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
      if (t0 > t1) return false;
    }
    return true;
  }

  // Moeller-Trumbore, two-sided, hit parameter in (0, s_max).
  static bool HitParameter(const Triangle& t, const Vec3& o, const Vec3& d, double s_max,
                           double* s_hit) {
    const Vec3 p = d.cross(t.e2);
    const double det = t.e1.dot(p);
    if (std::abs(det) < 1e-300) return false;
    const double inv_det = 1.0 / det;
    const Vec3 s = o - t.a;
    const double u = s.dot(p) * inv_det;
    if (u < 0.0 || u > 1.0) return false;
    const Vec3 q = s.cross(t.e1);
    const double v = d.dot(q) * inv_det;
    if (v < 0.0 || u + v > 1.0) return false;
    const double hit = t.e2.dot(q) * inv_det;
    *s_hit = hit;
    return hit > 0.0 && hit < s_max;
  }
  static bool HitsTriangle(const Triangle& t, const Vec3& o, const Vec3& d, double s_max) {
    double s = 0.0;
    return HitParameter(t, o, d, s_max, &s);
  }

  std::vector<Triangle> tris_;
  std::vector<int> order_;
  std::vector<Vec3> centroids_;
  std::vector<Node> nodes_;
  double max_bias_ = 0.0;
};

}  // namespace articover::gpu::detail
