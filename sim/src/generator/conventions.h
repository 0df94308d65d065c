#pragma once
// Object files in the conventions of the field's public assets (the facts are in
// worlds/README.md, "apartment"): one generator model (an object in its own frame: origin on the
// floor at the middle of its front edge, front facing -y, Z-up, metres, the root link `world`)
// written as a ReplicaCAD/Habitat Y-up URDF with .glb meshes, a ROS package, a PartNet-Mobility
// folder, a SolidWorks URDF export, a centred OBJ mesh, or a glTF mesh. Each writer also says how
// the world YAML places the file so that it lands where the model is, and how its joints and
// handles are named in the loaded world.
#include <map>
#include <string>
#include <vector>

#include "articover/sim/generator.h"
#include "model.h"

namespace articover::gen {

/// An object file and how the world YAML's `objects:` entry places it.
struct WrittenObject {
  std::vector<WorldFile> files;  // paths relative to the world folder
  /// The entry's keys after name, xyz_m and yaw_deg, in order: {"urdf", "fridge/urdf/fridge.urdf"},
  /// {"up_axis", "y"}, ...
  std::vector<std::pair<std::string, std::string>> keys;
  /// The file's root origin in the object frame: `xyz_m` is where it goes (z: floor: auto).
  V3 root_in_object{};
  /// Per articulated object of the model: its joint's name in the file, and its handle in that
  /// joint's child link frame as loaded (metres, after the loader's scale).
  std::map<std::string, std::string> joint_of;
  std::map<std::string, V3> handle_of;
};

/// joint_of and handle_of for a file whose link frames are the model's own (ROS, SolidWorks).
void NameObjectsInModelFrames(const Model& m, WrittenObject& out);

/// ReplicaCAD/Habitat: DIR/NAME.urdf in Habitat's Y-up frame (placed with `up_axis: y`), every
/// number list comma-separated, one .glb visual per link in Y-up link coordinates (links with the
/// same geometry share one file), the shapes as box/cylinder collisions, inertials.
WrittenObject WriteHabitat(const Model& m, const std::string& dir);

/// A ROS package PKG: PKG/package.xml, PKG/urdf/NAME.urdf (root link `world`) with
/// package://PKG/meshes/visual/LINK.dae (Z_UP Collada) visuals and .../collision/LINK.stl
/// collisions, a <gazebo> block and a commented-out <transmission>. Needs `package_paths`.
WrittenObject WriteRosPackage(const Model& m, const std::string& pkg);

/// PartNet-Mobility (SAPIEN): DIR/mobility.urdf with links link_0.. and joints joint_0.. (moving
/// parts first, the body last on `base` by a fixed joint rpy (pi/2, 0, -pi/2)), Y-up meshes
/// normalised to a unit box and centred, one OBJ (+ .mtl) per shape in DIR/textured_objs, joints
/// before links, <limit> without effort or velocity, lower limits "-0.0"; semantics.txt,
/// meta.json, bounding_box.json. Placed with `scale_to_height_m`.
WrittenObject WritePartNet(const Model& m, const std::string& dir, const std::string& category);

/// A SolidWorks URDF export: PKG/urdf/NAME.urdf with every attribute on a line of its own, the
/// root link the model's one child of `world` (wherever its frame is: floor: auto rests it),
/// package://PKG/meshes/LINK.STL (binary, upper-case extension), fixed joints with
/// axis="0 0 0" and <limit lower="0" upper="0" .../>, unnamed materials.
WrittenObject WriteSolidWorks(const Model& m, const std::string& pkg);

/// The whole (static) model as one OBJ (+ .mtl) centred on its bounding box, half of it below
/// z = 0 as Isaac-style models are: placed with `floor: auto`.
WrittenObject WriteCentredObj(const Model& m, const std::string& path);

/// The whole (static) model as a glTF 2 mesh in the specification's Y-up frame (front +z): a
/// .gltf with its .bin, or (binary) one .glb.
WrittenObject WriteGltfMesh(const Model& m, const std::string& path, bool binary);

}  // namespace articover::gen
