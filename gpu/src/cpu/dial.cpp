// Dial's bucket queue (circular buckets over integer distances), exact for integer weights.
//
// Bucket b holds the cells whose tentative distance d has d / width == b (mod the ring size).
// With width <= the minimum edge weight, relaxing any cell of the lowest non-empty bucket i
// yields d >= i * width + width, i.e. a later bucket; so bucket i never grows while it is being
// processed and all of its current labels are final (Dinitz). Width 1 is classic Dial.
// Labels span at most [i * width, (i + 1) * width + max_edge), so a ring of
// max_edge / width + 2 buckets (rounded up to a power of two) never wraps onto a bucket that
// still holds entries.
#include <algorithm>
#include <cstdint>
#include <vector>

#include "articover/core/error.h"
#include "cpu/cpu_backends.h"
#include "cpu/padded_grid.h"

namespace articover::gpu::cpu {

PathField DialSolver::Solve(const EdgeWeights& weights, int source_cell) {
  ValidateSolveInput(weights, source_cell);
  detail::PaddedGrid g(weights, ws_);
  int32_t* const dist = g.dist.data();
  const int32_t* const cost = g.cost.data();

  const int32_t min_edge = std::min(weights.straight, weights.diagonal);  // cell_cost >= 0
  const int32_t max_edge = std::max(weights.straight, weights.diagonal) + g.max_cell_cost;
  int32_t width = bucket_width_ > 0 ? std::min(bucket_width_, min_edge) : min_edge;
  ARTICOVER_CHECK(width >= 1);
  // A power of two >= max_edge / width + 2, so the ring index is a mask, not a modulo.
  int64_t ring = 1;
  while (ring < static_cast<int64_t>(max_edge) / width + 2) ring *= 2;
  const uint32_t mask = static_cast<uint32_t>(ring - 1);
  const uint32_t uwidth = static_cast<uint32_t>(width);
  std::vector<std::vector<int32_t>>& buckets = ws_.buckets;
  buckets.resize(static_cast<size_t>(ring));
  for (auto& b : buckets) b.clear();  // (empty after a completed solve; cleared after a throw)
  // Settled flags: with width > 1 a cell can be queued twice in one bucket (improved within it).
  std::vector<uint8_t>& done = ws_.done;
  done.assign(g.dist.size(), 0);

  const int32_t src = g.Padded(source_cell, weights.geometry.width);
  dist[src] = 0;
  buckets[0].push_back(src);
  int64_t pending = 1;
  int64_t slot = 0;  // current bucket index in the ring
  while (pending > 0) {
    std::vector<int32_t>& bucket = buckets[static_cast<size_t>(slot)];
    if (bucket.empty()) {
      slot = slot + 1 == ring ? 0 : slot + 1;
      continue;
    }
    // New entries always go to later buckets, so `bucket` does not change while we iterate.
    for (size_t j = 0; j < bucket.size(); ++j) {
      const int32_t u = bucket[j];
      // Labels only decrease, so an entry whose cell has a lower label now was settled in an
      // earlier bucket already: the done flag covers stale entries too.
      if (done[u]) continue;
      done[u] = 1;
      const int32_t du = dist[u];
      for (int k = 0; k < 8; ++k) {
        const int32_t v = u + g.offset[k];
        const int32_t c = cost[v];
        if (c < 0) continue;
        const int32_t nd = du + g.step[k] + c;  // < kUnreachable: ValidateSolveInput's bound
        if (nd < dist[v]) {
          dist[v] = nd;
          buckets[(static_cast<uint32_t>(nd) / uwidth) & mask].push_back(v);
          ++pending;
        }
      }
    }
    pending -= static_cast<int64_t>(bucket.size());
    bucket.clear();
    slot = slot + 1 == ring ? 0 : slot + 1;
  }
  return g.Unpad(weights, source_cell);
}

}  // namespace articover::gpu::cpu
