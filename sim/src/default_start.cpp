// The default start of a world that names none (loader_common.h: DefaultStart).
//
// Choices and why:
//  - The object to face is the articulated object whose assembly (the placed model it belongs
//    to; the whole world for a bare file) has the largest closed-state bounding box, then the
//    largest moving part, then the lowest index: the run's work is opening it.
//  - Its front is the side of the assembly's box that the moving part's centre moves towards
//    at half opening, measured from the assembly's centre in units of the box's half extents.
//    Half opening rather than fully open: a door hinged at a side edge swung by 90 degrees is as
//    far sideways as forwards, at 45 degrees it is clearly in front. A part that moves only
//    vertically falls back to -y (the shipped worlds look at their objects along +y).
//  - The distance from the front face lets the horizontal field of view span the assembly's
//    width, and keeps the footprint clear of the part's swept volume.
#include <algorithm>
#include <cmath>
#include <vector>

#include "loader_common.h"

namespace articover::detail {
namespace {

// Links in the subtree of `root` (all links for root 0).
std::vector<bool> Subtree(const World& w, int root) {
  std::vector<bool> in(w.links.size(), false);
  for (size_t l = 0; l < w.links.size(); ++l) {
    int cur = int(l);
    while (cur != root && w.links[size_t(cur)].parent_joint >= 0) {
      cur = w.joints[size_t(w.links[size_t(cur)].parent_joint)].parent_link;
    }
    in[l] = cur == root;
  }
  return in;
}

// The link whose subtree is the object a moving part belongs to: the ancestor hung from the
// root by a fixed joint (a placed model), or the root itself when the part hangs from it.
int AssemblyRoot(const World& w, int link) {
  int cur = link;
  while (true) {
    const Joint& j = w.joints[size_t(w.links[size_t(cur)].parent_joint)];
    if (j.parent_link == 0) return (j.type == JointType::kFixed && cur != link) ? cur : 0;
    cur = j.parent_link;
  }
}

AlignedBox3 BoxOf(const World& w, const std::vector<Iso3>& X_WL, const std::vector<bool>& in) {
  AlignedBox3 box;
  for (const Geometry& g : w.geometries) {
    if (!in[size_t(g.link)] || g.role == GeometryRole::kFloor) continue;
    for (const Vec3f& p : w.meshes[size_t(g.mesh)].positions) {
      box.extend(X_WL[size_t(g.link)] * p.cast<double>());
    }
  }
  return box;
}

double Volume(const AlignedBox3& b) { return b.isEmpty() ? -1.0 : b.volume(); }

struct Target {
  AlignedBox3 box;               // the assembly, closed
  Vec2 front = Vec2(0.0, -1.0);  // outward normal of the side to stand on
  double protrusion_m = 0.0;     // how far the moving part sweeps beyond that side
};

WorldState Closed(const World& w) {
  WorldState s = WorldState::Initial(w);
  s.articulation.assign(w.objects.size(), 0.0);
  return s;
}

// The axis-aligned outward normal of the box side nearest to direction v (in half extents).
Vec2 SideOf(const AlignedBox3& box, const Vec2& v) {
  const Vec2 half = (box.sizes().head<2>() / 2.0).cwiseMax(1e-3);
  const Vec2 u = v.cwiseQuotient(half);
  if (u.cwiseAbs().maxCoeff() < 1e-6) return Vec2(0.0, -1.0);
  if (std::abs(u.x()) > std::abs(u.y())) return Vec2(u.x() > 0 ? 1.0 : -1.0, 0.0);
  return Vec2(0.0, u.y() > 0 ? 1.0 : -1.0);
}

Target TargetFor(const World& w, size_t k, const AlignedBox3& assembly,
                 const std::vector<bool>& part) {
  Target t;
  t.box = assembly;
  WorldState s = Closed(w);
  s.articulation[k] = 0.5;
  const AlignedBox3 half_open = BoxOf(w, LinkPoses(w, s), part);
  if (!half_open.isEmpty()) {
    t.front = SideOf(assembly, (half_open.center() - assembly.center()).head<2>());
  }
  const Vec2 c = assembly.center().head<2>();
  const double face = (assembly.sizes().head<2>() / 2.0).dot(t.front.cwiseAbs());
  for (double p : {0.25, 0.5, 0.75, 1.0}) {
    s.articulation[k] = p;
    const AlignedBox3 b = BoxOf(w, LinkPoses(w, s), part);
    if (b.isEmpty()) continue;
    for (const Vec3& corner : {b.min(), b.max()}) {
      t.protrusion_m = std::max(t.protrusion_m, (corner.head<2>() - c).dot(t.front) - face);
    }
  }
  return t;
}

// The largest articulated object's target; the whole geometry seen from -y without one.
Target ChooseTarget(const World& w) {
  const std::vector<Iso3> X_WL = LinkPoses(w, Closed(w));
  Target t;
  t.box = BoxOf(w, X_WL, std::vector<bool>(w.links.size(), true));
  double best_assembly = -1.0, best_part = -1.0;
  size_t best = w.objects.size();
  for (size_t k = 0; k < w.objects.size(); ++k) {
    const int child = w.joints[size_t(w.objects[k].joint)].child_link;
    const double va = Volume(BoxOf(w, X_WL, Subtree(w, AssemblyRoot(w, child))));
    const double vp = Volume(BoxOf(w, X_WL, Subtree(w, child)));
    if (va > best_assembly || (va == best_assembly && vp > best_part)) {
      best_assembly = va, best_part = vp, best = k;
    }
  }
  if (best == w.objects.size() || best_assembly < 0.0) return t;
  const int child = w.joints[size_t(w.objects[best].joint)].child_link;
  return TargetFor(w, best, BoxOf(w, X_WL, Subtree(w, AssemblyRoot(w, child))), Subtree(w, child));
}

}  // namespace

Pose2 DefaultStart(const World& w) {
  Pose2 pose;
  const Target t = ChooseTarget(w);
  if (t.box.isEmpty()) return pose;
  const Vec2 half = t.box.sizes().head<2>() / 2.0;
  const double width = 2.0 * half.dot(Vec2(t.front.y(), t.front.x()).cwiseAbs());
  const double r = w.robot.footprint_radius_m;
  const double view = width / 2.0 / std::tan(w.robot.camera.fov_h_rad / 2.0);
  // Clear of the part's sweep and of the inscribed radius of the closed front, with a margin of
  // two cells so that the start cell is free on the costmap.
  const double margin = 2.0 * w.grid.resolution_m;
  const double d = std::max({view, t.protrusion_m + r + margin, r + margin});
  Vec2 p = t.box.center().head<2>() + t.front * (half.dot(t.front.cwiseAbs()) + d);
  for (const ReachableSurface& s : w.reachable) {
    if (s.kind != ReachableSurface::Kind::kPlane || s.region.isEmpty()) continue;
    const Vec2 lo = s.region.min() + Vec2(r, r), hi = s.region.max() - Vec2(r, r);
    if ((lo.array() <= hi.array()).all()) {
      p = p.cwiseMax(lo).cwiseMin(hi).eval();
    } else {
      p = s.region.center();
    }
    break;
  }
  pose.x = p.x(), pose.y = p.y();
  pose.yaw = std::atan2(-t.front.y(), -t.front.x());
  return pose;
}

}  // namespace articover::detail
