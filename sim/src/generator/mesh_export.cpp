#include "mesh_export.h"

#include <assimp/scene.h>
#include <assimp/Exporter.hpp>
#include <assimp/IOStream.hpp>
#include <assimp/IOSystem.hpp>

#include <array>
#include <cmath>
#include <cstring>
#include <map>
#include <memory>
#include <sstream>

#include "articover/core/error.h"
#include "format.h"
#include "frames.h"

namespace articover::gen {
namespace {

using Eigen::Vector3d;

MeshGroup& GroupOf(MeshSet& set, const std::string& material) {
  for (MeshGroup& g : set.groups)
    if (g.material == material) return g;
  set.groups.push_back({material, {}, {}, {}});
  return set.groups.back();
}

// Appends a vertex moved by X (normals by X's rotation); -0 becomes 0 so no file says "-0".
uint32_t Put(MeshGroup& g, const Eigen::Affine3d& X, const Vector3d& p, const Vector3d& n) {
  const Eigen::Matrix3d R = X.linear() / X.linear().col(0).norm();
  g.P.push_back(Vec(ToV3(X * p)));
  g.N.push_back(Vec(ToV3(R * n)));
  return uint32_t(g.P.size() - 1);
}

void AddBox(MeshGroup& g, const Eigen::Affine3d& X, const Vector3d& h) {
  // Each face: its outward normal axis and sign; corners counter-clockwise seen from outside.
  for (int axis = 0; axis < 3; ++axis) {
    for (int sign : {-1, 1}) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      Vector3d n = Vector3d::Zero();
      n[axis] = sign;
      const std::array<std::array<int, 2>, 4> uv = {{{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}};
      std::array<uint32_t, 4> c{};
      for (int k = 0; k < 4; ++k) {
        Vector3d p;
        p[axis] = sign * h[axis];
        // (u, v, n) is right-handed: counter-clockwise in (u, v) faces +n; mirror u for -n.
        p[u] = sign * uv[size_t(k)][0] * h[u];
        p[v] = uv[size_t(k)][1] * h[v];
        c[size_t(k)] = Put(g, X, p, n);
      }
      g.idx.insert(g.idx.end(), {c[0], c[1], c[2], c[0], c[2], c[3]});
    }
  }
}

// cos and sin of k * 22.5 degrees from square roots (no libm trigonometry in written values).
std::array<double, 2> Circle(int k) {
  const double r2 = std::sqrt(2.0);
  const std::array<double, 5> q = {1.0, std::sqrt(2.0 + r2) / 2, r2 / 2, std::sqrt(2.0 - r2) / 2,
                                   0.0};
  const int r = k % 4;
  switch ((k / 4) % 4) {
    case 0:
      return {q[size_t(r)], q[size_t(4 - r)]};
    case 1:
      return {-q[size_t(4 - r)] + 0.0, q[size_t(r)]};
    case 2:
      return {-q[size_t(r)], -q[size_t(4 - r)] + 0.0};
    default:
      return {q[size_t(4 - r)], -q[size_t(r)]};
  }
}

// A cylinder of radius r and half length hl along local z: smooth sides, flat caps.
void AddCylinder(MeshGroup& g, const Eigen::Affine3d& X, double r, double hl) {
  constexpr int kSides = 16;
  const uint32_t side = uint32_t(g.P.size());
  for (int k = 0; k < kSides; ++k) {
    const auto [c, s] = Circle(k);
    for (double z : {-hl, hl}) Put(g, X, {r * c, r * s, z}, {c, s, 0.0});
  }
  for (uint32_t k = 0; k < kSides; ++k) {
    const uint32_t a = side + 2 * k, b = side + 2 * ((k + 1) % kSides);
    g.idx.insert(g.idx.end(), {a, b, b + 1, a, b + 1, a + 1});
  }
  for (double sign : {-1.0, 1.0}) {
    const uint32_t centre = Put(g, X, {0.0, 0.0, sign * hl}, {0.0, 0.0, sign});
    for (int k = 0; k < kSides; ++k) {
      const auto [c, s] = Circle(k);
      Put(g, X, {r * c, r * s, sign * hl}, {0.0, 0.0, sign});
    }
    for (uint32_t k = 0; k < kSides; ++k) {
      const uint32_t a = centre + 1 + k, b = centre + 1 + (k + 1) % kSides;
      if (sign > 0)
        g.idx.insert(g.idx.end(), {centre, a, b});
      else
        g.idx.insert(g.idx.end(), {centre, b, a});
    }
  }
}

// Files the exporter writes, kept in memory under the names it opens them with.
class MemoryStream : public Assimp::IOStream {
 public:
  explicit MemoryStream(std::string* out) : out_(out) {}
  size_t Read(void*, size_t, size_t) override { return 0; }
  size_t Write(const void* data, size_t size, size_t count) override {
    const size_t n = size * count;
    if (out_->size() < pos_ + n) out_->resize(pos_ + n);
    std::memcpy(out_->data() + pos_, data, n);
    pos_ += n;
    return count;
  }
  aiReturn Seek(size_t offset, aiOrigin origin) override {
    pos_ = origin == aiOrigin_SET   ? offset
           : origin == aiOrigin_CUR ? pos_ + offset
                                    : out_->size() + offset;
    return aiReturn_SUCCESS;
  }
  size_t Tell() const override { return pos_; }
  size_t FileSize() const override { return out_->size(); }
  void Flush() override {}

