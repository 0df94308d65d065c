// URDF reader: kinematics in closed form, primitives, mesh resolution, Collada up axis, errors.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "articover/sim/loader.h"
#include "test_util.h"

namespace articover {
namespace {

using test::ExpectInputError;
using test::TempDir;
using test::Urdf;

const char* kDoorUrdf = R"(
  <link name="base"><visual><geometry><box size="0.1 0.1 0.1"/></geometry></visual></link>
  <link name="door"><visual><origin xyz="0.5 0 0"/><geometry><box size="1 0.02 2"/></geometry></visual></link>
  <link name="drawer"/>
  <joint name="hinge" type="revolute">
    <parent link="base"/><child link="door"/>
    <origin xyz="1 0 0"/><axis xyz="0 0 1"/>
    <limit lower="0" upper="1.5707963267948966"/>
  </joint>
  <joint name="slide" type="prismatic">
    <parent link="base"/><child link="drawer"/>
    <origin xyz="0 0 0.5" rpy="0 0 1.5707963267948966"/><axis xyz="0 1 0"/>
    <limit lower="0" upper="0.4" effort="10"/>
  </joint>)";

TEST(UrdfTest, RevoluteJointPosesInClosedForm) {
  TempDir dir;
  const World w = LoadWorld(dir.Write("door.urdf", Urdf(kDoorUrdf)));
  ASSERT_EQ(w.links.size(), 3u);
  EXPECT_EQ(w.links[0].name, "base");
  ASSERT_EQ(w.objects.size(), 2u);  // bare URDF: one object per movable joint
  const int door = w.FindLink("door");
  const int obj = w.FindObject("hinge");
  ASSERT_GE(door, 0);
  ASSERT_GE(obj, 0);
  EXPECT_DOUBLE_EQ(w.objects[obj].q_closed, 0.0);
  EXPECT_DOUBLE_EQ(w.objects[obj].q_open, std::numbers::pi / 2);
  for (double p : {0.0, 0.5, 1.0}) {
    WorldState s = WorldState::Initial(w);
    s.articulation[obj] = p;
    const Iso3 X_WD = LinkPoses(w, s)[door];
    const double theta = p * std::numbers::pi / 2;
    EXPECT_NEAR((X_WD.translation() - Vec3(1, 0, 0)).norm(), 0.0, 1e-12) << p;
    const Vec3 tip = X_WD * Vec3(1, 0, 0);  // the door's free edge
    EXPECT_NEAR((tip - Vec3(1 + std::cos(theta), std::sin(theta), 0)).norm(), 0.0, 1e-12) << p;
  }
}

TEST(UrdfTest, PrismaticJointPosesInClosedForm) {
  TempDir dir;
  const World w = LoadWorld(dir.Write("door.urdf", Urdf(kDoorUrdf)));
  const int drawer = w.FindLink("drawer");
  const int obj = w.FindObject("slide");
  ASSERT_GE(obj, 0);
  EXPECT_DOUBLE_EQ(w.joints[w.FindJoint("slide")].effort, 10.0);
  EXPECT_DOUBLE_EQ(w.joints[w.FindJoint("slide")].velocity, 0.0);  // not given: accepted
  for (double p : {0.0, 0.5, 1.0}) {
    WorldState s = WorldState::Initial(w);
    s.articulation[obj] = p;
    const Iso3 X_WD = LinkPoses(w, s)[drawer];
    // Axis +y in a joint frame yawed by 90 degrees is world -x.
    EXPECT_NEAR((X_WD.translation() - Vec3(-0.4 * p, 0, 0.5)).norm(), 0.0, 1e-12) << p;
  }
}

TEST(UrdfTest, PrimitiveMeshCountsBoundsAndOrigins) {
  TempDir dir;
  const World w = LoadWorld(dir.Write("prims.urdf", Urdf(R"(
    <link name="base">
      <visual name="b"><origin xyz="1 0 0"/><geometry><box size="1 2 3"/></geometry></visual>
      <visual name="c"><geometry><cylinder radius="0.5" length="2"/></geometry></visual>
      <visual name="s"><origin xyz="0 0 5"/><geometry><sphere radius="0.25"/></geometry></visual>
      <collision><geometry><box size="1 2 3"/></geometry></collision>
    </link>)")));
  ASSERT_EQ(w.meshes.size(), 4u);
  ASSERT_EQ(w.geometries.size(), 4u);
  const TriangleMesh& box = w.meshes[0];
  EXPECT_EQ(box.triangle_count(), 12u);
  EXPECT_NEAR(box.area_m2(), 22.0, 1e-5);
  EXPECT_TRUE(box.bounds().min().isApprox(Vec3(0.5, -1, -1.5), 1e-6));
  EXPECT_TRUE(box.bounds().max().isApprox(Vec3(1.5, 1, 1.5), 1e-6));
  const TriangleMesh& cyl = w.meshes[1];
  EXPECT_EQ(cyl.triangle_count(), 96u);  // 24 side quads + 2 x 24 cap triangles
  EXPECT_NEAR(cyl.bounds().max().z(), 1.0, 1e-6);
  EXPECT_NEAR(cyl.bounds().max().x(), 0.5, 1e-6);
  // Polygon area approaches the true area: 24-gon caps 2 * 24/2 * r^2 sin(2pi/24).
  const double cap = 12 * 0.25 * std::sin(2 * std::numbers::pi / 24);
  const double side = 24 * 2 * 0.5 * std::sin(std::numbers::pi / 24) * 2.0;
  EXPECT_NEAR(cyl.area_m2(), 2 * cap + side, 1e-4);
  const TriangleMesh& sph = w.meshes[2];
  EXPECT_NEAR(sph.bounds().center().z(), 5.0, 1e-6);
  EXPECT_NEAR(sph.bounds().sizes().x(), 0.5, 1e-6);
  EXPECT_TRUE(w.geometries[0].visual);
  EXPECT_FALSE(w.geometries[0].collision);
  EXPECT_TRUE(w.geometries[3].collision);
  EXPECT_FALSE(w.geometries[3].visual);
  // Outward normals: every box vertex normal points away from the box centre.
  for (size_t i = 0; i < box.positions.size(); ++i) {
    EXPECT_GT((box.positions[i] - Vec3f(1, 0, 0)).dot(box.normals[i]), 0.0f);
  }
  // Bare defaults: the reachable plane is the x-y bounds grown by 1.5 m at 1.4 m.
  ASSERT_EQ(w.reachable.size(), 1u);
  const AlignedBox3 b = w.Bounds();
  EXPECT_NEAR(w.reachable[0].region.min().x(), b.min().x() - 1.5, 1e-9);
  EXPECT_NEAR(w.reachable[0].region.max().y(), b.max().y() + 1.5, 1e-9);
  EXPECT_DOUBLE_EQ(w.reachable[0].z_min, 1.4);
  EXPECT_TRUE(w.rois.empty());
}

TEST(UrdfTest, MaterialsInlineAndNamed) {
  TempDir dir;
  const World w = LoadWorld(dir.Write("mat.urdf", Urdf(R"(
    <material name="blue"><color rgba="0 0 1 1"/></material>
    <link name="base">
      <visual><geometry><box size="1 1 1"/></geometry><material name="blue"/></visual>
      <visual><geometry><box size="1 1 1"/></geometry>
        <material name="red"><color rgba="1 0 0 1"/></material></visual>
    </link>)")));
  ASSERT_EQ(w.meshes.size(), 2u);
  EXPECT_EQ(w.meshes[0].material.name, "blue");
  EXPECT_TRUE(w.meshes[0].material.diffuse.isApprox(Vec3f(0, 0, 1)));
  EXPECT_TRUE(w.meshes[1].material.diffuse.isApprox(Vec3f(1, 0, 0)));
}

TEST(UrdfTest, RoiMarkedVisualsBecomeRois) {
  TempDir dir;
  const World w = LoadWorld(dir.Write("roi.urdf", Urdf(R"(
    <link name="base">
      <visual name="roi_shelf"><geometry><box size="0.6 0.3 0.02"/></geometry></visual>
      <visual><geometry><box size="0.2 0.2 0.2"/></geometry><material name="ROI_paint"><color rgba="1 0 0 1"/></material></visual>
      <visual name="body"><geometry><box size="1 1 1"/></geometry></visual>
    </link>)")));
  ASSERT_EQ(w.rois.size(), 2u);
  const RoiSurface& r = w.rois[0];
  const double area = 2 * (0.6 * 0.3 + 0.6 * 0.02 + 0.3 * 0.02);
  EXPECT_NEAR(r.area_m2, area, 1e-6);
  EXPECT_NEAR(double(r.texel_count), area * 100 * 100, 0.02 * area * 1e4);
  EXPECT_EQ(w.rois[1].name, "base/ROI_paint");
  EXPECT_EQ(w.meshes.size(), 3u);  // ROI visuals stay scene geometry too
}

TEST(UrdfTest, InertialIsRead) {
  TempDir dir;
  const World w = LoadWorld(dir.Write("inertial.urdf", Urdf(R"(
    <link name="base"><inertial><origin xyz="0 0 0.1"/><mass value="2"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.2" iyz="0" izz="0.3"/></inertial></link>)")));
  ASSERT_TRUE(w.links[0].mass_kg.has_value());
  EXPECT_DOUBLE_EQ(*w.links[0].mass_kg, 2.0);
  EXPECT_TRUE(w.links[0].com_in_link_m->isApprox(Vec3(0, 0, 0.1)));
  EXPECT_TRUE(w.links[0].inertia_diag_kgm2->isApprox(Vec3(0.1, 0.2, 0.3)));
}

// ---- mesh files ----------------------------------------------------------------------------

const char* kTriObj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 2 4\n";

std::string MeshLink(const std::string& filename, const std::string& extra = "") {
  return "<link name=\"base\"><visual><geometry><mesh filename=\"" + filename + "\"" + extra +
         "/></geometry></visual></link>";
}

TEST(UrdfTest, MeshRelativeAndPackagePaths) {
  TempDir dir;
  dir.Write("ws/src/pkg/meshes/tri.obj", kTriObj);
  const auto rel = dir.Write("ws/src/pkg/urdf/rel.urdf", Urdf(MeshLink("../meshes/tri.obj")));
  const auto pkg =
      dir.Write("ws/src/pkg/urdf/pkg.urdf", Urdf(MeshLink("package://pkg/meshes/tri.obj")));
  const auto scaled = dir.Write("ws/src/pkg/urdf/scaled.urdf",
                                Urdf(MeshLink("package://pkg/meshes/tri.obj", " scale=\"2 3 4\"")));
  for (const auto& p : {rel, pkg}) {
    const World w = LoadWorld(p);
    ASSERT_EQ(w.meshes.size(), 1u) << p;
    EXPECT_EQ(w.meshes[0].triangle_count(), 2u);
    EXPECT_TRUE(w.meshes[0].bounds().max().isApprox(Vec3(1, 1, 1), 1e-6));
  }
  const World s = LoadWorld(scaled);
  EXPECT_TRUE(s.meshes[0].bounds().max().isApprox(Vec3(2, 3, 4), 1e-6));

  // A package outside the URDF's folder and parents needs a package path.
  dir.Write("elsewhere/other/tri.obj", kTriObj);
  const auto other =
      dir.Write("ws/src/pkg/urdf/other.urdf", Urdf(MeshLink("package://other/tri.obj")));
  ExpectInputError([&] { LoadWorld(other); },
                   {"other.urdf", "link[base].visual[0].geometry.mesh", "not found"});
  LoadOptions opt;
  opt.package_paths = {dir.path() / "elsewhere"};
  EXPECT_EQ(LoadWorld(other, opt).meshes.size(), 1u);
  // file:// inside the allowed roots.
  const auto file_uri =
      dir.Write("ws/src/pkg/urdf/file.urdf",
                Urdf(MeshLink("file://" + (dir.path() / "ws/src/pkg/meshes/tri.obj").string())));
  EXPECT_EQ(LoadWorld(file_uri).meshes.size(), 1u);
}

TEST(UrdfTest, MissingMeshIsAnError) {
  TempDir dir;
  const auto p = dir.Write("robot.urdf", Urdf(MeshLink("meshes/nothing.stl")));
  ExpectInputError([&] { LoadWorld(p); },
                   {"robot.urdf", "link[base].visual[0].geometry.mesh.filename", "file not found",
                    "nothing.stl"});
}

TEST(UrdfTest, MeshPathEscapingTheRootsIsAnError) {
  TempDir dir;
  dir.Write("secret.obj", kTriObj);
  const auto p = dir.Write("a/b/c/d/robot.urdf", Urdf(MeshLink("../../../../secret.obj")));
  ExpectInputError([&] { LoadWorld(p); },
                   {"robot.urdf", "geometry.mesh", "outside the allowed folders"});
  const auto abs =
      dir.Write("a/b/c/d/abs.urdf", Urdf(MeshLink((dir.path() / "secret.obj").string())));
  ExpectInputError([&] { LoadWorld(abs); }, {"abs.urdf", "outside the allowed folders"});
  // Up to two parents of the URDF folder are allowed (pkg/urdf/../meshes).
  dir.Write("a/b/m.obj", kTriObj);
  const auto ok = dir.Write("a/b/c/d/ok.urdf", Urdf(MeshLink("../../m.obj")));
  EXPECT_EQ(LoadWorld(ok).meshes.size(), 1u);
}

TEST(UrdfTest, DegenerateTrianglesAreDroppedAndCounted) {
  TempDir dir;
  dir.Write("deg.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 2 0 0\nf 1 2 3\nf 1 2 4\n");
  const World w = LoadWorld(dir.Write("deg.urdf", Urdf(MeshLink("deg.obj"))));
  ASSERT_EQ(w.meshes.size(), 1u);
  EXPECT_EQ(w.meshes[0].triangle_count(), 1u);
  EXPECT_EQ(w.load_report.degenerate_triangles_dropped, 1);
}

TEST(UrdfTest, NanVertexIsAnError) {
  TempDir dir;
  dir.Write("nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n");
  const auto p = dir.Write("nan.urdf", Urdf(MeshLink("nan.obj")));
  ExpectInputError([&] { LoadWorld(p); }, {"nan.urdf", "geometry.mesh"});
}

// ---- Collada up axis -------------------------------------------------------------------------

std::vector<Vec3> SortedVertices(const World& w) {
  std::vector<Vec3> v;
  for (const TriangleMesh& m : w.meshes) {
    for (const Vec3f& p : m.positions) v.push_back(p.cast<double>());
  }
  std::sort(v.begin(), v.end(), [](const Vec3& a, const Vec3& b) {
    return std::tie(a.x(), a.y(), a.z()) < std::tie(b.x(), b.y(), b.z());
  });
  return v;
}

TEST(UrdfTest, ColladaUpAxisIsHonoured) {
  TempDir dir;
  // The same physical triangle, 1 m tall, written Z-up and Y-up: (x, y, z)_Z = (x, -z, y)_Y.
  dir.Write(
      "z.dae",
      test::Collada("Z_UP", test::ColladaGeometry("t", {0, 0, 0, 1, 0, 0, 0, -0.5, 1}, {0, 1, 2}),
                    "<node id=\"t\" name=\"t\"><instance_geometry url=\"#t\"/></node>"));
  dir.Write(
      "y.dae",
      test::Collada("Y_UP", test::ColladaGeometry("t", {0, 0, 0, 1, 0, 0, 0, 1, 0.5}, {0, 1, 2}),
                    "<node id=\"t\" name=\"t\"><instance_geometry url=\"#t\"/></node>"));
  const World wz = LoadWorld(dir.Write("z.urdf", Urdf(MeshLink("z.dae"))));
  const World wy = LoadWorld(dir.Write("y.urdf", Urdf(MeshLink("y.dae"))));
  const std::vector<Vec3> vz = SortedVertices(wz), vy = SortedVertices(wy);
  ASSERT_EQ(vz.size(), 3u);
  ASSERT_EQ(vy.size(), 3u);
  for (size_t i = 0; i < 3; ++i) EXPECT_LT((vz[i] - vy[i]).norm(), 1e-6) << i;
  EXPECT_NEAR(wz.Bounds().max().z(), 1.0, 1e-6);  // Z-up file unchanged
  EXPECT_NEAR(wz.Bounds().min().y(), -0.5, 1e-6);
}

TEST(UrdfTest, ColladaUnitIsApplied) {
  TempDir dir;
  std::string dae =
      test::Collada("Z_UP", test::ColladaGeometry("t", {0, 0, 0, 100, 0, 0, 0, 0, 100}, {0, 1, 2}),
                    "<node id=\"t\" name=\"t\"><instance_geometry url=\"#t\"/></node>");
  dae.replace(dae.find("meter=\"1\""), 9, "meter=\"0.01\"");
  dir.Write("cm.dae", dae);
  const World w = LoadWorld(dir.Write("cm.urdf", Urdf(MeshLink("cm.dae"))));
  EXPECT_NEAR(w.Bounds().max().x(), 1.0, 1e-6);
  EXPECT_NEAR(w.Bounds().max().z(), 1.0, 1e-6);
}

// ---- errors --------------------------------------------------------------------------------

TEST(UrdfTest, LowerAboveUpperIsAnError) {
  TempDir dir;
  const auto p = dir.Write("limits.urdf", Urdf(R"(<link name="a"/><link name="b"/>
    <joint name="j" type="revolute"><parent link="a"/><child link="b"/>
    <limit lower="1" upper="0"/></joint>)"));
  ExpectInputError([&] { LoadWorld(p); },
                   {"limits.urdf", "joint[j].limit", "greater than upper", "line"});
}

TEST(UrdfTest, UnknownAndUnsupportedJointTypesAreErrors) {
  TempDir dir;
  const auto bad = dir.Write("type.urdf", Urdf(R"(<link name="a"/><link name="b"/>
    <joint name="j" type="hinge"><parent link="a"/><child link="b"/></joint>)"));
  ExpectInputError([&] { LoadWorld(bad); },
                   {"type.urdf", "joint[j].type", "unknown joint type 'hinge'"});
  const auto floating = dir.Write("floating.urdf", Urdf(R"(<link name="a"/><link name="b"/>
    <joint name="j" type="floating"><parent link="a"/><child link="b"/></joint>)"));
  ExpectInputError([&] { LoadWorld(floating); },
                   {"floating.urdf", "joint[j].type", "not supported"});
}

TEST(UrdfTest, TreeErrors) {
  TempDir dir;
  const auto missing = dir.Write("missing.urdf", Urdf(R"(<link name="a"/>
    <joint name="j" type="fixed"><parent link="a"/><child link="ghost"/></joint>)"));
  ExpectInputError([&] { LoadWorld(missing); },
                   {"missing.urdf", "joint[j].child", "'ghost' is not defined"});
  const auto two = dir.Write("two.urdf", Urdf(R"(<link name="a"/><link name="b"/><link name="c"/>
    <joint name="j1" type="fixed"><parent link="a"/><child link="c"/></joint>
    <joint name="j2" type="fixed"><parent link="b"/><child link="c"/></joint>)"));
  ExpectInputError([&] { LoadWorld(two); }, {"two.urdf", "joint[j2].child", "only one parent"});
  const auto cycle =
      dir.Write("cycle.urdf", Urdf(R"(<link name="root"/><link name="a"/><link name="b"/>
    <joint name="r" type="fixed"><parent link="root"/><child link="c"/></joint>
    <joint name="j1" type="fixed"><parent link="a"/><child link="b"/></joint>
    <joint name="j2" type="fixed"><parent link="b"/><child link="a"/></joint>)"));
  ExpectInputError([&] { LoadWorld(cycle); }, {"cycle.urdf"});
  const auto cycle2 =
      dir.Write("cycle2.urdf", Urdf(R"(<link name="root"/><link name="a"/><link name="b"/>
    <joint name="j0" type="fixed"><parent link="root"/><child link="a"/></joint>
    <joint name="j1" type="fixed"><parent link="a"/><child link="b"/></joint>
    <joint name="j2" type="fixed"><parent link="b"/><child link="root"/></joint>)"));
  ExpectInputError([&] { LoadWorld(cycle2); }, {"cycle2.urdf", "cycle"});
}

TEST(UrdfTest, NanInOriginIsAnError) {
  TempDir dir;
  const auto p = dir.Write("nan.urdf", Urdf(R"(<link name="a"/><link name="b"/>
    <joint name="j" type="fixed"><parent link="a"/><child link="b"/><origin xyz="0 nan 0"/></joint>)"));
  ExpectInputError([&] { LoadWorld(p); }, {"nan.urdf", "joint[j].origin.xyz", "NaN"});
}

TEST(UrdfTest, MalformedXmlAndXacroAreErrors) {
  TempDir dir;
  const auto p = dir.Write("broken.urdf", "<robot name=\"x\"><link name=\"a\"></robot>");
  ExpectInputError([&] { LoadWorld(p); }, {"broken.urdf", "malformed XML"});
  const auto x = dir.Write("x.urdf", Urdf("<xacro:macro name=\"m\"/><link name=\"a\"/>"));
  ExpectInputError([&] { LoadWorld(x); }, {"x.urdf", "xacro"});
}

}  // namespace
}  // namespace articover
