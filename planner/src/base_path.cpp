// OMPL base-path validation (see base_path.h for the model and the determinism argument).
#include "articover/planner/base_path.h"

#include <ompl/base/MotionValidator.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/datastructures/NearestNeighborsLinear.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>

namespace articover::planner {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

bool CellPassable(const gpu::Grid<uint8_t>& nav2, int x, int y) {
  return nav2.geometry.Contains(x, y) && nav2.at(x, y) < kInscribedCost;
}

bool PointValid(const gpu::Grid<uint8_t>& nav2, const Eigen::Vector2d& p) {
  const Eigen::Vector2i c = nav2.geometry.CellOf(p);
  return CellPassable(nav2, c.x(), c.y());
}

class CostmapValidity : public ob::StateValidityChecker {
 public:
  CostmapValidity(const ob::SpaceInformationPtr& si, const gpu::Costmap& cm)
      : ob::StateValidityChecker(si), cm_(cm) {
    specs_.clearanceComputationType = ob::StateValidityCheckerSpecs::EXACT;
  }
  bool isValid(const ob::State* s) const override { return PointValid(cm_.nav2, Point(s)); }
  double clearance(const ob::State* s) const override {
    const Eigen::Vector2i c = cm_.nav2.geometry.CellOf(Point(s));
    if (!cm_.nav2.geometry.Contains(c.x(), c.y())) return 0.0;
    const float d = cm_.distance.distance_m.at(c.x(), c.y());
    return std::isfinite(d) ? double(d) : std::numeric_limits<double>::max();
  }
  static Eigen::Vector2d Point(const ob::State* s) {
    const auto* v = s->as<ob::RealVectorStateSpace::StateType>();
    return {v->values[0], v->values[1]};
  }

 private:
  const gpu::Costmap& cm_;
};

/// Exact: every cell the segment touches must be passable.
class ExactMotionValidator : public ob::MotionValidator {
 public:
  ExactMotionValidator(const ob::SpaceInformationPtr& si, const gpu::Grid<uint8_t>& nav2)
      : ob::MotionValidator(si), nav2_(nav2) {}
  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    const bool ok = SegmentValid(nav2_, CostmapValidity::Point(s1), CostmapValidity::Point(s2));
    if (ok) {
      ++valid_;
    } else {
      ++invalid_;
    }
    return ok;
  }
  bool checkMotion(const ob::State* s1, const ob::State* s2,
                   std::pair<ob::State*, double>& last_valid) const override {
    // Bisect for the last valid point (used by some planners; RRTConnect uses the plain one).
    if (checkMotion(s1, s2)) return true;
    const Eigen::Vector2d a = CostmapValidity::Point(s1), b = CostmapValidity::Point(s2);
    double lo = 0.0, hi = 1.0;
    for (int i = 0; i < 30; ++i) {
      const double mid = 0.5 * (lo + hi);
      if (SegmentValid(nav2_, a, a + mid * (b - a))) {
        lo = mid;
      } else {
        hi = mid;
      }
    }
    if (last_valid.first != nullptr)
      si_->getStateSpace()->interpolate(s1, s2, lo, last_valid.first);
    last_valid.second = lo;
    return false;
  }

 private:
  const gpu::Grid<uint8_t>& nav2_;
};

class SeededSampler : public ob::RealVectorStateSampler {
 public:
  SeededSampler(const ob::StateSpace* space, uint32_t seed) : ob::RealVectorStateSampler(space) {
    rng_.setLocalSeed(seed);
  }
};

class SeededRRTConnect : public og::RRTConnect {
 public:
  SeededRRTConnect(const ob::SpaceInformationPtr& si, uint32_t seed) : og::RRTConnect(si) {
    rng_.setLocalSeed(seed);
    setNearestNeighbors<ompl::NearestNeighborsLinear>();  // no randomised pivots (GNAT)
  }
};

class SeededSimplifier : public og::PathSimplifier {
 public:
  SeededSimplifier(const ob::SpaceInformationPtr& si, uint32_t seed) : og::PathSimplifier(si) {
    rng_.setLocalSeed(seed);
  }
};

