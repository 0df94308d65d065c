// Scene composition in the world YAML: objects placed under a name prefix (URDF Z-up and Y-up,
// mesh files), floor: auto, scale_to_height_m, overlaps, duplicate names, the room.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "articover/sim/loader.h"
#include "test_util.h"

namespace articover {
namespace {

using test::ExpectInputError;
using test::TempDir;
using test::Urdf;

// An OBJ box from corner lo to corner hi (12 outward triangles).
std::string BoxObj(const Vec3& lo, const Vec3& hi) {
  std::string s;
  for (int i = 0; i < 8; ++i) {
    const Vec3 p((i & 1) ? hi.x() : lo.x(), (i & 2) ? hi.y() : lo.y(), (i & 4) ? hi.z() : lo.z());
    s += "v " + std::to_string(p.x()) + " " + std::to_string(p.y()) + " " + std::to_string(p.z()) +
         "\n";
  }
  // Faces as quads (1-based corners); assimp triangulates them.
  s += "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n";
  return s;
}

// Z-up cabinet: a 0.6 x 0.4 x 1.0 body standing on z = 0, a door hinged at its front-left edge.
const char* kCabinetA = R"(
  <link name="body"><visual><origin xyz="0 0 0.5"/><geometry><box size="0.6 0.4 1.0"/></geometry></visual></link>
  <link name="door"><visual><origin xyz="0.3 0 0"/><geometry><box size="0.6 0.02 1.0"/></geometry></visual></link>
  <link name="shelf"/>
  <joint name="door_joint" type="revolute">
    <parent link="body"/><child link="door"/>
    <origin xyz="-0.3 -0.21 0.5"/><axis xyz="0 0 1"/>
    <limit lower="0" upper="1.5" effort="1" velocity="1"/>
  </joint>
  <joint name="shelf_joint" type="fixed">
    <parent link="body"/><child link="shelf"/><origin xyz="0 0 0.5"/>
  </joint>)";

// Y-up cabinet in Habitat's conventions: commas in attributes, a package:// mesh centred on the
// origin (half of it below y = 0), a drawer sliding out along the model's +z (its front).
const char* kCabinetB = R"(
  <link name="body"><visual><geometry>
    <mesh filename="package://cab_pkg/meshes/body.obj" scale="1, 1, 1"/></geometry></visual></link>
  <link name="drawer"><visual name="roi_inside"><geometry><box size="0.4,0.02,0.3"/></geometry></visual></link>
  <joint name="drawer_joint" type="prismatic">
    <parent link="body"/><child link="drawer"/>
    <origin xyz="0,0.1,0.05"/><axis xyz="0, 0, 1"/>
    <limit lower="0" upper="0.3" effort="1" velocity="1"/>
  </joint>)";

struct Scene {
  TempDir dir;
  Scene() {
    dir.Write("a/cabinet_a.urdf", Urdf(kCabinetA, "cabinet_a"));
    dir.Write("cab_pkg/urdf/cabinet_b.urdf", Urdf(kCabinetB, "cabinet_b"));
    // x 0.6, height (y) 0.8, depth (z) 0.4, centred on the origin.
    dir.Write("cab_pkg/meshes/body.obj", BoxObj(Vec3(-0.3, -0.4, -0.2), Vec3(0.3, 0.4, 0.2)));
    // 1 x 1 x 0.5, centred: scale_to_height_m 0.75 makes it 1.5 x 1.5 x 0.75.
    dir.Write("table.obj", BoxObj(Vec3(-0.5, -0.5, -0.25), Vec3(0.5, 0.5, 0.25)));
  }
  std::filesystem::path World(const std::string& objects, const std::string& extra = "") {
    return dir.Write("scene.yaml",
                     "objects:\n" + objects +
                         "roi:\n  surfaces:\n    - {name: shelf, link: a/shelf, box: {size_m: "
                         "[0.5, 0.3, 0.0]}}\n" +
                         extra);
  }
};

const char* kThree = R"(  - {name: a, urdf: a/cabinet_a.urdf, xyz_m: [-2.0, 0.0], yaw_deg: 90}
  - {name: b, urdf: cab_pkg/urdf/cabinet_b.urdf, xyz_m: [2.0, 0.0], up_axis: y}
  - {name: table, mesh: table.obj, xyz_m: [0.0, 3.0], scale_to_height_m: 0.75}
)";

