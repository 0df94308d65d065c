// Shared input checks of the shortest-path solvers, and the brute-force Bellman-Ford oracle.
#include <algorithm>
#include <cstdint>
#include <limits>
#include <string>

#include "articover/core/error.h"
#include "cpu/cpu_backends.h"

namespace articover::gpu::cpu {

int64_t MaxPathCostBound(const EdgeWeights& weights) {
  // Every label a label-correcting solver holds is the cost of a simple path: at most one edge
  // into each passable cell, each costing at most diagonal + cell_cost(cell).
  const int64_t step = std::max(weights.straight, weights.diagonal);
  int64_t bound = 0;
  for (const int32_t c : weights.cell_cost) {
    if (c >= 0) bound += step + c;
  }
  return bound;
}

namespace {

int64_t MaxEdgeWeight(const EdgeWeights& weights) {
  int32_t max_cost = 0;
  for (const int32_t c : weights.cell_cost) max_cost = std::max(max_cost, c);
  return static_cast<int64_t>(std::max(weights.straight, weights.diagonal)) + max_cost;
}

}  // namespace

void ValidateSolveInput(const EdgeWeights& weights, int source_cell) {
  const GridGeometry& g = weights.geometry;
  if (g.width <= 0 || g.height <= 0 || static_cast<int64_t>(weights.cell_cost.size()) != g.size()) {
    throw InputError("", "weights",
                     "cell_cost has " + std::to_string(weights.cell_cost.size()) +
                         " entries for a " + std::to_string(g.width) + " x " +
                         std::to_string(g.height) + " grid");
  }
  if (weights.straight <= 0 || weights.diagonal <= 0) {
    throw InputError("", "weights",
                     "step weights must be positive (straight " + std::to_string(weights.straight) +
                         ", diagonal " + std::to_string(weights.diagonal) + ")");
  }
  for (const int32_t c : weights.cell_cost) {
    if (c < 0 && c != kImpassable) {
      throw InputError("", "weights", "negative cell cost " + std::to_string(c));
    }
  }
  // dist + w must stay below kUnreachable for every label (see MaxPathCostBound).
  const int64_t bound = MaxPathCostBound(weights) + MaxEdgeWeight(weights);
  if (bound >= static_cast<int64_t>(kUnreachable)) {
    throw InputError("", "weights",
                     "path costs could reach " + std::to_string(bound) +
                         " fixed-point units, beyond int32 (grid too large or inflation_weight "
                         "too high)");
  }
  if (source_cell < 0 || source_cell >= g.size()) {
    throw InputError("", "source",
                     "cell " + std::to_string(source_cell) + " is off the " +
                         std::to_string(g.width) + " x " + std::to_string(g.height) + " grid");
  }
  if (weights.cell_cost[source_cell] < 0) {
    const int x = source_cell % g.width;
    const int y = source_cell / g.width;
    throw InputError("", "source",
                     "cell " + std::to_string(source_cell) + " (" + std::to_string(x) + ", " +
                         std::to_string(y) + ") is impassable (lethal or inscribed cost)");
  }
}

PathField SolveBellmanFordReference(const EdgeWeights& weights, int source_cell, int* sweeps) {
  ValidateSolveInput(weights, source_cell);
  const GridGeometry& g = weights.geometry;
  const int64_t inf = std::numeric_limits<int64_t>::max();
  std::vector<int64_t> dist(static_cast<size_t>(g.size()), inf);
  dist[source_cell] = 0;
  int n_sweeps = 0;
  bool changed = true;
  while (changed) {
    changed = false;
    ++n_sweeps;
    for (int y = 0; y < g.height; ++y) {
      for (int x = 0; x < g.width; ++x) {
        const int p = g.Index(x, y);
        if (weights.cell_cost[p] < 0) continue;
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dx = -1; dx <= 1; ++dx) {
            if (dx == 0 && dy == 0) continue;
            if (!g.Contains(x + dx, y + dy)) continue;
            const int q = g.Index(x + dx, y + dy);
            if (dist[q] == inf) continue;
            const int64_t step = (dx != 0 && dy != 0) ? weights.diagonal : weights.straight;
            const int64_t d = dist[q] + step + weights.cell_cost[p];
            if (d < dist[p]) {
              dist[p] = d;
              changed = true;
            }
          }
        }
      }
    }
  }
  PathField field;
  field.source = source_cell;
  field.dist = Grid<int32_t>(g, kUnreachable);
  for (size_t i = 0; i < dist.size(); ++i) {
    if (dist[i] != inf) {
      ARTICOVER_CHECK(dist[i] < kUnreachable);
      field.dist.data[i] = static_cast<int32_t>(dist[i]);
    }
  }
  if (sweeps) *sweeps = n_sweeps;
  return field;
}

}  // namespace articover::gpu::cpu
