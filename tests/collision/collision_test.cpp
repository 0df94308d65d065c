// ObjectCollisionChecker: pairs of articulated objects whose joint motions would make their
// moving parts interpenetrate. An analytic world (two doors facing each other across a corridor,
// built in code) where the onset is known in closed form, touching-at-rest cases, and the
// shipped kitchen with pairs chosen from its geometry.
#include "articover/sim/collision.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <thread>

#include "articover/core/error.h"
#include "articover/core/world.h"
#include "articover/sim/loader.h"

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

void AddBox(World& w, int link, const std::string& name, const Vec3& lo, const Vec3& hi) {
  w.meshes.push_back(BoxMesh(name, lo, hi));
  Geometry g;
  g.link = link;
  g.mesh = static_cast<int>(w.meshes.size()) - 1;
  w.geometries.push_back(g);
}

// A one-box object on a joint from `parent_link`; returns the object index.
int AddObject(World& w, const std::string& name, JointType type, const Iso3& X_PJ, const Vec3& axis,
              double q_open, const Vec3& lo, const Vec3& hi, int parent_link = 0) {
  const int link = static_cast<int>(w.links.size());
  Link l;
  l.name = name;
  l.parent_joint = static_cast<int>(w.joints.size());
  w.links.push_back(l);
  Joint j;
  j.name = name + "_joint";
  j.type = type;
  j.parent_link = parent_link;
  j.child_link = link;
  j.X_PJ = X_PJ;
  j.axis = axis;
  j.lower = 0.0;
  j.upper = q_open;
  w.joints.push_back(j);
  AddBox(w, link, name + "_box", lo, hi);
  ArticulatedObject o;
  o.name = name;
  o.joint = static_cast<int>(w.joints.size()) - 1;
  o.q_open = q_open;
  w.objects.push_back(o);
  return static_cast<int>(w.objects.size()) - 1;
}

World EmptyWorld() {
  World w;
  w.name = "test";
  Link root;
  root.name = "world";
  w.links.push_back(root);
  // Static geometry is not the checker's business: a floor the doors stand on changes nothing.
  AddBox(w, 0, "floor", Vec3(-5, -5, -0.1), Vec3(5, 5, 0));
  return w;
}

// The corridor: door A hinged at the origin about +z, panel x in [0, w], y in [0, t] in its frame,
// swings toward +y. Door B is A mirrored at the plane y = D/2: hinged at (0, D) about -z, panel
// y in [-t, 0], swings toward -y. At the same angle theta they are mirror images, so they first
// touch on the mirror plane when A's highest corner (w, t) reaches it:
//   w sin(theta) + t cos(theta) = D/2.
// D is chosen so that this happens at theta = 0.8 rad, i.e. p = 0.5 for q_open = 1.6.
constexpr double kW = 0.5, kT = 0.02, kH = 0.8;
constexpr double kOnsetTheta = 0.8;
const double kD = 2.0 * (kW * std::sin(kOnsetTheta) + kT * std::cos(kOnsetTheta));

World Corridor(double q_open) {
  World w = EmptyWorld();
  AddObject(w, "door_a", JointType::kRevolute, Iso3::Identity(), Vec3::UnitZ(), q_open,
            Vec3(0, 0, 0.05), Vec3(kW, kT, 0.05 + kH));
  Iso3 X = Iso3::Identity();
  X.translation() = Vec3(0, kD, 0);
  AddObject(w, "door_b", JointType::kRevolute, X, -Vec3::UnitZ(), q_open, Vec3(0, -kT, 0.05),
            Vec3(kW, 0, 0.05 + kH));
  return w;
}

// Oracle: the penetration depth of the two panels at equal angle theta, by the separating-axis
// theorem on the 2D rectangles (both boxes span the same z range, and every edge is vertical or
// horizontal in the rotated frames, so the 3D candidate axes reduce to the four in-plane face
// normals and z, whose overlap is the full height).
double CorridorDepth(double theta) {
  const double c = std::cos(theta), s = std::sin(theta);
  std::array<Vec2, 4> A, B;
  const std::array<Vec2, 4> local = {Vec2(0, 0), Vec2(kW, 0), Vec2(kW, kT), Vec2(0, kT)};
  for (int i = 0; i < 4; ++i) {
    A[i] = Vec2(c * local[i].x() - s * local[i].y(), s * local[i].x() + c * local[i].y());
    B[i] = Vec2(A[i].x(), kD - A[i].y());  // mirror image
  }
  const std::array<Vec2, 4> axes = {Vec2(c, s), Vec2(-s, c), Vec2(c, -s), Vec2(s, c)};
  double depth = std::numeric_limits<double>::infinity();
  for (const Vec2& n : axes) {
    double a_lo = 1e9, a_hi = -1e9, b_lo = 1e9, b_hi = -1e9;
    for (int i = 0; i < 4; ++i) {
      a_lo = std::min(a_lo, A[i].dot(n));
      a_hi = std::max(a_hi, A[i].dot(n));
      b_lo = std::min(b_lo, B[i].dot(n));
      b_hi = std::max(b_hi, B[i].dot(n));
    }
    depth = std::min(depth, std::min(a_hi - b_lo, b_hi - a_lo));
  }
  return std::max(0.0, std::min(depth, kH));
}