Iso3 PoseOf(const World& w, const std::string& link, const WorldState& s) {
  const int l = w.FindLink(link);
  EXPECT_GE(l, 0) << link;
  return LinkPoses(w, s)[std::max(l, 0)];
}

TEST(ComposeTest, ThreeObjectsArePrefixedAndPlaced) {
  Scene scene;
  const World w = LoadWorld(scene.World(kThree));
  for (const char* l : {"a/body", "a/door", "a/shelf", "b/body", "b/drawer", "table"}) {
    EXPECT_GE(w.FindLink(l), 0) << l;
  }
  for (const char* j : {"a", "a/door_joint", "a/shelf_joint", "b", "b/drawer_joint", "table"}) {
    EXPECT_GE(w.FindJoint(j), 0) << j;
  }
  // One articulated object per movable joint of each placed object, named with the prefix.
  ASSERT_EQ(w.objects.size(), 2u);
  EXPECT_GE(w.FindObject("a/door_joint"), 0);
  EXPECT_GE(w.FindObject("b/drawer_joint"), 0);
  ASSERT_EQ(w.rois.size(), 1u);
  EXPECT_EQ(w.rois[0].link, w.FindLink("a/shelf"));

  const WorldState s = WorldState::Initial(w);
  // a: yaw 90 turns the hinge origin (-0.3, -0.21, 0.5) into (0.21, -0.3, 0.5).
  EXPECT_TRUE(PoseOf(w, "a/door", s).translation().isApprox(Vec3(-1.79, -0.3, 0.5), 1e-9));
  EXPECT_TRUE(PoseOf(w, "a/shelf", s).translation().isApprox(Vec3(-2.0, 0.0, 0.5), 1e-9));
  // b: Y-up, centred on its origin: floor: auto lifts the root by half its 0.8 m height.
  const Iso3 X_b = PoseOf(w, "b/body", s);
  EXPECT_TRUE(X_b.translation().isApprox(Vec3(2.0, 0.0, 0.4), 1e-6));
  EXPECT_TRUE((X_b.linear() * Vec3::UnitY()).isApprox(Vec3::UnitZ(), 1e-12));  // its up is up
  // Its drawer origin (0, 0.1, 0.05) in Y-up is 0.1 up and 0.05 towards -y in the world.
  EXPECT_TRUE(PoseOf(w, "b/drawer", s).translation().isApprox(Vec3(2.0, -0.05, 0.5), 1e-6));
  WorldState open = s;
  open.articulation[w.FindObject("b/drawer_joint")] = 1.0;
  const Vec3 travel =
      PoseOf(w, "b/drawer", open).translation() - PoseOf(w, "b/drawer", s).translation();
  EXPECT_TRUE(travel.isApprox(Vec3(0.0, -0.3, 0.0), 1e-9)) << travel.transpose();
  // table: 0.5 m high scaled to 0.75 m, standing on the floor.
  EXPECT_TRUE(PoseOf(w, "table", s).translation().isApprox(Vec3(0.0, 3.0, 0.375), 1e-9));

  const AlignedBox3 b = w.Bounds();
  EXPECT_NEAR(b.min().z(), 0.0, 1e-6);   // every object on the floor
  EXPECT_NEAR(b.max().y(), 3.75, 1e-6);  // the table is 1.5 m wide
  // No reachable key: the floor-plane bounds grown by 1.5 m.
  ASSERT_EQ(w.reachable.size(), 1u);
  EXPECT_NEAR(w.reachable[0].region.max().y(), 3.75 + 1.5, 1e-6);
  // The comma numbers were accepted with a warning.
  bool comma = false;
  for (const std::string& m : w.load_report.warnings) comma |= m.find("comma") != m.npos;
  EXPECT_TRUE(comma);
}

