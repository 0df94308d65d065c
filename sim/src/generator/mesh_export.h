#pragma once
// Mesh files of the generator's shapes: boxes and cylinders triangulated into one group per
// material, written by assimp's exporter (glTF 2 text and binary, OBJ with its .mtl, binary STL)
// or, for Z-up Collada, by hand: assimp's Collada exporter always writes Y_UP and stamps the
// current time into the file, and the shipped files must be the same bytes on every run.
//
// Determinism: the same shapes give the same bytes (the exporters write no time, no pointer and
// no random name; checked by tests/generator/mesh_export_test.cpp). The files carry assimp's
// version in a comment or the glTF `generator`, so another assimp version writes other bytes.
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "articover/sim/generator.h"
#include "model.h"

namespace articover::gen {

/// The triangles of one material (a name of Colors()), in the frame of the file.
struct MeshGroup {
  std::string material;
  std::vector<Eigen::Vector3d> P, N;
  std::vector<uint32_t> idx;  // counter-clockwise seen from outside
};

/// Triangles grouped by material, in the order the materials first appear.
struct MeshSet {
  std::vector<MeshGroup> groups;

  /// Appends the shape (a box: 24 vertices with face normals; a cylinder: 16 sides, vertices at
  /// multiples of 22.5 degrees so its bounds are those of its box) moved by X, a rotation with
  /// a uniform scale and a translation, into its material's group.
  void Add(const Shape& s, const Eigen::Affine3d& X);
  bool empty() const { return groups.empty(); }
  Eigen::AlignedBox3d Bounds() const;
};

/// The shapes of one link, moved by X.
MeshSet LinkMeshes(const MLink& link, const Eigen::Affine3d& X);

/// Writes the set with assimp's exporter. format: "glb2", "gltf2", "obj" or "stlb"; name: the
/// main file's path in the world folder (a .gltf's .bin and an .obj's .mtl are named after it).
std::vector<WorldFile> ExportMeshes(const MeshSet& set, const std::string& format,
                                    const std::string& name);

/// A Collada 1.4.1 document, <up_axis>Z_UP</up_axis> in metres, one node per material.
std::string ColladaZUp(const MeshSet& set);

}  // namespace articover::gen
