// One small fixture per asset convention of the field, written by the world builder's
// convention writers into a temporary folder, composed by a world YAML with the keys that
// convention needs, and loaded: its geometry lands where the generator's model has it (on the
// floor, at its height after scaling, Y-up turned to Z-up, joint axes moving the parts outwards),
// its links and joints are prefixed and unique, and the leniencies the convention relies on are
// reported. compose_test.cpp and lenient_test.cpp test the loader's keys and leniencies on
// hand-written inline files; these test whole files in each convention.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>

#include "../sim/test_util.h"
#include "articover/sim/loader.h"
#include "generator/apartment.h"
#include "generator/conventions.h"
#include "generator/furniture.h"
#include "mesh_import.h"
#include "model_compare.h"

namespace articover {
namespace {

using test::ExpectLandsLikeTheModel;

void WriteAll(const test::TempDir& dir, const std::vector<WorldFile>& files) {
  for (const WorldFile& f : files) dir.Write(f.name, f.bytes);
}

// A 0.6 m wide, 0.45 m deep, 0.8 m high cabinet: a door below, two drawers of one height above.
gen::Model Cabinet() {
  gen::Model m("cabinet");
  gen::Cabinet(m, "body", {0.0, 0.0, 0.0}, 0.0, 0.6, 0.45, 0.72, 0.08,
               {gen::DoorSection("door", "left"), gen::DrawerSection("drawer_b", 0.16, 2.0, 0.35),
                gen::DrawerSection("drawer_a", 0.16, 2.0, 0.35)});
  return m;
}

// The model placed at (x, y, yaw) as the object NAME, and the YAML entry that places its file
// there (the writer's root offset turned by the yaw).
struct Placed {
  gen::Model scene{"fixture"};
  std::string entry;
};

Placed Place(const gen::Model& m, const gen::WrittenObject& w, const std::string& name, double x,
             double y, double yaw_deg, const std::string& extra = "") {
  Placed p;
  gen::PlaceObject(p.scene, m, name, x, y, yaw_deg);
  const double a = gen::Radians(yaw_deg), c = std::cos(a), s = std::sin(a);
  const gen::V3& r = w.root_in_object;
  p.entry = "  - name: " + name + "\n    " + w.keys[0].first + ": " + w.keys[0].second +
            "\n    xyz_m: [" + std::to_string(x + c * r[0] - s * r[1]) + ", " +
            std::to_string(y + s * r[0] + c * r[1]) + "]\n    yaw_deg: " + std::to_string(yaw_deg) +
            "\n";
  for (size_t i = 1; i < w.keys.size(); ++i) {
    p.entry += "    " + w.keys[i].first + ": " + w.keys[i].second + "\n";
  }
  p.entry += extra;
  return p;
}

std::string FileText(const gen::WrittenObject& w, const std::string& name) {
  for (const WorldFile& f : w.files)
    if (f.name == name) return f.bytes;
  ADD_FAILURE() << name << " not written";
  return "";
}

bool Warned(const World& w, const std::string& part) {
  for (const std::string& m : w.load_report.warnings)
    if (m.find(part) != std::string::npos) return true;
  return false;
}

void ExpectUniqueNames(const World& w) {
  std::set<std::string> links, joints;
  for (const Link& l : w.links) EXPECT_TRUE(links.insert(l.name).second) << l.name;
  for (const Joint& j : w.joints) EXPECT_TRUE(joints.insert(j.name).second) << j.name;
}

TEST(ConventionsTest, HabitatYUpUrdfWithGlbAndCommasLoadsUpright) {
  test::TempDir dir;
  const gen::Model m = Cabinet();
  const gen::WrittenObject w = gen::WriteHabitat(m, "cab");
  WriteAll(dir, w.files);
  const std::string urdf = FileText(w, "cab/cabinet.urdf");
  EXPECT_NE(urdf.find("scale=\"1, 1, 1\""), std::string::npos);
  // Both drawers have the same geometry in their link frames: one .glb serves both.
  EXPECT_NE(urdf.find("<link name=\"drawer_a\">"), std::string::npos);
  size_t shared = 0;
  for (size_t at = 0; (at = urdf.find("filename=\"drawer_b.glb\"", at)) != std::string::npos; ++at)
    ++shared;
  EXPECT_EQ(shared, 2u) << urdf;
  // The drawers slide along Habitat's +z (the front), in Y-up link coordinates the glb keeps.
  EXPECT_NE(urdf.find("<axis xyz=\"0, 0, 1\"/>"), std::string::npos);
  detail::LoadContext ctx;
  ctx.keep_mesh_axes = true;
  AlignedBox3 glb;
  for (const TriangleMesh& t : detail::ImportMeshFile(dir.path() / "cab/body.glb",
                                                      Eigen::Affine3d::Identity(), ctx, "t", "m"))
    glb.extend(t.bounds());
  EXPECT_NEAR(glb.sizes().y(), 0.8, 1e-6);  // its height is along y

  const Placed p = Place(m, w, "cab", 1.0, 2.0, 30.0);
  const World world = LoadWorld(dir.Write("w.yaml", "objects:\n" + p.entry));
  ExpectLandsLikeTheModel(p.scene, world, "cab", w);
  ExpectUniqueNames(world);
  EXPECT_NEAR(world.Bounds().min().z(), 0.0, 1e-6);
  EXPECT_NEAR(world.Bounds().max().z(), 0.8, 1e-6);
  EXPECT_TRUE(Warned(world, "comma-separated numbers"));
}

// Loaded bare, the Habitat file is judged Y-up (glTF visuals, a vertical hinge, drawers sliding
// across y) and lands as its `up_axis: y` composition at the origin does, open and closed.
TEST(ConventionsTest, BareHabitatUrdfIsReadYUpAsItsComposition) {
  test::TempDir dir;
  const gen::WrittenObject w = gen::WriteHabitat(Cabinet(), "cab");
  WriteAll(dir, w.files);
  const World bare = LoadWorld(dir.path() / "cab/cabinet.urdf");
  EXPECT_TRUE(Warned(bare, "read Y-up")) << testing::PrintToString(bare.load_report.warnings);
  EXPECT_NEAR(bare.Bounds().sizes().z(), 0.8, 1e-6);
  const World composed =
      LoadWorld(dir.Write("w.yaml",
                          "objects:\n  - name: cab\n    urdf: cab/cabinet.urdf\n    up_axis: y\n"
                          "    floor: keep\n"));
  ASSERT_EQ(bare.objects.size(), 3u);
  ASSERT_EQ(composed.objects.size(), bare.objects.size());
  int compared = 0;
  for (size_t k = 0; k <= bare.objects.size(); ++k) {
    WorldState a = WorldState::Initial(bare), b = WorldState::Initial(composed);
    if (k < bare.objects.size()) {
      ASSERT_EQ(composed.objects[k].name, "cab/" + bare.objects[k].name);
      a.articulation[k] = b.articulation[k] = 1.0;  // one object open at a time, then none
    }
    for (size_t l = 0; l < bare.links.size(); ++l) {
      const auto it =
          std::find_if(composed.links.begin(), composed.links.end(),
                       [&](const Link& c) { return c.name == "cab/" + bare.links[l].name; });
      ASSERT_NE(it, composed.links.end()) << bare.links[l].name;
      const int c = static_cast<int>(it - composed.links.begin());
      for (bool visual : {true, false}) {
        const AlignedBox3 want = test::LoadedBounds(composed, c, b, visual);
        if (want.isEmpty()) continue;  // the root "base" carries no geometry
        test::ExpectNear(test::LoadedBounds(bare, int(l), a, visual), want, 1e-6,
                         bare.links[l].name + " with object " + std::to_string(k) + " open");
        ++compared;
      }
    }
  }
  EXPECT_EQ(compared, 4 * 4 * 2);  // 4 links with geometry, 4 states, visuals and collisions
}

// glTF visuals alone do not make a file Y-up: with a vertical hinge and a drawer sliding along
// x it stays Z-up (the glb converted by its specification), and says why.
TEST(ConventionsTest, GlbVisualsWithZUpJointsStayZUp) {
  test::TempDir dir;
  WriteAll(dir, gen::WriteHabitat(Cabinet(), "cab").files);
  const std::string link =
      "<visual><geometry><mesh filename=\"cab/body.glb\"/></geometry></visual>";
  const World w = LoadWorld(dir.Write(
      "z.urdf",
      "<robot name=\"z\"><link name=\"base\">" + link + "</link><link name=\"door\">" + link +
          "</link><link name=\"drawer\">" + link +
          "</link><joint name=\"hinge\" type=\"revolute\"><parent link=\"base\"/>"
          "<child link=\"door\"/><axis xyz=\"0 0 1\"/><limit lower=\"0\" upper=\"1\"/>"
          "</joint><joint name=\"slide\" type=\"prismatic\"><parent link=\"base\"/>"
          "<child link=\"drawer\"/><axis xyz=\"1 0 0\"/><limit lower=\"0\" upper=\"0.3\"/>"
          "</joint></robot>"));
  EXPECT_TRUE(Warned(w, "read Z-up")) << testing::PrintToString(w.load_report.warnings);
  EXPECT_FALSE(Warned(w, "read Y-up"));
  EXPECT_NEAR(w.Bounds().sizes().z(), 0.8, 1e-6);  // the glb's y, turned up by the glTF rule
}

// The turn applies at the root: geometry and inertial on the root link turn with the frames.
TEST(ConventionsTest, BareYUpRootGeometryAndInertialTurnUpright) {
  test::TempDir dir;
  WriteAll(dir, gen::WriteHabitat(Cabinet(), "cab").files);
  const std::string body =
      "<visual><geometry><mesh filename=\"cab/body.glb\"/></geometry></visual>";
  const World w = LoadWorld(
      dir.Write("y.urdf",
                "<robot name=\"y\"><link name=\"base\"><inertial><origin xyz=\"0 0.4 0\"/>"
                "<mass value=\"2\"/><inertia ixx=\"1\" iyy=\"2\" izz=\"3\" ixy=\"0\" ixz=\"0\" "
                "iyz=\"0\"/></inertial>" +
                    body + "</link><link name=\"door\">" + body +
                    "</link><joint name=\"hinge\" type=\"revolute\"><parent link=\"base\"/>"
                    "<child link=\"door\"/><axis xyz=\"0 1 0\"/><limit lower=\"0\" upper=\"1\"/>"
                    "</joint></robot>"));
  EXPECT_TRUE(Warned(w, "read Y-up")) << testing::PrintToString(w.load_report.warnings);
  EXPECT_NEAR(w.Bounds().sizes().z(), 0.8, 1e-6);
  EXPECT_NEAR(w.Bounds().min().z(), 0.0, 1e-6);
  ASSERT_TRUE(w.links[0].com_in_link_m && w.links[0].inertia_diag_kgm2);
  EXPECT_TRUE(w.links[0].com_in_link_m->isApprox(Vec3(0, 0, 0.4), 1e-12));
  EXPECT_TRUE(w.links[0].inertia_diag_kgm2->isApprox(Vec3(1, 3, 2), 1e-12));
  // The hinge turns about the world's z.
  const Joint& j = w.joints[0];
  EXPECT_TRUE((j.X_PJ.linear() * j.axis).isApprox(Vec3::UnitZ(), 1e-12));
}

TEST(ConventionsTest, CentredObjRestsOnTheFloorWithFloorAuto) {
  test::TempDir dir;
  const gen::Model m = gen::Sofa();
  const gen::WrittenObject w = gen::WriteCentredObj(m, "sofa/sofa.obj");
  WriteAll(dir, w.files);
  const World bare = LoadWorld(dir.path() / "sofa/sofa.obj");
  EXPECT_NEAR(bare.Bounds().min().z(), -0.425, 1e-6);  // centred on z = 0: half below
  EXPECT_NEAR(bare.Bounds().max().z(), 0.425, 1e-6);
  EXPECT_NEAR(bare.Bounds().center().x(), 0.0, 1e-6);

  const Placed p = Place(m, w, "sofa", 2.0, 1.0, 180.0);
  EXPECT_NE(p.entry.find("floor: auto"), std::string::npos);
  const World world = LoadWorld(dir.Write("w.yaml", "objects:\n" + p.entry));
  ExpectLandsLikeTheModel(p.scene, world, "sofa", w);
  EXPECT_NEAR(world.Bounds().min().z(), 0.0, 1e-6);
  // floor: keep leaves it where the file has it, half below the floor.
  std::string keep = p.entry;
  keep.replace(keep.find("floor: auto"), 11, "floor: keep");
  EXPECT_NEAR(LoadWorld(dir.Write("k.yaml", "objects:\n" + keep)).Bounds().min().z(), -0.425, 1e-6);
}

TEST(ConventionsTest, RosPackageUrisResolveThroughPackagePaths) {
  test::TempDir dir;
  const gen::Model m = Cabinet();
  gen::WrittenObject w = gen::WriteRosPackage(m, "cab_description");
  // The package in a workspace, the expanded URDF elsewhere (as `xacro -o robots/...` leaves it):
  // only package_paths finds package://cab_description/.
  for (WorldFile& f : w.files) f.name = "ws/src/" + f.name;
  WriteAll(dir, w.files);
  const std::string urdf = FileText(w, "ws/src/cab_description/urdf/cabinet.urdf");
  EXPECT_NE(urdf.find("package://cab_description/meshes/visual/body.dae"), std::string::npos);
  EXPECT_NE(urdf.find("filename=\"libgazebo_ros_joint_state_publisher.so\""), std::string::npos);
  EXPECT_NE(urdf.find("<!-- <transmission"), std::string::npos);
  dir.Write("robots/cabinet.urdf", urdf);
  w.keys[0].second = "robots/cabinet.urdf";

  const Placed p = Place(m, w, "cab", 0.5, 0.5, -90.0);
  test::ExpectInputError([&] { LoadWorld(dir.Write("no_paths.yaml", "objects:\n" + p.entry)); },
                         {"package://cab_description/meshes/", "package paths"});
  const World world =
      LoadWorld(dir.Write("w.yaml", "package_paths: [ws/src]\nobjects:\n" + p.entry));
  ExpectLandsLikeTheModel(p.scene, world, "cab", w);  // the Z_UP .dae and the .stl alike
  ExpectUniqueNames(world);
  EXPECT_TRUE(world.load_report.warnings.empty()) << world.load_report.warnings.front();
}

TEST(ConventionsTest, PartNetMobilityIsNormalisedAndScaledBackTwice) {
  test::TempDir dir;
  const gen::Model m = Cabinet();
  const gen::WrittenObject w = gen::WritePartNet(m, "45001", "StorageFurniture");
  WriteAll(dir, w.files);
  const std::string urdf = FileText(w, "45001/mobility.urdf");
  for (const char* part : {"<link name=\"link_0\">", "<joint name=\"joint_2\" type=\"prismatic\">",
                           "rpy=\"1.570796326794897 0 -1.570796326794897\"", "lower=\"-0.0\"",
                           "textured_objs/original-1.obj"}) {
    EXPECT_NE(urdf.find(part), std::string::npos) << part;
  }
  EXPECT_EQ(urdf.find("effort"), std::string::npos);
  EXPECT_LT(urdf.find("<joint "), urdf.find("<link name=\"link_0\">"));  // joints first
  EXPECT_NE(FileText(w, "45001/semantics.txt").find("link_0 hinge rotation_door"),
            std::string::npos);
  // Normalised: the largest side of the bounds is one unit.
  const World bare = LoadWorld(dir.path() / "45001/mobility.urdf");
  EXPECT_NEAR(bare.Bounds().sizes().maxCoeff(), 1.0, 1e-5);

  // Two instances of one folder, told apart by their prefixes.
  const Placed a = Place(m, w, "a", 1.0, 1.0, 0.0), b = Place(m, w, "b", 3.0, 1.0, 90.0);
  const World world = LoadWorld(dir.Write("w.yaml", "objects:\n" + a.entry + b.entry));
  EXPECT_NE(a.entry.find("scale_to_height_m: 0.8"), std::string::npos);
  ExpectLandsLikeTheModel(a.scene, world, "a", w);
  ExpectLandsLikeTheModel(b.scene, world, "b", w);
  ExpectUniqueNames(world);
  EXPECT_GE(world.FindLink("a/link_0"), 0);
  EXPECT_GE(world.FindLink("b/link_0"), 0);
  // The drawers' travel is back in metres; the door's angle never scaled.
  const Joint& drawer = world.joints[size_t(world.FindJoint("a/joint_1"))];
  EXPECT_NEAR(drawer.upper, 0.35, 1e-5);
  EXPECT_DOUBLE_EQ(world.joints[size_t(world.FindJoint("a/joint_0"))].upper, 1.6);
  for (const char* warning : {"without effort or velocity", "before its link", "read as 0"}) {
    EXPECT_TRUE(Warned(world, warning)) << warning;
  }
}

TEST(ConventionsTest, SolidWorksExportRestsItsTopCentredRootOnTheFloor) {
  test::TempDir dir;
  const gen::Model m = gen::DiningTable();
  const gen::WrittenObject w = gen::WriteSolidWorks(m, "dining_table");
  WriteAll(dir, w.files);
  const std::string urdf = FileText(w, "dining_table/urdf/dining_table.urdf");
  for (const char* part :
       {"<link\n    name=\"base_link\">", "filename=\"package://dining_table/meshes/leg_1.STL\"",
        "<axis\n      xyz=\"0 0 0\" />", "<material\n        name=\"\">"}) {
    EXPECT_NE(urdf.find(part), std::string::npos) << part;
  }
  const Placed p = Place(m, w, "table", 2.0, 2.0, 90.0);
  const World world = LoadWorld(dir.Write("w.yaml", "objects:\n" + p.entry));
  ExpectLandsLikeTheModel(p.scene, world, "table", w);
  EXPECT_NEAR(world.Bounds().min().z(), 0.0, 1e-6);  // the root was 0.75 m up in the file
  EXPECT_NEAR(world.Bounds().max().z(), 0.75, 1e-6);
  EXPECT_TRUE(Warned(world, "upper-case mesh extension '.STL'"));
  EXPECT_TRUE(Warned(world, "zero axis on a fixed joint"));
}

TEST(ConventionsTest, GltfAndGlbMeshesFollowTheSpecificationsYUp) {
  test::TempDir dir;
  const gen::Model shelf = gen::Bookshelf(), chair = gen::ChairModel();
  const gen::WrittenObject gltf = gen::WriteGltfMesh(shelf, "shelf/shelf.gltf", false);
  const gen::WrittenObject glb = gen::WriteGltfMesh(chair, "chair/chair.glb", true);
  ASSERT_EQ(gltf.files.size(), 2u);  // .bin and .gltf
  ASSERT_EQ(glb.files.size(), 1u);
  WriteAll(dir, gltf.files);
  WriteAll(dir, glb.files);
  const Placed s = Place(shelf, gltf, "shelf", 1.0, 3.0, 0.0);
  const Placed c = Place(chair, glb, "chair", 1.0, 1.0, -90.0);
  const World world = LoadWorld(dir.Write("w.yaml", "objects:\n" + s.entry + c.entry));
  ExpectLandsLikeTheModel(s.scene, world, "shelf", gltf);
  ExpectLandsLikeTheModel(c.scene, world, "chair", glb);
  EXPECT_NEAR(world.Bounds().max().z(), 1.8, 1e-6);  // upright: the shelf's height is z
}

}  // namespace
}  // namespace articover
