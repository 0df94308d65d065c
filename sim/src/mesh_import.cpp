#include "mesh_import.h"

#include <assimp/config.h>
#include <assimp/material.h>
#include <assimp/postprocess.h>

#include <system_error>

#include "articover/core/image.h"
#include "primitives.h"

namespace articover::detail {

namespace fs = std::filesystem;

namespace {

constexpr uintmax_t kMaxMeshFileBytes = uintmax_t{2} << 30;  // 2 GiB

std::string Extension(const fs::path& p) { return Lower(p.extension().string()); }

// Resolves a material's texture reference; returns an empty path (with a warning) when the file
// is missing, and throws when it lies outside the allowed roots or is too large.
fs::path ResolveTexture(const aiScene* scene, const aiString& ref, const fs::path& mesh_file,
                        LoadContext& ctx, const std::string& file, const std::string& element) {
  const std::string name = ref.C_Str();
  if (name.empty()) return {};
  if (name[0] == '*' || scene->GetEmbeddedTexture(name.c_str())) {
    // Embedded texture: check its size, keep no path (the renderer draws the diffuse colour).
    if (const aiTexture* tex = scene->GetEmbeddedTexture(name.c_str())) {
      std::optional<std::pair<int, int>> size;
      if (tex->mHeight > 0) {
        size = std::make_pair(static_cast<int>(tex->mWidth), static_cast<int>(tex->mHeight));
      } else {
        size = PngSize(tex->pcData, tex->mWidth);
      }
      if (size && (size->first > kMaxTextureSide || size->second > kMaxTextureSide)) {
        throw InputError(file, element,
                         "embedded texture is " + std::to_string(size->first) + "x" +
                             std::to_string(size->second) + ", above the limit of " +
                             std::to_string(kMaxTextureSide) + " per side");
      }
    }
    return {};
  }
  std::string uri = name;
  if (uri.rfind("file://", 0) == 0) uri = uri.substr(7);
  fs::path p = uri;
  if (p.is_relative()) p = mesh_file.parent_path() / p;
  p = NormalAbsolute(p);
  if (!InsideRoots(p, ctx.allowed_roots)) {
    throw InputError(file, element,
                     "texture '" + name + "' of " + mesh_file.filename().string() +
                         " lies outside the allowed folders");
  }
  std::error_code ec;
  if (!fs::is_regular_file(p, ec)) {
    ctx.Warn(file + ": " + element + ": texture '" + name + "' not found; using the colour");
    return {};
  }
  if (auto size = PngSize(p)) {
    if (size->first > kMaxTextureSide || size->second > kMaxTextureSide) {
      throw InputError(file, element,
                       "texture " + p.string() + " is " + std::to_string(size->first) + "x" +
                           std::to_string(size->second) + ", above the limit of " +
                           std::to_string(kMaxTextureSide) + " per side");
    }
  }
  return p;
}

}  // namespace

Eigen::Affine3d ToEigen(const aiMatrix4x4& m) {
  Eigen::Matrix4d e;
  e << m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2, m.c3, m.c4, m.d1, m.d2, m.d3,
      m.d4;
  Eigen::Affine3d a;
  a.matrix() = e;
  return a;
}

Eigen::Affine3d SceneToZUp(const fs::path& path) {
  const std::string ext = Extension(path);
  Eigen::Affine3d X = Eigen::Affine3d::Identity();
  if (ext == ".dae" || ext == ".gltf" || ext == ".glb") {
    // Y-up -> Z-up: (x, y, z) -> (x, -z, y).
    X.linear() << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  }
  return X;
}

const aiScene* ReadScene(Assimp::Importer& importer, const fs::path& path, const std::string& file,
                         const std::string& element) {
  std::error_code ec;
  const uintmax_t bytes = fs::file_size(path, ec);
  if (ec) throw InputError(file, element, "cannot read '" + path.string() + "': " + ec.message());
  if (bytes > kMaxMeshFileBytes) {
    throw InputError(file, element, "mesh file " + path.string() + " is larger than 2 GiB");
  }
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE,
                              aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const unsigned flags = aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                         aiProcess_GenSmoothNormals | aiProcess_SortByPType |
                         aiProcess_ValidateDataStructure;
  const aiScene* scene = importer.ReadFile(path.string(), flags);
  if (!scene || !scene->mRootNode) {
    throw InputError(file, element,
                     "cannot import mesh " + path.string() + ": " + importer.GetErrorString());
  }
  return scene;
}

TriangleMesh ConvertMesh(const aiScene* scene, const aiMesh* mesh, const Eigen::Affine3d& X,
                         const fs::path& mesh_file, LoadContext& ctx, const std::string& file,
                         const std::string& element) {
  TriangleMesh out;
  out.name = mesh->mName.length > 0 ? mesh->mName.C_Str() : mesh_file.stem().string();
  ctx.AddTriangles(mesh->mNumFaces, file, element);
  out.positions.reserve(mesh->mNumVertices);
  for (unsigned i = 0; i < mesh->mNumVertices; ++i) {
    const aiVector3D& v = mesh->mVertices[i];
    out.positions.emplace_back(v.x, v.y, v.z);
  }
  if (mesh->HasNormals()) {
    for (unsigned i = 0; i < mesh->mNumVertices; ++i) {
      const aiVector3D& n = mesh->mNormals[i];
      out.normals.emplace_back(n.x, n.y, n.z);
    }
  }
  if (mesh->HasTextureCoords(0)) {
    for (unsigned i = 0; i < mesh->mNumVertices; ++i) {
      const aiVector3D& t = mesh->mTextureCoords[0][i];
      out.uvs.emplace_back(t.x, t.y);
    }
  }
  for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
    const aiFace& face = mesh->mFaces[f];
    if (face.mNumIndices != 3) continue;  // points/lines that survived SortByPType
    out.indices.insert(out.indices.end(), {face.mIndices[0], face.mIndices[1], face.mIndices[2]});
  }
  // NaN check before transforming (a NaN in a vertex must not hide behind a NaN-safe transform).
  int64_t dropped = CleanMesh(out, file, element);
  TransformMesh(out, X);
  // A transform can collapse triangles (zero scale): clean again after it.
  dropped += CleanMesh(out, file, element);
  if (ctx.report) ctx.report->degenerate_triangles_dropped += dropped;

