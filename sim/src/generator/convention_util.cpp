#include "convention_util.h"

#include "checks.h"
#include "conventions.h"
#include "format.h"
#include "frames.h"
#include "writers.h"

namespace articover::gen {

std::string Attr(const V3& v, bool commas) {
  const std::string sep = commas ? ", " : " ";
  return Fmt(v[0]) + sep + Fmt(v[1]) + sep + Fmt(v[2]);
}

std::string InertialXml(const MLink& link, const Eigen::Matrix3d& R, bool commas) {
  double M;
  V3 com;
  M3 I;
  Inertial(link, M, com, I);
  Eigen::Matrix3d Ie;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) Ie(a, b) = I[size_t(a)][size_t(b)];
  const Eigen::Matrix3d Iw = R.transpose() * Ie * R;
  auto f = [&](int a, int b) { return Fmt(Iw(a, b) + 0.0); };
  return "<inertial><origin xyz=\"" + Attr(ToV3(R.transpose() * Vec(com)), commas) + "\" rpy=\"" +
         Attr({}, commas) + "\"/><mass value=\"" + Fmt(M) + "\"/><inertia ixx=\"" + f(0, 0) +
         "\" ixy=\"" + f(0, 1) + "\" ixz=\"" + f(0, 2) + "\" iyy=\"" + f(1, 1) + "\" iyz=\"" +
         f(1, 2) + "\" izz=\"" + f(2, 2) + "\"/></inertial>";
}

MeshSet ModelMeshes(const Model& m, const Eigen::Affine3d& X) {
  const std::vector<Eigen::Isometry3d> X_OL = LinkPosesOf(m, {});
  MeshSet set;
  for (size_t i = 0; i < m.links.size(); ++i)
    for (const Shape& s : m.links[i].shapes) set.Add(s, X * X_OL[i]);
  return set;
}

Eigen::AlignedBox3d ModelBounds(const Model& m) {
  return ModelMeshes(m, Eigen::Affine3d::Identity()).Bounds();
}

V3 HandleIn(const Model& m, const Obj& o, const Eigen::Isometry3d& X_OC) {
  const Eigen::Isometry3d X_OL = LinkPosesOf(m, {})[size_t(m.by_name.at(o.link))];
  return ToV3(X_OC.inverse() * (X_OL * Vec(o.handle)));
}

void NameObjectsInModelFrames(const Model& m, WrittenObject& out) {
  const std::vector<Eigen::Isometry3d> X_OL = LinkPosesOf(m, {});
  for (const Obj& ob : m.objects) {
    out.joint_of[ob.name] = ob.joint;
    out.handle_of[ob.name] = HandleIn(m, ob, X_OL[size_t(m.by_name.at(ob.link))]);
  }
}

std::string UrdfHeader(const std::string& convention) {
  return "<!-- Written by articover's world builder (sim/src/generator/) in the conventions of " +
         convention + "; regenerate, do not edit. -->";
}

}  // namespace articover::gen