// The p in [0.5, 0.75] at which the oracle depth reaches `depth` (it increases there).
double CorridorOnsetP(double depth, double q_open) {
  double lo = 0.8 / q_open, hi = 1.2 / q_open;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (CorridorDepth(mid * q_open) > depth ? hi : lo) = mid;
  }
  return 0.5 * (lo + hi);
}

WorldState Closed(const World& w) {
  WorldState s = WorldState::Initial(w);
  std::fill(s.articulation.begin(), s.articulation.end(), 0.0);
  return s;
}

TEST(CollisionTest, OracleSanity) {
  // The oracle itself: apart below the onset angle, just touching at it, overlapping above.
  EXPECT_DOUBLE_EQ(CorridorDepth(0.79), 0.0);
  EXPECT_NEAR(CorridorDepth(kOnsetTheta), 0.0, 1e-12);
  EXPECT_GT(CorridorDepth(0.82), 0.002);
  EXPECT_NEAR(CorridorOnsetP(0.0, 1.6), 0.5, 1e-9);
}

TEST(CollisionTest, CorridorDepthMatchesTheAnalyticOverlap) {
  const World w = Corridor(1.6);
  const ObjectCollisionChecker checker(w);
  EXPECT_EQ(checker.PieceCount(0), 1);
  EXPECT_EQ(checker.PieceCount(1), 1);
  EXPECT_TRUE(checker.Notes().empty());
  const WorldState closed = Closed(w);
  // Depth over the motion from closed to p (both doors together): the deepest state is the end
  // state, since the overlap grows with the angle up to p = 0.75 (1.2 rad).
  for (double p : {0.3, 0.49, 0.51, 0.53, 0.56, 0.6, 0.7}) {
    const double expected = CorridorDepth(p * 1.6);
    EXPECT_NEAR(checker.MaxPenetration(closed, 0, p, 1, p, 0.0), expected, 5e-4) << "p=" << p;
  }
}

TEST(CollisionTest, CorridorOverlapStartsAtTheKnownOpening) {
  const World w = Corridor(1.6);
  const ObjectCollisionChecker checker(w);
  const WorldState closed = Closed(w);
  // Tiny margin: the doors first touch at p = 0.5 (theta = 0.8 rad).
  EXPECT_FALSE(checker.Collide(closed, 0, 0.49, 1, 0.49, 1e-4));
  EXPECT_TRUE(checker.Collide(closed, 0, 0.51, 1, 0.51, 1e-4));
  // Default 5 mm margin: the onset moves to where the analytic depth reaches 5 mm.
  const double p5 = CorridorOnsetP(0.005, 1.6);
  EXPECT_GT(p5, 0.505);  // the margin matters (a depth of 5 mm is about 0.01 in p later)
  EXPECT_FALSE(checker.Collide(closed, 0, p5 - 0.003, 1, p5 - 0.003));
  EXPECT_TRUE(checker.Collide(closed, 0, p5 + 0.003, 1, p5 + 0.003));
  // Symmetric in the argument order.
  EXPECT_TRUE(checker.Collide(closed, 1, p5 + 0.003, 0, p5 + 0.003));
  // One door fully open (1.6 rad: its highest point at y = 0.499 m) with the other closed
  // (y >= D - t = 0.725 m): clear.
  EXPECT_FALSE(checker.Collide(closed, 0, 1.0, 1, 0.0));
  EXPECT_FALSE(checker.Collide(closed, 0, 0.0, 1, 1.0));
}