  if (mesh->mMaterialIndex < scene->mNumMaterials) {
    const aiMaterial* mat = scene->mMaterials[mesh->mMaterialIndex];
    aiString name;
    if (mat->Get(AI_MATKEY_NAME, name) == AI_SUCCESS) out.material.name = name.C_Str();
    aiColor4D diffuse;
    if (mat->Get(AI_MATKEY_COLOR_DIFFUSE, diffuse) == AI_SUCCESS) {
      out.material.diffuse = Vec3f(diffuse.r, diffuse.g, diffuse.b);
      if (!out.material.diffuse.allFinite()) out.material.diffuse = Vec3f(0.7f, 0.7f, 0.7f);
    }
    aiString tex;
    if (mat->GetTextureCount(aiTextureType_DIFFUSE) > 0 &&
        mat->GetTexture(aiTextureType_DIFFUSE, 0, &tex) == AI_SUCCESS) {
      out.material.texture = ResolveTexture(scene, tex, mesh_file, ctx, file, element);
    }
  }
  return out;
}

std::vector<TriangleMesh> ImportMeshFile(const fs::path& path, const Eigen::Affine3d& X_LM,
                                         LoadContext& ctx, const std::string& file,
                                         const std::string& element) {
  Assimp::Importer importer;
  const aiScene* scene = ReadScene(importer, path, file, element);
  std::vector<TriangleMesh> out;
  const Eigen::Affine3d X_LS = ctx.keep_mesh_axes ? X_LM : Eigen::Affine3d(X_LM * SceneToZUp(path));
  // Iterative walk (deep hostile hierarchies must not overflow the stack).
  std::vector<std::pair<const aiNode*, Eigen::Affine3d>> stack{
      {scene->mRootNode, X_LS * ToEigen(scene->mRootNode->mTransformation)}};
  while (!stack.empty()) {
    auto [node, X] = stack.back();
    stack.pop_back();
    if (!X.matrix().allFinite()) {
      throw InputError(file, element,
                       "mesh " + path.filename().string() + ": node '" + node->mName.C_Str() +
                           "' has a NaN or infinite transform");
    }
    for (unsigned i = 0; i < node->mNumMeshes; ++i) {
      if (node->mMeshes[i] >= scene->mNumMeshes) continue;
      TriangleMesh m =
          ConvertMesh(scene, scene->mMeshes[node->mMeshes[i]], X, path, ctx, file, element);
      if (!m.indices.empty()) out.push_back(std::move(m));
    }
    for (unsigned c = 0; c < node->mNumChildren; ++c) {
      stack.emplace_back(node->mChildren[c], X * ToEigen(node->mChildren[c]->mTransformation));
    }
  }
  if (out.empty()) {
    throw InputError(file, element, "mesh " + path.string() + " contains no triangles");
  }
  return out;
}

}  // namespace articover::detail
