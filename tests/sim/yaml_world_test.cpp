// World YAML: every section read as documented, defaults as documented, strict errors.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "articover/sim/loader.h"
#include "test_util.h"

namespace articover {
namespace {

using test::ExpectInputError;
using test::TempDir;

const std::string kSmall = std::string(ARTICOVER_SOURCE_DIR) + "/tests/data/worlds_small/";
constexpr double kDeg = std::numbers::pi / 180.0;

TEST(YamlWorldTest, FullWorldFileIsReadAsDocumented) {
  const World w = LoadWorld(kSmall + "cupboard.yaml");
  EXPECT_EQ(w.name, "small_cupboard");
  ASSERT_EQ(w.rois.size(), 4u);
  // shelf_top: a flat box is one quad (+z) of 0.4 x 0.6 m -> 40 x 60 texels.
  EXPECT_EQ(w.rois[0].name, "shelf_top");
  EXPECT_EQ(w.rois[0].texel_count, 40 * 60);
  EXPECT_EQ(w.rois[0].mesh.triangle_count(), 2u);
  EXPECT_GT(w.rois[0].mesh.normals[0].z(), 0.99f);
  // drawer_inside: faces +z (0.3 x 0.5) and -x (0.5 x 0.1).
  EXPECT_EQ(w.rois[1].texel_count, 30 * 50 + 50 * 10);
  EXPECT_EQ(w.rois[1].link, w.FindLink("drawer"));
  EXPECT_EQ(w.rois[2].texel_count, 60 * 100);
  // shelf_visual: the URDF visual box 0.4 x 0.6 x 0.02, all faces.
  EXPECT_NEAR(w.rois[3].area_m2, 2 * (0.4 * 0.6 + 0.4 * 0.02 + 0.6 * 0.02), 1e-6);
  EXPECT_NEAR(double(w.rois[3].texel_count), w.rois[3].area_m2 * 1e4,
              0.03 * w.rois[3].area_m2 * 1e4);

  ASSERT_EQ(w.objects.size(), 2u);
  const ArticulatedObject& door = w.objects[0];
  EXPECT_EQ(door.joint, w.FindJoint("door_hinge"));
  EXPECT_DOUBLE_EQ(door.q_closed, 0.0);
  EXPECT_DOUBLE_EQ(door.q_open, -1.5707963);
  EXPECT_EQ(door.kind, "door");
  const ArticulatedObject& drawer = w.objects[1];
  EXPECT_DOUBLE_EQ(drawer.q_closed, 0.0);  // default: lower limit
  EXPECT_DOUBLE_EQ(drawer.q_open, 0.3);    // default: upper limit
  ASSERT_TRUE(drawer.handle_in_child.has_value());
  EXPECT_TRUE(drawer.handle_in_child->isApprox(Vec3(0.18, 0, 0)));

  ASSERT_EQ(w.reachable.size(), 2u);
  EXPECT_DOUBLE_EQ(w.reachable[0].z_min, 1.2);
  EXPECT_DOUBLE_EQ(w.reachable[0].z_max, 1.6);
  EXPECT_EQ(w.reachable[1].kind, ReachableSurface::Kind::kSphere);
  EXPECT_DOUBLE_EQ(w.reachable[1].radius, 0.8);

  EXPECT_DOUBLE_EQ(w.robot.footprint_radius_m, 0.25);
  EXPECT_NEAR(w.robot.camera.fov_h_rad, 90 * kDeg, 1e-12);
  EXPECT_EQ(w.robot.camera.width, 800);
  EXPECT_EQ(w.robot.camera.height, 400);
  EXPECT_NEAR(w.robot.camera.fov_v_rad(), 2 * std::atan(0.5), 1e-12);
  EXPECT_NEAR(w.robot.tilt_max_rad, 60 * kDeg, 1e-12);
  EXPECT_NEAR(w.robot.initial_pose.yaw, std::numbers::pi, 1e-12);
  ASSERT_EQ(w.panorama_anchors.size(), 1u);
  EXPECT_EQ(w.panorama_anchors[0].link, w.FindLink("door"));
  EXPECT_DOUBLE_EQ(w.costs.gain_per_texel, 2e-4);
  EXPECT_DOUBLE_EQ(w.costs.travel_cost_per_m, 0.2);
  EXPECT_DOUBLE_EQ(w.grid.inscribed_radius_m, 0.25);  // default: footprint radius
  EXPECT_DOUBLE_EQ(w.grid.inflation_radius_m, 0.6);

  // The door swings about +z at (0.21, -0.3): at p = 1 (q = -90 deg) its far edge is at x+0.6.
  WorldState s = WorldState::Initial(w);
  s.articulation[0] = 1.0;
  const Iso3 X_WD = LinkPoses(w, s)[w.FindLink("door")];
  EXPECT_LT((X_WD * Vec3(0, 0.6, 0) - Vec3(0.21 + 0.6, -0.3, 0)).norm(), 1e-6);
}

TEST(YamlWorldTest, TexelDensityOptionOverridesTheFile) {
  LoadOptions opt;
  opt.texels_per_m = 50;
  const World w = LoadWorld(kSmall + "cupboard.yaml", opt);
  EXPECT_EQ(w.rois[0].texel_count, 20 * 30);
  EXPECT_DOUBLE_EQ(w.rois[0].texels_per_m, 50.0);
}

std::string Minimal(const std::string& extra) {
  return "urdf: " + kSmall +
         "cupboard.urdf\n"
         "roi:\n  surfaces:\n    - {name: a, link: body, box: {size_m: [0.1, 0.1, 0]}}\n"
         "reachable:\n  - {min_m: [-1, -1], max_m: [1, 1], height_m: 1.4}\n" +
         extra;
}

TEST(YamlWorldTest, DefaultsAreTheDocumentedOnes) {
  TempDir dir;
  const World w = LoadWorld(dir.Write("min.yaml", Minimal("")));
  EXPECT_EQ(w.name, "min");         // file stem
  EXPECT_EQ(w.objects.size(), 2u);  // no articulations key: one per movable joint
  EXPECT_NEAR(w.robot.camera.fov_h_rad, 58 * kDeg, 1e-3);
  EXPECT_EQ(w.robot.camera.width, 640);
  EXPECT_DOUBLE_EQ(w.robot.camera.far_m, 4.0);
  EXPECT_DOUBLE_EQ(w.costs.gain_per_texel, 1e-4);
  EXPECT_DOUBLE_EQ(w.costs.travel_cost_per_m, 0.1);
  EXPECT_DOUBLE_EQ(w.grid.resolution_m, 0.05);
  EXPECT_DOUBLE_EQ(w.grid.inflation_radius_m, 0.55);
  EXPECT_DOUBLE_EQ(w.rois[0].texels_per_m, 100.0);
  EXPECT_EQ(w.rois[0].link, w.FindLink("body"));
  const World rootless = LoadWorld(dir.Write(
      "rootless.yaml",
      "urdf: " + kSmall +
          "cupboard.urdf\n"
          "roi:\n  surfaces:\n    - {name: a, quad_m: [[0,0,0],[1,0,0],[1,1,0],[0,1,0]]}\n"
          "reachable:\n  - {min_m: [-1, -1], max_m: [1, 1]}\n"));
  EXPECT_EQ(rootless.rois[0].link, 0);  // no link: the root
  const World none = LoadWorld(dir.Write("none.yaml", Minimal("articulations: []\n")));
  EXPECT_TRUE(none.objects.empty());
}

TEST(YamlWorldTest, RoiFromMeshFile) {
  TempDir dir;
  dir.Write("quad.obj", "v 0 0 0\nv 0.2 0 0\nv 0.2 0.1 0\nv 0 0.1 0\nf 1 2 3 4\n");
  const World w = LoadWorld(
      dir.Write("m.yaml", "urdf: " + kSmall +
                              "cupboard.urdf\n"
                              "roi:\n  surfaces:\n    - {name: q, link: body, mesh: quad.obj}\n"
                              "reachable:\n  - {min_m: [-1, -1], max_m: [1, 1]}\n"));
  ASSERT_EQ(w.rois.size(), 1u);
  EXPECT_EQ(w.rois[0].texel_count, 20 * 10);  // the quad was triangulated and paired
}

TEST(YamlWorldTest, UnknownKeyNamesTheKeyPath) {
  TempDir dir;
  const auto p = dir.Write("typo.yaml", Minimal("robot:\n  camera:\n    fov_h_degs: 60\n"));
  ExpectInputError([&] { LoadWorld(p); },
                   {"typo.yaml", "robot.camera.fov_h_degs", "unknown key", "line 9"});
  const auto top = dir.Write("top.yaml", Minimal("robto: {}\n"));
  ExpectInputError([&] { LoadWorld(top); }, {"top.yaml", "robto", "unknown key"});
}

TEST(YamlWorldTest, DuplicateKeyIsAnError) {
  TempDir dir;
  const auto p = dir.Write("dup.yaml", Minimal("costs:\n  beta: 1\n  beta: 2\n"));
  ExpectInputError([&] { LoadWorld(p); }, {"dup.yaml", "costs.beta", "duplicate key"});
}

TEST(YamlWorldTest, WrongTypeIsAnError) {
  TempDir dir;
  const auto p = dir.Write("type.yaml", Minimal("robot:\n  camera:\n    fov_h_deg: wide\n"));
  ExpectInputError([&] { LoadWorld(p); },
                   {"type.yaml", "robot.camera.fov_h_deg", "expected a number", "'wide'"});
  const auto l = dir.Write("list.yaml", Minimal("robot:\n  height_band_m: [1, 2, 3]\n"));
  ExpectInputError([&] { LoadWorld(l); },
                   {"list.yaml", "robot.height_band_m", "list of 2 numbers"});
  const auto i = dir.Write("int.yaml", Minimal("robot:\n  camera: {width_px: 640.5}\n"));
  ExpectInputError([&] { LoadWorld(i); }, {"int.yaml", "robot.camera.width_px", "integer"});
}

TEST(YamlWorldTest, MalformedYamlIsAnError) {
  TempDir dir;
  const auto p = dir.Write("bad.yaml", "roi: [unclosed\nreachable: {\n");
  ExpectInputError([&] { LoadWorld(p); }, {"bad.yaml", "malformed YAML", "line"});
}

// A world that marks no ROI asks for the automatic ones (revealed, faces up); the loader only
// records the request (experiments/auto_world.h resolves it).
TEST(YamlWorldTest, WorldWithoutRoiRequestsRevealedRois) {
  TempDir dir;
  const auto p = dir.Write("noroi.yaml", "urdf: " + kSmall +
                                             "cupboard.urdf\n"
                                             "reachable:\n  - {min_m: [-1, -1], max_m: [1, 1]}\n");
  const World w = LoadWorld(p);
  EXPECT_TRUE(w.rois.empty());
  EXPECT_EQ(w.auto_request.rois, AutoRequest::Rois::kRevealed);
  EXPECT_FALSE(w.auto_request.all_faces);
  EXPECT_TRUE(w.auto_request.articulations);  // no articulations: key
  EXPECT_EQ(w.objects.size(), 2u);            // the candidates: every movable joint
  EXPECT_FALSE(w.auto_outcome.resolved);
  // A bare URDF without ROI requests the same.
  const World bare = LoadWorld(kSmall + "cupboard.urdf");
  EXPECT_TRUE(bare.rois.empty());
  EXPECT_EQ(bare.auto_request.rois, AutoRequest::Rois::kRevealed);
  EXPECT_TRUE(bare.auto_request.articulations);
  // Marked ROIs and listed articulations ask for nothing automatic.
  const World marked = LoadWorld(kSmall + "cupboard.yaml");
  EXPECT_EQ(marked.auto_request.rois, AutoRequest::Rois::kOff);
  EXPECT_FALSE(marked.auto_request.articulations);
}

TEST(YamlWorldTest, AutoRoiAndArticulationSyntax) {
  TempDir dir;
  const std::string head =
      "urdf: " + kSmall + "cupboard.urdf\nreachable:\n  - {min_m: [-1, -1], max_m: [1, 1]}\n";
  const World v = LoadWorld(dir.Write(
      "v.yaml",
      head + "roi: {auto: visible, faces: all, texels_per_m: 50}\narticulations: auto\n"));
  EXPECT_EQ(v.auto_request.rois, AutoRequest::Rois::kVisible);
  EXPECT_TRUE(v.auto_request.all_faces);
  EXPECT_DOUBLE_EQ(v.auto_request.texels_per_m, 50.0);
  EXPECT_TRUE(v.auto_request.articulations);
  EXPECT_EQ(v.objects.size(), 2u);
  // auto replaces the URDF's marked visuals; an explicit list of articulations wins.
  const World r = LoadWorld(dir.Write(
      "r.yaml",
      head + "roi: {auto: revealed}\narticulations:\n  - {name: d, joint: door_hinge}\n"));
  EXPECT_EQ(r.auto_request.rois, AutoRequest::Rois::kRevealed);
  EXPECT_FALSE(r.auto_request.articulations);
  ASSERT_EQ(r.objects.size(), 1u);
  const std::vector<std::pair<std::string, std::vector<std::string>>> bad = {
      {"roi: {auto: hidden}\n", {"roi.auto", "unknown automatic ROI kind 'hidden'"}},
      {"roi: {auto: revealed, faces: sideways}\n", {"roi.faces", "want up or all"}},
      {"roi: {faces: up}\n", {"roi.faces", "only allowed with auto"}},
      {"roi:\n  auto: revealed\n  surfaces:\n    - {name: a, quad_m: "
       "[[0,0,0],[1,0,0],[1,1,0],[0,1,0]]}\n",
       {"roi.auto", "surfaces or auto, not both"}},
      {"articulations: sometimes\n", {"articulations", "a list of articulations or auto"}},
  };
  for (const auto& [extra, parts] : bad) {
    SCOPED_TRACE(extra);
    const auto p = dir.Write("bad.yaml", head + extra);
    std::vector<std::string> all = parts;
    all.push_back("bad.yaml");
    ExpectInputError([&] { LoadWorld(p); }, all);
  }
}

TEST(YamlWorldTest, SemanticErrorsNameTheElement) {
  TempDir dir;
  struct Case {
    std::string extra, element, problem;
  };
  const std::vector<Case> cases = {
      {"articulations:\n  - {name: x, joint: nope}\n", "articulations[0].joint", "no joint named"},
      {"articulations:\n  - {name: x, joint: world_to_body}\n", "articulations[0].joint", "fixed"},
      {"articulations:\n  - {name: x, joint: drawer_slide, open: 2}\n", "articulations[0].open",
       "outside the joint limits"},
      {"articulations:\n  - {name: x, joint: drawer_slide, initial: 1.5}\n",
       "articulations[0].initial", "[0, 1]"},
      {"panorama_anchors:\n  - {name: a, link: nowhere}\n", "panorama_anchors[0].link",
       "no link named"},
      {"robot:\n  camera: {fov_h_deg: 200}\n", "robot.camera.fov_h_deg", "(0, 180)"},
      {"robot:\n  camera: {near_m: 1, far_m: 0.5}\n", "robot.camera.far_m", "greater than near_m"},
      {"grid: {resolution_m: 0}\n", "grid.resolution_m", "[0.005, 1]"},
      {"grid: {inflation_radius_m: 0.2}\n", "grid.inflation_radius_m", "inscribed_radius_m"},
      {"floor_links: [ghost]\n", "floor_links", "no link named"},
  };
  for (size_t i = 0; i < cases.size(); ++i) {
    const auto p = dir.Write("case" + std::to_string(i) + ".yaml", Minimal(cases[i].extra));
    ExpectInputError([&] { LoadWorld(p); },
                     {"case" + std::to_string(i) + ".yaml", cases[i].element, cases[i].problem});
  }
  const auto two = dir.Write(
      "two.yaml", "urdf: " + kSmall +
                      "cupboard.urdf\n"
                      "roi:\n  surfaces:\n    - {name: a, box: {size_m: [1, 1, 1]}, quad_m: []}\n"
                      "reachable:\n  - {min_m: [-1, -1], max_m: [1, 1]}\n");
  ExpectInputError([&] { LoadWorld(two); }, {"two.yaml", "roi.surfaces[0]", "exactly one of"});
}

TEST(YamlWorldTest, FloorLinksGetTheFloorRole) {
  TempDir dir;
  const World w = LoadWorld(dir.Write("floor.yaml", Minimal("floor_links: [drawer]\n")));
  int floors = 0;
  for (const Geometry& g : w.geometries) {
    if (g.role == GeometryRole::kFloor) {
      EXPECT_EQ(g.link, w.FindLink("drawer"));
      ++floors;
    }
  }
  EXPECT_EQ(floors, 1);
}

}  // namespace
}  // namespace articover
