// GridPath and MotionSweep (approach.h).
#include "articover/planner/approach.h"

#include <algorithm>
#include <cmath>

#include "articover/gpu/costmap.h"
#include "articover/gpu/occupancy.h"
#include "articover/gpu/shortest_path.h"

namespace articover::planner {
namespace {

// Collinear runs of grid cells collapse into one segment (DriveAlong turns at every waypoint).
std::vector<Vec2> Simplify(const std::vector<Vec2>& pts) {
  if (pts.size() <= 2) return pts;
  std::vector<Vec2> out{pts.front()};
  for (size_t i = 1; i + 1 < pts.size(); ++i) {
    const Vec2 a = pts[i] - out.back(), b = pts[i + 1] - pts[i];
    const double cross = a.x() * b.y() - a.y() * b.x();
    if (std::abs(cross) > 1e-9 * std::max(1.0, a.norm() * b.norm())) out.push_back(pts[i]);
  }
  out.push_back(pts.back());
  return out;
}

}  // namespace

struct GridRoutes::Impl {
  const World* world = nullptr;
  gpu::GridGeometry geo;
  gpu::HeightBand band;
  gpu::OccupancyGrid occ;
  std::unique_ptr<gpu::DistanceTransform> edt;
  gpu::EdgeWeights weights;
  Vec2 from = Vec2::Zero();
  std::optional<int> src;
  gpu::PathField field;

  // The nearest cell to p (by centre distance, ties by index) within kSnapRadiusM that passes
  // `ok`.
  template <class Ok>
  std::optional<int> Nearest(const Vec2& p, Ok ok) const {
    const Eigen::Vector2i c = geo.CellOf(p);
    const int r = int(std::ceil(kSnapRadiusM / geo.resolution_m));
    std::optional<int> best;
    double best_d = kSnapRadiusM;
    for (int y = c.y() - r; y <= c.y() + r; ++y) {
      for (int x = c.x() - r; x <= c.x() + r; ++x) {
        if (!geo.Contains(x, y)) continue;
        const int i = geo.Index(x, y);
        if (!ok(i)) continue;
        const double d = (geo.CellCenter(x, y) - p).norm();
        if (d < best_d || (d == best_d && best && i < *best)) best_d = d, best = i;
      }
    }
    return best;
  }
  Vec2 Center(int i) const { return geo.CellCenter(i % geo.width, i / geo.width); }
};

GridRoutes::GridRoutes(const World& world, const WorldState& state, const Vec2& from)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.world = &world;
  m.geo = gpu::MakeGridGeometry(world, world.grid.resolution_m);
  m.band = gpu::RobotHeightBand(world);
  m.occ = gpu::ComputeOccupancyCpu(world, state, m.geo, m.band);
  m.edt = gpu::MakeDistanceTransform("cpu-edt", nullptr);
  const gpu::InflationParams infl{world.grid.inscribed_radius_m, world.grid.inflation_radius_m,
                                  world.grid.cost_scaling_factor};
  const gpu::Costmap cm =
      gpu::MakeCostmap(m.edt->Compute(m.occ), infl, "cpu-edt", gpu::GridEdge::kObstacle);
  m.weights = gpu::MakeEdgeWeights(cm.nav2, world.costs.inflation_weight);
  m.from = from;
  m.src =
      m.Nearest(from, [&](int i) { return m.weights.cell_cost[size_t(i)] != gpu::kImpassable; });
  if (m.src) m.field = gpu::MakeShortestPathSolver("cpu-dial", nullptr)->Solve(m.weights, *m.src);
}

GridRoutes::~GridRoutes() = default;
GridRoutes::GridRoutes(GridRoutes&&) noexcept = default;
GridRoutes& GridRoutes::operator=(GridRoutes&&) noexcept = default;

std::vector<uint8_t> GridRoutes::ClearIn(const std::vector<WorldState>& states,
                                         const World* moving) const {
  const Impl& m = *impl_;
  gpu::OccupancyGrid swept = m.occ;
  for (const WorldState& gs : states) {
    const gpu::OccupancyGrid o =
        gpu::ComputeOccupancyCpu(moving ? *moving : *m.world, gs, m.geo, m.band);
    for (size_t i = 0; i < o.data.size(); ++i) swept.data[i] |= o.data[i];
  }
  gpu::DistanceField d = m.edt->Compute(swept);
  gpu::BoundByGridEdge(&d);  // as the loop's costmap (Navigator) bounds it
  const double need =
      std::max(m.world->grid.inscribed_radius_m, m.world->robot.footprint_radius_m) +
      m.geo.resolution_m;
  std::vector<uint8_t> clear(d.distance_m.data.size());
  for (size_t i = 0; i < clear.size(); ++i) clear[i] = d.distance_m.data[i] > need;
  return clear;
}

