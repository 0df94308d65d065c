// SolidWorks' URDF exporter (sw_urdf_exporter) writes every attribute on a line of its own,
// one binary STL per link with an upper-case extension under package://PKG/meshes/, unnamed
// materials, and fixed joints with a zero axis and a zero <limit>. The root link is wherever the
// assembly's origin was (here: the model's one child of `world`, e.g. a table top's centre).
#include <sstream>

#include "articover/core/error.h"
#include "checks.h"
#include "convention_util.h"
#include "conventions.h"
#include "format.h"
#include "frames.h"
#include "writers.h"

namespace articover::gen {
namespace {

// `<tag` then one attribute per line, then ` />` (or `>` when the element has children).
std::string Element(const std::string& indent, const std::string& tag,
                    const std::vector<std::pair<std::string, std::string>>& attrs,
                    bool children = false) {
  std::string s = indent + "<" + tag;
  for (size_t i = 0; i < attrs.size(); ++i) {
    s += "\n" + indent + "  " + attrs[i].first + "=\"" + attrs[i].second + "\"";
  }
  return s + (children ? ">\n" : " />\n");
}

std::string Inertial(const MLink& link, const std::string& in) {
  double M;
  V3 com;
  M3 I;
  gen::Inertial(link, M, com, I);
  auto f = [&](int a, int b) { return Fmt(I[size_t(a)][size_t(b)] + 0.0); };
  return in + "<inertial>\n" +
         Element(in + "  ", "origin", {{"xyz", Attr(com)}, {"rpy", "0 0 0"}}) +
         Element(in + "  ", "mass", {{"value", Fmt(M)}}) +
         Element(in + "  ", "inertia",
                 {{"ixx", f(0, 0)},
                  {"ixy", f(0, 1)},
                  {"ixz", f(0, 2)},
                  {"iyy", f(1, 1)},
                  {"iyz", f(1, 2)},
                  {"izz", f(2, 2)}}) +
         in + "</inertial>\n";
}

std::string Link(const MLink& link, const std::string& pkg, WrittenObject& out) {
  const std::string mesh = "meshes/" + link.name + ".STL";
  for (WorldFile& f :
       ExportMeshes(LinkMeshes(link, Eigen::Affine3d::Identity()), "stlb", pkg + "/" + mesh)) {
    out.files.push_back(std::move(f));
  }
  const auto& c = Colors().at(link.shapes.front().material);
  const std::string origin = Element("      ", "origin", {{"xyz", "0 0 0"}, {"rpy", "0 0 0"}});
  const std::string geometry =
      "      <geometry>\n" +
      Element("        ", "mesh", {{"filename", "package://" + pkg + "/" + mesh}}) +
      "      </geometry>\n";
  return Element("  ", "link", {{"name", link.name}}, true) + Inertial(link, "    ") +
         "    <visual>\n" + origin + geometry +
         Element("      ", "material", {{"name", ""}}, true) +
         Element("        ", "color", {{"rgba", Fv(std::vector<double>(c.begin(), c.end()))}}) +
         "      </material>\n    </visual>\n    <collision>\n" + origin + geometry +
         "    </collision>\n  </link>\n";
}

std::string Joint(const MJoint& j) {
  const bool fixed = j.type == "fixed";
  return Element("  ", "joint", {{"name", j.name}, {"type", j.type}}, true) +
         Element("    ", "origin", {{"xyz", Attr(j.xyz)}, {"rpy", Attr(j.rpy)}}) +
         Element("    ", "parent", {{"link", j.parent}}) +
         Element("    ", "child", {{"link", j.child}}) +
         Element("    ", "axis", {{"xyz", fixed ? "0 0 0" : Attr(j.axis)}}) +
         Element("    ", "limit",
                 {{"lower", Fmt(j.lower)},
                  {"upper", Fmt(j.upper)},
                  {"effort", Fmt(j.dyn.effort)},
                  {"velocity", Fmt(j.dyn.velocity)}}) +
         "  </joint>\n";
}

}  // namespace

WrittenObject WriteSolidWorks(const Model& m, const std::string& pkg) {
  // The root: the one link hung from `world`, whose frame the file is written in.
  const MJoint* root = nullptr;
  for (const MJoint& j : m.joints) {
    if (j.parent != "world") continue;
    ARTICOVER_CHECK(!root);
    root = &j;
  }
  ARTICOVER_CHECK(root && root->type == "fixed" && root->rpy == V3{});
  WrittenObject out;
  std::ostringstream o;
  o << "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n"
    << UrdfHeader("SolidWorks' URDF exporter") << "\n<robot\n  name=\"" << m.name << "\">\n";
  for (const MLink& link : m.links) {
    if (link.name != "world") o << Link(link, pkg, out);
  }
  for (const MJoint& j : m.joints) {
    if (&j != root) o << Joint(j);
  }
  o << "</robot>\n";
  const std::string urdf = pkg + "/urdf/" + m.name + ".urdf";
  out.files.insert(out.files.begin(), {urdf, o.str()});
  out.keys = {{"urdf", urdf}};
  out.root_in_object = root->xyz;
  NameObjectsInModelFrames(m, out);
  return out;
}

}  // namespace articover::gen
