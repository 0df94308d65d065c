// Eq. 1 edge weights in integer fixed point, the metres view of a PathField, path extraction.
#include "articover/gpu/shortest_path.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "articover/core/error.h"
#include "articover/gpu/costmap.h"
#include "cpu/cpu_backends.h"

namespace articover::gpu {

EdgeWeights MakeEdgeWeights(const Grid<uint8_t>& nav2, double inflation_weight) {
  const GridGeometry& g = nav2.geometry;
  if (!(g.resolution_m > 0.0) || !std::isfinite(g.resolution_m)) {
    throw InputError("", "resolution_m",
                     "must be positive and finite, got " + std::to_string(g.resolution_m));
  }
  // Cell costs are at most round(1e4 * inflation_weight); keep them well inside int32.
  if (!(inflation_weight >= 0.0) || !(inflation_weight <= 1e5)) {
    throw InputError("", "inflation_weight",
                     "must be in [0, 1e5], got " + std::to_string(inflation_weight));
  }
  ARTICOVER_CHECK(static_cast<int64_t>(nav2.data.size()) == g.size());
  EdgeWeights w;
  w.geometry = g;
  // std::llround: round half away from zero.
  const double straight = std::llround(kFixedPointPerMetre * g.resolution_m);
  const double diagonal = std::llround(kFixedPointPerMetre * g.resolution_m * std::sqrt(2.0));
  if (straight < 1 || diagonal > 1e8) {
    throw InputError("", "resolution_m",
                     std::to_string(g.resolution_m) + " m gives a step of " +
                         std::to_string(straight) +
                         " fixed-point units (1e-4 m); need at least 1 and at most 1e8");
  }
  w.straight = static_cast<int32_t>(straight);
  w.diagonal = static_cast<int32_t>(diagonal);
  int32_t lut[256];
  for (int c = 0; c < 256; ++c) {
    lut[c] = c <= kMaxFreeCost ? static_cast<int32_t>(std::llround(
                                     kFixedPointPerMetre * inflation_weight * c / kMaxFreeCost))
                               : kImpassable;
  }
  w.cell_cost.resize(nav2.data.size());
  for (size_t i = 0; i < nav2.data.size(); ++i) w.cell_cost[i] = lut[nav2.data[i]];
  // Overflow safety: every label of every solver (Dijkstra, Dial, Bellman-Ford) is the cost of a
  // simple path, at most sum over passable cells of (diagonal + cell_cost); that plus one more
  // edge must stay below kUnreachable (INT32_MAX) so dist + w never overflows.
  const int64_t bound = cpu::MaxPathCostBound(w) + w.diagonal + lut[kMaxFreeCost];
  if (bound >= static_cast<int64_t>(kUnreachable)) {
    throw InputError("", "inflation_weight",
                     "path costs on this " + std::to_string(g.width) + " x " +
                         std::to_string(g.height) + " grid could reach " + std::to_string(bound) +
                         " fixed-point units (1e-4 m), beyond int32; use a smaller grid, a "
                         "coarser resolution or a smaller inflation_weight");
  }
  return w;
}

Grid<float> PathField::ToMetres() const {
  Grid<float> m(dist.geometry, std::numeric_limits<float>::infinity());
  for (size_t i = 0; i < dist.data.size(); ++i) {
    const int32_t d = dist.data[i];
    if (d != kUnreachable && d >= 0) {
      m.data[i] = static_cast<float>(static_cast<double>(d) / kFixedPointPerMetre);
    }
  }
  return m;
}

std::vector<int> ExtractPath(const PathField& field, const EdgeWeights& weights, int target_cell) {
  const GridGeometry& g = field.dist.geometry;
  ARTICOVER_CHECK(static_cast<int64_t>(field.dist.data.size()) == g.size());
  ARTICOVER_CHECK(static_cast<int64_t>(weights.cell_cost.size()) == g.size());
  std::vector<int> path;
  if (target_cell < 0 || target_cell >= g.size()) return path;
  if (field.dist.data[target_cell] == kUnreachable) return path;
  const auto& dist = field.dist.data;
  int c = target_cell;
  path.push_back(c);
  // Each step goes to the predecessor q with dist(q) + w(q -> c) == dist(c), lowest index first
  // (neighbours are scanned in increasing index order). Where the field is not exact for these
  // weights (an approximate backend), the neighbour minimising dist(q) + w(q -> c) among those
  // with a strictly lower dist is taken instead, so the walk still strictly descends.
  while (c != field.source) {
    const int cx = c % g.width, cy = c / g.width;
    const int64_t dc = dist[c];
    const int64_t into = weights.cell_cost[c] < 0 ? 0 : weights.cell_cost[c];
    int exact = -1, best = -1;
    int64_t best_val = std::numeric_limits<int64_t>::max();
    for (int dy = -1; dy <= 1 && exact < 0; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if ((dx == 0 && dy == 0) || !g.Contains(cx + dx, cy + dy)) continue;
        const int q = g.Index(cx + dx, cy + dy);
        const int64_t dq = dist[q];
        if (dist[q] == kUnreachable || dq >= dc) continue;
        const int64_t val =
            dq + ((dx != 0 && dy != 0) ? weights.diagonal : weights.straight) + into;
        if (val == dc) {
          exact = q;
          break;
        }
        if (val < best_val) {
          best_val = val;
          best = q;
        }
      }
    }
    const int next = exact >= 0 ? exact : best;
    if (next < 0) return {};  // a local minimum that is not the source: no path in this field
    c = next;
    path.push_back(c);
  }
  return {path.rbegin(), path.rend()};
}

int HopDepth(const PathField& field, const EdgeWeights& weights) {
  const GridGeometry& g = field.dist.geometry;
  ARTICOVER_CHECK(static_cast<int64_t>(field.dist.data.size()) == g.size());
  ARTICOVER_CHECK(static_cast<int64_t>(weights.cell_cost.size()) == g.size());
  const auto& dist = field.dist.data;
  // Every edge weight is positive, so increasing distance is a topological order of the
  // shortest-path DAG; ties (equal distances) cannot be predecessors of each other.
  std::vector<int> order;
  for (int c = 0; c < static_cast<int>(g.size()); ++c) {
    if (dist[c] != kUnreachable) order.push_back(c);
  }
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return dist[a] < dist[b]; });
  std::vector<int> hops(static_cast<size_t>(g.size()), -1);
  int depth = 0;
  for (int c : order) {
    if (c == field.source) {
      hops[c] = 0;
      continue;
    }
    const int cx = c % g.width, cy = c / g.width;
    const int64_t into = weights.cell_cost[c] < 0 ? 0 : weights.cell_cost[c];
    int best = -1;
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if ((dx == 0 && dy == 0) || !g.Contains(cx + dx, cy + dy)) continue;
        const int q = g.Index(cx + dx, cy + dy);
        if (hops[q] < 0) continue;  // unreachable, or not before c in the order
        const int64_t w = ((dx != 0 && dy != 0) ? weights.diagonal : weights.straight) + into;
        if (int64_t(dist[q]) + w == int64_t(dist[c]) && (best < 0 || hops[q] < best)) {
          best = hops[q];
        }
      }
    }
    if (best < 0) {
      throw InputError("", "distance field",
                       "not exact for these weights: cell " + std::to_string(c) +
                           " has no neighbour on a shortest path to it");
    }
    hops[c] = best + 1;
    depth = std::max(depth, hops[c]);
  }
  return depth;
}

}  // namespace articover::gpu
