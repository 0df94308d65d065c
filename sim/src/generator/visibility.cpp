// Ray-cast visibility checks of a generator model: closed containers hide their ROIs from every
// feasible camera position and from rays through the gaps around their fronts, opened ones show
// them, plain-view ROIs are visible, and opening one object reveals no ROI of another compartment
// of the same carcass. Geometry only (oriented boxes; cylinders as their boxes), no rendering.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include "checks.h"

namespace articover::gen {
namespace {

using Eigen::Vector3d;

// True if the segment o + t d, t in (1e-7, tmax), hits the box.
bool RayHitsBox(const Vector3d& o, const Vector3d& d, const Vector3d& inv, const Obb& b,
                double tmax) {
  double t0 = 1e-7, t1 = tmax;
  for (int k = 0; k < 3; ++k) {  // world bounds first: cheap and rejects most boxes
    double a = (b.lo[k] - o[k]) * inv[k], c = (b.hi[k] - o[k]) * inv[k];
    if (a > c) std::swap(a, c);
    t0 = std::max(t0, a);
    t1 = std::min(t1, c);
    if (t0 > t1) return false;
  }
  const Vector3d p = b.c - o;
  t0 = 1e-7;
  t1 = tmax;
  for (int i = 0; i < 3; ++i) {
    const double e = b.ax.col(i).dot(p), f = b.ax.col(i).dot(d), h = b.h[i];
    if (std::abs(f) > 1e-12) {
      double a = (e - h) / f, c = (e + h) / f;
      if (a > c) std::swap(a, c);
      t0 = std::max(t0, a);
      t1 = std::min(t1, c);
      if (t0 > t1) return false;
    } else if (std::abs(e) > h) {
      return false;
    }
  }
  return true;
}

bool Blocked(const std::vector<Obb>& boxes, const Vector3d& o, const Vector3d& d, double tmax) {
  Vector3d inv;
  for (int k = 0; k < 3; ++k) inv[k] = std::abs(d[k]) > 1e-15 ? 1.0 / d[k] : 1e15;
  for (const auto& b : boxes)
    if (RayHitsBox(o, d, inv, b, tmax)) return true;
  return false;
}

// Samples on an ROI (a grid of about `step`), 0.5 mm above it, in the world at the state p.
std::vector<Vector3d> RoiPoints(const Model& m, const Roi& r,
                                const std::map<std::string, double>& p, double step) {
  const Eigen::Isometry3d X = LinkPosesOf(m, p)[size_t(m.by_name.at(r.link))];
  const int nx = std::max(2, int(std::lround(r.size[0] / step)) + 1);
  const int ny = std::max(2, int(std::lround(r.size[1] / step)) + 1);
  std::vector<Vector3d> pts;
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      pts.push_back(X * Vector3d(r.center[0] - r.size[0] / 2 + r.size[0] * i / (nx - 1),
                                 r.center[1] - r.size[1] / 2 + r.size[1] * j / (ny - 1),
                                 r.center[2] + 0.0005));
  return pts;
}

// Feasible camera positions: a `step` grid on the reachable planes, base >= 0.3 m from obstacles.
std::vector<Vector3d> CameraPoints(const Model& m, const std::vector<Obb>& boxes, double step) {
  std::vector<Vector3d> out;
  for (const auto& r : m.reachable) {
    const std::vector<double> hs = r.height
                                       ? std::vector<double>{*r.height}
                                       : std::vector<double>{r.height_range[0], r.height_range[1]};
    const int nx = int((r.max[0] - r.min[0]) / step), ny = int((r.max[1] - r.min[1]) / step);
    for (int i = 0; i <= nx; ++i) {
      for (int j = 0; j <= ny; ++j) {
        const double x = r.min[0] + (i + 0.5) * (r.max[0] - r.min[0]) / (nx + 1);
        const double y = r.min[1] + (j + 0.5) * (r.max[1] - r.min[1]) / (ny + 1);
        if (FootprintClearance(boxes, x, y) < 0.3) continue;
        for (double h : hs) out.emplace_back(x, y, h);
      }
    }
  }
  return out;
}

// The fraction of the points that some camera within `far` sees unobstructed.
double VisibleFraction(const std::vector<Obb>& boxes, const std::vector<Vector3d>& pts,
                       const std::vector<Vector3d>& cams, double far) {
  int seen = 0;
  for (const auto& p : pts) {
    for (const auto& c : cams) {
      const Vector3d d = c - p;
      const double L = d.norm();
      if (L <= far && !Blocked(boxes, p, d / L, L)) {
        ++seen;
        break;
      }
    }
  }
  return double(seen) / double(std::max<size_t>(1, pts.size()));
}

// Points in the 2 mm gap around a closed front: loops at its front face, middle and back face.
std::vector<Vector3d> GapPoints(const Obb& box, double step) {
  int th = 0;
  for (int i = 1; i < 3; ++i)
    if (box.h[i] < box.h[th]) th = i;
  const int u = th == 0 ? 1 : 0, v = th == 2 ? 1 : 2;
  std::vector<Vector3d> out;
  for (double w : {-box.h[th], 0.0, box.h[th]}) {
    const double hu = box.h[u] + GAP / 2, hv = box.h[v] + GAP / 2;
    const double per = 4 * (hu + hv);
    const int n = std::max(8, int(per / step));
    for (int k = 0; k < n; ++k) {
      const double s = per * k / n;
      double a, b;
      if (s < 2 * hu) {
        a = -hu + s, b = -hv;
      } else if (s < 2 * hu + 2 * hv) {
        a = hu, b = -hv + (s - 2 * hu);
      } else if (s < 4 * hu + 2 * hv) {
        a = hu - (s - 2 * hu - 2 * hv), b = hv;
      } else {
        a = -hu, b = hv - (s - 4 * hu - 2 * hv);
      }
      Vector3d loc;
      loc[th] = w;
      loc[u] = a;
      loc[v] = b;
      out.push_back(box.c + box.ax * loc);
    }
  }
  return out;
}

const Obj& ObjectNamed(const Model& m, const std::string& name) {
  for (const auto& o : m.objects)
    if (o.name == name) return o;
  return m.objects.front();
}

// Rays from the ROI's samples through the gaps around its container's fronts that escape (get
// 0.5 m past the gap without hitting anything but walls; rays heading down hit the floor).
int GapLeaks(const Model& m, const Roi& r, const std::vector<Obb>& closed) {
  const std::string& container = ObjectNamed(m, r.reveal[0]).container;
  std::vector<Obb> nonwall;
  std::vector<Vector3d> gaps;
  for (const auto& b : closed) {
    if (b.role != "wall") nonwall.push_back(b);
    for (const auto& o : m.objects) {
      const std::string front = o.kind == "drawer" ? "front" : "panel";
      if (o.container == container && m.links[size_t(b.link)].name == o.link && b.name == front) {
        for (const auto& g : GapPoints(b, 0.03)) gaps.push_back(g);
      }
    }
  }
  int leaks = 0;
  for (const auto& p : RoiPoints(m, r, {}, 0.08)) {
    for (const auto& g : gaps) {
      const Vector3d d = g - p;
      const double L = d.norm();
      if (d.z() < 0) continue;
      if (!Blocked(nonwall, p, d / L, L + 0.5)) ++leaks;
    }
  }
  return leaks;
}

std::string Percent(double f) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.0f%%", 100 * f);
  return buf;
}

void CheckRoi(const Model& m, const Roi& r, const std::vector<Obb>& closed,
              const std::vector<Vector3d>& cams, std::vector<std::string>& errors) {
  const double f_closed = VisibleFraction(closed, RoiPoints(m, r, {}, 0.08), cams, m.far_m);
  if (r.reveal.empty()) {
    if (f_closed < 0.5)
      errors.push_back("plain-view ROI " + r.name + " only " + Percent(f_closed) + " visible");
    return;
  }
  if (f_closed > 0)
    errors.push_back("ROI " + r.name + " visible while closed (" + Percent(f_closed) +
                     " of samples)");
  if (const int leaks = GapLeaks(m, r, closed))
    errors.push_back("ROI " + r.name + ": " + std::to_string(leaks) + " rays escape through gaps");
  std::map<std::string, double> open;
  for (const auto& o : r.reveal) open[o] = 1.0;
  const std::vector<Obb> opened = WorldBoxes(m, open);
  const double f_open =
      VisibleFraction(opened, RoiPoints(m, r, open, 0.08), CameraPoints(m, opened, 0.3), m.far_m);
  if (f_open < 0.5)
    errors.push_back("ROI " + r.name + ": only " + Percent(f_open) + " visible when opened");
}

// Opening one object reveals no ROI of another compartment of the same carcass.
void CheckNeighbours(const Model& m, const Obj& o, std::vector<std::string>& errors) {
  std::vector<const Roi*> others;
  for (const auto& r : m.rois) {
    if (r.reveal.empty() || std::count(r.reveal.begin(), r.reveal.end(), o.name)) continue;
    if (ObjectNamed(m, r.reveal[0]).container == o.container) others.push_back(&r);
  }
  if (others.empty()) return;
  const std::map<std::string, double> open = {{o.name, 1.0}};
  const std::vector<Obb> opened = WorldBoxes(m, open);
  const std::vector<Vector3d> cams = CameraPoints(m, opened, 0.3);
  for (const Roi* r : others) {
    const double f = VisibleFraction(opened, RoiPoints(m, *r, open, 0.08), cams, m.far_m);
    if (f > 0)
      errors.push_back("opening " + o.name + " reveals " + r->name + " (" + Percent(f) + ")");
  }
}

}  // namespace

std::vector<std::string> CheckVisibility(const Model& m) {
  std::vector<std::string> errors;
  const std::vector<Obb> closed = WorldBoxes(m, {});
  const std::vector<Vector3d> cams = CameraPoints(m, closed, 0.3);
  for (const auto& r : m.rois) CheckRoi(m, r, closed, cams, errors);
  for (const auto& o : m.objects) CheckNeighbours(m, o, errors);
  return errors;
}

}  // namespace articover::gen
