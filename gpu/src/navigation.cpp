// Navigator: occupancy -> distance -> costmap -> edge weights -> shortest paths (navigation.h).
#include "articover/gpu/navigation.h"

#include <chrono>
#include <cmath>
#include <limits>

#include "articover/core/error.h"
#include "articover/gpu/context.h"
#include "auto_backend.h"

namespace articover::gpu {
namespace {

using Clock = std::chrono::steady_clock;

double Ms(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

std::string Num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.3f", v);
  return buf;
}

}  // namespace

struct Navigator::Impl {
  GlContext* gl = nullptr;
  std::unique_ptr<OccupancyRenderer> renderer;
  std::unique_ptr<DistanceTransform> distance;
  BackendChoice distance_choice;
  std::unique_ptr<ShortestPathSolver> solver;  // created on first use
  BackendChoice path_choice;
  NavigationParams params;
};

double NavigationMaps::PathMetres(int cell) const {
  if (paths.source < 0 || cell < 0 || cell >= static_cast<int>(paths.dist.data.size())) {
    return std::numeric_limits<double>::infinity();
  }
  const int32_t d = paths.dist.data[static_cast<size_t>(cell)];
  if (d == kUnreachable) return std::numeric_limits<double>::infinity();
  return d / kFixedPointPerMetre;
}

bool NavigationMaps::Reachable(int cell) const { return std::isfinite(PathMetres(cell)); }

Eigen::Vector2i ResolveSourceCell(const Grid<uint8_t>& nav2, const Eigen::Vector2d& from_m,
                                  SourceMode mode, double snap_radius_m, std::string* note) {
  const GridGeometry& g = nav2.geometry;
  const Eigen::Vector2i c = g.CellOf(from_m);
  // Appended piecewise: "(" + std::string&& trips GCC 12's -Wrestrict false positive.
  std::string where = "(";
  where += Num(from_m.x());
  where += ", ";
  where += Num(from_m.y());
  where += ") m";
  if (!g.Contains(c.x(), c.y())) {
    const Eigen::Vector2d hi = g.origin_m + g.resolution_m * Eigen::Vector2d(g.width, g.height);
    throw InputError("", "start",
                     where + " is off the map [" + Num(g.origin_m.x()) + ", " + Num(hi.x()) +
                         "] x [" + Num(g.origin_m.y()) + ", " + Num(hi.y()) + "] m");
  }
  const uint8_t v = nav2.at(c.x(), c.y());
  if (v <= kMaxFreeCost) return c;
  const std::string why =
      v == kLethalCost ? "inside an obstacle" : "within the inscribed radius of an obstacle";
  if (mode == SourceMode::kStrict) {
    throw InputError("", "start", where + " is " + why + " (nav2 cost " + std::to_string(v) + ")");
  }
  const int r = static_cast<int>(std::ceil(snap_radius_m / g.resolution_m));
  double best_d2 = std::numeric_limits<double>::infinity();
  Eigen::Vector2i best(-1, -1);
  for (int dy = -r; dy <= r; ++dy) {
    for (int dx = -r; dx <= r; ++dx) {
      const int x = c.x() + dx, y = c.y() + dy;
      if (!g.Contains(x, y) || nav2.at(x, y) > kMaxFreeCost) continue;
      const double d2 = (g.CellCenter(x, y) - from_m).squaredNorm();
      if (d2 > snap_radius_m * snap_radius_m) continue;
      if (d2 < best_d2 || (d2 == best_d2 && g.Index(x, y) < g.Index(best.x(), best.y()))) {
        best_d2 = d2;
        best = {x, y};
      }
    }
  }
  if (best.x() < 0) {
    throw InputError(
        "", "start",
        where + " is " + why + " and no passable cell lies within " + Num(snap_radius_m) + " m");
  }
  if (note != nullptr) {
    *note = "start " + where + " is " + why + "; snapped to cell (" + std::to_string(best.x()) +
            ", " + std::to_string(best.y()) + ") " + Num(std::sqrt(best_d2)) + " m away";
  }
  return best;
}

Navigator::Navigator(GlContext* gl, const World& world, const NavigationParams& params)
    : world_(&world), impl_(std::make_unique<Impl>()) {
  impl_->gl = gl;
  impl_->params = params;
  const double res = params.resolution_m > 0.0 ? params.resolution_m : world.grid.resolution_m;
  geometry_ = MakeGridGeometry(world, res);
  inflation_.inscribed_radius_m = world.grid.inscribed_radius_m;
  inflation_.inflation_radius_m = world.grid.inflation_radius_m;
  inflation_.cost_scaling_factor = world.grid.cost_scaling_factor;
  if (gl != nullptr) {
    const int limit = gl->caps().max_texture_size;
    if (geometry_.width > limit || geometry_.height > limit) {
      throw InputError(world.source.string(), "resolution",
                       "a grid of " + std::to_string(geometry_.width) + " x " +
                           std::to_string(geometry_.height) + " cells at " + Num(res) +
                           " m exceeds GL_MAX_TEXTURE_SIZE " + std::to_string(limit) + " of " +
                           gl->caps().renderer + "; use a coarser resolution");
    }
    impl_->renderer = std::make_unique<OccupancyRenderer>(gl, world);
  }
  impl_->distance_choice = ResolveDistanceBackend(params.distance_backend, gl, geometry_.width,
                                                  geometry_.height, inflation_.inflation_radius_m);
  impl_->distance =
      MakeDistanceTransform(impl_->distance_choice.name, gl, inflation_.inflation_radius_m);
}

Navigator::~Navigator() = default;

NavigationMaps Navigator::ComputeCostmap(const WorldState& state) {
  NavigationMaps m;
  m.geometry = geometry_;
  auto t0 = Clock::now();
  if (impl_->renderer) {
    m.occupancy = impl_->renderer->Render(state, geometry_);
    m.occupancy_backend = "gles-raster";
  } else {
    m.occupancy = ComputeOccupancyCpu(*world_, state, geometry_, RobotHeightBand(*world_));
    m.occupancy_backend = "cpu-raster";
  }
  auto t1 = Clock::now();
  m.timings_ms.emplace_back("occupancy", Ms(t0, t1));
  DistanceField field = impl_->distance->Compute(m.occupancy);
  auto t2 = Clock::now();
  m.timings_ms.emplace_back("distance", Ms(t1, t2));
  // The grid covers the reachable region only: the footprint stays inside it.
  m.costmap =
      MakeCostmap(std::move(field), inflation_, impl_->distance->name(), GridEdge::kObstacle);
  m.weights = MakeEdgeWeights(m.costmap.nav2, world_->costs.inflation_weight);
  auto t3 = Clock::now();
  m.timings_ms.emplace_back("costmap_cpu", Ms(t2, t3));
  m.distance_backend = impl_->distance->name();
  m.distance_reason = impl_->distance_choice.reason;
  return m;
}

NavigationMaps Navigator::Compute(const WorldState& state, const Eigen::Vector2d& from_m,
                                  SourceMode mode) {
  NavigationMaps m = ComputeCostmap(state);
  m.requested_cell = geometry_.CellOf(from_m);
  m.source_cell = ResolveSourceCell(m.costmap.nav2, from_m, mode, world_->robot.footprint_radius_m,
                                    &m.snap_note);
  m.snapped = m.source_cell != m.requested_cell;
  if (!impl_->solver) {
    impl_->path_choice =
        ResolvePathBackend(impl_->params.path_backend, impl_->gl, geometry_.width, geometry_.height,
                           impl_->params.path_candidates, world_->costs.inflation_weight);
    impl_->solver = MakeShortestPathSolver(impl_->path_choice.name, impl_->gl);
  }
  auto t0 = Clock::now();
  m.paths = impl_->solver->Solve(m.weights, geometry_.Index(m.source_cell.x(), m.source_cell.y()));
  m.timings_ms.emplace_back("path", Ms(t0, Clock::now()));
  m.path_backend = impl_->solver->name();
  m.backend_reason = impl_->path_choice.reason;
  return m;
}

}  // namespace articover::gpu
