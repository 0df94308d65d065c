// GridPath and MotionSweep (approach.h).
#include "articover/planner/approach.h"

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

std::optional<GridRoute> GridPath(const World& world, const WorldState& state, const Vec2& from,
                                  const Vec2& to, const std::vector<WorldState>& goal_states) {
  const gpu::GridGeometry geo = gpu::MakeGridGeometry(world, world.grid.resolution_m);
  const gpu::HeightBand band = gpu::RobotHeightBand(world);
  const gpu::OccupancyGrid occ = gpu::ComputeOccupancyCpu(world, state, geo, band);
  auto edt = gpu::MakeDistanceTransform("cpu-edt", nullptr);
  gpu::InflationParams infl{world.grid.inscribed_radius_m, world.grid.inflation_radius_m,
                            world.grid.cost_scaling_factor};
  const gpu::Costmap cm = gpu::MakeCostmap(edt->Compute(occ), infl, "cpu-edt");
  const gpu::EdgeWeights w = gpu::MakeEdgeWeights(cm.nav2, world.costs.inflation_weight);
  std::vector<uint8_t> goal_clear;  // 1 = clear in every goal state
  if (!goal_states.empty()) {
    gpu::OccupancyGrid swept = occ;
    for (const WorldState& gs : goal_states) {
      const gpu::OccupancyGrid o = gpu::ComputeOccupancyCpu(world, gs, geo, band);
      for (size_t i = 0; i < o.data.size(); ++i) swept.data[i] |= o.data[i];
    }
    const gpu::DistanceField d = edt->Compute(swept);
    const double need =
        std::max(world.grid.inscribed_radius_m, world.robot.footprint_radius_m) + geo.resolution_m;
    goal_clear.resize(d.distance_m.data.size());
    for (size_t i = 0; i < goal_clear.size(); ++i) goal_clear[i] = d.distance_m.data[i] > need;
  }
  // The nearest cell to p (by centre distance, ties by index) that passes `ok`.
  auto nearest = [&](const Vec2& p, auto ok) -> std::optional<int> {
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
  };
  auto center = [&](int i) { return geo.CellCenter(i % geo.width, i / geo.width); };
  auto passable = [&](int i) { return w.cell_cost[size_t(i)] != gpu::kImpassable; };
  const auto src = nearest(from, passable);
  if (!src) return std::nullopt;
  auto solver = gpu::MakeShortestPathSolver("cpu-dial", nullptr);
  const gpu::PathField field = solver->Solve(w, *src);
  const auto dst = nearest(to, [&](int i) {
    return field.dist.data[size_t(i)] != gpu::kUnreachable &&
           (goal_clear.empty() || goal_clear[size_t(i)]);
  });
  if (!dst) return std::nullopt;
  const std::vector<int> cells = gpu::ExtractPath(field, w, *dst);
  if (cells.empty()) return std::nullopt;
  GridRoute route;
  const Eigen::Vector2i tc = geo.CellOf(to), sc = geo.CellOf(from);
  const bool goal_exact = geo.Contains(tc.x(), tc.y()) && geo.Index(tc.x(), tc.y()) == *dst;
  const bool start_exact = geo.Contains(sc.x(), sc.y()) && geo.Index(sc.x(), sc.y()) == *src;
  route.goal = goal_exact ? to : center(*dst);
  route.goal_snap_m = (route.goal - to).norm();
  route.start_snap_m = start_exact ? 0.0 : (center(*src) - from).norm();
  std::vector<Vec2> pts{from};
  if (!start_exact) pts.push_back(center(*src));
  for (size_t i = 1; i + 1 < cells.size(); ++i) pts.push_back(center(cells[i]));
  pts.push_back(route.goal);
  route.path = Simplify(pts);
  return route;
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
