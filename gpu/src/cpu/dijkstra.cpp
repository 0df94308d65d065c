// Dijkstra with a binary heap and lazy deletion: the textbook oracle for every other solver.
#include <algorithm>
#include <cstdint>
#include <functional>
#include <vector>

#include "cpu/cpu_backends.h"
#include "cpu/padded_grid.h"

namespace articover::gpu::cpu {

PathField DijkstraSolver::Solve(const EdgeWeights& weights, int source_cell) {
  ValidateSolveInput(weights, source_cell);
  detail::PaddedGrid g(weights, ws_);
  int32_t* const dist = g.dist.data();
  const int32_t* const cost = g.cost.data();

  // Heap entries pack (distance, padded cell) into one uint64 so the comparison is one integer
  // compare; a popped entry whose distance is no longer the cell's is stale and skipped.
  std::vector<uint64_t>& heap = ws_.heap;
  heap.clear();
  const auto key = [](int32_t d, int32_t cell) {
    return (static_cast<uint64_t>(static_cast<uint32_t>(d)) << 32) | static_cast<uint32_t>(cell);
  };
  const int32_t src = g.Padded(source_cell, weights.geometry.width);
  dist[src] = 0;
  heap.push_back(key(0, src));
  const std::greater<uint64_t> cmp;
  while (!heap.empty()) {
    std::pop_heap(heap.begin(), heap.end(), cmp);
    const uint64_t top = heap.back();
    heap.pop_back();
    const int32_t u = static_cast<int32_t>(top & 0xffffffffu);
    const int32_t du = static_cast<int32_t>(top >> 32);
    if (du != dist[u]) continue;
    for (int k = 0; k < 8; ++k) {
      const int32_t v = u + g.offset[k];
      const int32_t c = cost[v];
      if (c < 0) continue;
      const int32_t nd = du + g.step[k] + c;  // < kUnreachable: ValidateSolveInput's bound
      if (nd < dist[v]) {
        dist[v] = nd;
        heap.push_back(key(nd, v));
        std::push_heap(heap.begin(), heap.end(), cmp);
      }
    }
  }
  return g.Unpad(weights, source_cell);
}

}  // namespace articover::gpu::cpu
