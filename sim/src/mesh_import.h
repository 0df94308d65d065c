#pragma once
// Mesh files through assimp (Collada, OBJ, STL, glTF 2, ...). Everything comes out Z-up in
// metres: Collada honours its <up_axis> and <unit> (assimp turns the scene Y-up and applies the
// unit; we then rotate Y-up to Z-up), glTF is Y-up by specification and is rotated the same
// way, formats without an up axis (OBJ, STL, PLY) are taken as they are.
#include <assimp/scene.h>
#include <assimp/Importer.hpp>

#include <Eigen/Geometry>
#include <filesystem>
#include <string>
#include <vector>

#include "loader_common.h"

namespace articover::detail {

/// Reads a file with triangulation, joined vertices and smooth normals; points and lines are
/// dropped. Throws InputError when assimp fails or the scene has no triangles.
const aiScene* ReadScene(Assimp::Importer& importer, const std::filesystem::path& path,
                         const std::string& file, const std::string& element);

/// The rotation that takes this file's assimp scene frame to our Z-up frame (identity for
/// formats without an up axis).
Eigen::Affine3d SceneToZUp(const std::filesystem::path& path);

Eigen::Affine3d ToEigen(const aiMatrix4x4& m);

/// Converts one assimp mesh, transforming positions by X (normals by its normal matrix), taking
/// the first uv channel and the material's diffuse colour/texture. Degenerate triangles are
/// dropped and counted in ctx.report; NaN/Inf vertices throw.
TriangleMesh ConvertMesh(const aiScene* scene, const aiMesh* mesh, const Eigen::Affine3d& X,
                         const std::filesystem::path& mesh_file, LoadContext& ctx,
                         const std::string& file, const std::string& element);

/// All meshes of a file flattened through its node hierarchy, transformed by X_LM after the
/// Z-up conversion (X_LM: mesh file frame in the link frame, including a scale).
std::vector<TriangleMesh> ImportMeshFile(const std::filesystem::path& path,
                                         const Eigen::Affine3d& X_LM, LoadContext& ctx,
                                         const std::string& file, const std::string& element);

}  // namespace articover::detail
