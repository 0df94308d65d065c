#pragma once
// Internal: the GLES Bellman-Ford shortest-path solvers (paper Alg. 2 and 3, and a compute
// variant past the hop-depth floor). All of them give exactly the Dijkstra distances of
// shortest_path.h (integer fixed point, no rounding anywhere).
//
//  "gles-bf-flags" (Alg. 3)  full-screen fragment passes, ping-pong R32I targets; the changed
//      flag is the sign bit (changed: ~dist, unchanged: dist, unreachable: INT32_MAX); an atomic
//      counter counts changed cells per pass and is read back through a ring of buffers
//      `readback_delay` passes late (no pipeline flush per pass). Stops when a pass changed
//      nothing; the passes already in flight are harmless (they change nothing either).
//      Counts with a fragment atomic counter, or an SSBO atomicAdd where the device (or
//      ARTICOVER_GL_DISABLE=atomic_counters) has none.
//  "gles-bf-xfb" (Alg. 2)  wavefront: the frontier (cells whose distance dropped) is a points
//      buffer; a geometry shader relaxes each frontier cell's 8 out-edges with imageAtomicMin
//      (the only write, no racy store) and emits each improved neighbour once per pass (a
//      per-cell stamp image, imageAtomicMax) into transform feedback. The primitives-generated
//      and -written queries give the next frontier size (GLES 3.2 has no DrawTransformFeedback)
//      and detect overflow; an overflowed pass is recovered exactly (its side effects are all
//      done, its list is rebuilt from the stamps into a grown buffer), so no cell is dropped.
//      Needs transform feedback, geometry shaders and image access in geometry shaders.
//  "gles-bf-tiles" (compute, GLES 3.1)  16x16 tiles relaxed to convergence in shared memory
//      against a 1-cell halo; only tiles next to a tile that changed in the previous global pass
//      work; the changed-tile count is read back late as for flags. Needs far fewer global
//      passes than the hop depth (about hop depth / tile size on open ground).
//
// PathField::iterations = passes executed (including the readback_delay trailing passes);
// PathField::global_passes = passes with a global synchronisation (the same number here).
// last_stats() says more (the pass that reached the fixpoint, frontier sizes, overflows).
#include <cstdint>
#include <memory>
#include <string>

#include "articover/gpu/shortest_path.h"

namespace articover::gpu {

struct GlesBfOptions {
  /// Ring-buffer readback delay in passes (the paper uses 3). 0 = read synchronously.
  int readback_delay = 3;
  /// gles-bf-xfb: frontier buffer capacity in cells at the first Solve; grows on overflow.
  int xfb_initial_capacity = 4096;
  /// gles-bf-tiles: tile edge in cells (work group BF_TILE x BF_TILE, or x BF_TILE/2 when the
  /// device allows fewer than BF_TILE^2 invocations per group).
  int tile = 16;
  /// gles-bf-flags: count with an SSBO atomic even where fragment atomic counters exist (the
  /// fallback path; a test hook).
  bool flags_ssbo_counter = false;
};

/// Details of the last Solve.
struct GlesBfStats {
  int passes = 0;         // passes executed (PathField::iterations)
  int fixpoint_pass = 0;  // 1-based index of the first pass that changed nothing
  int64_t work = 0;       // xfb: frontier cells processed; tiles: changed tiles; flags: changed
                          // cells (sum over the passes read back)
  int max_frontier = 0;   // xfb: largest frontier
  int overflows = 0;      // xfb: passes whose frontier overflowed the buffer (recovered)
  int capacity = 0;       // xfb: frontier buffer capacity (cells) after the Solve
};

enum class GlesBfVariant { kFlags, kXfb, kTiles };

class GlesBellmanFord : public ShortestPathSolver {
 public:
  /// Throws EnvironmentError when ctx is null or lacks what the variant needs (naming it).
  GlesBellmanFord(GlContext* ctx, GlesBfVariant variant, const GlesBfOptions& options = {});
  ~GlesBellmanFord() override;
  std::string name() const override;
  /// Throws InputError for a bad source or weights (cpu::ValidateSolveInput) or a grid larger
  /// than GL_MAX_TEXTURE_SIZE.
  PathField Solve(const EdgeWeights& weights, int source_cell) override;
  const GlesBfStats& last_stats() const { return stats_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  GlesBfStats stats_;
};

/// Factory entries for backends.cpp.
std::unique_ptr<ShortestPathSolver> MakeGlesBfFlags(GlContext* ctx);
std::unique_ptr<ShortestPathSolver> MakeGlesBfXfb(GlContext* ctx);
std::unique_ptr<ShortestPathSolver> MakeGlesBfTiles(GlContext* ctx);

}  // namespace articover::gpu