TEST(ComposeTest, MarkedRoisOfObjectsAreUsedWithoutSurfaces) {
  Scene scene;
  const auto path = scene.dir.Write(
      "marked.yaml", "objects:\n  - {name: b, urdf: cab_pkg/urdf/cabinet_b.urdf, up_axis: y}\n");
  const World w = LoadWorld(path);
  ASSERT_EQ(w.rois.size(), 1u);
  EXPECT_EQ(w.rois[0].name, "b/drawer/roi_inside");
  EXPECT_EQ(w.rois[0].link, w.FindLink("b/drawer"));
}

// A composition may mark no ROI, as a bare URDF may: it loads with a request for the revealed
// surfaces, which experiments::ResolveWorld turns into ROIs.
TEST(ComposeTest, CompositionWithoutRoisLoads) {
  Scene scene;
  const World w = LoadWorld(scene.dir.Write(
      "bare.yaml", "objects:\n  - {name: a, urdf: a/cabinet_a.urdf}\nroom: {size_m: [3, 3]}\n"));
  EXPECT_TRUE(w.rois.empty());
  EXPECT_EQ(w.auto_request.rois, AutoRequest::Rois::kRevealed);
  EXPECT_EQ(w.objects.size(), 1u);
}

TEST(ComposeTest, ScaleAppliesToJointOriginsAndPrismaticTravel) {
  Scene scene;
  const World w = LoadWorld(scene.World(
      "  - {name: a, urdf: a/cabinet_a.urdf, xyz_m: [0.0, 0.0, 0.1], floor: keep}\n"
      "  - {name: b, urdf: cab_pkg/urdf/cabinet_b.urdf, up_axis: y, scale: 2, xyz_m: [3, 0]}\n"));
  const Joint& drawer = w.joints[w.FindJoint("b/drawer_joint")];
  EXPECT_DOUBLE_EQ(drawer.upper, 0.6);
  const WorldState s = WorldState::Initial(w);
  EXPECT_TRUE(PoseOf(w, "b/body", s).translation().isApprox(Vec3(3.0, 0.0, 0.8), 1e-6));
  EXPECT_TRUE(PoseOf(w, "b/drawer", s).translation().isApprox(Vec3(3.0, -0.1, 1.0), 1e-6));
  // floor: keep puts the root at the given z.
  EXPECT_TRUE(PoseOf(w, "a/body", s).translation().isApprox(Vec3(0.0, 0.0, 0.1), 1e-9));
}

TEST(ComposeTest, OverlapIsAnErrorNamingBoth) {
  Scene scene;
  const auto path = scene.World(
      "  - {name: a, urdf: a/cabinet_a.urdf}\n"
      "  - {name: table, mesh: table.obj, xyz_m: [0.6, 0.0]}\n");
  ExpectInputError([&] { LoadWorld(path); },
                   {"scene.yaml", "objects[1]", "'table' overlaps object 'a'"});
  // Side by side (touching) is fine.
  EXPECT_NO_THROW(
      LoadWorld(scene.World("  - {name: a, urdf: a/cabinet_a.urdf}\n"
                            "  - {name: table, mesh: table.obj, xyz_m: [0.8, 0.0]}\n")));
}

TEST(ComposeTest, DuplicateAndClashingNamesAreErrors) {
  Scene scene;
  ExpectInputError(
      [&] {
        LoadWorld(
            scene.World("  - {name: a, urdf: a/cabinet_a.urdf}\n"
                        "  - {name: a, mesh: table.obj, xyz_m: [3, 0]}\n"));
      },
      {"objects[1].name", "duplicate object name 'a'", "objects[0]"});
  ExpectInputError([&] { LoadWorld(scene.World("  - {name: a/b, mesh: table.obj}\n")); },
                   {"objects[0].name", "must not contain '/'"});
  ExpectInputError(
      [&] { LoadWorld(scene.World("  - {name: a, urdf: a/cabinet_a.urdf, mesh: table.obj}\n")); },
      {"objects[0]", "exactly one of urdf, mesh"});
  ExpectInputError(
      [&] { LoadWorld(scene.World("  - {name: a, urdf: a/cabinet_a.urdf, up_axis: x}\n")); },
      {"objects[0].up_axis", "want z or y"});
  ExpectInputError(
      [&] { LoadWorld(scene.World("  - {name: a, urdf: a/cabinet_a.urdf, scale: 0}\n")); },
      {"objects[0].scale", "must be positive"});
  // ROIs name the prefixed links.
  const auto unprefixed =
      scene.dir.Write("u.yaml",
                      "objects:\n  - {name: a, urdf: a/cabinet_a.urdf}\nroi:\n  surfaces:\n"
                      "    - {name: s, link: shelf, box: {size_m: [0.5, 0.3, 0.0]}}\n");
  ExpectInputError([&] { LoadWorld(unprefixed); }, {"roi.surfaces[0].link", "no link named"});
}