uint32_t Seed32(uint64_t seed, uint64_t salt) {
  uint64_t z = seed + 0x9e3779b97f4a7c15ULL * (salt + 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  z ^= z >> 31;
  const uint32_t s = uint32_t(z ^ (z >> 32));
  return s == 0 ? 1u : s;  // OMPL ignores seed 0
}

std::vector<Eigen::Vector2d> ToPoints(const og::PathGeometric& p) {
  std::vector<Eigen::Vector2d> out;
  for (size_t i = 0; i < p.getStateCount(); ++i)
    out.push_back(CostmapValidity::Point(p.getState(i)));
  return out;
}

bool AllSegmentsValid(const gpu::Grid<uint8_t>& nav2, const std::vector<Eigen::Vector2d>& pts) {
  for (size_t i = 0; i + 1 < pts.size(); ++i) {
    if (!SegmentValid(nav2, pts[i], pts[i + 1])) return false;
  }
  return !pts.empty() && PointValid(nav2, pts.front()) && PointValid(nav2, pts.back());
}

/// Nearest passable cell centre within radius (Euclidean, ties by lowest index).
bool Escape(const gpu::Grid<uint8_t>& nav2, const Eigen::Vector2d& p, double radius_m,
            Eigen::Vector2d* out) {
  const gpu::GridGeometry& g = nav2.geometry;
  const int r = int(std::ceil(radius_m / g.resolution_m)) + 1;
  const Eigen::Vector2i c = g.CellOf(p);
  double best = std::numeric_limits<double>::infinity();
  for (int y = c.y() - r; y <= c.y() + r; ++y) {
    for (int x = c.x() - r; x <= c.x() + r; ++x) {
      if (!CellPassable(nav2, x, y)) continue;
      const double d = (g.CellCenter(x, y) - p).norm();
      if (d <= radius_m && d < best) {
        best = d;
        *out = g.CellCenter(x, y);
      }
    }
  }
  return std::isfinite(best);
}

}  // namespace

bool SegmentValid(const gpu::Grid<uint8_t>& nav2, const Eigen::Vector2d& a_m,
                  const Eigen::Vector2d& b_m) {
  const gpu::GridGeometry& g = nav2.geometry;
  const Eigen::Vector2d a = (a_m - g.origin_m) / g.resolution_m;
  const Eigen::Vector2d b = (b_m - g.origin_m) / g.resolution_m;
  constexpr double kEps = 1e-9;  // touching a cell's boundary counts as entering it
  const int x0 = int(std::floor(std::min(a.x(), b.x()) - kEps));
  const int x1 = int(std::floor(std::max(a.x(), b.x()) + kEps));
  for (int x = x0; x <= x1; ++x) {
    // The part of the segment with u in [x, x+1] (closed).
    double ylo, yhi;
    const double dx = b.x() - a.x();
    if (std::abs(dx) < 1e-15) {
      ylo = std::min(a.y(), b.y());
      yhi = std::max(a.y(), b.y());
    } else {
      double t0 = (x - kEps - a.x()) / dx, t1 = (x + 1 + kEps - a.x()) / dx;
      if (t0 > t1) std::swap(t0, t1);
      t0 = std::max(t0, 0.0);
      t1 = std::min(t1, 1.0);
      if (t0 > t1) continue;
      const double ya = a.y() + t0 * (b.y() - a.y()), yb = a.y() + t1 * (b.y() - a.y());
      ylo = std::min(ya, yb);
      yhi = std::max(ya, yb);
    }
    const int y0 = int(std::floor(ylo - kEps)), y1 = int(std::floor(yhi + kEps));
    for (int y = y0; y <= y1; ++y) {
      if (!CellPassable(nav2, x, y)) return false;
    }
  }
  return true;
}

double PolylineLength(const std::vector<Eigen::Vector2d>& path_m) {
  double l = 0.0;
  for (size_t i = 0; i + 1 < path_m.size(); ++i) l += (path_m[i + 1] - path_m[i]).norm();
  return l;
}