TEST(CollisionTest, DoorsThatCrossMidSwingCollide) {
  // Doors that open to pi: both end poses lie flat against their own walls (A in y in [-t, 0],
  // B in y in [D, D + t]), but on the way they pass through each other (both reach y = w = 0.5
  // > D/2 = 0.37 at pi/2).
  const double pi = 3.14159265358979323846;
  const World w = Corridor(pi);
  const WorldState closed = Closed(w);
  WorldState open = closed;
  open.articulation = {1.0, 1.0};
  const ObjectCollisionChecker checker(w);
  EXPECT_FALSE(checker.Collide(open, 0, 1.0, 1, 1.0)) << "the open end state itself is clear";
  EXPECT_TRUE(checker.Collide(closed, 0, 1.0, 1, 1.0)) << "the swing crosses";
  EXPECT_TRUE(checker.Collide(open, 0, 0.0, 1, 0.0)) << "and so does closing both";
  // Sampling only the two end states misses it: the path samples are what finds it.
  CollisionCheckParams ends;
  ends.min_samples = 1;
  ends.max_sample_travel_m = 100.0;
  const ObjectCollisionChecker coarse(w, ends);
  EXPECT_FALSE(coarse.Collide(closed, 0, 1.0, 1, 1.0));
  // One at a time, each door swings clear of the other closed one... but not of the open one.
  EXPECT_FALSE(checker.Collide(closed, 0, 1.0, 1, 0.0));
  WorldState b_open = closed;
  b_open.articulation[1] = 1.0;
  EXPECT_FALSE(checker.Collide(b_open, 0, 1.0, 1, 1.0));  // B lies flat behind its wall line
}

TEST(CollisionTest, TouchingAtRestIsNotACollision) {
  // Three drawers sliding along -y out of a cabinet: d0 z in [0.1, 0.3], d1 exactly on top of it
  // (z in [0.3, 0.5], faces shared), d2 modelled 1 cm into d1 (z in [0.49, 0.7]).
  World w = EmptyWorld();
  auto slide = [](double z) {
    Iso3 X = Iso3::Identity();
    X.translation() = Vec3(0, 0, z);
    return X;
  };
  const Vec3 lo(-0.25, 0.0, 0.0);
  AddObject(w, "d0", JointType::kPrismatic, slide(0.1), -Vec3::UnitY(), 0.4, lo,
            Vec3(0.25, 0.5, 0.2));
  AddObject(w, "d1", JointType::kPrismatic, slide(0.3), -Vec3::UnitY(), 0.4, lo,
            Vec3(0.25, 0.5, 0.2));
  AddObject(w, "d2", JointType::kPrismatic, slide(0.49), -Vec3::UnitY(), 0.4, lo,
            Vec3(0.25, 0.5, 0.21));
  const ObjectCollisionChecker checker(w);
  const WorldState closed = Closed(w);
  // Shared faces: sliding past each other at different speeds never counts.
  EXPECT_FALSE(checker.Collide(closed, 0, 1.0, 1, 0.3));
  EXPECT_FALSE(checker.Collide(closed, 0, 0.0, 1, 1.0));
  EXPECT_NEAR(checker.MaxPenetration(closed, 0, 1.0, 1, 0.3), 0.0, 1e-3);
  // The modelled overlap is reported and excluded.
  ASSERT_EQ(checker.Notes().size(), 1u);
  EXPECT_NE(checker.Notes()[0].find("d2_box"), std::string::npos) << checker.Notes()[0];
  EXPECT_NE(checker.Notes()[0].find("d1_box"), std::string::npos) << checker.Notes()[0];
  EXPECT_FALSE(checker.Collide(closed, 1, 1.0, 2, 0.0));
  EXPECT_TRUE(checker.CompatiblePairs(closed, 1.0).size() == 3u);
}

