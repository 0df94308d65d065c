// Collada scenes in the original's conventions: node roles by name, animations as keyframed
// joints, red-texel ROIs, the camera's horizontal FOV, Z-up conversion.
#include <gtest/gtest.h>
#include <png.h>

#include <cmath>
#include <cstring>
#include <numbers>

#include "articover/sim/loader.h"
#include "test_util.h"

namespace articover {
namespace {

using test::Collada;
using test::ColladaGeometry;
using test::TempDir;

// 4x4 RGBA PNG whose top two rows (as stored) are red, the rest black.
void WriteTargetPng(const std::filesystem::path& p) {
  std::vector<uint8_t> px(4 * 4 * 4, 0);
  for (int y = 0; y < 4; ++y) {
    for (int x = 0; x < 4; ++x) {
      uint8_t* q = &px[(y * 4 + x) * 4];
      q[0] = y < 2 ? 255 : 0;
      q[3] = 255;
    }
  }
  png_image img;
  std::memset(&img, 0, sizeof(img));
  img.version = PNG_IMAGE_VERSION;
  img.width = 4;
  img.height = 4;
  img.format = PNG_FORMAT_RGBA;
  ASSERT_TRUE(png_image_write_to_file(&img, p.c_str(), 0, px.data(), 0, nullptr));
}

std::string Matrix(double yaw, const Vec3& t) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  char buf[256];
  std::snprintf(buf, sizeof(buf), "%.9f %.9f 0 %.9f %.9f %.9f 0 %.9f 0 0 1 %.9f 0 0 0 1", c, -s,
                t.x(), s, c, t.y(), t.z());
  return buf;
}

std::string Quad(const std::string& id, double x0, double y0, double x1, double y1, double z) {
  return ColladaGeometry(id, {x0, y0, z, x1, y0, z, x1, y1, z, x0, y1, z}, {0, 1, 2, 0, 2, 3});
}

std::string Node(const std::string& id, const std::string& geometry, const std::string& matrix = "",
                 const std::string& children = "", const std::string& extra = "") {
  std::string n = "<node id=\"" + id + "\" name=\"" + id + "\" type=\"NODE\">";
  if (!matrix.empty()) n += "<matrix sid=\"transform\">" + matrix + "</matrix>";
  if (!geometry.empty())
    n += "<instance_geometry url=\"#" + geometry + "\">" + extra + "</instance_geometry>";
  return n + children + "</node>\n";
}

std::string SceneDae() {
  std::string geoms = Quad("floor-mesh", -3, -3, 3, 3, 0) + Quad("proj-mesh", -1, -1, 1, 1, 0.001) +
                      Quad("plane-mesh", -2, -1, 3, 1, 1.4) +
                      Quad("door-mesh", 0, -0.01, 1, 0.01, 1) +
                      ColladaGeometry("target-mesh", {0, 0, 0, 1, 0, 0, 1, 0, 1, 0, 0, 1},
                                      {0, 1, 2, 0, 2, 3}, {0, 0, 1, 0, 1, 1, 0, 1}, "mat");
  const std::string libs =
      "<library_cameras><camera id=\"cam\" name=\"cam\"><optics><technique_common><perspective>"
      "<xfov sid=\"xfov\">58</xfov><aspect_ratio>1.777778</aspect_ratio><znear sid=\"znear\">0.1"
      "</znear><zfar sid=\"zfar\">100</zfar></perspective></technique_common></optics></camera>"
      "</library_cameras>\n"
      "<library_images><image id=\"tex\" name=\"tex\"><init_from>target.png</init_from></image>"
      "</library_images>\n"
      "<library_effects><effect id=\"mat-fx\"><profile_COMMON>"
      "<newparam sid=\"tex-surface\"><surface "
      "type=\"2D\"><init_from>tex</init_from></surface></newparam>"
      "<newparam sid=\"tex-sampler\"><sampler2D><source>tex-surface</source></sampler2D></newparam>"
      "<technique sid=\"common\"><lambert><diffuse><texture texture=\"tex-sampler\" "
      "texcoord=\"UVMap\"/>"
      "</diffuse></lambert></technique></profile_COMMON></effect></library_effects>\n"
      "<library_materials><material id=\"mat\" name=\"mat\"><instance_effect "
      "url=\"#mat-fx\"/></material>"
      "</library_materials>\n"
      "<library_animations><animation id=\"door-anim\">"
      "<source id=\"door-in\"><float_array id=\"door-in-a\" count=\"3\">0 1 2</float_array>"
      "<technique_common><accessor source=\"#door-in-a\" count=\"3\" stride=\"1\"><param "
      "name=\"TIME\" type=\"float\"/>"
      "</accessor></technique_common></source>"
      "<source id=\"door-out\"><float_array id=\"door-out-a\" count=\"48\">" +
      Matrix(0, Vec3(2, 0, 0)) + " " + Matrix(std::numbers::pi / 4, Vec3(2, 0, 0)) + " " +
      Matrix(std::numbers::pi / 2, Vec3(2, 0, 0)) +
      "</float_array><technique_common><accessor source=\"#door-out-a\" count=\"3\" stride=\"16\">"
      "<param name=\"TRANSFORM\" type=\"float4x4\"/></accessor></technique_common></source>"
      "<source id=\"door-interp\"><Name_array id=\"door-interp-a\" count=\"3\">LINEAR LINEAR "
      "LINEAR</Name_array>"
      "<technique_common><accessor source=\"#door-interp-a\" count=\"3\" stride=\"1\"><param "
      "name=\"INTERPOLATION\" type=\"name\"/>"
      "</accessor></technique_common></source>"
      "<sampler id=\"door-sampler\"><input semantic=\"INPUT\" source=\"#door-in\"/>"
      "<input semantic=\"OUTPUT\" source=\"#door-out\"/><input semantic=\"INTERPOLATION\" "
      "source=\"#door-interp\"/></sampler>"
      "<channel source=\"#door-sampler\" "
      "target=\"door/transform\"/></animation></library_animations>\n";
  const std::string bind =
      "<bind_material><technique_common><instance_material symbol=\"mat\" target=\"#mat\">"
      "<bind_vertex_input semantic=\"UVMap\" input_semantic=\"TEXCOORD\" input_set=\"0\"/>"
      "</instance_material></technique_common></bind_material>";
  const std::string nodes =
      Node("floor", "floor-mesh") + Node("FloorProjection", "proj-mesh") +
      Node("Plane", "plane-mesh") +
      Node("target", "target-mesh", Matrix(0, Vec3(0, 2, 0)), "", bind) +
      Node("door", "door-mesh", Matrix(0, Vec3(2, 0, 0)),
           "<node id=\"Camera_001\" name=\"Camera_001\" type=\"NODE\"><matrix sid=\"transform\">" +
               Matrix(0, Vec3(1, 0, 0.5)) + "</matrix></node>") +
      "<node id=\"Camera\" name=\"Camera\" type=\"NODE\"><matrix sid=\"transform\">" +
      Matrix(0, Vec3(0, -2, 1.4)) + "</matrix><instance_camera url=\"#cam\"/></node>\n" +
      "<node id=\"Camera_002\" name=\"Camera_002\" type=\"NODE\"><matrix sid=\"transform\">" +
      Matrix(0, Vec3(0, 0, 2)) + "</matrix></node>\n";
  return Collada("Z_UP", geoms, nodes, libs);
}

TEST(ColladaCompatTest, NodeRolesAnimationRoiAndCamera) {
  TempDir dir;
  WriteTargetPng(dir.path() / "target.png");
  const World w = LoadWorld(dir.Write("scene.dae", SceneDae()));
  EXPECT_EQ(w.name, "scene");

  // Plane -> reachable surface at its height, not geometry.
  ASSERT_EQ(w.reachable.size(), 1u);
  EXPECT_TRUE(w.reachable[0].region.min().isApprox(Vec2(-2, -1), 1e-6));
  EXPECT_TRUE(w.reachable[0].region.max().isApprox(Vec2(3, 1), 1e-6));
  EXPECT_NEAR(w.reachable[0].z_min, 1.4, 1e-6);

  // Roles.
  int floors = 0, visual_only = 0;
  for (const Geometry& g : w.geometries) {
    const std::string& name = w.meshes[g.mesh].name;
    EXPECT_NE(name, "Plane");
    if (g.role == GeometryRole::kFloor) {
      ++floors;
      EXPECT_EQ(name, "floor");
    }
    if (g.role == GeometryRole::kVisualOnly) {
      ++visual_only;
      EXPECT_EQ(name, "FloorProjection");
    }
  }
  EXPECT_EQ(floors, 1);
  EXPECT_EQ(visual_only, 1);

  // Camera: xfov is the horizontal FOV; the aspect sets the image height.
  EXPECT_NEAR(w.robot.camera.fov_h_rad, 58 * std::numbers::pi / 180, 1e-4);
  EXPECT_EQ(w.robot.camera.height, 360);

  // ROI: red texels of the texture; uv v = 0 is the image's bottom row.
  ASSERT_EQ(w.rois.size(), 1u);
  const RoiSurface& roi = w.rois[0];
  EXPECT_EQ(roi.name, "target");
  EXPECT_EQ(roi.texture_width, 4);
  EXPECT_EQ(roi.texture_height, 4);
  EXPECT_EQ(roi.texel_count, 8);
  for (int j = 0; j < 4; ++j) {
    for (int i = 0; i < 4; ++i)
      EXPECT_EQ(roi.texel_mask[j * 4 + i], j >= 2 ? 1 : 0) << i << "," << j;
  }
  EXPECT_NEAR(roi.area_m2, 1.0, 1e-6);
  EXPECT_NEAR(roi.mesh.bounds().min().y(), 2.0, 1e-6);  // node transform applied

  // Animation -> keyframed joint sampled at its keys, p over the time range.
  const int door = w.FindLink("door");
  ASSERT_GE(door, 0);
  const Joint& j = w.joints[w.links[door].parent_joint];
  EXPECT_EQ(j.type, JointType::kKeyframed);
  ASSERT_EQ(j.keyframes.size(), 3u);
  EXPECT_DOUBLE_EQ(j.keyframes[1].t, 0.5);
  ASSERT_EQ(w.objects.size(), 1u);
  EXPECT_DOUBLE_EQ(w.objects[0].q_open, 1.0);

  // Camera_001 rides on the door.
  ASSERT_EQ(w.panorama_anchors.size(), 2u);
  const PanoramaAnchor* a1 = nullptr;
  for (const auto& a : w.panorama_anchors) {
    if (a.name == "Camera_001") a1 = &a;
  }
  ASSERT_NE(a1, nullptr);
  EXPECT_EQ(a1->link, door);
  for (double p : {0.0, 0.5, 1.0, 0.25}) {
    WorldState s = WorldState::Initial(w);
    s.articulation[0] = p;
    const Vec3 pos = LinkPoses(w, s)[a1->link] * a1->position_in_link;
    const double yaw =
        p * std::numbers::pi / 2;  // keys at 0, 45, 90 degrees: slerp is exact in between
    EXPECT_LT((pos - Vec3(2 + std::cos(yaw), std::sin(yaw), 0.5)).norm(), 1e-5) << p;
  }
}

TEST(ColladaCompatTest, YUpSceneIsConvertedToZUp) {
  TempDir dir;
  // Plane at height 1.4 written Y-up: (x, y, z)_Z = (x, -z, y)_Y.
  const std::string geoms = ColladaGeometry(
      "plane-mesh", {-2, 1.4, 1, 3, 1.4, 1, 3, 1.4, -1, -2, 1.4, -1}, {0, 1, 2, 0, 2, 3});
  const World w = LoadWorld(dir.Write(
      "y.dae", Collada("Y_UP", geoms, Node("Plane", "plane-mesh") + Node("box", "plane-mesh"))));
  ASSERT_EQ(w.reachable.size(), 1u);
  EXPECT_NEAR(w.reachable[0].z_min, 1.4, 1e-6);
  EXPECT_TRUE(w.reachable[0].region.min().isApprox(Vec2(-2, -1), 1e-6));
  EXPECT_TRUE(w.reachable[0].region.max().isApprox(Vec2(3, 1), 1e-6));
}

TEST(ColladaCompatTest, TargetWithoutTextureGetsAnAutomaticAtlas) {
  TempDir dir;
  const World w = LoadWorld(
      dir.Write("t.dae", Collada("Z_UP", Quad("m", 0, 0, 0.5, 0.2, 1), Node("target_1", "m"))));
  ASSERT_EQ(w.rois.size(), 1u);
  EXPECT_EQ(w.rois[0].texel_count, 50 * 20);
  EXPECT_FALSE(w.load_report.warnings.empty());
}

TEST(ColladaCompatTest, MutatedScenesNeverCrash) {
  TempDir dir;
  WriteTargetPng(dir.path() / "target.png");
  const int ok = test::LoadMutants(dir, "m.dae", SceneDae(), 200, 7);
  EXPECT_GT(ok, 10);
}

}  // namespace
}  // namespace articover