int64_t GridRoutes::ReachableCells() const {
  if (!impl_->src) return 0;
  int64_t n = 0;
  for (const auto d : impl_->field.dist.data) n += d != gpu::kUnreachable;
  return n;
}

std::optional<GridRoute> GridRoutes::To(const Vec2& to,
                                        const std::vector<uint8_t>* goal_clear) const {
  const Impl& m = *impl_;
  if (!m.src) return std::nullopt;
  const auto dst = m.Nearest(to, [&](int i) {
    return m.field.dist.data[size_t(i)] != gpu::kUnreachable &&
           (!goal_clear || (*goal_clear)[size_t(i)]);
  });
  if (!dst) return std::nullopt;
  const std::vector<int> cells = gpu::ExtractPath(m.field, m.weights, *dst);
  if (cells.empty()) return std::nullopt;
  GridRoute route;
  const Eigen::Vector2i tc = m.geo.CellOf(to), sc = m.geo.CellOf(m.from);
  const bool goal_exact = m.geo.Contains(tc.x(), tc.y()) && m.geo.Index(tc.x(), tc.y()) == *dst;
  const bool start_exact = m.geo.Contains(sc.x(), sc.y()) && m.geo.Index(sc.x(), sc.y()) == *m.src;
  route.goal = goal_exact ? to : m.Center(*dst);
  route.goal_snap_m = (route.goal - to).norm();
  route.start_snap_m = start_exact ? 0.0 : (m.Center(*m.src) - m.from).norm();
  std::vector<Vec2> pts{m.from};
  if (!start_exact) pts.push_back(m.Center(*m.src));
  for (size_t i = 1; i + 1 < cells.size(); ++i) pts.push_back(m.Center(cells[i]));
  pts.push_back(route.goal);
  route.path = Simplify(pts);
  return route;
}

std::optional<GridRoute> GridPath(const World& world, const WorldState& state, const Vec2& from,
                                  const Vec2& to, const std::vector<WorldState>& goal_states) {
  const GridRoutes routes(world, state, from);
  if (goal_states.empty()) return routes.To(to, nullptr);
  const std::vector<uint8_t> clear = routes.ClearIn(goal_states);
  return routes.To(to, &clear);
}

std::optional<PoseRoute> FirstReachable(const GridRoutes& routes, const std::vector<Pose2>& poses,
                                        const std::vector<uint8_t>* goal_clear) {
  for (size_t i = 0; i < poses.size(); ++i) {
    if (auto r = routes.To(Vec2(poses[i].x, poses[i].y), goal_clear)) return PoseRoute{i, *r};
  }
  return std::nullopt;
}

World MovingPart(const World& world, int object) {
  const int joint = world.objects[size_t(object)].joint;
  // A link moves with the object when the chain of joints above it passes the object's joint.
  std::vector<uint8_t> moves(world.links.size(), 0);
  for (size_t l = 0; l < world.links.size(); ++l) {
    for (int jn = world.links[l].parent_joint; jn >= 0 && !moves[l];
         jn = world.links[size_t(world.joints[size_t(jn)].parent_link)].parent_joint) {
      moves[l] = jn == joint;
    }
  }
  // The kinematics stay (link poses); only the moving geometry and its meshes are kept.
  World part = world;
  part.geometries.clear();
  part.meshes.clear();
  part.rois.clear();
  for (const Geometry& g : world.geometries) {
    if (!moves[size_t(g.link)] || g.role != GeometryRole::kObstacle) continue;
    Geometry kept = g;
    kept.mesh = int(part.meshes.size());
    part.meshes.push_back(world.meshes[size_t(g.mesh)]);
    part.geometries.push_back(kept);
  }
  return part;
}

std::vector<WorldState> MotionSweep(const WorldState& state, int object, double target,
                                    int samples) {
  std::vector<WorldState> sweep;
  const double from = state.articulation[size_t(object)];
  for (int k = 1; k <= samples; ++k) {
    WorldState ws = state;
    ws.articulation[size_t(object)] = from + (target - from) * k / double(samples);
    sweep.push_back(ws);
  }
  return sweep;
}

}  // namespace articover::planner
