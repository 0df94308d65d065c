#pragma once
// Single-source shortest paths on the 8-connected grid (paper Eq. 1, Alg. 2-3).
//
// Edge weight from cell q to its neighbour p, in integer fixed point (units of 1e-4 m, so
// every backend must give identical distances):
//   w(q->p) = step(q,p) + cell_cost(p)
//   step    = round(1e4 * resolution_m)            for the 4 straight neighbours
//           = round(1e4 * resolution_m * sqrt(2))  for the 4 diagonal neighbours
//   cell_cost(p) = round(1e4 * inflation_weight * nav2(p) / 252)   for nav2(p) <= 252
//   nav2(p) in {253, 254}: p is impassable (no edge into it).
// Diagonal moves are allowed whenever the target cell is passable (no corner-cutting rule).
// dist(source) = 0; unreachable cells hold kUnreachable.
// "round" is std::llround (half away from zero). Overflow safety: every label any solver holds
// is the cost of a simple path, at most B = sum over passable cells of (diagonal + cell_cost);
// MakeEdgeWeights (and every CPU solver, for hand-made weights) throws InputError unless
// B + one more edge < INT32_MAX, so dist + w never overflows int32. For 0.05 m cells and
// inflation_weight 1 this allows ~200k cells at full cost 252 and ~3M cells at cost 0.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "articover/gpu/grid.h"

namespace articover::gpu {

class GlContext;

constexpr int32_t kUnreachable = INT32_MAX;
constexpr int32_t kImpassable = -1;
constexpr double kFixedPointPerMetre = 1e4;

struct EdgeWeights {
  GridGeometry geometry;
  int32_t straight = 0;
  int32_t diagonal = 0;
  std::vector<int32_t> cell_cost;  // per cell; kImpassable for lethal/inscribed cells
};

/// Builds the integer weights from a nav2 costmap (0..254).
EdgeWeights MakeEdgeWeights(const Grid<uint8_t>& nav2, double inflation_weight);

struct PathField {
  Grid<int32_t> dist;     // fixed point, kUnreachable where unreachable
  int source = -1;        // cell index
  int iterations = 0;     // relaxation passes (GLES) / 0 for Dijkstra-type solvers
  int global_passes = 0;  // passes with a global synchronisation (compute variants)
  /// Metres-equivalent float copy: dist / 1e4, +inf where unreachable.
  Grid<float> ToMetres() const;
};

class ShortestPathSolver {
 public:
  virtual ~ShortestPathSolver() = default;
  virtual std::string name() const = 0;
  /// Throws InputError if source is off the grid or impassable.
  virtual PathField Solve(const EdgeWeights& weights, int source_cell) = 0;
};

/// Names: "cpu-dijkstra" (binary heap, the textbook oracle), "cpu-dial" (bucket queue),
/// "gles-bf-xfb" (Alg. 2), "gles-bf-flags" (Alg. 3), "gles-bf-tiles" (compute, tiles relaxed to
/// convergence in shared memory). GLES solvers need ctx. Throws InputError for unknown names.
std::unique_ptr<ShortestPathSolver> MakeShortestPathSolver(const std::string& name, GlContext* ctx);

/// Descends the distance field from `target` to the source: the cell sequence source..target
/// (empty if target is unreachable or off the grid). Each step goes to a neighbour q with
/// dist(q) + w(q -> c) == dist(c); ties break by the lowest neighbour index, deterministically.
/// For a field that is not exact for these weights, the neighbour with the smallest
/// dist(q) + w(q -> c) among those with a lower dist is taken (empty if none leads to source).
std::vector<int> ExtractPath(const PathField& field, const EdgeWeights& weights, int target_cell);

/// The hop depth of an exact distance field: the largest, over the reached cells, of the fewest
/// edges on any shortest path from the source to the cell (0 when only the source is reached).
/// Jacobi Bellman-Ford (Alg. 3) has every distance final after exactly that many passes, so it
/// is the pass count of the Bellman-Ford floor (docs/performance.md, "Floors"). Throws
/// InputError if `field` is not exact for `weights` (a reached cell other than the source
/// without a neighbour q such that dist(q) + w(q -> c) == dist(c)).
int HopDepth(const PathField& field, const EdgeWeights& weights);

}  // namespace articover::gpu
