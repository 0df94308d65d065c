// The up axis of a bare URDF (see up_axis.h for the rule and its reasons).
#include "up_axis.h"

#include <cmath>
#include <functional>
#include <numbers>
#include <set>

#include "primitives.h"

namespace articover::detail {
namespace {

// Rotation of every link frame in the root frame, with every joint at zero.
std::vector<Eigen::Matrix3d> LinkRotations(const World& w) {
  std::vector<Eigen::Matrix3d> R(w.links.size(), Eigen::Matrix3d::Identity());
  std::vector<char> done(w.links.size(), 0);
  std::function<const Eigen::Matrix3d&(int)> of = [&](int l) -> const Eigen::Matrix3d& {
    if (!done[l]) {
      done[l] = 1;  // set first: a cycle (rejected by ReadUrdf) cannot recurse forever
      const int j = w.links[l].parent_joint;
      if (j >= 0) R[l] = of(w.joints[j].parent_link) * w.joints[j].X_PJ.linear();
    }
    return R[l];
  };
  for (size_t l = 0; l < w.links.size(); ++l) of(static_cast<int>(l));
  return R;
}

// How many joint axes fit furniture standing on a floor normal to `up` (see up_axis.h).
int Plausibility(const World& w, const std::vector<Eigen::Matrix3d>& R, const Vec3& up) {
  int score = 0;
  for (const Joint& j : w.joints) {
    const Vec3 a = (R[j.parent_link] * j.X_PJ.linear() * j.axis).normalized();
    const double c = std::abs(a.dot(up));
    if (j.type == JointType::kRevolute || j.type == JointType::kContinuous) {
      score += c > 0.9;
    } else if (j.type == JointType::kPrismatic) {
      score += (c < 0.1) - (c > 0.9);
    }
  }
  return score;
}

}  // namespace

UpAxisGuess GuessUpAxis(const UrdfModel& model) {
  int gltf = 0, other = 0;
  for (const UrdfShape& s : model.shapes) {
    if (!s.visual || s.mesh_ext.empty()) continue;
    (s.mesh_ext == ".glb" || s.mesh_ext == ".gltf" ? gltf : other) += 1;
  }
  UpAxisGuess g;
  if (gltf == 0 || other > 0) return g;
  const std::vector<Eigen::Matrix3d> R = LinkRotations(model.world);
  const int y = Plausibility(model.world, R, Vec3::UnitY());
  const int z = Plausibility(model.world, R, Vec3::UnitZ());
  g.y_up = y >= z;
  g.reason = "every visual mesh is glTF (" + std::to_string(gltf) +
             (gltf == 1 ? " visual" : " visuals") +
             ", as Habitat/ReplicaCAD write) and the joint " + "axes fit " +
             (g.y_up ? "Y-up furniture at least as well" : "Z-up furniture better") + " (score " +
             std::to_string(y) + " Y-up, " + std::to_string(z) + " Z-up)";
  return g;
}

void TurnYUpToZUp(UrdfModel& model) {
  World& w = model.world;
  Iso3 R = Iso3::Identity();
  R.linear() = Eigen::AngleAxisd(std::numbers::pi / 2, Vec3::UnitX()).toRotationMatrix();
  std::set<int> turned;
  for (const Geometry& g : w.geometries) {
    if (g.link == 0 && turned.insert(g.mesh).second) {
      TransformMesh(w.meshes[g.mesh], Eigen::Affine3d(R.matrix()));
    }
  }
  for (Joint& j : w.joints) {
    if (j.parent_link == 0) j.X_PJ = R * j.X_PJ;
  }
  Link& root = w.links[0];
  if (root.com_in_link_m) *root.com_in_link_m = R.linear() * *root.com_in_link_m;
  // A quarter turn about x swaps the y and z principal axes: the moments stay diagonal.
  if (root.inertia_diag_kgm2) std::swap(root.inertia_diag_kgm2->y(), root.inertia_diag_kgm2->z());
}

UrdfModel ReadBareUrdf(const std::filesystem::path& path, LoadContext& ctx) {
  const int64_t triangles_before = ctx.triangles_total;
  UrdfModel model = ReadUrdf(path, ctx);
  const UpAxisGuess guess = GuessUpAxis(model);
  if (!guess.reason.empty() && !guess.y_up)
    ctx.Warn(path.string() + ": read Z-up: " + guess.reason);
  if (!guess.y_up) return model;
  // Read again with the glTF meshes in the axes they are written in: Habitat's meshes are in
  // the Y-up link frames, not in glTF's own Y-up that the Z-up reading converted.
  ctx.triangles_total = triangles_before;
  const bool keep = ctx.keep_mesh_axes;
  ctx.keep_mesh_axes = true;
  model = ReadUrdf(path, ctx);
  ctx.keep_mesh_axes = keep;
  TurnYUpToZUp(model);
  ctx.Warn(path.string() + ": read Y-up (turned +90 degrees about x at the root link '" +
           model.world.links[0].name + "'): " + guess.reason +
           "; to read it Z-up, place it in a world YAML with `objects:` and `up_axis: z`");
  return model;
}

}  // namespace articover::detail
