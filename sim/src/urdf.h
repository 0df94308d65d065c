#pragma once
// A lenient URDF reader on tinyxml2: accepts what public models commonly do (joint limits
// without effort/velocity, unknown extension elements such as <gazebo> or <transmission>) and is
// strict where the geometry or kinematics would be wrong (unknown joint types, lower > upper,
// missing or doubly-parented links, cycles, NaN/Inf, missing mesh files).
#include <filesystem>
#include <string>
#include <vector>

#include "loader_common.h"

namespace articover::detail {

/// One <visual> or <collision> of the URDF and the World::meshes it produced.
struct UrdfShape {
  std::string name;  // the element's name attribute (may be empty)
  int link = 0;
  bool visual = true;  // false: <collision>
  std::string material_name;
  std::string mesh_ext;  // lower-case extension of the <mesh> file (".glb"), "" for primitives
  std::vector<int> meshes;
};

struct UrdfModel {
  World world;  // name, source, links (root first), joints, meshes, geometries
  std::vector<UrdfShape> shapes;
};

/// Reads `path`. Adds the URDF folder and up to two of its parents to ctx's package and allowed
/// roots (after the roots already there).
UrdfModel ReadUrdf(const std::filesystem::path& path, LoadContext& ctx);

/// Bare URDF defaults (docs/world-format.md): ROIs from visuals named or coloured roi*, one
/// articulated object per movable joint, the default reachable plane.
World BareUrdfWorld(UrdfModel model, LoadContext& ctx);

/// ROI surfaces from URDF visuals whose visual or material name starts with "roi".
void AddMarkedRois(const UrdfModel& model, World& world, double texels_per_m,
                   const std::string& file);

/// Merges the given World::meshes into one mesh (same link frame).
TriangleMesh MergeMeshes(const World& world, const std::vector<int>& meshes,
                         const std::string& name);

}  // namespace articover::detail
