#include "checks.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include "format.h"
#include "frames.h"

namespace articover::gen {

std::vector<Eigen::Isometry3d> LinkPosesOf(const Model& m, const std::map<std::string, double>& p) {
  std::vector<Eigen::Isometry3d> pose(m.links.size(), Eigen::Isometry3d::Identity());
  std::map<std::string, double> q;
  for (const auto& o : m.objects) {
    const MJoint& j = m.J(o.joint);
    auto it = p.find(o.name);
    q[j.name] = j.lower + (it == p.end() ? 0.0 : it->second) * (j.upper - j.lower);
  }
  for (const auto& j : m.joints) {  // parent-first
    Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
    const double v = q.count(j.name) ? q[j.name] : 0.0;
    const Eigen::Vector3d axis(j.axis[0], j.axis[1], j.axis[2]);
    if (j.type == "revolute") motion.linear() = Eigen::AngleAxisd(v, axis).toRotationMatrix();
    if (j.type == "prismatic") motion.translation() = axis * v;
    pose[size_t(m.by_name.at(j.child))] =
        pose[size_t(m.by_name.at(j.parent))] * JointOrigin(j) * motion;
  }
  return pose;
}

namespace {

bool AabbOverlap(const Obb& a, const Obb& b, double margin) {
  for (int k = 0; k < 3; ++k)
    if (a.lo[k] - margin > b.hi[k] + margin || b.lo[k] - margin > a.hi[k] + margin) return false;
  return true;
}

// Separating axis test (Ericson, RTCD 4.4.1), both boxes grown by margin.
bool ObbOverlap(const Obb& a, const Obb& b, double margin) {
  const Eigen::Vector3d ha = a.h.array() + margin, hb = b.h.array() + margin;
  const Eigen::Matrix3d R = a.ax.transpose() * b.ax;
  const Eigen::Matrix3d AR = R.cwiseAbs().array() + 1e-9;
  const Eigen::Vector3d t = a.ax.transpose() * (b.c - a.c);
  for (int i = 0; i < 3; ++i)
    if (std::abs(t[i]) > ha[i] + hb.dot(AR.row(i))) return false;
  for (int j = 0; j < 3; ++j)
    if (std::abs(t.dot(R.col(j))) > ha.dot(AR.col(j)) + hb[j]) return false;
  for (int i = 0; i < 3; ++i) {
    const int i1 = (i + 1) % 3, i2 = (i + 2) % 3;
    for (int j = 0; j < 3; ++j) {
      const int j1 = (j + 1) % 3, j2 = (j + 2) % 3;
      const double ra = ha[i1] * AR(i2, j) + ha[i2] * AR(i1, j);
      const double rb = hb[j1] * AR(i, j2) + hb[j2] * AR(i, j1);
      if (std::abs(t[i2] * R(i1, j) - t[i1] * R(i2, j)) > ra + rb) return false;
    }
  }
  return true;
}

bool Touch(const Obb& a, const Obb& b, double margin) {
  return AabbOverlap(a, b, margin) && ObbOverlap(a, b, margin);
}

std::string LinkName(const Model& m, int link) { return m.links[size_t(link)].name; }

// 1. closed parts keep >= 1.8 mm from everything else
void CheckClosed(const Model& m, const std::vector<Obb>& closed, std::vector<std::string>& errors) {
  std::set<int> moving;
  for (const auto& o : m.objects) moving.insert(m.by_name.at(o.link));
  for (const auto& a : closed) {
    if (!moving.count(a.link)) continue;
    for (const auto& b : closed) {
      if (b.link == a.link || (moving.count(b.link) && b.link < a.link)) continue;
      if (Touch(a, b, 0.0009)) {
        errors.push_back("closed: " + LinkName(m, a.link) + "/" + a.name + " within 1.8 mm of " +
                         LinkName(m, b.link) + "/" + b.name);
      }
    }
  }
}

// 2. one object opens fully (others closed) without touching anything; outward motion
void CheckOpens(const Model& m, const Obj& o, const std::vector<Obb>& closed,
                std::vector<std::string>& errors) {
  const int link = m.by_name.at(o.link);
  Eigen::Vector3d c0 = Eigen::Vector3d::Zero(), c1 = c0;
  for (int k = 0; k <= 20; ++k) {
    const std::vector<Obb> mine = WorldBoxes(m, {{o.name, k / 20.0}}, link);
    for (const auto& a : mine) {
      for (const auto& b : closed) {
        if (b.link == link || !Touch(a, b, 0.0002)) continue;
        char buf[32];
        std::snprintf(buf, sizeof(buf), "%.2f", k / 20.0);
        errors.push_back(o.name + " at p=" + buf + " touches " + LinkName(m, b.link) + "/" +
                         b.name);
        return;
      }
    }
    if (k == 0) c0 = mine[0].c;
    c1 = mine[0].c;
  }
  const Eigen::Vector3d n(std::sin(o.yaw), -std::cos(o.yaw), 0.0);
  const Eigen::Vector3d disp = c1 - c0;
  if (o.kind == "sliding_door") {
    if (disp.norm() < 0.3) errors.push_back(o.name + ": slides only " + Fmt(disp.norm()) + " m");
  } else if (disp.dot(n) <= 0.05) {
    errors.push_back(o.name + ": does not open outwards");
  }
}

// 3. a required blocking pair collides somewhere on the grid of both openings
bool Blocks(const Model& m, const std::string& a, const std::string& b) {
  const Obj* oa = nullptr;
  const Obj* ob = nullptr;
  for (const auto& o : m.objects) {
    if (o.name == a) oa = &o;
    if (o.name == b) ob = &o;
  }
  if (!oa || !ob) return false;
  const int la = m.by_name.at(oa->link), lb = m.by_name.at(ob->link);
  for (double pa : {0.25, 0.5, 0.75, 1.0}) {
    for (double pb : {0.25, 0.5, 0.75, 1.0}) {
      const std::vector<Obb> A = WorldBoxes(m, {{a, pa}, {b, pb}}, la);
      const std::vector<Obb> B = WorldBoxes(m, {{a, pa}, {b, pb}}, lb);
      for (const auto& x : A)
        for (const auto& y : B)
          if (Touch(x, y, 0.0)) return true;
    }
  }
  return false;
}

}  // namespace

std::vector<Obb> WorldBoxes(const Model& m, const std::map<std::string, double>& p, int only_link) {
  const std::vector<Eigen::Isometry3d> pose = LinkPosesOf(m, p);
  std::vector<Obb> out;
  for (size_t li = 0; li < m.links.size(); ++li) {
    if (only_link >= 0 && int(li) != only_link) continue;
    for (const auto& s : m.links[li].shapes) {
      Obb b;
      b.c = pose[li] * Eigen::Vector3d(s.center[0], s.center[1], s.center[2]);
      b.ax = pose[li].linear();
      if (s.rpy != V3{}) b.ax = b.ax * RpyMatrix(s.rpy);
      b.h = Eigen::Vector3d(s.size[0], s.size[1], s.size[2]) * 0.5;
      const Eigen::Vector3d ext = b.ax.cwiseAbs() * b.h;
      b.lo = b.c - ext;
      b.hi = b.c + ext;
      b.link = int(li);
      b.name = s.name;
      b.role = s.role;
      out.push_back(b);
    }
  }
  return out;
}

double FootprintClearance(const std::vector<Obb>& boxes, double x, double y) {
  double best = 1e9;
  for (const auto& b : boxes) {
    if (b.role == "floor" || b.hi[2] < 0.02 || b.lo[2] > 1.8) continue;
    const double dx = std::max({b.lo[0] - x, 0.0, x - b.hi[0]});
    const double dy = std::max({b.lo[1] - y, 0.0, y - b.hi[1]});
    best = std::min(best, std::sqrt(dx * dx + dy * dy));
  }
  return best;
}

std::vector<std::string> CheckGeometry(const Model& m) {
  std::vector<std::string> errors;
  const std::vector<Obb> closed = WorldBoxes(m, {});
  CheckClosed(m, closed, errors);
  for (const auto& o : m.objects) CheckOpens(m, o, closed, errors);
  for (const auto& [a, b] : m.required_blocks) {
    if (!Blocks(m, a, b))
      errors.push_back("required blocking pair " + a + " / " + b + " does not block");
  }
  // 4. initial pose
  if (FootprintClearance(closed, m.start_x, m.start_y) < 0.3)
    errors.push_back("initial pose within 0.3 m of an obstacle");
  return errors;
}

}  // namespace articover::gen