TEST(CollisionTest, NestedObjectsShareNoPieces) {
  // A turntable (revolute about z) carrying a drawer: the drawer moves with the table, so the
  // pair compares the table's own box against the drawer's, which slides along the table top.
  World w = EmptyWorld();
  Iso3 X = Iso3::Identity();
  X.translation() = Vec3(0, 0, 0.5);
  const int table = AddObject(w, "table", JointType::kRevolute, X, Vec3::UnitZ(), 1.0,
                              Vec3(-0.5, -0.5, -0.05), Vec3(0.5, 0.5, 0.0));
  const int table_link = static_cast<int>(w.links.size()) - 1;
  const int drawer = AddObject(w, "drawer", JointType::kPrismatic, Iso3::Identity(), Vec3::UnitX(),
                               0.3, Vec3(-0.1, -0.1, 0.0), Vec3(0.1, 0.1, 0.1), table_link);
  // A wall standing over the table: the drawer hits it when the table turns with the drawer out.
  const int wall = AddObject(w, "wall", JointType::kPrismatic, Iso3::Identity(), Vec3::UnitZ(), 0.1,
                             Vec3(0.2, 0.2, 0.52), Vec3(0.25, 0.25, 0.7));
  const ObjectCollisionChecker checker(w);
  EXPECT_EQ(checker.PieceCount(table), 2);  // its own box and the drawer's
  EXPECT_EQ(checker.PieceCount(drawer), 1);
  const WorldState closed = Closed(w);
  EXPECT_FALSE(checker.Collide(closed, table, 1.0, drawer, 1.0));
  // Drawer out 0.3 m (x in [0.2, 0.4] on the table) and the table turned by 1 rad (57 deg):
  // the drawer's part at radius 0.3 m covers +-18 deg about the table's heading and sweeps
  // through the post at 45 deg (radius 0.28..0.35 m). With the drawer in (radius <= 0.14 m) the
  // table turns freely: its own box (z <= 0.5) passes under the post (z >= 0.52).
  WorldState out = closed;
  out.articulation[drawer] = 1.0;
  EXPECT_TRUE(checker.Collide(out, table, 1.0, wall, 0.0));
  EXPECT_FALSE(checker.Collide(closed, table, 1.0, wall, 0.0));
}

TEST(CollisionTest, BadQueriesThrow) {
  const World w = Corridor(1.6);
  const ObjectCollisionChecker checker(w);
  const WorldState closed = Closed(w);
  EXPECT_THROW(checker.Collide(closed, 0, 1.0, 0, 1.0), InputError);
  EXPECT_THROW(checker.Collide(closed, 0, 1.0, 2, 1.0), InputError);
  EXPECT_THROW(checker.Collide(closed, -1, 1.0, 1, 1.0), InputError);
  EXPECT_THROW(checker.Collide(closed, 0, 1.0, 1, 1.0, -0.1), InputError);
  WorldState wrong = closed;
  wrong.articulation.push_back(0.0);
  EXPECT_THROW(checker.Collide(wrong, 0, 1.0, 1, 1.0), InputError);
  EXPECT_THROW(checker.CompatiblePairs(wrong, 1.0), InputError);
  CollisionCheckParams p;
  p.max_sample_travel_m = 0.0;
  try {
    ObjectCollisionChecker bad(w, p);
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("collision.max_sample_travel_m"), std::string::npos);
  }
}

// ---- the shipped kitchen ----

class KitchenCollisionTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    world_ =
        new World(LoadWorld(std::string(ARTICOVER_SOURCE_DIR) + "/worlds/kitchen/kitchen.yaml"));
    checker_ = new ObjectCollisionChecker(*world_);
  }
  static void TearDownTestSuite() {
    delete checker_;
    delete world_;
  }
  int Obj(const char* name) const {
    const int o = world_->FindObject(name);
    EXPECT_GE(o, 0) << name;
    return o;
  }
  bool BothOpen(const char* a, const char* b, double pa = 1.0, double pb = 1.0) const {
    return checker_->Collide(Closed(*world_), Obj(a), pa, Obj(b), pb);
  }
  static World* world_;
  static ObjectCollisionChecker* checker_;
};
World* KitchenCollisionTest::world_ = nullptr;
ObjectCollisionChecker* KitchenCollisionTest::checker_ = nullptr;

TEST_F(KitchenCollisionTest, NothingPenetratesAtRest) {
  // The generator keeps 2 mm gaps between all fronts: no piece pair is excluded.
  EXPECT_TRUE(checker_->Notes().empty());
  EXPECT_EQ(checker_->PieceCount(Obj("base_a_door")), 2);  // panel and handle
}

TEST_F(KitchenCollisionTest, CornerDoorsBlockEachOther) {
  // base_a (fixed at (0.95, 3.4), front facing -y): door hinged at x = 0.67 about -z, panel
  // 0.56 x 0.018 x 0.73. Fully open (1.6 rad) it stands out from the north wall along -y, in
  // x in [0.654, 0.688], y in [2.84, 3.40]. base_b (at (0.6, 3.1), yaw 90 deg, front facing +x
  // at x = 0.6): door hinged at (0.6, 3.38) about +z, panel along y in [2.82, 3.38]. Its free
  // edge swings out along +x by 0.56 sin(phi): it reaches base_a's open door (5.4 cm away,
  // handle 2.8 cm) at phi of about 3-5 deg, i.e. p of about 0.05 of its 1.55 rad.
  EXPECT_TRUE(BothOpen("base_a_door", "base_b_door"));
  EXPECT_TRUE(BothOpen("base_a_door", "base_b_door", 1.0, 0.25));
  // Each alone (the other closed) is clear: 2.6 cm between base_a's open door and base_b's
  // handle.
  EXPECT_FALSE(BothOpen("base_a_door", "base_b_door", 1.0, 0.0));
  EXPECT_FALSE(BothOpen("base_a_door", "base_b_door", 0.0, 1.0));
  // The same corner above the counter.
  EXPECT_TRUE(BothOpen("upper_a_door", "upper_d_door"));
}

