// Occupancy by rendering (OccupancyRenderer) against its CPU reference (ComputeOccupancyCpu),
// on tiny worlds built in code, and the door test: the costmap changes where a door swings.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <random>
#include <string>

#include "articover/core/error.h"
#include "articover/gpu/context.h"
#include "articover/gpu/costmap.h"
#include "articover/gpu/occupancy.h"
#include "articover/sim/loader.h"
#include "cpu/cpu_backends.h"

namespace articover::gpu {
namespace {

GlContext* Ctx() {
  static std::unique_ptr<GlContext> ctx = GlContext::Create();  // throws -> the test fails
  return ctx.get();
}

// Axis-aligned box [lo, hi] as 12 triangles, optionally rotated about z by yaw around its centre.
TriangleMesh Box(const Vec3& lo, const Vec3& hi, double yaw_rad = 0.0) {
  TriangleMesh m;
  m.name = "box";
  const Vec3 c = 0.5 * (lo + hi);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(yaw_rad, Vec3::UnitZ()).toRotationMatrix();
  for (int i = 0; i < 8; ++i) {
    const Vec3 p((i & 1) ? hi.x() : lo.x(), (i & 2) ? hi.y() : lo.y(), (i & 4) ? hi.z() : lo.z());
    m.positions.push_back((c + R * (p - c)).cast<float>());
  }
  const uint32_t f[12][3] = {{0, 1, 3}, {0, 3, 2}, {4, 6, 7}, {4, 7, 5}, {0, 4, 5}, {0, 5, 1},
                             {2, 3, 7}, {2, 7, 6}, {0, 2, 6}, {0, 6, 4}, {1, 5, 7}, {1, 7, 3}};
  for (auto& t : f) m.indices.insert(m.indices.end(), {t[0], t[1], t[2]});
  return m;
}

// A vertical quad of zero thickness from (x0, y0) to (x1, y1), z in [z0, z1].
TriangleMesh Sheet(double x0, double y0, double x1, double y1, double z0, double z1) {
  TriangleMesh m;
  m.positions = {Vec3f(x0, y0, z0), Vec3f(x1, y1, z0), Vec3f(x1, y1, z1), Vec3f(x0, y0, z1)};
  m.indices = {0, 1, 2, 0, 2, 3};
  return m;
}

World BaseWorld(double w_m = 4.0, double h_m = 3.0) {
  World world;
  world.name = "test";
  world.source = "in-code";
  world.links.push_back({"world", -1});
  ReachableSurface plane;
  plane.name = "plane";
  plane.region = AlignedBox2(Vec2(0, 0), Vec2(w_m, h_m));
  world.reachable.push_back(plane);
  world.robot.height_band_min_m = 0.02;
  world.robot.height_band_max_m = 1.8;
  return world;
}

void Add(World& world, TriangleMesh mesh, GeometryRole role = GeometryRole::kObstacle,
         int link = 0) {
  world.meshes.push_back(std::move(mesh));
  Geometry g;
  g.link = link;
  g.mesh = static_cast<int>(world.meshes.size()) - 1;
  g.role = role;
  world.geometries.push_back(g);
}

int64_t CountDiff(const OccupancyGrid& a, const OccupancyGrid& b) {
  int64_t n = 0;
  for (size_t i = 0; i < a.data.size(); ++i) n += a.data[i] != b.data[i];
  return n;
}
int64_t CountSet(const OccupancyGrid& a) {
  int64_t n = 0;
  for (uint8_t v : a.data) n += v;
  return n;
}

TEST(GridGeometry, FromReachableRegionAndErrors) {
  World world = BaseWorld(4.0, 3.0);
  const GridGeometry g = MakeGridGeometry(world, 0.05);
  EXPECT_EQ(g.width, 80);
  EXPECT_EQ(g.height, 60);
  EXPECT_EQ(g.origin_m, Vec2(0, 0));
  EXPECT_EQ(MakeGridGeometry(world, 0.07).width, 58);  // ceil(4 / 0.07)
  EXPECT_THROW(MakeGridGeometry(world, 0.0), InputError);
  EXPECT_THROW(MakeGridGeometry(world, -0.1), InputError);
  World flat = BaseWorld(4.0, 0.0);
  EXPECT_THROW(MakeGridGeometry(flat, 0.05), InputError);
  World none = BaseWorld();
  none.reachable.clear();
  EXPECT_THROW(MakeGridGeometry(none, 0.05), InputError);
}

TEST(Occupancy, AxisAlignedBoxesExactlyAsCpu) {
  World world = BaseWorld();
  // Box edges deliberately off cell centres (x.x13, ...) so no tie decides a cell.
  Add(world, Box({0.513, 0.613, 0.0}, {1.337, 0.911, 0.9}));    // table-like block
  Add(world, Box({2.013, 1.013, -1.0}, {2.487, 2.689, 3.0}));   // crosses the whole band
  Add(world, Box({3.013, 0.213, 1.9}, {3.787, 0.987, 2.5}));    // above the band: not an obstacle
  Add(world, Box({0.213, 2.213, -0.5}, {0.787, 2.787, 0.01}));  // below the band: not an obstacle
  Add(world, Box({0.0, 0.0, -0.1}, {4.0, 3.0, 0.0}), GeometryRole::kFloor);
  Add(world, Box({3.113, 2.113, 0.0}, {3.887, 2.887, 1.0}), GeometryRole::kVisualOnly);
  const GridGeometry g = MakeGridGeometry(world, 0.05);
  const WorldState s = WorldState::Initial(world);
  OccupancyRenderer renderer(Ctx(), world);
  const OccupancyGrid gpu = renderer.Render(s, g);
  const OccupancyGrid cpu = ComputeOccupancyCpu(world, s, g, RobotHeightBand(world));
  EXPECT_EQ(CountDiff(gpu, cpu), 0);
  // Analytic. Table top (z = 0.9, inside the band): centres in [0.513, 1.337] x [0.613, 0.911]
  // are columns 10..26, rows 12..17; the outline adds row 18 (the edge y = 0.911 is 18.22 in
  // cell units, within 1/2 of row 18's centre line, so the line exits those diamonds): 17 x 7.
  EXPECT_EQ(gpu.at(10, 12), 1);
  EXPECT_EQ(gpu.at(26, 17), 1);
  EXPECT_EQ(gpu.at(18, 18), 1);  // outline row
  EXPECT_EQ(gpu.at(18, 19), 0);
  EXPECT_EQ(gpu.at(9, 14), 0);   // centre 0.475 < 0.513 (the edge at 0.513 is in cell 10)
  EXPECT_EQ(gpu.at(27, 14), 0);  // centre 1.375, edge 1.337 lies in cell 26
  EXPECT_EQ(gpu.at(70, 10), 0);  // above the band
  EXPECT_EQ(gpu.at(10, 50), 0);  // below the band
  EXPECT_EQ(gpu.at(70, 50), 0);  // visual only
  // The tall box crosses the whole band: its top and bottom faces are clipped away and its
  // vertical sides have no projected area, so only its outline (columns 40..49 x rows 20..53,
  // the perimeter: 2 * 10 + 2 * 34 - 4 = 84 cells) is marked; the inside stays free. This is the
  // documented rule (a slice of surfaces, not of solids); the costmap is unaffected outside.
  EXPECT_EQ(gpu.at(40, 30), 1);
  EXPECT_EQ(gpu.at(49, 30), 1);
  EXPECT_EQ(gpu.at(45, 20), 1);
  EXPECT_EQ(gpu.at(45, 53), 1);
  EXPECT_EQ(gpu.at(45, 30), 0);
  EXPECT_EQ(CountSet(gpu), 17 * 7 + 84);
}

TEST(Occupancy, RotatedGeometryAgreesUpToTies) {
  World world = BaseWorld();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ux(0.3, 3.7), uy(0.3, 2.7), us(0.05, 0.6),
      yaw(0, std::numbers::pi), z(-0.5, 2.0);
  for (int i = 0; i < 25; ++i) {
    const Vec3 c(ux(rng), uy(rng), 0.0);
    const Vec3 half(us(rng), 0.5 * us(rng), 0.0);
    const double z0 = z(rng);
    Add(world, Box(c - half + Vec3(0, 0, z0), c + half + Vec3(0, 0, z0 + 0.8), yaw(rng)));
  }
  const GridGeometry g = MakeGridGeometry(world, 0.05);
  const WorldState s = WorldState::Initial(world);
  OccupancyRenderer renderer(Ctx(), world);
  const OccupancyGrid gpu = renderer.Render(s, g);
  const OccupancyGrid cpu = ComputeOccupancyCpu(world, s, g, RobotHeightBand(world));
  const int64_t diff = CountDiff(gpu, cpu), set = CountSet(cpu);
  std::printf("[ stats    ] rotated boxes: %lld occupied (cpu), %lld differing cells\n",
              static_cast<long long>(set), static_cast<long long>(diff));
  ASSERT_GT(set, 500);
  // Differences come only from float (GPU) vs double (CPU) vertex positions deciding a centre
  // or diamond corner that lies within ~1e-6 cells of an edge, and from the GL line
  // rasteriser's sub-pixel snapping (llvmpipe: 8 bits) at edge endpoints; at most 1 % of
  // the occupied cells.
  EXPECT_LE(diff, set / 100);
}

TEST(Occupancy, ThinWallMarksAConnectedChain) {
  World world = BaseWorld();
  // Zero-thickness walls: axis-aligned, diagonal, and one crossing the band only partly.
  Add(world, Sheet(0.313, 1.513, 3.687, 1.513, 0.0, 2.5));
  Add(world, Sheet(0.41, 0.23, 2.93, 2.81, 0.5, 1.0));
  const GridGeometry g = MakeGridGeometry(world, 0.05);
  const WorldState s = WorldState::Initial(world);
  OccupancyRenderer renderer(Ctx(), world);
  const OccupancyGrid gpu = renderer.Render(s, g);
  const OccupancyGrid cpu = ComputeOccupancyCpu(world, s, g, RobotHeightBand(world));
  std::printf("[ stats    ] thin walls: %lld occupied (cpu), %lld (gpu), %lld differing\n",
              static_cast<long long>(CountSet(cpu)), static_cast<long long>(CountSet(gpu)),
              static_cast<long long>(CountDiff(gpu, cpu)));
  // Axis-aligned sheet at y = 1.513 (row 30): every column whose centre lies in (0.313, 3.687).
  for (int x = 7; x <= 73; ++x) EXPECT_EQ(gpu.at(x, 30), 1) << x;
  // Diagonal sheet (y-major? |dx| = 2.52 < |dy| = 2.58: one cell per row) leaves no row empty.
  for (int y = 5; y <= 55; ++y) {
    int in_row = 0;
    for (int x = 0; x < g.width; ++x) in_row += gpu.at(x, y) && y != 30;
    if (y != 30) {
      EXPECT_GE(in_row, 1) << y;
    }
  }
  EXPECT_LE(CountDiff(gpu, cpu), 4);  // endpoint conventions only
}

// A wall along y = 2 with a doorway x in [1.5, 2.5] closed by a hinged panel (revolute joint
// about z at (1.5, 2.0)). p = 1 swings the panel by -90 deg into the room at y < 2, i.e. into
// the robot's path along the wall.
World DoorWorld() {
  World world = BaseWorld(4.0, 3.0);
  Add(world, Box({0.0, 1.98, 0.0}, {1.5, 2.02, 2.0}));
  Add(world, Box({2.5, 1.98, 0.0}, {4.0, 2.02, 2.0}));
  world.links.push_back({"door", 0});
  Joint hinge;
  hinge.name = "hinge";
  hinge.type = JointType::kRevolute;
  hinge.parent_link = 0;
  hinge.child_link = 1;
  hinge.X_PJ = Iso3::Identity();
  hinge.X_PJ.translation() = Vec3(1.5, 2.0, 0.0);
  hinge.axis = Vec3::UnitZ();
  hinge.lower = -std::numbers::pi / 2;
  hinge.upper = 0.0;
  world.joints.push_back(hinge);
  world.links[1].parent_joint = 0;
  // Panel in the link frame: from the hinge along +x, 1 m wide, 4 cm thick.
  Add(world, Box({0.0, -0.02, 0.0}, {1.0, 0.02, 2.0}), GeometryRole::kObstacle, 1);
  ArticulatedObject door;
  door.name = "door";
  door.joint = 0;
  door.q_closed = 0.0;
  door.q_open = -std::numbers::pi / 2;
  door.kind = "door";
  world.objects.push_back(door);
  return world;
}

TEST(Occupancy, DoorOpeningChangesTheCostmapWhereThePanelIs) {
  const World world = DoorWorld();
  const GridGeometry g = MakeGridGeometry(world, 0.05);
  OccupancyRenderer renderer(Ctx(), world);
  WorldState closed = WorldState::Initial(world);
  WorldState open = closed;
  open.articulation[0] = 1.0;
  const OccupancyGrid occ_closed = renderer.Render(closed, g);
  const OccupancyGrid occ_open = renderer.Render(open, g);
  EXPECT_EQ(CountDiff(occ_closed, ComputeOccupancyCpu(world, closed, g, RobotHeightBand(world))),
            0);
  EXPECT_EQ(CountDiff(occ_open, ComputeOccupancyCpu(world, open, g, RobotHeightBand(world))), 0);
  auto cell = [&](double x, double y) { return g.CellOf(Vec2(x, y)); };
  auto at = [&](const OccupancyGrid& o, double x, double y) {
    const Eigen::Vector2i c = cell(x, y);
    return o.at(c.x(), c.y());
  };
  // Closed: the doorway (x in (1.5, 2.5), y = 2) is blocked, the room below is free.
  for (double x : {1.62, 1.87, 2.13, 2.38}) {
    EXPECT_EQ(at(occ_closed, x, 2.01), 1) << x;
    EXPECT_EQ(at(occ_open, x, 2.01), 0) << x;  // freed by opening
  }
  // Open: the panel lies along x = 1.5, y in [1.0, 2.0] (x in [1.48, 1.52]).
  for (double y : {1.07, 1.33, 1.61, 1.89}) {
    EXPECT_EQ(at(occ_open, 1.51, y), 1) << y;
    EXPECT_EQ(at(occ_closed, 1.51, y), 0) << y;
    EXPECT_EQ(at(occ_open, 1.63, y), 0) << y;  // beside the panel: still free
  }
  EXPECT_EQ(at(occ_open, 1.51, 0.93), 0);  // past the panel's end (y = 1.0)
  // Exactly the swept cells change: everything that differs is in the doorway or the panel.
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      if (occ_open.at(x, y) == occ_closed.at(x, y)) continue;
      const Vec2 c = g.CellCenter(x, y);
      const bool in_doorway = c.x() > 1.45 && c.x() < 2.55 && std::abs(c.y() - 2.0) < 0.06;
      const bool in_panel = std::abs(c.x() - 1.5) < 0.06 && c.y() > 0.95 && c.y() < 2.06;
      EXPECT_TRUE(in_doorway || in_panel) << x << "," << y;
    }
  }
  // The costmap: a cell 0.2 m in front of the open panel becomes inscribed (impassable).
  auto nav2_at = [&](const OccupancyGrid& o, double x, double y) {
    const Costmap cm =
        MakeCostmap(cpu::EdtDistanceTransform().Compute(o), InflationParams{}, "cpu-edt");
    const Eigen::Vector2i c = cell(x, y);
    return cm.nav2.at(c.x(), c.y());
  };
  EXPECT_EQ(nav2_at(occ_closed, 1.71, 1.4), 0);  // 0.6 m from the wall: free
  EXPECT_EQ(nav2_at(occ_open, 1.71, 1.4), kInscribedCost);
}

