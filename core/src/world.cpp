#include "articover/core/world.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "articover/core/error.h"

namespace articover {

AlignedBox3 TriangleMesh::bounds() const {
  AlignedBox3 box;  // empty
  for (const Vec3f& p : positions) box.extend(p.cast<double>());
  return box;
}

double TriangleMesh::area_m2() const {
  double area = 0.0;
  for (size_t t = 0; t + 2 < indices.size(); t += 3) {
    const Vec3 a = positions[indices[t]].cast<double>();
    const Vec3 b = positions[indices[t + 1]].cast<double>();
    const Vec3 c = positions[indices[t + 2]].cast<double>();
    area += 0.5 * (b - a).cross(c - a).norm();
  }
  return area;
}

Iso3 Joint::Motion(double q) const {
  Iso3 m = Iso3::Identity();
  switch (type) {
    case JointType::kFixed:
      break;
    case JointType::kRevolute:
    case JointType::kContinuous:
      m.linear() = Eigen::AngleAxisd(q, axis).toRotationMatrix();
      break;
    case JointType::kPrismatic:
      m.translation() = q * axis;
      break;
    case JointType::kKeyframed: {
      if (keyframes.empty()) break;
      const double t = std::clamp(q, 0.0, 1.0);
      auto it = std::lower_bound(keyframes.begin(), keyframes.end(), t,
                                 [](const Keyframe& k, double v) { return k.t < v; });
      if (it == keyframes.begin()) return it->X_JC;
      if (it == keyframes.end()) return keyframes.back().X_JC;
      const Keyframe& k1 = *it;
      const Keyframe& k0 = *(it - 1);
      const double span = k1.t - k0.t;
      const double s = span > 0 ? (t - k0.t) / span : 1.0;
      const Eigen::Quaterniond q0(k0.X_JC.linear()), q1(k1.X_JC.linear());
      m.linear() = q0.slerp(s, q1).toRotationMatrix();
      m.translation() = (1 - s) * k0.X_JC.translation() + s * k1.X_JC.translation();
      break;
    }
  }
  return m;
}

double ArticulationCost::operator()(double p_prev, double p_new) const {
  const double dp = std::abs(p_new - p_prev);
  if (dp <= 1e-9) return 0.0;
  return fixed + per_unit * dp;
}

double CameraIntrinsics::fov_v_rad() const {
  const double aspect = static_cast<double>(width) / static_cast<double>(height);
  return 2.0 * std::atan(std::tan(0.5 * fov_h_rad) / aspect);
}

namespace {
template <typename T>
int FindByName(const std::vector<T>& items, const std::string& name) {
  for (size_t i = 0; i < items.size(); ++i) {
    if (items[i].name == name) return static_cast<int>(i);
  }
  return -1;
}
}  // namespace

int World::FindLink(const std::string& name) const { return FindByName(links, name); }
int World::FindJoint(const std::string& name) const { return FindByName(joints, name); }
int World::FindObject(const std::string& name) const { return FindByName(objects, name); }

int64_t World::TotalRoiTexels() const {
  int64_t n = 0;
  for (const RoiSurface& r : rois) n += r.texel_count;
  return n;
}

AlignedBox3 World::Bounds() const {
  const std::vector<Iso3> X_WL = LinkPoses(*this, WorldState::Initial(*this));
  AlignedBox3 box;
  for (const Geometry& g : geometries) {
    for (const Vec3f& p : meshes[g.mesh].positions) box.extend(X_WL[g.link] * p.cast<double>());
  }
  for (const RoiSurface& r : rois) {
    for (const Vec3f& p : r.mesh.positions) box.extend(X_WL[r.link] * p.cast<double>());
  }
  return box;
}

WorldState WorldState::Initial(const World& world) {
  WorldState s;
  s.articulation.reserve(world.objects.size());
  for (const ArticulatedObject& o : world.objects) s.articulation.push_back(o.p0);
  s.base = world.robot.initial_pose;
  s.camera_height_m = world.reachable.empty() ? 1.4 : world.reachable.front().z_min;
  return s;
}

std::vector<double> JointPositions(const World& world, const WorldState& state) {
  ARTICOVER_CHECK(state.articulation.size() == world.objects.size());
  std::vector<double> q(world.joints.size());
  for (size_t j = 0; j < world.joints.size(); ++j) q[j] = world.joints[j].default_position;
  for (size_t o = 0; o < world.objects.size(); ++o) {
    const ArticulatedObject& obj = world.objects[o];
    q[obj.joint] = obj.JointPosition(std::clamp(state.articulation[o], 0.0, 1.0));
  }
  return q;
}

std::vector<Iso3> LinkPoses(const World& world, const WorldState& state) {
  const std::vector<double> q = JointPositions(world, state);
  const size_t n = world.links.size();
  std::vector<Iso3> X_WL(n, Iso3::Identity());
  std::vector<uint8_t> done(n, 0);
  // Iterative (a hostile URDF may hold a chain of 10^5 links): walk up to a resolved ancestor,
  // then resolve back down. Loaders guarantee a tree, so every walk ends at the root.
  std::vector<int> chain;
  for (size_t start = 0; start < n; ++start) {
    chain.clear();
    for (int link = static_cast<int>(start); !done[link];) {
      chain.push_back(link);
      const int j = world.links[link].parent_joint;
      if (j < 0) break;
      link = world.joints[j].parent_link;
      ARTICOVER_CHECK(chain.size() <= n);
    }
    for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
      const int link = *it;
      const int j = world.links[link].parent_joint;
      if (j >= 0) {
        const Joint& joint = world.joints[j];
        X_WL[link] = X_WL[joint.parent_link] * joint.X_PJ * joint.Motion(q[j]);
      }
      done[link] = 1;
    }
  }
  return X_WL;
}

Iso3 CameraPose(const WorldState& state) {
  Iso3 X_WC = Iso3::Identity();
  X_WC.translation() = Vec3(state.base.x, state.base.y, state.camera_height_m);
  X_WC.linear() = (Eigen::AngleAxisd(state.base.yaw + state.camera_pan_rad, Vec3::UnitZ()) *
                   Eigen::AngleAxisd(state.camera_tilt_rad, Vec3::UnitY()))
                      .toRotationMatrix();
  return X_WC;
}

CoverageState CoverageState::Empty(const World& world) {
  CoverageState c;
  for (const RoiSurface& r : world.rois) {
    c.observed.emplace_back(static_cast<size_t>(r.texture_width) * r.texture_height, 0);
  }
  return c;
}

void CoverageState::CheckShape(const World& world) const {
  if (observed.size() != world.rois.size()) {
    throw InputError("", "coverage",
                     "has " + std::to_string(observed.size()) + " ROI masks, the world has " +
                         std::to_string(world.rois.size()) + " ROIs");
  }
  for (size_t r = 0; r < world.rois.size(); ++r) {
    if (observed[r].size() != world.rois[r].texel_mask.size()) {
      throw InputError("", "coverage.observed[" + std::to_string(r) + "]",
                       "size " + std::to_string(observed[r].size()) +
                           " != " + std::to_string(world.rois[r].texel_mask.size()) +
                           " texels of ROI '" + world.rois[r].name + "'");
    }
  }
}

int64_t CoverageState::ObservedTexels() const {
  int64_t n = 0;
  for (const auto& m : observed) n += std::count(m.begin(), m.end(), uint8_t{1});
  return n;
}

double CoverageState::Fraction(const World& world) const {
  const int64_t total = world.TotalRoiTexels();
  return total > 0 ? static_cast<double>(ObservedTexels()) / static_cast<double>(total) : 0.0;
}

}  // namespace articover
