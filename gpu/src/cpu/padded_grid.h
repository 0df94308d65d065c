#pragma once
// Internal to the CPU solvers: the grid with a one-cell impassable border, so the inner loop of
// Dijkstra / Dial visits the 8 neighbours by fixed index offsets without bounds checks.
#include <algorithm>
#include <cstdint>
#include <vector>

#include "articover/gpu/shortest_path.h"
#include "cpu/cpu_backends.h"

namespace articover::gpu::cpu::detail {

struct PaddedGrid {
  int pw = 0, ph = 0;          // padded width / height (w + 2, h + 2)
  std::vector<int32_t>& cost;  // cell_cost, kImpassable on the border
  std::vector<int32_t>& dist;  // kUnreachable everywhere
  int32_t offset[8] = {};      // neighbour index offsets
  int32_t step[8] = {};        // matching step weights
  int32_t max_cell_cost = 0;

  PaddedGrid(const EdgeWeights& w, SolverWorkspace& ws) : cost(ws.cost), dist(ws.dist) {
    const int gw = w.geometry.width, gh = w.geometry.height;
    pw = gw + 2;
    ph = gh + 2;
    const size_t n = static_cast<size_t>(pw) * ph;
    cost.resize(n);
    dist.assign(n, kUnreachable);
    std::fill(cost.begin(), cost.begin() + pw, kImpassable);
    std::fill(cost.end() - pw, cost.end(), kImpassable);
    for (int y = 0; y < gh; ++y) {
      const int32_t* src = w.cell_cost.data() + static_cast<size_t>(y) * gw;
      int32_t* dst = cost.data() + static_cast<size_t>(y + 1) * pw;
      dst[0] = kImpassable;
      dst[pw - 1] = kImpassable;
      for (int x = 0; x < gw; ++x) {
        dst[x + 1] = src[x];
        if (src[x] > max_cell_cost) max_cell_cost = src[x];
      }
    }
    const int32_t o[8] = {-1, 1, -pw, pw, -pw - 1, -pw + 1, pw - 1, pw + 1};
    for (int k = 0; k < 8; ++k) {
      offset[k] = o[k];
      step[k] = k < 4 ? w.straight : w.diagonal;
    }
  }
  int32_t Padded(int cell, int gw) const { return (cell / gw + 1) * pw + cell % gw + 1; }

  /// Copies the interior of dist into a PathField.
  PathField Unpad(const EdgeWeights& w, int source) const {
    PathField f;
    f.source = source;
    f.dist = Grid<int32_t>(w.geometry, kUnreachable);
    const int gw = w.geometry.width, gh = w.geometry.height;
    for (int y = 0; y < gh; ++y) {
      const int32_t* src = dist.data() + static_cast<size_t>(y + 1) * pw + 1;
      int32_t* dst = f.dist.data.data() + static_cast<size_t>(y) * gw;
      for (int x = 0; x < gw; ++x) dst[x] = src[x];
    }
    return f;
  }
};

}  // namespace articover::gpu::cpu::detail