// The shipped worlds (boxes on a 1 cm raster, faces exactly on the band limit, rotated doors):
// GPU and CPU agree up to sub-pixel ties. Measured on llvmpipe: 0 differing cells in kitchen and
// office at 5 cm and 1 cm, 1 of 13846 occupied cells in kitchen at 2 cm; all doors open: see
// the printed counts. Bound: 0.1 % of the occupied cells.
TEST(Occupancy, ShippedWorldsAgreeWithCpu) {
  for (const char* file : {"worlds/kitchen/kitchen.yaml", "worlds/office/office.yaml"}) {
    const World world = LoadWorld(std::string(ARTICOVER_SOURCE_DIR) + "/" + file);
    OccupancyRenderer renderer(Ctx(), world);
    for (double res : {0.05, 0.02}) {
      for (double p : {0.0, 1.0}) {
        const GridGeometry g = MakeGridGeometry(world, res);
        WorldState s = WorldState::Initial(world);
        for (double& a : s.articulation) a = p;
        const OccupancyGrid gpu = renderer.Render(s, g);
        const OccupancyGrid cpu = ComputeOccupancyCpu(world, s, g, RobotHeightBand(world));
        const int64_t diff = CountDiff(gpu, cpu), set = CountSet(cpu);
        std::printf("[ stats    ] %s res %.2f p=%.0f: %lld occupied, %lld differing\n", file, res,
                    p, static_cast<long long>(set), static_cast<long long>(diff));
        EXPECT_GT(set, 0);
        EXPECT_LE(diff, set / 1000) << file << " " << res << " " << p;
      }
    }
  }
}

