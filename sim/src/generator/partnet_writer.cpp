// PartNet-Mobility (SAPIEN) `mobility.urdf`: every mesh is in one Y-up, normalised, centred
// object frame P; the body link hangs from `base` by a fixed joint with rpy (pi/2, 0, -pi/2) that
// stands it up (P's +y up, its +x the front); each moving link's frame is P moved to its joint
// (no rotation), and its visuals sit at minus that offset so the meshes stay in P.
//
// A point v of the model's object frame is, in P, k * R^T (v - c): c the closed bounds' centre,
// k one over their largest side, R the root joint's rotation. The loader's scale_to_height_m
// (the model's height) undoes k.
#include <numbers>
#include <set>
#include <sstream>

#include "articover/core/error.h"
#include "checks.h"
#include "convention_util.h"
#include "conventions.h"
#include "format.h"
#include "frames.h"

namespace articover::gen {
namespace {

using Eigen::Vector3d;

// The root joint's rpy as PartNet writes it, and the rotation it is.
constexpr const char* kRootRpy = "1.570796326794897 0 -1.570796326794897";
Eigen::Matrix3d RootRotation() {
  return RpyMatrix({std::numbers::pi / 2, 0.0, -std::numbers::pi / 2});
}

struct Frame {
  Vector3d c;         // the object's centre
  double k;           // normalisation
  Eigen::Matrix3d R;  // P's axes in the object frame
  Eigen::Affine3d ToP() const {
    Eigen::Affine3d X = Eigen::Affine3d::Identity();
    X.linear() = k * R.transpose();
    X.translation() = -k * (R.transpose() * c);
    return X;
  }
};

// PartNet writes zero lower limits as "-0.0".
std::string Limit(double v) { return v == 0.0 ? "-0.0" : Fmt(v); }

// The links that move (one joint each, hung from the body); everything else is the body.
std::vector<const MJoint*> MovingJoints(const Model& m) {
  std::vector<const MJoint*> out;
  std::set<std::string> moving;
  for (const MJoint& j : m.joints) {
    if (j.type == "fixed") {
      ARTICOVER_CHECK(!moving.count(j.parent));  // PartNet has no parts on moving parts
      continue;
    }
    ARTICOVER_CHECK(!moving.count(j.parent));
    moving.insert(j.child);
    out.push_back(&j);
  }
  return out;
}

// One OBJ per shape, as PartNet's textured_objs hold them; returns the link's <visual>s.
std::string Visuals(const Model& m, const MLink& link, const Frame& f, const Vector3d& offset,
                    const std::string& dir, int& part, WrittenObject& out) {
  const Eigen::Isometry3d X_OL = LinkPosesOf(m, {})[size_t(m.by_name.at(link.name))];
  std::string xml;
  for (const Shape& s : link.shapes) {
    MeshSet set;
    set.Add(s, f.ToP() * X_OL);
    const std::string obj = "textured_objs/original-" + std::to_string(++part) + ".obj";
    for (WorldFile& file : ExportMeshes(set, "obj", dir + "/" + obj)) {
      out.files.push_back(std::move(file));
    }
    const std::string origin = "<origin xyz=\"" + Attr(ToV3(-offset)) + "\"/>";
    xml += "\t\t<visual name=\"" + link.name + "-" + std::to_string(part) + "\">\n\t\t\t" + origin +
           "\n\t\t\t<geometry>\n\t\t\t\t<mesh filename=\"" + obj +
           "\"/>\n\t\t\t</geometry>\n\t\t</visual>\n\t\t<collision>\n\t\t\t" + origin +
           "\n\t\t\t<geometry>\n\t\t\t\t<mesh filename=\"" + obj +
           "\"/>\n\t\t\t</geometry>\n\t\t</collision>\n";
  }
  return xml;
}

std::string JointXml(const std::string& name, const std::string& type, const std::string& child,
                     const std::string& parent, const std::string& origin,
                     const std::string& rest = "") {
  return "\t<joint name=\"" + name + "\" type=\"" + type + "\">\n\t\t" + origin +
         "\n\t\t<child link=\"" + child + "\"/>\n\t\t<parent link=\"" + parent + "\"/>\n" + rest +
         "\t</joint>\n";
}

std::string Json(const V3& v) {
  std::string s(1, '[');
  s += Attr(v, true);
  return s + "]";
}

}  // namespace

WrittenObject WritePartNet(const Model& m, const std::string& dir, const std::string& category) {
  const Eigen::AlignedBox3d box = ModelBounds(m);
  const Frame f{box.center(), 1.0 / box.sizes().maxCoeff(), RootRotation()};
  const std::vector<const MJoint*> moving = MovingJoints(m);
  const std::string body = "link_" + std::to_string(moving.size());
  WrittenObject out;
  std::string joints, links, semantics;
  const std::vector<Eigen::Isometry3d> X_OL = LinkPosesOf(m, {});
  int part = 0;
  std::string body_visuals;
  for (size_t i = 0; i < moving.size(); ++i) {
    const MJoint& j = *moving[i];
    const std::string link = "link_" + std::to_string(i), joint = "joint_" + std::to_string(i);
    const Eigen::Isometry3d X_OJ = X_OL[size_t(m.by_name.at(j.child))];
    const Vector3d at = f.ToP() * X_OJ.translation();
    const Vector3d axis = f.R.transpose() * (X_OJ.linear() * Vec(j.axis));
    const double k = j.type == "prismatic" ? f.k : 1.0;
    joints += JointXml(joint, j.type, link, body, "<origin xyz=\"" + Attr(ToV3(at)) + "\"/>",
                       "\t\t<axis xyz=\"" + Attr(ToV3(axis)) + "\"/>\n\t\t<limit lower=\"" +
                           Limit(k * j.lower) + "\" upper=\"" + Fmt(k * j.upper) + "\"/>\n");
    links += "\t<link name=\"" + link + "\">\n" + Visuals(m, m.L(j.child), f, at, dir, part, out) +
             "\t</link>\n";
    for (const Obj& ob : m.objects) {
      if (ob.joint != j.name) continue;
      out.joint_of[ob.name] = joint;
      Eigen::Isometry3d X_OC = Eigen::Isometry3d::Identity();  // P's axes at the joint, metres
      X_OC.linear() = f.R;
      X_OC.translation() = X_OJ.translation();
      out.handle_of[ob.name] = HandleIn(m, ob, X_OC);
      semantics += link + (j.type == "prismatic" ? " slider drawer\n" : " hinge rotation_door\n");
    }
  }
  for (const MLink& l : m.links) {
    bool is_moving = false;
    for (const MJoint* j : moving) is_moving |= j->child == l.name;
    if (!is_moving) body_visuals += Visuals(m, l, f, Vector3d::Zero(), dir, part, out);
  }
  joints += JointXml("joint_" + std::to_string(moving.size()), "fixed", body, "base",
                     "<origin rpy=\"" + std::string(kRootRpy) + "\" xyz=\"0 0 0\"/>");
  links += "\t<link name=\"" + body + "\">\n" + body_visuals + "\t</link>\n";
  // Joints before links, as the PartNet files have them.
  out.files.insert(
      out.files.begin(),
      {dir + "/mobility.urdf", "<?xml version=\"1.0\" ?>\n" + UrdfHeader("PartNet-Mobility") +
                                   "\n<robot name=\"" + m.name + "\">\n\t<link name=\"base\"/>\n" +
                                   joints + links + "</robot>\n"});
  const Eigen::AlignedBox3d p = ModelMeshes(m, f.ToP()).Bounds();
  out.files.push_back({dir + "/semantics.txt", semantics + body + " static furniture_body\n"});
  out.files.push_back({dir + "/meta.json", "{\"model_cat\": \"" + category +
                                               "\", \"source\": \"articover world builder\"}\n"});
  out.files.push_back(
      {dir + "/bounding_box.json",
       "{\"min\": " + Json(ToV3(p.min())) + ", \"max\": " + Json(ToV3(p.max())) + "}\n"});
  out.keys = {{"urdf", dir + "/mobility.urdf"}, {"scale_to_height_m", Yf(box.sizes().z())}};
  out.root_in_object = ToV3(f.c);
  return out;
}

}  // namespace articover::gen