TEST_F(KitchenCollisionTest, OtherBlockingPairsFromTheWorldNotes) {
  // worlds/README.md: the fridge door (2.0 rad, hinged on the drawer side) swings in front of
  // the drawer stack past about 100 deg; adjacent wall-cabinet doors hinged at their common edge
  // touch past 87 deg.
  for (const char* d : {"drawer_a1", "drawer_a2", "drawer_a3"})
    EXPECT_TRUE(BothOpen("fridge_door", d)) << d;
  EXPECT_TRUE(BothOpen("upper_b_door", "upper_c_door"));
  // Half open, the fridge door is still clear of the drawers.
  EXPECT_FALSE(BothOpen("fridge_door", "drawer_a1", 0.5, 1.0));
}

TEST_F(KitchenCollisionTest, FarApartAndSideBySidePairsAreCompatible) {
  // base_a_door (north wall, x < 1.25 m) and the pantry door (east wall, x = 4.5 m, sliding
  // along the wall): more than 3 m apart.
  EXPECT_FALSE(BothOpen("base_a_door", "pantry_door"));
  EXPECT_DOUBLE_EQ(
      checker_->MaxPenetration(Closed(*world_), Obj("base_a_door"), 1.0, Obj("pantry_door"), 1.0),
      0.0);
  // The sink's double doors are hinged at their outer corners and swing apart; stacked drawers
  // share only 2 mm gaps.
  EXPECT_FALSE(BothOpen("sink_door_l", "sink_door_r"));
  EXPECT_FALSE(BothOpen("drawer_a1", "drawer_a2"));
  EXPECT_FALSE(BothOpen("drawer_a2", "drawer_a3", 0.3, 1.0));
}

TEST_F(KitchenCollisionTest, CompatiblePairsAtFullOpening) {
  const WorldState closed = Closed(*world_);
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<std::pair<int, int>> pairs = checker_->CompatiblePairs(closed, 1.0);
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  const int n = static_cast<int>(world_->objects.size());
  std::printf("kitchen: %zu of %d pairs compatible at opening 1.0 (CompatiblePairs %.1f ms)\n",
              pairs.size(), n * (n - 1) / 2, ms);
  // Consistent with Collide, sorted, a < b.
  size_t k = 0;
  for (int a = 0; a < n; ++a) {
    for (int b = a + 1; b < n; ++b) {
      const bool listed = k < pairs.size() && pairs[k] == std::make_pair(a, b);
      if (listed) ++k;
      EXPECT_EQ(listed, !checker_->Collide(closed, a, 1.0, b, 1.0))
          << world_->objects[a].name << " / " << world_->objects[b].name;
      if (!listed) {
        std::printf("  colliding: %s / %s\n", world_->objects[a].name.c_str(),
                    world_->objects[b].name.c_str());
      }
    }
  }
  EXPECT_EQ(k, pairs.size());
  // Identical twice, and from a second checker built from the same world.
  EXPECT_EQ(checker_->CompatiblePairs(closed, 1.0), pairs);
  const ObjectCollisionChecker again(*world_);
  EXPECT_EQ(again.CompatiblePairs(closed, 1.0), pairs);
  // An opening past 1 is clamped: the same pairs.
  EXPECT_EQ(checker_->CompatiblePairs(closed, 1.5), pairs);
  // Const queries keep their Bullet scratch per call: two threads get the same answer.
  std::vector<std::pair<int, int>> from_thread;
  std::thread t([&] { from_thread = checker_->CompatiblePairs(closed, 1.0); });
  const std::vector<std::pair<int, int>> here = checker_->CompatiblePairs(closed, 1.0);
  t.join();
  EXPECT_EQ(from_thread, pairs);
  EXPECT_EQ(here, pairs);
  // Objects already at the opening are left out.
  WorldState some_open = closed;
  some_open.articulation[Obj("pantry_door")] = 1.0;
  for (const auto& [a, b] : checker_->CompatiblePairs(some_open, 1.0)) {
    EXPECT_NE(a, Obj("pantry_door"));
    EXPECT_NE(b, Obj("pantry_door"));
  }
}

}  // namespace
}  // namespace articover