// The renderer keeps one grid per group of links (the static ones, each movable link) and pose,
// and ORs them: over a sequence of states with one or two objects moved at a time (what a
// planner step asks for), every grid equals a fresh renderer's single-pass render, bit for bit.
TEST(Occupancy, CachedLinkGroupsEqualFreshRenders) {
  const World world = LoadWorld(std::string(ARTICOVER_SOURCE_DIR) + "/worlds/kitchen/kitchen.yaml");
  OccupancyRenderer cached(Ctx(), world);
  const GridGeometry g = MakeGridGeometry(world, 0.05);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  WorldState s = WorldState::Initial(world);
  int differing_from_initial = 0;
  const OccupancyGrid initial = cached.Render(s, g);
  for (int k = 0; k < 24; ++k) {
    // Move one or two objects; sometimes go back to a state seen before (a cache hit).
    if (k % 5 == 4) s = WorldState::Initial(world);
    for (int m = 0; m < 1 + k % 2; ++m) {
      s.articulation[size_t(rng() % s.articulation.size())] = k % 3 == 0 ? 1.0 : u(rng);
    }
    const OccupancyGrid a = cached.Render(s, g);
    OccupancyRenderer fresh(Ctx(), world);
    const OccupancyGrid b = fresh.Render(s, g);
    EXPECT_EQ(a.data, b.data) << "state " << k;
    differing_from_initial += CountDiff(a, initial) > 0;
  }
  EXPECT_GT(differing_from_initial, 10);  // the states really moved obstacles
  // Another grid and another band are not served from the cache of the first.
  const GridGeometry g2 = MakeGridGeometry(world, 0.02);
  OccupancyRenderer fresh(Ctx(), world);
  EXPECT_EQ(cached.Render(s, g2).data, fresh.Render(s, g2).data);
  const HeightBand low{0.0, 0.3};
  EXPECT_EQ(cached.Render(s, g2, low).data, fresh.Render(s, g2, low).data);
  EXPECT_NE(cached.Render(s, g2, low).data, cached.Render(s, g2).data);
}

TEST(Occupancy, GridLargerThanTextureLimitIsAnInputError) {
  World world = BaseWorld();
  OccupancyRenderer renderer(Ctx(), world);
  GridGeometry g = MakeGridGeometry(world, 0.05);
  g.width = Ctx()->caps().max_texture_size + 1;
  try {
    renderer.Render(WorldState::Initial(world), g);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("GL_MAX_TEXTURE_SIZE"), std::string::npos);
  }
}

}  // namespace
}  // namespace articover::gpu
