// Simulation (Bullet in the loop) on tiny analytic worlds built in code.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "articover/core/error.h"
#include "articover/core/world.h"
#include "articover/sim/physics.h"

namespace articover {
namespace {

// An axis-aligned box mesh [lo, hi] with outward-wound triangles (8 vertices, 12 triangles).
TriangleMesh BoxMesh(const std::string& name, const Vec3& lo, const Vec3& hi) {
  TriangleMesh m;
  m.name = name;
  for (int i = 0; i < 8; ++i) {
    m.positions.emplace_back(static_cast<float>(i & 1 ? hi.x() : lo.x()),
                             static_cast<float>(i & 2 ? hi.y() : lo.y()),
                             static_cast<float>(i & 4 ? hi.z() : lo.z()));
  }
  const uint32_t f[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                             {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  for (const auto& t : f) m.indices.insert(m.indices.end(), {t[0], t[1], t[2]});
  return m;
}

void AddBox(World& w, int link, const std::string& name, const Vec3& lo, const Vec3& hi,
            GeometryRole role = GeometryRole::kObstacle) {
  w.meshes.push_back(BoxMesh(name, lo, hi));
  Geometry g;
  g.link = link;
  g.mesh = static_cast<int>(w.meshes.size()) - 1;
  g.role = role;
  w.geometries.push_back(g);
}

Link MakeLink(const std::string& name, int parent_joint) {
  Link l;
  l.name = name;
  l.parent_joint = parent_joint;
  return l;
}

World EmptyWorld() {
  World w;
  w.name = "test";
  w.links.push_back(MakeLink("world", -1));
  AddBox(w, 0, "floor", Vec3(-5, -5, -0.1), Vec3(5, 5, 0), GeometryRole::kFloor);
  w.robot.footprint_radius_m = 0.3;
  w.robot.initial_pose = Pose2{-3.0, -3.0, 0.0};  // clear of every test object
  return w;
}

constexpr double kDoorWidth = 0.8, kDoorThickness = 0.04, kDoorUpper = 1.6, kDoorOpen = 1.5;

// An articulated object on a new link, jointed to the world link at `at` about or along
// `axis`, limits [0, upper], open at q_open; returns its index. Its link is the last one.
int AddObject(World& w, const std::string& name, JointType type, const Vec3& at, const Vec3& axis,
              double upper, double q_open, const std::string& kind) {
  w.links.push_back(MakeLink(name, static_cast<int>(w.joints.size())));
  Joint j;
  j.name = name + "_joint";
  j.type = type;
  j.parent_link = 0;
  j.child_link = static_cast<int>(w.links.size()) - 1;
  j.X_PJ.translation() = at;
  j.axis = axis;
  j.lower = 0.0;
  j.upper = upper;
  w.joints.push_back(j);
  ArticulatedObject o;
  o.name = name;
  o.joint = static_cast<int>(w.joints.size()) - 1;
  o.q_closed = 0.0;
  o.q_open = q_open;
  o.kind = kind;
  w.objects.push_back(o);
  return static_cast<int>(w.objects.size()) - 1;
}

// A door hinged at the origin about +Z: panel x in [0, w], y in [0, t] in its own frame; it
// swings toward +y. q_open = 1.5 rad, limits [0, 1.6].
int AddDoor(World& w, const Vec3& hinge = Vec3::Zero()) {
  const int link = static_cast<int>(w.links.size());
  w.links.push_back(MakeLink("door", static_cast<int>(w.joints.size())));
  Joint j;
  j.name = "door_hinge";
  j.type = JointType::kRevolute;
  j.parent_link = 0;
  j.child_link = link;
  j.X_PJ.translation() = hinge;
  j.axis = Vec3::UnitZ();
  j.lower = 0.0;
  j.upper = kDoorUpper;
  w.joints.push_back(j);
  AddBox(w, link, "door_panel", Vec3(0, 0, 0.01), Vec3(kDoorWidth, kDoorThickness, 2.0));
  ArticulatedObject o;
  o.name = "door";
  o.joint = static_cast<int>(w.joints.size()) - 1;
  o.q_closed = 0.0;
  o.q_open = kDoorOpen;
  o.kind = "door";
  w.objects.push_back(o);
  return static_cast<int>(w.objects.size()) - 1;
}

// A drawer sliding along +x out of a carcass whose walls touch it (they must be excluded from
// collision with the drawer). Drawer (child frame) x in [-0.5, 0], closed at world x in [0.5, 1].
int AddDrawer(World& w) {
  const int link = static_cast<int>(w.links.size());
  w.links.push_back(MakeLink("drawer", static_cast<int>(w.joints.size())));
  Joint j;
  j.name = "drawer_slide";
  j.type = JointType::kPrismatic;
  j.parent_link = 0;
  j.child_link = link;
  j.X_PJ.translation() = Vec3(1.0, 0.0, 0.5);
  j.axis = Vec3::UnitX();
  j.lower = 0.0;
  j.upper = 0.45;
  w.joints.push_back(j);
  AddBox(w, link, "drawer_box", Vec3(-0.5, -0.25, 0.0), Vec3(0.0, 0.25, 0.2));
  AddBox(w, 0, "carcass_left", Vec3(0.5, 0.25, 0.5), Vec3(1.0, 0.27, 0.7));
  AddBox(w, 0, "carcass_right", Vec3(0.5, -0.27, 0.5), Vec3(1.0, -0.25, 0.7));
  AddBox(w, 0, "carcass_back", Vec3(0.48, -0.27, 0.5), Vec3(0.5, 0.27, 0.7));
  AddBox(w, 0, "carcass_bottom", Vec3(0.48, -0.27, 0.48), Vec3(1.0, 0.27, 0.5));
  ArticulatedObject o;
  o.name = "drawer";
  o.joint = static_cast<int>(w.joints.size()) - 1;
  o.q_closed = 0.0;
  o.q_open = 0.4;
  o.kind = "drawer";
  w.objects.push_back(o);
  return static_cast<int>(w.objects.size()) - 1;
}

TEST(PhysicsTest, BulletIsTheFloat32Build) {
  // Debian's pkg-config `bullet` is the float32 library; BT_USE_DOUBLE_PRECISION must not be
  // defined where articover_sim includes Bullet, or layouts disagree and memory is corrupted.
  EXPECT_EQ(Simulation::ScalarBytes(), 4);
  EXPECT_TRUE(Simulation::BulletLayoutSelfTest());
}

TEST(PhysicsTest, ParamsValidateNamesTheField) {
  SimulationParams p;
  EXPECT_NO_THROW(p.Validate());
  p.time_step_s = -1.0;
  try {
    p.Validate();
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("simulation.time_step_s"), std::string::npos) << e.what();
  }
  SimulationParams q;
  q.substeps = 0;
  EXPECT_THROW(q.Validate(), InputError);
  // Defaults the docs state.
  const SimulationParams d;
  EXPECT_DOUBLE_EQ(d.time_step_s, 1.0 / 240.0);
  EXPECT_DOUBLE_EQ(d.base_linear_speed_mps, 0.5);
  EXPECT_DOUBLE_EQ(d.base_angular_speed_radps, 1.0);
  EXPECT_DOUBLE_EQ(d.articulation_noise_p, 0.0);
  EXPECT_DOUBLE_EQ(ManipulationParams{}.reach_m, 0.6);
}

TEST(PhysicsTest, RevoluteDoorReachesTargetAndHoldsItsLimit) {
  World w = EmptyWorld();
  const int door = AddDoor(w);
  Simulation sim(w, WorldState::Initial(w));
  const auto t0 = std::chrono::steady_clock::now();
  const ExecutionResult r = sim.MoveArticulation(door, 1.0);
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("door 0 -> 1.5 rad: simulated %.3f s in %d steps, wall %.4f s\n", r.sim_time_s,
              r.steps, wall_s);
  EXPECT_TRUE(r.reached);
  EXPECT_FALSE(r.blocked);
  EXPECT_NEAR(r.achieved_q, kDoorOpen, SimulationParams{}.revolute_tolerance_rad + 1e-6);
  EXPECT_NEAR(r.achieved.articulation[door], 1.0, 0.01);
  // At most 1 rad/s (joint speed limit): it takes at least 1.5 s, and not absurdly long.
  EXPECT_GE(r.sim_time_s, kDoorOpen / 1.0);
  EXPECT_LT(r.sim_time_s, 5.0);

  // Command past the upper limit through the test hook: the limit constraint stops it.
  const ExecutionResult over = sim.MoveJointUnclamped(door, 2.5);
  EXPECT_TRUE(over.blocked);
  EXPECT_EQ(over.blocked_by, "joint limit");
  EXPECT_NEAR(over.achieved_q, kDoorUpper, 0.02);
  EXPECT_LE(over.achieved_q, kDoorUpper + 0.02);

  // And back to closed.
  const ExecutionResult back = sim.MoveArticulation(door, 0.0);
  EXPECT_TRUE(back.reached);
  EXPECT_NEAR(back.achieved_q, 0.0, 0.011);
}

TEST(PhysicsTest, PrismaticDrawerMovesToTargetInsideTouchingCarcass) {
  World w = EmptyWorld();
  const int drawer = AddDrawer(w);
  Simulation sim(w, WorldState::Initial(w));
  // The carcass walls touch the drawer: they are excluded from collision with it.
  EXPECT_EQ(sim.Notes().size(), 4u);
  const ExecutionResult half = sim.MoveArticulation(drawer, 0.5);
  EXPECT_TRUE(half.reached) << (half.events.empty() ? "" : half.events.back());
  EXPECT_NEAR(half.achieved_q, 0.2, SimulationParams{}.prismatic_tolerance_m + 1e-6);
  const ExecutionResult full = sim.MoveArticulation(drawer, 1.0);
  EXPECT_TRUE(full.reached) << (full.events.empty() ? "" : full.events.back());
  EXPECT_NEAR(full.achieved_q, 0.4, SimulationParams{}.prismatic_tolerance_m + 1e-6);
  EXPECT_NEAR(sim.State().articulation[drawer], 1.0, 0.01);
}

TEST(PhysicsTest, DoorBlockedByBoxStopsAtTheContactAngle) {
  World w = EmptyWorld();
  const int door = AddDoor(w);
  // Box whose corner nearest the swinging door is c = (0.5, 0.5): it extends to -x and +y, so
  // c has the smallest polar angle of all its points and the door's front face (offset t from
  // the hinge line) touches c first, at theta = atan2(cy, cx) - asin(t / |c|) = 41.76 deg.
  AddBox(w, 0, "obstacle_box", Vec3(0.2, 0.5, 0.0), Vec3(0.5, 0.8, 1.5));
  const double d = std::hypot(0.5, 0.5);
  const double theta_contact = std::atan2(0.5, 0.5) - std::asin(kDoorThickness / d);
  Simulation sim(w, WorldState::Initial(w));
  const ExecutionResult r = sim.MoveArticulation(door, 1.0);
  EXPECT_TRUE(r.blocked);
  EXPECT_FALSE(r.reached);
  EXPECT_EQ(r.blocked_by, "obstacle_box (link world)");
  // Tolerance 1.5 deg: the solver lets the 20 N*m motor press the corner in by a few mm
  // (0.7 m lever: 5 mm = 0.4 deg), contacts form within the 2 mm box margin, and the stall
  // detector stops within 0.3 s at < 2% of the speed limit. Larger errors mean wrong geometry.
  EXPECT_NEAR(r.achieved_q, theta_contact, 1.5 * std::numbers::pi / 180.0)
      << "contact expected at " << theta_contact * 180 / std::numbers::pi << " deg, got "
      << r.achieved_q * 180 / std::numbers::pi;
}

TEST(PhysicsTest, BaseFollowsLShapedPath) {
  World w = EmptyWorld();
  // An L-shaped corridor the path stays inside (walls 0.45 m or more from the centre line).
  AddBox(w, 0, "wall_south", Vec3(-1, -0.9, 0), Vec3(3, -0.8, 2.5));
  AddBox(w, 0, "wall_east", Vec3(2.8, -0.9, 0), Vec3(2.9, 2.5, 2.5));
  w.robot.initial_pose = Pose2{0.0, 0.0, 0.0};
  Simulation sim(w, WorldState::Initial(w));
  const std::vector<Vec2> path = {Vec2(0, 0), Vec2(2, 0), Vec2(2, 1.5)};
  const ExecutionResult r = sim.DriveAlong(path, std::numbers::pi / 2);
  EXPECT_TRUE(r.reached);
  EXPECT_FALSE(r.blocked) << r.blocked_by;
  ASSERT_EQ(r.waypoint_poses.size(), 2u);
  EXPECT_NEAR(r.waypoint_poses[0].x, 2.0, 0.05);
  EXPECT_NEAR(r.waypoint_poses[0].y, 0.0, 0.05);
  EXPECT_NEAR(r.waypoint_poses[1].x, 2.0, 0.05);
  EXPECT_NEAR(r.waypoint_poses[1].y, 1.5, 0.05);
  EXPECT_NEAR(r.achieved.base.yaw, std::numbers::pi / 2, 1e-6);
  EXPECT_NEAR(r.driven_length_m, 3.5, 1e-6);
  // Speed limits: 3.5 m at <= 0.5 m/s plus a quarter turn at <= 1 rad/s.
  EXPECT_GE(r.sim_time_s, 3.5 / 0.5 + (std::numbers::pi / 2) / 1.0);
  EXPECT_LT(r.sim_time_s, 3.5 / 0.5 + (std::numbers::pi / 2) / 1.0 + 4.0);
}

TEST(PhysicsTest, PathIntoWallStopsAtContact) {
  World w = EmptyWorld();
  AddBox(w, 0, "wall", Vec3(2.0, -2.0, 0.0), Vec3(2.2, 2.0, 2.5));
  w.robot.initial_pose = Pose2{0.0, 0.0, 0.0};
  Simulation sim(w, WorldState::Initial(w));
  const ExecutionResult r = sim.DriveAlong({Vec2(4, 0)}, 0.0);
  EXPECT_TRUE(r.blocked);
  EXPECT_FALSE(r.reached);
  EXPECT_EQ(r.blocked_by, "wall (link world)");
  const double expected_x = 2.0 - w.robot.footprint_radius_m - SimulationParams{}.contact_skin_m;
  EXPECT_NEAR(r.achieved.base.x, expected_x, 0.003);
  EXPECT_NEAR(r.achieved.base.y, 0.0, 1e-9);
  EXPECT_NEAR(r.driven_length_m, expected_x, 0.003);
  // Driving away from the wall afterwards is not blocked.
  const ExecutionResult back = sim.DriveAlong({Vec2(0, 0)}, 0.0);
  EXPECT_TRUE(back.reached) << back.blocked_by;
}

TEST(PhysicsTest, OpenDoorBlocksTheBase) {
  World w = EmptyWorld();
  const int door = AddDoor(w);
  w.robot.initial_pose = Pose2{-1.0, 1.0, 0.0};
  Simulation sim(w, WorldState::Initial(w));
  ASSERT_TRUE(sim.MoveArticulation(door, 1.0).reached);
  const ExecutionResult r = sim.DriveAlong({Vec2(1.0, 1.0)}, 0.0);
  EXPECT_TRUE(r.blocked);
  EXPECT_EQ(r.blocked_by, "object door");
  // The open panel's front face crosses y = 1 near x = 0.03: the base stops ~0.3 m before it.
  EXPECT_GT(r.achieved.base.x, -0.35);
  EXPECT_LT(r.achieved.base.x, -0.2);
}

TEST(PhysicsTest, MassFromTheWorldSlowsAHeavyDoor) {
  World w = EmptyWorld();
  const int door = AddDoor(w);
  Simulation light(w, WorldState::Initial(w));
  EXPECT_TRUE(light.Notes().empty());
  const ExecutionResult a = light.MoveArticulation(door, 1.0);
  // 300 kg about the hinge: I ~ m w^2 / 3 = 64 kg m^2, so 20 N*m accelerates at ~0.3 rad/s^2.
  w.links[w.joints[w.objects[door].joint].child_link].mass_kg = 300.0;
  Simulation heavy(w, WorldState::Initial(w));
  const ExecutionResult b = heavy.MoveArticulation(door, 1.0);
  EXPECT_TRUE(a.reached);
  EXPECT_TRUE(b.reached);
  EXPECT_GT(b.sim_time_s, a.sim_time_s + 1.0);
}

TEST(PhysicsTest, DoorInItsFrameOpensAndTheDoorwayIsPassableOnlyWhenOpen) {
  World w = EmptyWorld();
  const int door = AddDoor(w);
  // Wall pieces flush with the closed panel on both sides (the hinge-side jamb is in the way
  // of the panel's front corner: without the touching-pair exclusion the door jams, see below).
  AddBox(w, 0, "wall_left", Vec3(-2.0, 0.0, 0.0), Vec3(0.0, kDoorThickness, 2.5));
  AddBox(w, 0, "wall_right", Vec3(kDoorWidth, 0.0, 0.0), Vec3(3.0, kDoorThickness, 2.5));
  w.robot.initial_pose = Pose2{0.45, -1.0, std::numbers::pi / 2};
  {
    Simulation closed(w, WorldState::Initial(w));
    EXPECT_EQ(closed.Notes().size(), 2u);
    const ExecutionResult r = closed.DriveAlong({Vec2(0.45, 1.5)}, std::numbers::pi / 2);
    EXPECT_TRUE(r.blocked);
    EXPECT_EQ(r.blocked_by, "object door");
    EXPECT_NEAR(r.achieved.base.y, -w.robot.footprint_radius_m, 0.003);
  }
  Simulation sim(w, WorldState::Initial(w));
  const ExecutionResult open = sim.MoveArticulation(door, 1.0);
  EXPECT_TRUE(open.reached) << open.blocked_by;
  // Open at 1.5 rad the panel leaves x in [0.07, 0.8] clear; the base (r = 0.3) at x = 0.45 fits.
  const ExecutionResult r = sim.DriveAlong({Vec2(0.45, 1.5)}, std::numbers::pi / 2);
  EXPECT_TRUE(r.reached) << r.blocked_by;
  EXPECT_NEAR(r.achieved.base.y, 1.5, 1e-6);
}

TEST(PhysicsTest, WithoutTheExclusionAJambJamsTheDoorAtTheAnalyticAngle) {
  // A hinge-side jamb 1 mm from the panel, exclusion off: the panel's front corner (radius t
  // from the hinge) swings to x = -t sin(q) and meets the jamb at q = asin(gap / t) = 0.025 rad.
  World w = EmptyWorld();
  const int door = AddDoor(w);
  const double gap = 0.001;
  AddBox(w, 0, "wall_left", Vec3(-2.0, 0.0, 0.0), Vec3(-gap, kDoorThickness, 2.5));
  SimulationParams p;
  p.touching_ignore_distance_m = 0.0;
  Simulation sim(w, WorldState::Initial(w), p);
  EXPECT_TRUE(sim.Notes().empty());
  const ExecutionResult r = sim.MoveArticulation(door, 1.0);
  EXPECT_TRUE(r.blocked);
  EXPECT_EQ(r.blocked_by, "wall_left (link world)");
  EXPECT_NEAR(r.achieved_q, std::asin(gap / kDoorThickness), 0.005);
  // With the default 5 mm exclusion distance the same jamb is excluded and the door opens.
  Simulation excluded(w, WorldState::Initial(w));
  EXPECT_EQ(excluded.Notes().size(), 1u);
  EXPECT_TRUE(excluded.MoveArticulation(door, 1.0).reached);
}

TEST(PhysicsTest, DoorSwingIsStoppedByTheRobotBase) {
  World w = EmptyWorld();
  const int door = AddDoor(w);
  w.robot.initial_pose = Pose2{0.5, 0.6, 0.0};  // inside the door's swept disc
  Simulation sim(w, WorldState::Initial(w));
  EXPECT_TRUE(sim.Notes().empty());
  const ExecutionResult r = sim.MoveArticulation(door, 1.0);
  EXPECT_TRUE(r.blocked);
  EXPECT_EQ(r.blocked_by, "robot base");
  EXPECT_LT(r.achieved_q, 1.0);
}

struct RunOutcome {
  std::vector<double> numbers;
  std::vector<std::string> events;
};

RunOutcome RunScenario(const SimulationParams& params) {
  World w = EmptyWorld();
  const int door = AddDoor(w);
  AddBox(w, 0, "obstacle_box", Vec3(0.2, 0.5, 0.0), Vec3(0.5, 0.8, 1.5));
  AddBox(w, 0, "wall", Vec3(4.0, -2.0, 0.0), Vec3(4.2, 2.0, 2.5));
  w.robot.initial_pose = Pose2{1.5, -1.0, 0.0};
  Simulation sim(w, WorldState::Initial(w), params);
  RunOutcome out;
  auto record = [&](const ExecutionResult& r) {
    out.numbers.insert(
        out.numbers.end(),
        {r.achieved.base.x, r.achieved.base.y, r.achieved.base.yaw, r.sim_time_s, r.driven_length_m,
         r.achieved_q, r.achieved.articulation[door], static_cast<double>(r.blocked)});
    out.events.insert(out.events.end(), r.events.begin(), r.events.end());
  };
  record(sim.MoveArticulation(door, 1.0));
  record(sim.DriveAlong({Vec2(3.0, -1.0), Vec2(3.0, 0.5), Vec2(5.0, 0.5)}, 1.0));
  record(sim.MoveArticulation(door, 0.2));
  record(sim.PointCamera(0.5, -0.2));
  return out;
}

TEST(PhysicsTest, DeterministicBitForBit) {
  const RunOutcome a = RunScenario({});
  const RunOutcome b = RunScenario({});
  ASSERT_EQ(a.numbers.size(), b.numbers.size());
  for (size_t i = 0; i < a.numbers.size(); ++i) EXPECT_EQ(a.numbers[i], b.numbers[i]) << i;
  EXPECT_EQ(a.events, b.events);
  // With noise off the seed does not matter.
  SimulationParams other_seed;
  other_seed.noise_seed = 12345;
  EXPECT_EQ(RunScenario(other_seed).numbers, a.numbers);
}

TEST(PhysicsTest, NoiseIsSeededAndReproducible) {
  SimulationParams noisy;
  noisy.noise_seed = 42;
  noisy.base_noise_translation_fraction = 0.05;
  noisy.base_noise_rotation_fraction = 0.05;
  noisy.base_noise_yaw_rad_per_sqrt_m = 0.02;
  noisy.articulation_noise_p = 0.05;
  const RunOutcome a = RunScenario(noisy);
  const RunOutcome b = RunScenario(noisy);
  EXPECT_EQ(a.numbers, b.numbers);
  const RunOutcome clean = RunScenario({});
  EXPECT_NE(a.numbers, clean.numbers);
  SimulationParams noisy2 = noisy;
  noisy2.noise_seed = 43;
  EXPECT_NE(RunScenario(noisy2).numbers, a.numbers);
}

TEST(PhysicsTest, ManipulationPoseClearsTheDoorSwing) {
  World w = EmptyWorld();
  const int door = AddDoor(w);
  w.objects[door].handle_in_child = Vec3(0.7, kDoorThickness, 1.0);
  const WorldState s = WorldState::Initial(w);
  const std::optional<Pose2> pose = ManipulationPose(w, s, door);
  ASSERT_TRUE(pose.has_value());
  // In front of the door (the side it opens toward, +y): reach 0.6 along the handle's opening
  // direction z x (0.7, t), which is perpendicular to the hinge-handle radius...
  const Vec2 h(0.7, kDoorThickness);
  const Vec2 n = Vec2(-h.y(), h.x()).normalized();
  EXPECT_NEAR((Vec2(pose->x, pose->y) - h).dot(n), 0.6, 1e-5);
  EXPECT_GT(pose->y, 0.6);
  // ...shifted away from the hinge so the footprint clears the swept disc (radius |(w, t)|).
  const double swept = std::hypot(kDoorWidth, kDoorThickness);
  const double need = swept + w.robot.footprint_radius_m + ManipulationParams{}.clearance_m;
  EXPECT_NEAR(std::hypot(pose->x, pose->y), need, 0.05);
  EXPECT_GE(std::hypot(pose->x, pose->y), need - 1e-6);
  // Facing the handle.
  EXPECT_NEAR(pose->yaw, std::atan2(kDoorThickness - pose->y, 0.7 - pose->x), 1e-9);

  // The drawer: no handle given, so the child collider centre (0.75, 0, 0.6); pull direction +x.
  World w2 = EmptyWorld();
  const int drawer = AddDrawer(w2);
  const std::optional<Pose2> dp = ManipulationPose(w2, WorldState::Initial(w2), drawer);
  ASSERT_TRUE(dp.has_value());
  EXPECT_NEAR(dp->x, 0.75 + 0.6, 1e-9);
  EXPECT_NEAR(dp->y, 0.0, 1e-9);
  EXPECT_NEAR(std::abs(dp->yaw), std::numbers::pi, 1e-9);
  EXPECT_FALSE(ManipulationPose(w2, WorldState::Initial(w2), 7).has_value());
}

// A dishwasher's door: hinged at its foot about +x on the carcass front (y = 0, the carcass
// behind at y > 0), lowered toward -y; the handle near its top, 28 mm in front of its face.
int AddLoweringDoor(World& w) {
  const int flap = AddObject(w, "flap", JointType::kRevolute, Vec3(0.0, 0.0, 0.12), Vec3::UnitX(),
                             1.55, 1.55, "dishwasher");
  AddBox(w, static_cast<int>(w.links.size()) - 1, "flap_panel", Vec3(-0.3, -0.02, 0.0),
         Vec3(0.3, 0.0, 0.7));
  w.objects[flap].handle_in_child = Vec3(0.0, -0.028, 0.68);
  return flap;
}

TEST(PhysicsTest, ALoweredDoorIsOperatedFromInFrontOfIt) {
  World w = EmptyWorld();
  const int flap = AddLoweringDoor(w);
  WorldState s = WorldState::Initial(w);
  // At every opening the robot stands in front of the handle (toward -y), reach away: fully
  // lowered, the handle's last motion is downward and 14 mm toward the carcass, which must not
  // put the robot behind the handle.
  for (double p : {0.0, 0.5, 0.9, 1.0}) {
    s.articulation[flap] = p;
    const double q = 1.55 * p;
    const double hy = -0.028 * std::cos(q) - 0.68 * std::sin(q);
    const std::optional<Pose2> pose = ManipulationPose(w, s, flap);
    ASSERT_TRUE(pose.has_value()) << p;
    EXPECT_NEAR(pose->x, 0.0, 1e-9) << p;
    EXPECT_NEAR(pose->y, hy - ManipulationParams{}.reach_m, 1e-6) << p;
    EXPECT_NEAR(pose->yaw, std::numbers::pi / 2, 1e-9) << p;
  }
}

TEST(PhysicsTest, TheRobotHoldsTheWeightOfADoorItLowersAndLifts) {
  World w = EmptyWorld();
  const int flap = AddLoweringDoor(w);
  // The panel's estimated mass (density over its box, 2.5 kg) 0.35 m from the hinge weighs
  // 8.7 N*m when lowered, more than the hinge's effort limit.
  w.joints[size_t(w.objects[flap].joint)].effort = 5.0;
  {
    Simulation sim(w, WorldState::Initial(w));
    ASSERT_TRUE(sim.MoveArticulation(flap, 1.0).reached);
    const ExecutionResult half = sim.MoveArticulation(flap, 0.5);
    EXPECT_TRUE(half.reached) << half.events.back();
    const ExecutionResult shut = sim.MoveArticulation(flap, 0.0);
    EXPECT_TRUE(shut.reached) << shut.events.back();
    EXPECT_NEAR(shut.achieved_q, 0.0, SimulationParams{}.revolute_tolerance_rad + 1e-6);
  }
  // The joint's motor alone cannot lift it.
  SimulationParams motor_only;
  motor_only.hold_part_weight = false;
  Simulation sim(w, WorldState::Initial(w), motor_only);
  sim.MoveArticulation(flap, 1.0);
  const ExecutionResult shut = sim.MoveArticulation(flap, 0.0);
  EXPECT_FALSE(shut.reached);
  EXPECT_EQ(shut.blocked_by, "stalled (effort limit)");
}

TEST(PhysicsTest, AnOpenDoorCanAlsoBeOperatedFromBeyondItsFreeEdge) {
  World w = EmptyWorld();
  const int door = AddDoor(w);
  w.objects[door].handle_in_child = Vec3(0.7, kDoorThickness, 1.0);
  // Closed (and less than half open): the manipulation pose alone.
  WorldState s = WorldState::Initial(w);
  for (double p : {0.0, 0.4}) {
    s.articulation[door] = p;
    const std::vector<Pose2> poses = ManipulationPoses(w, s, door);
    ASSERT_EQ(poses.size(), 1u) << p;
    const std::optional<Pose2> first = ManipulationPose(w, s, door);
    EXPECT_EQ(poses[0].x, first->x);
    EXPECT_EQ(poses[0].y, first->y);
  }
  // Open: then the pose beyond the free edge, on the line from the hinge through the handle,
  // outside the swept disc, within reach of the handle and facing it.
  s.articulation[door] = 1.0;
  const std::vector<Pose2> poses = ManipulationPoses(w, s, door);
  ASSERT_EQ(poses.size(), 2u);
  EXPECT_EQ(poses[0].x, ManipulationPose(w, s, door)->x);
  const double q = kDoorOpen;
  const Vec2 h(0.7 * std::cos(q) - kDoorThickness * std::sin(q),
               0.7 * std::sin(q) + kDoorThickness * std::cos(q));
  const Vec2 e(poses[1].x, poses[1].y);
  EXPECT_NEAR(h.x() * e.y() - h.y() * e.x(), 0.0, 1e-9) << "on the hinge-handle line";
  EXPECT_GT(e.dot(h), 0.0);
  const double swept = std::hypot(kDoorWidth, kDoorThickness);
  // (The door's corners are float mesh positions.)
  EXPECT_NEAR(e.norm(), swept + w.robot.footprint_radius_m + ManipulationParams{}.clearance_m,
              1e-6);
  EXPECT_LE((e - h).norm(), ManipulationParams{}.reach_m);
  EXPECT_NEAR(poses[1].yaw, std::atan2(h.y() - e.y(), h.x() - e.x()), 1e-9);
  // Out of reach of the handle: no such pose.
  ManipulationParams short_arm;
  short_arm.reach_m = 0.3;
  EXPECT_EQ(ManipulationPoses(w, s, door, short_arm).size(), 1u);
}

TEST(PhysicsTest, KeyframedObjectMovesKinematicallyAndStopsOnPenetration) {
  World w = EmptyWorld();
  const int link = 1;
  w.links.push_back(MakeLink("slider", 0));
  Joint j;
  j.name = "slide_anim";
  j.type = JointType::kKeyframed;
  j.parent_link = 0;
  j.child_link = link;
  Keyframe k0, k1;
  k0.t = 0.0;
  k1.t = 1.0;
  k1.X_JC.translation() = Vec3(1.0, 0.0, 0.0);
  j.keyframes = {k0, k1};
  w.joints.push_back(j);
  AddBox(w, link, "slider_box", Vec3(0, 0, 0.1), Vec3(0.2, 0.2, 0.5));
  AddBox(w, 0, "stop_block", Vec3(0.7, 0.0, 0.0), Vec3(0.9, 0.2, 0.5));
  ArticulatedObject o;
  o.name = "slider";
  o.joint = 0;
  o.q_closed = 0.0;
  o.q_open = 1.0;
  w.objects.push_back(o);
  Simulation sim(w, WorldState::Initial(w));
  const ExecutionResult r = sim.MoveArticulation(0, 1.0);
  EXPECT_TRUE(r.blocked);
  EXPECT_EQ(r.blocked_by, "stop_block (link world)");
  // The box front (x = 0.2 + t) meets the block at x = 0.7: t = 0.5, to within one step.
  EXPECT_NEAR(r.achieved_q, 0.5, 0.5 / 240.0 + 1e-3);
}

}  // namespace
}  // namespace articover
