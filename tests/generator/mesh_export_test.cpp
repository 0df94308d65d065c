// The world builder's mesh files: assimp's exporters and the hand-written Z-up Collada write the
// same bytes every time, and each file read back through the loader's assimp import
// (sim/src/mesh_import.cpp) gives the shapes where they were: glTF and GLB turned from the
// specification's Y-up to Z-up (or kept, inside a Y-up object), OBJ, STL and Z_UP Collada as
// written, with the material colours.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "../sim/test_util.h"
#include "generator/frames.h"
#include "generator/mesh_export.h"
#include "mesh_import.h"

namespace articover {
namespace {

namespace fs = std::filesystem;
using gen::MeshSet;

// Writes the files into the folder and returns the first one's path.
fs::path WriteAll(const test::TempDir& dir, const std::vector<WorldFile>& files) {
  for (const WorldFile& f : files) dir.Write(f.name, f.bytes);
  return dir.path() / files.front().name;
}

// A 0.6 x 0.4 x 1.0 box standing on z = 0 (Z-up) and a leg cylinder beside it.
MeshSet Shapes(const Eigen::Affine3d& X = Eigen::Affine3d::Identity()) {
  gen::Shape box;
  box.name = "body";
  box.center = {0.0, 0.2, 0.5};
  box.size = {0.6, 0.4, 1.0};
  box.material = "carcass";
  gen::Shape leg;
  leg.name = "leg";
  leg.box = false;
  leg.center = {1.0, 0.0, 0.3};
  leg.size = {0.05, 0.05, 0.6};
  leg.material = "steel";
  MeshSet set;
  set.Add(box, X);
  set.Add(leg, X);
  return set;
}

const Eigen::AlignedBox3d kBounds(Eigen::Vector3d(-0.3, -0.025, 0.0),
                                  Eigen::Vector3d(1.025, 0.4, 1.0));

// Imports the file as the loader does: Y-up formats turned to Z-up unless `keep_axes`.
AlignedBox3 Imported(const fs::path& file, bool keep_axes, std::vector<Vec3f>* colours = nullptr) {
  detail::LoadContext ctx;
  ctx.keep_mesh_axes = keep_axes;
  AlignedBox3 box;
  for (const TriangleMesh& m :
       detail::ImportMeshFile(file, Eigen::Affine3d::Identity(), ctx, "test", "mesh")) {
    box.extend(m.bounds());
    if (colours) colours->push_back(m.material.diffuse);
  }
  return box;
}

void ExpectBounds(const AlignedBox3& got, const Eigen::AlignedBox3d& want, const char* what) {
  EXPECT_LT((got.min() - want.min()).norm(), 1e-6)
      << what << ": min " << got.min().transpose() << ", want " << want.min().transpose();
  EXPECT_LT((got.max() - want.max()).norm(), 1e-6)
      << what << ": max " << got.max().transpose() << ", want " << want.max().transpose();
}

// One mesh per material, each with its colour of Colors() (in whatever order assimp reads them).
void ExpectColours(const std::vector<Vec3f>& colours) {
  ASSERT_EQ(colours.size(), 2u);
  const Vec3f carcass(0.80f, 0.70f, 0.55f), steel(0.70f, 0.72f, 0.75f);
  const bool first = colours[0].isApprox(carcass, 1e-6f);
  EXPECT_TRUE(colours[first ? 0 : 1].isApprox(carcass, 1e-6f)) << colours[0].transpose();
  EXPECT_TRUE(colours[first ? 1 : 0].isApprox(steel, 1e-6f)) << colours[1].transpose();
}

TEST(MeshExportTest, CylinderBoundsAreItsBox) {
  const Eigen::AlignedBox3d b = Shapes().Bounds();
  EXPECT_LT((b.min() - kBounds.min()).norm(), 1e-15) << b.min().transpose();
  EXPECT_LT((b.max() - kBounds.max()).norm(), 1e-15) << b.max().transpose();
}

TEST(MeshExportTest, EveryFormatWritesTheSameBytesTwice) {
  for (const char* format : {"glb2", "gltf2", "obj", "stlb"}) {
    SCOPED_TRACE(format);
    const std::vector<WorldFile> a = gen::ExportMeshes(Shapes(), format, "d/shapes.x");
    const std::vector<WorldFile> b = gen::ExportMeshes(Shapes(), format, "d/shapes.x");
    ASSERT_EQ(a.size(), b.size());
    for (size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].name, b[i].name);
      EXPECT_TRUE(a[i].bytes == b[i].bytes) << a[i].name;
    }
  }
  EXPECT_EQ(gen::ColladaZUp(Shapes()), gen::ColladaZUp(Shapes()));
  // assimp's Collada exporter would stamp the time; ours says Z_UP and nothing else.
  const std::string dae = gen::ColladaZUp(Shapes());
  EXPECT_EQ(dae.find("<created>"), std::string::npos);
  EXPECT_NE(dae.find("<up_axis>Z_UP</up_axis>"), std::string::npos);
}

TEST(MeshExportTest, GltfAndGlbInTheSpecificationsFrameLoadUpright) {
  test::TempDir dir;
  Eigen::Affine3d to_y_up = Eigen::Affine3d::Identity();
  to_y_up.linear() = gen::YUpFrame().transpose();
  const std::vector<WorldFile> gltf = gen::ExportMeshes(Shapes(to_y_up), "gltf2", "a/shapes.gltf");
  ASSERT_EQ(gltf.size(), 2u);  // the .bin beside the .gltf, named after it
  EXPECT_EQ(gltf[0].name, "a/shapes.bin");
  EXPECT_NE(gltf[1].bytes.find("\"uri\": \"shapes.bin\""), std::string::npos);
  const fs::path gltf_file = WriteAll(dir, {gltf[1], gltf[0]});
  std::vector<Vec3f> colours;
  ExpectBounds(Imported(gltf_file, false, &colours), kBounds, "gltf");
  ExpectColours(colours);

  const fs::path glb = WriteAll(dir, gen::ExportMeshes(Shapes(to_y_up), "glb2", "b/shapes.glb"));
  ExpectBounds(Imported(glb, false), kBounds, "glb");
  // Inside a Y-up object the loader keeps the file's axes: +y is still up.
  const Eigen::AlignedBox3d y_up(Eigen::Vector3d(-0.3, 0.0, -0.4),
                                 Eigen::Vector3d(1.025, 1.0, 0.025));
  ExpectBounds(Imported(glb, true), y_up, "glb, axes kept");
}

TEST(MeshExportTest, ObjStlAndZUpColladaLoadAsWritten) {
  test::TempDir dir;
  const std::vector<WorldFile> obj = gen::ExportMeshes(Shapes(), "obj", "c/shapes.obj");
  ASSERT_EQ(obj.size(), 2u);
  EXPECT_EQ(obj[0].name, "c/shapes.mtl");
  EXPECT_NE(obj[1].bytes.find("mtllib shapes.mtl"), std::string::npos);
  std::vector<Vec3f> colours;
  ExpectBounds(Imported(WriteAll(dir, {obj[1], obj[0]}), false, &colours), kBounds, "obj");
  ExpectColours(colours);
  ExpectBounds(Imported(WriteAll(dir, gen::ExportMeshes(Shapes(), "stlb", "d/shapes.STL")), false),
               kBounds, "binary STL, upper-case extension");
  const fs::path dae = WriteAll(dir, {{"e/shapes.dae", gen::ColladaZUp(Shapes())}});
  colours.clear();
  ExpectBounds(Imported(dae, false, &colours), kBounds, "Z_UP Collada");
  ExpectColours(colours);
}

}  // namespace
}  // namespace articover
