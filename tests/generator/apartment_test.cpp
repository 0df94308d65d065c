// The shipped apartment (worlds/apartment) loads as the builder's model of the room says: every
// object, whatever convention its file is written in, has its geometry where the model has it,
// closed and with each articulated object opened; handles, kinds and costs are the model's;
// names are unique, every object stands on the floor, the start is free and the reachable plane
// is the room.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>
#include <string>

#include "../common/cli_util.h"
#include "../sim/test_util.h"
#include "articover/sim/loader.h"
#include "articover/sim/physics.h"
#include "generator/apartment.h"
#include "generator/checks.h"
#include "generator/frames.h"
#include "model_compare.h"

namespace articover {
namespace {

const std::filesystem::path kApartment =
    std::filesystem::path(ARTICOVER_SOURCE_DIR) / "worlds/apartment/apartment.yaml";

class ApartmentTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    world_ = new World(LoadWorld(kApartment));
    model_ = new gen::Model(gen::BuildApartmentModel());
  }
  static void TearDownTestSuite() {
    delete world_;
    delete model_;
  }
  static const World* world_;
  static const gen::Model* model_;
};
const World* ApartmentTest::world_ = nullptr;
const gen::Model* ApartmentTest::model_ = nullptr;

TEST_F(ApartmentTest, EveryObjectLandsWhereTheModelHasIt) {
  const std::vector<gen::ApartmentObject> objects = gen::ApartmentObjects();
  EXPECT_EQ(objects.size(), 8u);
  for (const gen::ApartmentObject& a : objects) {
    SCOPED_TRACE(a.name);
    test::ExpectLandsLikeTheModel(*model_, *world_, a.name, a.write(a.model));
    // On the floor, whatever the file's origin (centred, normalised, 0.75 m up).
    const AlignedBox3 b =
        test::LoadedObjectBounds(*world_, a.name, WorldState::Initial(*world_), true);
    EXPECT_NEAR(b.min().z(), 0.0, 1e-5);
  }
}

TEST_F(ApartmentTest, ArticulationsCarryTheModelsHandlesKindsAndCosts) {
  ASSERT_EQ(world_->objects.size(), model_->objects.size());
  const std::vector<Iso3> X_WL = LinkPoses(*world_, WorldState::Initial(*world_));
  const std::vector<Eigen::Isometry3d> X_ML = gen::LinkPosesOf(*model_, {});
  for (const gen::Obj& o : model_->objects) {
    SCOPED_TRACE(o.name);
    const int k = world_->FindObject(o.name);
    ASSERT_GE(k, 0);
    const ArticulatedObject& a = world_->objects[size_t(k)];
    EXPECT_EQ(a.kind, o.kind);
    EXPECT_DOUBLE_EQ(a.cost.fixed, o.cost[0]);
    EXPECT_DOUBLE_EQ(a.cost.per_unit, o.cost[1]);
    ASSERT_TRUE(a.handle_in_child.has_value());
    const Vec3 got = X_WL[size_t(world_->joints[size_t(a.joint)].child_link)] * *a.handle_in_child;
    const Vec3 want = X_ML[size_t(model_->by_name.at(o.link))] * gen::Vec(o.handle);
    EXPECT_LT((got - want).norm(), 1e-4) << got.transpose() << " vs " << want.transpose();
  }
}

TEST_F(ApartmentTest, NamesAreUniqueAndPrefixed) {
  std::set<std::string> links, joints;
  for (const Link& l : world_->links) EXPECT_TRUE(links.insert(l.name).second) << l.name;
  for (const Joint& j : world_->joints) EXPECT_TRUE(joints.insert(j.name).second) << j.name;
  for (const char* name : {"counter/drawer_1", "fridge/fridge_door", "sideboard/link_0",
                           "dining_table/base_link", "chair_1", "chair_2", "sofa", "bookshelf"}) {
    EXPECT_GE(world_->FindLink(name), 0) << name;
  }
}