TEST(ComposeTest, RoomAddsFloorAndWalls) {
  Scene scene;
  const World w =
      LoadWorld(scene.World(kThree, "room: {size_m: [6.0, 6.0], wall_height_m: 2.5}\n"));
  const int room = w.FindLink("room");
  ASSERT_GE(room, 0);
  int floors = 0, walls = 0;
  AlignedBox3 box;
  for (const Geometry& g : w.geometries) {
    if (g.link != room) continue;
    floors += g.role == GeometryRole::kFloor ? 1 : 0;
    walls += g.role == GeometryRole::kObstacle ? 1 : 0;
    box.extend(w.meshes[g.mesh].bounds());
  }
  EXPECT_EQ(floors, 1);
  EXPECT_EQ(walls, 4);
  // Centred on the objects' boxes (x -2.2 .. 2.3, y -0.3 .. 3.75), walls 0.1 m thick outside.
  EXPECT_NEAR(box.max().z(), 2.5, 1e-6);
  EXPECT_NEAR(box.sizes().x(), 6.2, 1e-5);
  EXPECT_NEAR(box.center().y(), 1.725, 1e-5);
  // The reachable plane is the room's interior.
  ASSERT_EQ(w.reachable.size(), 1u);
  EXPECT_NEAR(w.reachable[0].region.sizes().x(), 6.0, 1e-9);
  // An object outside the room is an error.
  ExpectInputError([&] { LoadWorld(scene.World(kThree, "room: {size_m: [3.0, 3.0]}\n")); },
                   {"objects[", "extends outside the room"});
}

TEST(ComposeTest, YUpObjectKeepsItsMeshAxes) {
  // A Y-up URDF with a Y-up Collada mesh 1 m tall along its y: both turn once, at the root.
  TempDir dir;
  dir.Write(
      "obj/tall.DAE",
      test::Collada("Y_UP", test::ColladaGeometry("t", {0, 0, 0, 0.2, 0, 0, 0, 1, 0.1}, {0, 1, 2}),
                    "<node id=\"t\" name=\"t\"><instance_geometry url=\"#t\"/></node>"));
  dir.Write("obj/tall.urdf", Urdf("<link name=\"base\"><visual name=\"roi_face\"><geometry>"
                                  "<mesh filename=\"tall.DAE\"/></geometry></visual></link>"));
  const World w = LoadWorld(dir.Write(
      "s.yaml", "objects:\n  - {name: t, urdf: obj/tall.urdf, up_axis: y, xyz_m: [1, 2]}\n"));
  const AlignedBox3 b = w.Bounds();
  EXPECT_NEAR(b.min().z(), 0.0, 1e-6);
  EXPECT_NEAR(b.max().z(), 1.0, 1e-6);
  EXPECT_NEAR(b.min().y(), 2.0 - 0.1, 1e-6);  // the mesh's +z is the world's -y
  EXPECT_NEAR(b.max().x(), 1.2, 1e-6);
  bool upper = false;
  for (const std::string& m : w.load_report.warnings) upper |= m.find("'.DAE'") != m.npos;
  EXPECT_TRUE(upper);
}

TEST(ComposeTest, MutatedCompositionsNeverCrash) {
  Scene scene;
  const std::string text = "objects:\n" + std::string(kThree) +
                           "room: {size_m: [6.0, 6.0], wall_height_m: 2.5}\n"
                           "roi:\n  surfaces:\n    - {name: s, link: a/shelf, box: {size_m: "
                           "[0.5, 0.3, 0.0]}}\n";
  test::LoadMutants(scene.dir, "mutant.yaml", text, 150, 7);
}

}  // namespace
}  // namespace articover
