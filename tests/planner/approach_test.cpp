// The approach routes the planner checks and the loop executes (planner/approach.h).
#include "articover/planner/approach.h"

#include <gtest/gtest.h>

#include "articover/sim/loader.h"
#include "articover/sim/physics.h"

namespace articover::planner {
namespace {

// The clear mask of a motion from the moving part alone equals the one from the whole world
// (occupancy is an OR over geometries, and only the moving part differs between the states),
// for every object of the kitchen: opening from the initial state, and closing from a state
// where it and every third object are open.
TEST(Approach, ClearMaskOfTheMovingPartEqualsTheWholeWorlds) {
  const World w = LoadWorld(std::string(ARTICOVER_SOURCE_DIR) + "/worlds/kitchen/kitchen.yaml");
  const WorldState closed = WorldState::Initial(w);
  const GridRoutes from_closed(w, closed, Vec2(closed.base.x, closed.base.y));
  const std::vector<uint8_t> at_rest = from_closed.ClearIn({});
  int differing = 0;
  for (int j = 0; j < int(w.objects.size()); ++j) {
    SCOPED_TRACE(w.objects[size_t(j)].name);
    const World part = MovingPart(w, j);
    EXPECT_FALSE(part.geometries.empty());
    EXPECT_LT(part.geometries.size(), w.geometries.size());
    const std::vector<WorldState> opening = MotionSweep(closed, j, 1.0);
    ASSERT_EQ(opening.size(), 8u);
    EXPECT_DOUBLE_EQ(opening.back().articulation[size_t(j)], 1.0);
    const std::vector<uint8_t> whole = from_closed.ClearIn(opening);
    EXPECT_EQ(from_closed.ClearIn(opening, &part), whole);
    differing += whole != at_rest;
    WorldState open = closed;
    for (size_t k = 0; k < open.articulation.size(); k += 3) open.articulation[k] = 1.0;
    open.articulation[size_t(j)] = 1.0;
    const GridRoutes from_open(w, open, Vec2(open.base.x, open.base.y));
    const std::vector<WorldState> closing = MotionSweep(open, j, 0.0);
    EXPECT_EQ(from_open.ClearIn(closing, &part), from_open.ClearIn(closing));
  }
  EXPECT_GT(differing, int(w.objects.size()) / 2) << "the motions must matter";
}

// GridPath is GridRoutes' route with the sweep's mask; a goal inside the swept region is moved
// out of it (or there is no route).
TEST(Approach, GridPathIsTheRouteWithTheSweepsMask) {
  const World w = LoadWorld(std::string(ARTICOVER_SOURCE_DIR) + "/worlds/kitchen/kitchen.yaml");
  const WorldState s = WorldState::Initial(w);
  const Vec2 from(s.base.x, s.base.y);
  const GridRoutes routes(w, s, from);
  for (int j = 0; j < int(w.objects.size()); ++j) {
    SCOPED_TRACE(w.objects[size_t(j)].name);
    const std::optional<Pose2> pose = ManipulationPose(w, s, j);
    if (!pose) continue;
    const Vec2 to(pose->x, pose->y);
    const std::vector<WorldState> sweep = MotionSweep(s, j, 1.0);
    const std::vector<uint8_t> clear = routes.ClearIn(sweep);
    const auto a = GridPath(w, s, from, to, sweep), b = routes.To(to, &clear);
    ASSERT_EQ(a.has_value(), b.has_value());
    if (!a) continue;
    EXPECT_EQ(a->path, b->path);
    EXPECT_EQ(a->goal, b->goal);
    EXPECT_EQ(a->goal_snap_m, b->goal_snap_m);
  }
}

}  // namespace
}  // namespace articover::planner
