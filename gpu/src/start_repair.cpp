// Start repair (start_repair.h): the reachable floor by BFS, then the nearest of its cells.
#include "articover/gpu/start_repair.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "articover/core/error.h"
#include "articover/core/pricing.h"
#include "articover/gpu/navigation.h"

namespace articover::gpu {
namespace {

std::string Num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.3f", v);
  return buf;
}

std::string Point(const Eigen::Vector2d& p) {
  // Appended piecewise: "(" + std::string&& trips GCC 12's -Wrestrict false positive.
  std::string s = "(";
  s += Num(p.x());
  s += ", ";
  s += Num(p.y());
  s += ") m";
  return s;
}

bool Free(const Grid<uint8_t>& nav2, int i) { return nav2.data[size_t(i)] <= kMaxFreeCost; }

// Labels the 8-connected components of free cells (label -1 elsewhere) by BFS in index order,
// so labels and the choice of the largest are deterministic. Returns the largest's label, -1
// when no cell is free.
int LabelFreeComponents(const Grid<uint8_t>& nav2, std::vector<int>& label) {
  const GridGeometry& g = nav2.geometry;
  label.assign(size_t(g.size()), -1);
  std::vector<int> queue;
  int best = -1, next = 0;
  int64_t best_size = 0;
  for (int seed = 0; seed < int(g.size()); ++seed) {
    if (label[size_t(seed)] >= 0 || !Free(nav2, seed)) continue;
    queue.assign(1, seed);
    label[size_t(seed)] = next;
    for (size_t k = 0; k < queue.size(); ++k) {
      const int x = queue[k] % g.width, y = queue[k] / g.width;
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          if (!g.Contains(x + dx, y + dy)) continue;
          const int n = g.Index(x + dx, y + dy);
          if (label[size_t(n)] >= 0 || !Free(nav2, n)) continue;
          label[size_t(n)] = next;
          queue.push_back(n);
        }
      }
    }
    if (int64_t(queue.size()) > best_size) best_size = int64_t(queue.size()), best = next;
    ++next;
  }
  return best;
}

}  // namespace

std::string StartRepair::Line() const {
  return "start " + Point(from_m) + " is " + reason +
         "; starting from the nearest free reachable cell " + Point(to_m) + ", " +
         Num((to_m - from_m).norm()) + " m away";
}

std::optional<StartRepair> FindStartRepair(const Grid<uint8_t>& nav2,
                                           const Eigen::Vector2d& from_m) {
  const GridGeometry& g = nav2.geometry;
  std::vector<int> label;
  const int floor = LabelFreeComponents(nav2, label);
  if (floor < 0) {
    throw InputError("", "start",
                     "the world has no free reachable cell: every cell of the costmap is inside "
                     "an obstacle or its inscribed radius");
  }
  StartRepair r;
  r.from_m = from_m;
  const Eigen::Vector2i c = g.CellOf(from_m);
  if (!g.Contains(c.x(), c.y())) {
    r.reason = "off the map (outside the reachable area)";
  } else {
    const int i = g.Index(c.x(), c.y());
    const uint8_t v = nav2.data[size_t(i)];
    if (v == kLethalCost) {
      r.reason = "inside an obstacle";
    } else if (v > kMaxFreeCost) {
      r.reason = "within the inscribed radius of an obstacle";
    } else if (label[size_t(i)] != floor) {
      r.reason = "in an enclosed free area not connected to the reachable floor";
    } else {
      return std::nullopt;
    }
  }
  double best_d2 = std::numeric_limits<double>::infinity();
  int best = -1;
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      const int i = g.Index(x, y);
      if (label[size_t(i)] != floor) continue;
      const double d2 = (g.CellCenter(x, y) - from_m).squaredNorm();
      if (d2 < best_d2) best_d2 = d2, best = i;  // strict: the lowest index wins a tie
    }
  }
  r.to_m = g.CellCenter(best % g.width, best / g.width);
  return r;
}

std::optional<StartRepair> RepairStart(const World& world, WorldState& state) {
  // No GL context: the CPU backends, so that the repair needs none and gives the same cell on
  // every machine.
  NavigationParams np;
  np.distance_backend = "cpu-edt";
  Navigator nav(nullptr, world, np);
  const NavigationMaps m = nav.ComputeCostmap(state);
  std::optional<StartRepair> r;
  try {
    r = FindStartRepair(m.costmap.nav2, Eigen::Vector2d(state.base.x, state.base.y));
  } catch (const InputError& e) {
    throw InputError(world.source.string(), e.element(), e.problem());
  }
  if (r) state.base.x = r->to_m.x(), state.base.y = r->to_m.y();
  return r;
}

}  // namespace articover::gpu