TEST_F(ApartmentTest, StartIsFreeAndTheRoomIsReachable) {
  const Pose2& start = world_->robot.initial_pose;
  EXPECT_DOUBLE_EQ(start.x, model_->start_x);
  EXPECT_DOUBLE_EQ(start.y, model_->start_y);
  EXPECT_NEAR(start.yaw, gen::Radians(model_->start_yaw_deg), 1e-12);
  EXPECT_GE(gen::FootprintClearance(gen::WorldBoxes(*model_, {}), start.x, start.y), 0.3);
  // The loaded obstacles agree: nothing in the robot's height band within 0.3 m.
  const std::vector<Iso3> X_WL = LinkPoses(*world_, WorldState::Initial(*world_));
  for (const Geometry& g : world_->geometries) {
    if (g.role != GeometryRole::kObstacle) continue;
    for (const Vec3f& p : world_->meshes[size_t(g.mesh)].positions) {
      const Vec3 q = X_WL[size_t(g.link)] * p.cast<double>();
      if (q.z() < 0.02 || q.z() > 1.8) continue;
      EXPECT_GE(std::hypot(q.x() - start.x, q.y() - start.y), 0.3) << q.transpose();
    }
  }
  ASSERT_EQ(world_->reachable.size(), 1u);
  EXPECT_TRUE(
      world_->reachable[0].region.isApprox(AlignedBox2(Vec2(0.0, 0.0), Vec2(7.0, 5.0)), 1e-12));
}

// The model keeps the ROIs the furniture builders mark (the YAML writes none): its checks prove
// that every container hides them while closed and shows them once opened.
TEST_F(ApartmentTest, ContainersHideWhatTheyHold) {
  int inside = 0;
  for (const gen::Roi& r : model_->rois) inside += r.reveal.empty() ? 0 : 1;
  // counter: cupboard shelf and bottom, three drawers, sink shelf and bottom; fridge: two
  // shelves, bottom, freezer drawer; sideboard: shelf, bottom, drawer.
  EXPECT_EQ(inside, int(model_->rois.size()));
  EXPECT_EQ(inside, 14);
  for (const std::string& p : gen::CheckVisibility(*model_)) ADD_FAILURE() << p;
  gen::Model leaky = *model_;
  auto& shapes = leaky.L("sideboard/body").shapes;
  const size_t before = shapes.size();
  shapes.erase(std::remove_if(shapes.begin(), shapes.end(),
                              [](const gen::Shape& s) { return s.name == "s0_stop_l"; }),
               shapes.end());
  ASSERT_EQ(shapes.size(), before - 1);
  EXPECT_FALSE(gen::CheckVisibility(leaky).empty());
}

// Bullet opens every articulated object fully, each from the closed room, whatever frames its
// file has (Habitat's Y-up links, PartNet's turned and scaled ones), and closes it again.
TEST_F(ApartmentTest, EveryArticulationOpensInTheSimulation) {
  for (size_t k = 0; k < world_->objects.size(); ++k) {
    SCOPED_TRACE(world_->objects[k].name);
    Simulation sim(*world_, WorldState::Initial(*world_));
    const ExecutionResult open = sim.MoveArticulation(int(k), 1.0);
    EXPECT_TRUE(open.reached) << open.blocked_by;
    EXPECT_NEAR(open.achieved.articulation[k], 1.0, 0.01);
    EXPECT_TRUE(sim.MoveArticulation(int(k), 0.0).reached);
  }
}

// Mutated apartment YAMLs (beside a copy of its object files) load or fail with an InputError,
// whatever key of which convention the mutation hits.
TEST_F(ApartmentTest, MutatedApartmentsNeverCrash) {
  test::TempDir dir;
  std::filesystem::copy(kApartment.parent_path(), dir.path(),
                        std::filesystem::copy_options::recursive);
  test::LoadMutants(dir, "apartment.yaml", testing::Slurp(kApartment), 40, 11);
}

}  // namespace
}  // namespace articover