BasePath PlanBasePath(const gpu::Costmap& costmap, const Eigen::Vector2d& start_m,
                      const Eigen::Vector2d& goal_m, const BasePathParams& params) {
  static std::once_flag quiet;
  std::call_once(quiet, [] { ompl::msg::setLogLevel(ompl::msg::LOG_ERROR); });

  BasePath out;
  const gpu::Grid<uint8_t>& nav2 = costmap.nav2;
  const gpu::GridGeometry& g = nav2.geometry;
  if (!PointValid(nav2, goal_m)) {
    out.status = "Invalid goal state";
    out.events.push_back("goal is off the grid or on a lethal/inscribed cell");
    return out;
  }
  Eigen::Vector2d start = start_m;
  if (!PointValid(nav2, start_m)) {
    Eigen::Vector2d e = start_m;
    if (!Escape(nav2, start_m, params.escape_radius_m, &e)) {
      out.status = "Invalid start state";
      out.events.push_back("start is on a lethal/inscribed cell and no passable cell is within " +
                           std::to_string(params.escape_radius_m) + " m");
      return out;
    }
    out.escaped = true;
    out.events.push_back("start on an impassable cell: escaped " +
                         std::to_string((e - start_m).norm()) + " m to the nearest passable cell");
    start = e;
  }

  auto space = std::make_shared<ob::RealVectorStateSpace>(2);
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, g.origin_m.x());
  bounds.setLow(1, g.origin_m.y());
  bounds.setHigh(0, g.origin_m.x() + g.width * g.resolution_m);
  bounds.setHigh(1, g.origin_m.y() + g.height * g.resolution_m);
  space->setBounds(bounds);
  const uint32_t sampler_seed = Seed32(params.seed, 1);
  space->setStateSamplerAllocator([sampler_seed](const ob::StateSpace* s) {
    return std::make_shared<SeededSampler>(s, sampler_seed);
  });
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker(std::make_shared<CostmapValidity>(si, costmap));
  si->setMotionValidator(std::make_shared<ExactMotionValidator>(si, nav2));
  si->setup();

  ob::ScopedState<> s(space), t(space);
  s[0] = start.x();
  s[1] = start.y();
  t[0] = goal_m.x();
  t[1] = goal_m.y();
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  pdef->setStartAndGoalStates(s, t, params.goal_tolerance_m);

  std::vector<Eigen::Vector2d> pts;
  if (si->checkMotion(s.get(), t.get())) {
    // The straight line is valid: that is what RRTConnect + shortcutting would return.
    out.status = "Exact solution";
    out.events.push_back("straight segment valid (OMPL motion validator); RRTConnect skipped");
    pts = {start, goal_m};
  } else {
    auto planner = std::make_shared<SeededRRTConnect>(si, Seed32(params.seed, 2));
    planner->setProblemDefinition(pdef);
    planner->setup();
    const ob::PlannerStatus st = planner->solve(
        ob::plannerOrTerminationCondition(ob::timedPlannerTerminationCondition(params.time_s),
                                          ob::exactSolnPlannerTerminationCondition(pdef)));
    out.status = st.asString();
    if (st != ob::PlannerStatus::EXACT_SOLUTION) return out;
    auto* path = pdef->getSolutionPath()->as<og::PathGeometric>();
    const std::vector<Eigen::Vector2d> raw = ToPoints(*path);
    SeededSimplifier simp(si, Seed32(params.seed, 3));
    simp.reduceVertices(*path);
    simp.collapseCloseVertices(*path);
    simp.shortcutPath(*path);
    simp.reduceVertices(*path);
    pts = ToPoints(*path);
    if (!AllSegmentsValid(nav2, pts)) {
      out.events.push_back("simplified path failed the exact re-check; using the raw path");
      pts = raw;
    }
  }
  if (!AllSegmentsValid(nav2, pts)) {
    out.status = "Approximate solution";
    out.events.push_back("OMPL path failed the exact re-check");
    return out;
  }
  if (out.escaped) pts.insert(pts.begin(), start_m);
  out.path_m = std::move(pts);
  out.length_m = PolylineLength(out.path_m);
  out.solved = true;
  return out;
}

}  // namespace articover::planner
