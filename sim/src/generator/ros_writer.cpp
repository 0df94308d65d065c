// A ROS description package as xacro expands it: a `world` root, meshes by package:// URI,
// Z-up Collada visuals and STL collisions of the same part, and the blocks that name files
// without being meshes (a Gazebo plugin, a commented-out transmission) for the loader to ignore.
#include <sstream>

#include "checks.h"
#include "convention_util.h"
#include "conventions.h"
#include "format.h"
#include "frames.h"

namespace articover::gen {
namespace {

std::string PackageXml(const std::string& pkg, const std::string& robot) {
  return "<?xml version=\"1.0\"?>\n<package format=\"3\">\n  <name>" + pkg +
         "</name>\n  <version>0.1.0</version>\n  <description>The " + robot +
         " of articover's apartment world, as a ROS description package.</description>\n"
         "  <maintainer email=\"articover@example.org\">articover</maintainer>\n"
         "  <license>same as articover</license>\n"
         "  <buildtool_depend>ament_cmake</buildtool_depend>\n"
         "  <exec_depend>xacro</exec_depend>\n"
         "  <export><build_type>ament_cmake</build_type></export>\n</package>\n";
}

std::string Link(const MLink& link, const std::string& pkg, WrittenObject& out) {
  if (link.shapes.empty()) return "  <link name=\"" + link.name + "\"/>\n";
  const MeshSet set = LinkMeshes(link, Eigen::Affine3d::Identity());
  const std::string visual = "meshes/visual/" + link.name + ".dae";
  const std::string collision = "meshes/collision/" + link.name + ".stl";
  out.files.push_back({pkg + "/" + visual, ColladaZUp(set)});
  for (WorldFile& f : ExportMeshes(set, "stlb", pkg + "/" + collision)) {
    out.files.push_back(std::move(f));
  }
  return "  <link name=\"" + link.name + "\">\n    " +
         InertialXml(link, Eigen::Matrix3d::Identity(), false) +
         "\n    <visual><geometry><mesh filename=\"package://" + pkg + "/" + visual +
         "\"/></geometry></visual>\n    <collision><geometry><mesh filename=\"package://" + pkg +
         "/" + collision + "\"/></geometry></collision>\n  </link>\n";
}

std::string Joint(const MJoint& j) {
  std::string s = "  <joint name=\"" + j.name + "\" type=\"" + j.type + "\">\n    <parent link=\"" +
                  j.parent + "\"/>\n    <child link=\"" + j.child + "\"/>\n    <origin xyz=\"" +
                  Attr(j.xyz) + "\" rpy=\"" + Attr(j.rpy) + "\"/>\n";
  if (j.type != "fixed") {
    s += "    <axis xyz=\"" + Attr(j.axis) + "\"/>\n    <limit lower=\"" + Fmt(j.lower) +
         "\" upper=\"" + Fmt(j.upper) + "\" effort=\"" + Fmt(j.dyn.effort) + "\" velocity=\"" +
         Fmt(j.dyn.velocity) + "\"/>\n    <dynamics damping=\"" + Fmt(j.dyn.damping) +
         "\" friction=\"" + Fmt(j.dyn.friction) + "\"/>\n";
  }
  s += "  </joint>\n";
  if (j.type != "fixed") {
    // As xacro leaves a disabled ros2_control block: a comment, not a mesh.
    s += "  <!-- <transmission name=\"" + j.name +
         "_transmission\"><type>transmission_interface/SimpleTransmission</type><joint name=\"" +
         j.name + "\"/></transmission> -->\n";
  }
  return s;
}

}  // namespace

WrittenObject WriteRosPackage(const Model& m, const std::string& pkg) {
  WrittenObject out;
  std::ostringstream o;
  o << "<?xml version=\"1.0\"?>\n"
    << UrdfHeader("ROS description packages, as xacro expands them") << "\n<robot name=\"" << m.name
    << "\">\n";
  for (const MLink& link : m.links) o << Link(link, pkg, out);
  for (const MJoint& j : m.joints) o << Joint(j);
  o << "  <gazebo>\n    <plugin name=\"joint_state_publisher\" "
       "filename=\"libgazebo_ros_joint_state_publisher.so\"><update_rate>30</update_rate>"
       "</plugin>\n  </gazebo>\n</robot>\n";
  const std::string urdf = pkg + "/urdf/" + m.name + ".urdf";
  out.files.insert(out.files.begin(),
                   {{urdf, o.str()}, {pkg + "/package.xml", PackageXml(pkg, m.name)}});
  out.keys = {{"urdf", urdf}};
  NameObjectsInModelFrames(m, out);
  return out;
}

}  // namespace articover::gen