 private:
  std::string* out_;
  size_t pos_ = 0;
};

class MemoryFiles : public Assimp::IOSystem {
 public:
  bool Exists(const char* name) const override { return files_.count(name) > 0; }
  char getOsSeparator() const override { return '/'; }
  Assimp::IOStream* Open(const char* name, const char* mode) override {
    if (mode[0] != 'w') return nullptr;  // the exporters only write
    files_[name].clear();
    return new MemoryStream(&files_[name]);
  }
  void Close(Assimp::IOStream* stream) override { delete stream; }
  const std::map<std::string, std::string>& files() const { return files_; }

 private:
  std::map<std::string, std::string> files_;
};

// An assimp scene of one mesh and one material per group, all on the root node.
std::unique_ptr<aiScene> SceneOf(const MeshSet& set) {
  auto scene = std::make_unique<aiScene>();
  const unsigned n = unsigned(set.groups.size());
  scene->mRootNode = new aiNode("root");
  scene->mRootNode->mNumMeshes = n;
  scene->mRootNode->mMeshes = new unsigned[n];
  scene->mNumMeshes = scene->mNumMaterials = n;
  scene->mMeshes = new aiMesh*[n];
  scene->mMaterials = new aiMaterial*[n];
  for (unsigned i = 0; i < n; ++i) {
    const MeshGroup& g = set.groups[i];
    aiMaterial* mat = scene->mMaterials[i] = new aiMaterial;
    const aiString name(g.material);
    mat->AddProperty(&name, AI_MATKEY_NAME);
    const auto& c = Colors().at(g.material);
    const aiColor4D diffuse{float(c[0]), float(c[1]), float(c[2]), float(c[3])};
    mat->AddProperty(&diffuse, 1, AI_MATKEY_COLOR_DIFFUSE);
    aiMesh* mesh = scene->mMeshes[i] = new aiMesh;
    scene->mRootNode->mMeshes[i] = i;
    mesh->mName = g.material;
    mesh->mMaterialIndex = i;
    mesh->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
    mesh->mNumVertices = unsigned(g.P.size());
    mesh->mVertices = new aiVector3D[g.P.size()];
    mesh->mNormals = new aiVector3D[g.P.size()];
    for (size_t v = 0; v < g.P.size(); ++v) {
      mesh->mVertices[v] = aiVector3D(float(g.P[v].x()), float(g.P[v].y()), float(g.P[v].z()));
      mesh->mNormals[v] = aiVector3D(float(g.N[v].x()), float(g.N[v].y()), float(g.N[v].z()));
    }
    mesh->mNumFaces = unsigned(g.idx.size() / 3);
    mesh->mFaces = new aiFace[mesh->mNumFaces];
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      mesh->mFaces[f].mNumIndices = 3;
      mesh->mFaces[f].mIndices = new unsigned[3]{g.idx[3 * f], g.idx[3 * f + 1], g.idx[3 * f + 2]};
    }
  }
  return scene;
}

// One <geometry>: positions and normals indexed alike (both inputs at offset 0).
void ColladaGeometry(std::ostringstream& o, const MeshGroup& g) {
  constexpr const char* kXyz =
      "<param name=\"X\" type=\"float\"/><param name=\"Y\" type=\"float\"/>"
      "<param name=\"Z\" type=\"float\"/>";
  const std::string id = g.material + "-mesh";
  o << "    <geometry id=\"" << id << "\" name=\"" << g.material << "\"><mesh>\n";
  for (const auto& [kind, values] : {std::pair{"positions", &g.P}, std::pair{"normals", &g.N}}) {
    std::string text;
    for (const Vector3d& v : *values) {
      if (!text.empty()) text += ' ';
      text += Fv(ToV3(v));
    }
    o << "      <source id=\"" << id << "-" << kind << "\"><float_array id=\"" << id << "-" << kind
      << "-array\" count=\"" << 3 * values->size() << "\">" << text
      << "</float_array>\n        <technique_common><accessor source=\"#" << id << "-" << kind
      << "-array\" count=\"" << values->size() << "\" stride=\"3\">" << kXyz
      << "</accessor></technique_common></source>\n";
  }
  o << "      <vertices id=\"" << id << "-vertices\"><input semantic=\"POSITION\" source=\"#" << id
    << "-positions\"/></vertices>\n";
  o << "      <triangles count=\"" << g.idx.size() / 3 << "\" material=\"" << g.material
    << "\"><input semantic=\"VERTEX\" source=\"#" << id
    << "-vertices\" offset=\"0\"/><input semantic=\"NORMAL\" source=\"#" << id
    << "-normals\" offset=\"0\"/>\n        <p>";
  for (size_t i = 0; i < g.idx.size(); ++i) o << (i ? " " : "") << g.idx[i];
  o << "</p></triangles>\n    </mesh></geometry>\n";
}

}  // namespace

