#pragma once
// Internal: the CPU backends of Alg. 1-3, exposed so that tests, benchmarks and the GLES
// backends (which use them as oracles) can construct them directly, without the name factory.
//
//  - EdtDistanceTransform ("cpu-edt"): exact Euclidean distance transform after Felzenszwalb and
//    Huttenlocher (two separable 1D lower-envelope passes over squared integer distances),
//    keeping the nearest obstacle cell through both passes. Deterministic for any thread count.
//  - DijkstraSolver ("cpu-dijkstra"): binary heap with lazy deletion, the textbook oracle.
//  - DialSolver ("cpu-dial"): Dial's bucket queue, exact for integer weights (circular buckets;
//    width 1 fixed-point unit, or by default the minimum edge weight, see below).
// Both solvers give bit-identical dist grids (exact integer arithmetic).
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "articover/gpu/costmap.h"
#include "articover/gpu/grid.h"
#include "articover/gpu/shortest_path.h"

namespace articover::gpu::cpu {

/// Squared EDT in cell units: d2[i] = min over obstacle cells j of |cell(i) - cell(j)|^2 and
/// nearest[i] = such a j (ties: deterministic, the lowest-row-then-lowest-column-envelope
/// winner of the two passes). d2 = INT64_MAX / nearest = -1 where the grid has no obstacle.
/// num_threads <= 0 picks automatically (1 for small grids, up to hardware_concurrency).
struct SquaredEdt {
  std::vector<int64_t> d2;
  std::vector<int32_t> nearest;
};
SquaredEdt ComputeSquaredEdt(const OccupancyGrid& occupancy, int num_threads = 0);

class EdtDistanceTransform : public DistanceTransform {
 public:
  /// num_threads <= 0: automatic (threads only when the grid is large enough to pay).
  explicit EdtDistanceTransform(int num_threads = 0) : num_threads_(num_threads) {}
  std::string name() const override { return "cpu-edt"; }
  /// Not safe to call concurrently on one object (it reuses a scratch buffer between calls).
  DistanceField Compute(const OccupancyGrid& occupancy) override;
  /// Compute into an existing field, reusing its buffers: on this VM a fresh 1024^2 field costs
  /// ~2k page faults per call, more than the transform itself.
  void ComputeInto(const OccupancyGrid& occupancy, DistanceField& field) override;

 private:
  int num_threads_;
  std::vector<int32_t> row_of_;  // pass-1 scratch, kept to avoid page faults on every call
};

/// Throws InputError("", "source", ...) when the source cell is off the grid or impassable;
/// also validates the weights themselves (sizes, positive steps, int32 overflow bound).
void ValidateSolveInput(const EdgeWeights& weights, int source_cell);

/// Largest finite distance any path on this grid can reach (sum over at most size()-1 edges of
/// the maximum edge weight); used for the overflow check.
int64_t MaxPathCostBound(const EdgeWeights& weights);

/// Scratch buffers of a solver, kept between Solve calls so that repeated solves on one grid
/// do not allocate (and page-fault) again. A solver object is therefore not safe to use from
/// two threads at once; use one per thread.
struct SolverWorkspace {
  std::vector<int32_t> cost;  // padded cell costs (one impassable border cell all around)
  std::vector<int32_t> dist;  // padded labels
  std::vector<uint8_t> done;  // Dial: settled flags
  std::vector<uint64_t> heap;
  std::vector<std::vector<int32_t>> buckets;
};

class DijkstraSolver : public ShortestPathSolver {
 public:
  std::string name() const override { return "cpu-dijkstra"; }
  PathField Solve(const EdgeWeights& weights, int source_cell) override;

 private:
  SolverWorkspace ws_;
};

/// Bucket queue over integer distances. With bucket_width = 1 this is Dial's algorithm proper
/// (a circular array of max edge weight + 2 buckets). The default (0) uses the minimum edge
/// weight as the width (Dinitz's variant): every label in the lowest non-empty bucket is then
/// already final (any relaxation from that bucket lands at least one minimum edge weight later,
/// i.e. in a later bucket), so the bucket can be settled in any order and the result is still
/// exact, with ~20 buckets instead of ~10^4 and no scanning of empty unit buckets.
class DialSolver : public ShortestPathSolver {
 public:
  explicit DialSolver(int32_t bucket_width = 0) : bucket_width_(bucket_width) {}
  std::string name() const override { return "cpu-dial"; }
  PathField Solve(const EdgeWeights& weights, int source_cell) override;

 private:
  int32_t bucket_width_;
  SolverWorkspace ws_;
};

/// Brute-force Bellman-Ford (relax every cell's 8 in-edges until nothing changes); slow, only
/// for tests. Returns the number of full sweeps in *sweeps if given.
PathField SolveBellmanFordReference(const EdgeWeights& weights, int source_cell,
                                    int* sweeps = nullptr);

}  // namespace articover::gpu::cpu
