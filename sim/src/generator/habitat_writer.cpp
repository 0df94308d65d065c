// ReplicaCAD/Habitat: the URDF's frames and the .glb meshes live in Habitat's Y-up world, not
// converted to Z-up as the glTF specification would have it. Every link frame of the model is
// turned into that frame (conjugated by the Y-up turn R: X' = R^T X R), so that the loader's
// `up_axis: y`, which turns the whole object by R at its root, gives back the model.
#include <map>
#include <sstream>

#include "checks.h"
#include "convention_util.h"
#include "conventions.h"
#include "format.h"
#include "frames.h"

namespace articover::gen {
namespace {

using Eigen::Matrix3d;

// A box collision with its sizes permuted (R^T is a signed permutation, so a box axis-aligned
// in the link is axis-aligned in the turned frame); a cylinder keeps its size and turns.
std::string Collision(const Shape& s, const Matrix3d& R) {
  const Eigen::Vector3d c = R.transpose() * Vec(s.center);
  const Matrix3d Rs = RpyMatrix(s.rpy);
  std::string g;
  V3 rpy;
  if (s.box) {
    const Eigen::Vector3d size = (R.transpose() * Vec(s.size)).cwiseAbs();
    g = "<box size=\"" + Attr(ToV3(size), true) + "\"/>";
    rpy = RpyAngles(R.transpose() * Rs * R);
  } else {
    g = "<cylinder radius=\"" + Fmt(s.size[0] / 2) + "\" length=\"" + Fmt(s.size[2]) + "\"/>";
    rpy = RpyAngles(R.transpose() * Rs);
  }
  return "    <collision name=\"" + s.name + "\"><origin xyz=\"" + Attr(ToV3(c), true) +
         "\" rpy=\"" + Attr(rpy, true) + "\"/><geometry>" + g + "</geometry></collision>\n";
}

// The link's visual: its .glb in the turned link frame; links with the same geometry share the
// first one's file (as Habitat's drawers do).
std::string Visual(const MLink& link, const Matrix3d& R, const std::string& dir,
                   std::map<std::string, std::string>& file_of, WrittenObject& out) {
  Eigen::Affine3d X = Eigen::Affine3d::Identity();
  X.linear() = R.transpose();
  const std::vector<WorldFile> glb =
      ExportMeshes(LinkMeshes(link, X), "glb2", dir + "/" + link.name + ".glb");
  auto [it, fresh] = file_of.emplace(glb[0].bytes, glb[0].name);
  if (fresh) out.files.push_back(glb[0]);
  const std::string file = it->second.substr(dir.size() + 1);
  return "    <visual><origin xyz=\"0, 0, 0\" rpy=\"0, 0, 0\"/><geometry><mesh filename=\"" + file +
         "\" scale=\"1, 1, 1\"/></geometry></visual>\n";
}

std::string Joint(const MJoint& j, const Matrix3d& R, const std::string& root) {
  const Eigen::Isometry3d X = JointOrigin(j);
  const std::string parent = j.parent == "world" ? root : j.parent;
  std::string s = "  <joint name=\"" + j.name + "\" type=\"" + j.type + "\">\n    <parent link=\"" +
                  parent + "\"/><child link=\"" + j.child + "\"/>\n    <origin xyz=\"" +
                  Attr(ToV3(R.transpose() * X.translation()), true) + "\" rpy=\"" +
                  Attr(RpyAngles(R.transpose() * X.linear() * R), true) + "\"/>\n";
  if (j.type != "fixed") {
    s += "    <axis xyz=\"" + Attr(ToV3(R.transpose() * Vec(j.axis)), true) +
         "\"/>\n    <limit lower=\"" + Fmt(j.lower) + "\" upper=\"" + Fmt(j.upper) +
         "\" effort=\"" + Fmt(j.dyn.effort) + "\" velocity=\"" + Fmt(j.dyn.velocity) +
         "\"/>\n    <dynamics damping=\"" + Fmt(j.dyn.damping) + "\" friction=\"" +
         Fmt(j.dyn.friction) + "\"/>\n";
  }
  return s + "  </joint>\n";
}

}  // namespace

WrittenObject WriteHabitat(const Model& m, const std::string& dir) {
  const Matrix3d R = YUpFrame();
  const std::string root = "base";  // the model's `world`: the object's frame, no geometry
  WrittenObject out;
  std::map<std::string, std::string> file_of;  // glb bytes -> the file that has them
  std::ostringstream o;
  o << "<?xml version=\"1.0\"?>\n"
    << UrdfHeader("ReplicaCAD/Habitat") << "\n<robot name=\"" << m.name << "\">\n  <link name=\""
    << root << "\"/>\n";
  for (const MLink& link : m.links) {
    if (link.name == "world") continue;
    o << "  <link name=\"" << link.name << "\">\n    " << InertialXml(link, R, true) << "\n";
    if (!link.shapes.empty()) o << Visual(link, R, dir, file_of, out);
    for (const Shape& s : link.shapes) o << Collision(s, R);
    o << "  </link>\n";
  }
  for (const MJoint& j : m.joints) o << Joint(j, R, root);
  o << "</robot>\n";
  const std::string urdf = dir + "/" + m.name + ".urdf";
  out.files.insert(out.files.begin(), {urdf, o.str()});
  out.keys = {{"urdf", urdf}, {"up_axis", "y"}};
  const std::vector<Eigen::Isometry3d> X_OL = LinkPosesOf(m, {});
  for (const Obj& ob : m.objects) {
    Eigen::Isometry3d X_OC = X_OL[size_t(m.by_name.at(ob.link))];
    X_OC.linear() = X_OC.linear() * R;  // the turned link frame
    out.joint_of[ob.name] = ob.joint;
    out.handle_of[ob.name] = HandleIn(m, ob, X_OC);
  }
  return out;
}

}  // namespace articover::gen
