// Static objects as one mesh file: an OBJ centred on its bounds (Isaac-style assets are centred on
// z = 0, half below the floor), or a glTF mesh in the specification's Y-up frame (+y up, front
// +z), which the loader turns to Z-up as the specification says.
#include "articover/core/error.h"
#include "convention_util.h"
#include "conventions.h"
#include "frames.h"

namespace articover::gen {
namespace {

void RequireStatic(const Model& m) {
  ARTICOVER_CHECK(m.objects.empty());
  for (const MJoint& j : m.joints) ARTICOVER_CHECK(j.type == "fixed");
}

}  // namespace

WrittenObject WriteCentredObj(const Model& m, const std::string& path) {
  RequireStatic(m);
  const Eigen::Vector3d c = ModelBounds(m).center();
  WrittenObject out;
  out.files = ExportMeshes(ModelMeshes(m, Eigen::Affine3d(Eigen::Translation3d(-c))), "obj", path);
  out.keys = {{"mesh", path}, {"floor", "auto"}};
  out.root_in_object = ToV3(c);
  return out;
}

WrittenObject WriteGltfMesh(const Model& m, const std::string& path, bool binary) {
  RequireStatic(m);
  Eigen::Affine3d X = Eigen::Affine3d::Identity();
  X.linear() = YUpFrame().transpose();
  WrittenObject out;
  out.files = ExportMeshes(ModelMeshes(m, X), binary ? "glb2" : "gltf2", path);
  out.keys = {{"mesh", path}};
  return out;
}

}  // namespace articover::gen