void MeshSet::Add(const Shape& s, const Eigen::Affine3d& X) {
  MeshGroup& g = GroupOf(*this, s.material);
  const Eigen::Affine3d X_S = X * ShapeFrame(s);
  if (s.box) {
    AddBox(g, X_S, Vec(s.size) / 2);
  } else {
    AddCylinder(g, X_S, s.size[0] / 2, s.size[2] / 2);
  }
}

Eigen::AlignedBox3d MeshSet::Bounds() const {
  Eigen::AlignedBox3d b;
  for (const MeshGroup& g : groups)
    for (const Vector3d& p : g.P) b.extend(p);
  return b;
}

MeshSet LinkMeshes(const MLink& link, const Eigen::Affine3d& X) {
  MeshSet set;
  for (const Shape& s : link.shapes) set.Add(s, X);
  return set;
}

std::vector<WorldFile> ExportMeshes(const MeshSet& set, const std::string& format,
                                    const std::string& name) {
  ARTICOVER_CHECK(!set.empty());
  const std::unique_ptr<aiScene> scene = SceneOf(set);
  Assimp::Exporter exporter;
  auto* io = new MemoryFiles;  // owned by the exporter
  exporter.SetIOHandler(io);
  if (exporter.Export(scene.get(), format, name) != aiReturn_SUCCESS) {
    throw std::runtime_error("assimp cannot write " + name + " as " + format + ": " +
                             exporter.GetErrorString());
  }
  std::vector<WorldFile> out;
  for (const auto& [file, bytes] : io->files()) out.push_back({file, bytes});
  return out;
}

std::string ColladaZUp(const MeshSet& set) {
  std::ostringstream o;
  o << "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n"
       "<COLLADA xmlns=\"http://www.collada.org/2005/11/COLLADASchema\" version=\"1.4.1\">\n"
       "  <asset><unit name=\"meter\" meter=\"1\"/><up_axis>Z_UP</up_axis></asset>\n"
       "  <library_effects>\n";
  for (const MeshGroup& g : set.groups) {
    const auto& c = Colors().at(g.material);
    o << "    <effect id=\"" << g.material << "-fx\"><profile_COMMON><technique sid=\"common\">"
      << "<lambert><diffuse><color>" << Fv(std::vector<double>(c.begin(), c.end()))
      << "</color></diffuse></lambert></technique></profile_COMMON></effect>\n";
  }
  o << "  </library_effects>\n  <library_materials>\n";
  for (const MeshGroup& g : set.groups) {
    o << "    <material id=\"" << g.material << "\" name=\"" << g.material
      << "\"><instance_effect url=\"#" << g.material << "-fx\"/></material>\n";
  }
  o << "  </library_materials>\n  <library_geometries>\n";
  for (const MeshGroup& g : set.groups) ColladaGeometry(o, g);
  o << "  </library_geometries>\n  <library_visual_scenes><visual_scene id=\"Scene\">\n";
  for (const MeshGroup& g : set.groups) {
    o << "    <node id=\"" << g.material << "-node\" name=\"" << g.material
      << "\"><instance_geometry url=\"#" << g.material
      << "-mesh\"><bind_material><technique_common><instance_material symbol=\"" << g.material
      << "\" target=\"#" << g.material
      << "\"/></technique_common></bind_material></instance_geometry></node>\n";
  }
  o << "  </visual_scene></library_visual_scenes>\n"
       "  <scene><instance_visual_scene url=\"#Scene\"/></scene>\n</COLLADA>\n";
  return o.str();
}

}  // namespace articover::gen
