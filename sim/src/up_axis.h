#pragma once
// Which way is up in a bare URDF. URDF specifies Z-up, but ReplicaCAD / Habitat objects write
// their link frames and glTF meshes in a Y-up world; loaded Z-up they lie on their back. Nothing
// in the file says which, so the loader judges by what such files have in common.
#include <filesystem>
#include <string>

#include "urdf.h"

namespace articover::detail {

/// The loader's judgement, with the evidence in words (for the warning in `articover info`).
struct UpAxisGuess {
  bool y_up = false;
  std::string reason;
};

/// Y-up when every visual mesh file is glTF (.glb/.gltf: Habitat's format; ROS, PartNet,
/// Isaac and SolidWorks exports write Collada, OBJ or STL) and the joint axes are not more
/// plausible Z-up than Y-up. A joint axis counts for an up axis u when it fits furniture standing
/// on a floor normal to u: a hinge along u (a door), a slide across u (a drawer); a slide along u
/// counts against it.
UpAxisGuess GuessUpAxis(const UrdfModel& model);

/// Turns the model from Y-up to Z-up by +90 degrees about x at its root link: the root's
/// geometry, its inertial and the origins of the joints hung from it, so every frame below
/// follows (the turn `up_axis: y` applies to a composed object).
void TurnYUpToZUp(UrdfModel& model);

/// ReadUrdf for a bare file: Z-up, or Y-up when GuessUpAxis says so (then read again with the
/// glTF meshes in their written axes, turned, and a warning saying why).
UrdfModel ReadBareUrdf(const std::filesystem::path& path, LoadContext& ctx);

}  // namespace articover::detail
