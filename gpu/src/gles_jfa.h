#pragma once
// Internal: the GLES jump flood distance transforms of Alg. 1 ("gles-jfa", "gles-jfa-bounded").
//
// Passes (all fragment shaders over a full-screen triangle, ping-pong between two R32I targets):
//   jump   steps s = 2^(k-1), ..., 2, 1, 9 taps each (texelFetch only: integer targets are never
//          filtered); k = ceil(log2 max(w, h)) for the full variant, k = ceil(log2 r) + 1 with
//          r = ceil(max_distance_m / resolution) + 1 cells for the bounded one
//   refine optional extra passes with steps 2, 1 (JFA+2) or 1 (JFA+1): lower error
// Alg. 1's init and final steps are fused into the first and the last of these passes
// (jfa_step.frag): the first one's taps read the occupancy (R8) and take an obstacle cell as its
// own seed (code x | y << 16); the last one writes the distance (metres between cell centres,
// float bits) and the nearest cell index to one RG32I target, read back in one glReadPixels.
// Results are those of separate init and final passes, bit for bit; on llvmpipe each pass
// costs a synchronisation, so fusing saves 2 of 9 passes at the kitchen's 100 x 80 grid.
// DistanceField::passes counts the passes (jump + refine; at least 1).
//
// Bounded variant contract: for every cell whose true distance d is <= max_distance_m + one
// cell the result is exact or the JFA approximation (the same error as the full JFA); every
// other cell gets +inf and nearest -1 ("at least max_distance_m away"), even if the flood
// happened to reach it. nav2 costs are 0 beyond the inflation radius, so with max_distance_m =
// inflation radius the costmap is the one of the full JFA up to JFA's own error.
#include <memory>
#include <string>

#include "articover/gpu/costmap.h"

namespace articover::gpu {

struct JfaOptions {
  double max_distance_m = 0.0;  // > 0: the bounded variant
  int refine_passes = 0;        // 0, 1 (JFA+1: step 1 again) or 2 (JFA+2: steps 2 and 1)
};

/// Per-stage GPU times of the last Compute (ms, synchronised with glFinish / timer queries)
/// when timing is on (set_timing(true)); zero otherwise.
struct JfaTimings {
  double upload_ms = 0.0;
  double flood_ms = 0.0;  // the passes (init and final fused into the first and last)
  double readback_ms = 0.0;
};

class GlesJfa : public DistanceTransform {
 public:
  /// Needs a current GLES 3.2 context (ctx != nullptr); compiles the shaders.
  GlesJfa(GlContext* ctx, const JfaOptions& options);
  ~GlesJfa() override;
  std::string name() const override;
  /// Throws InputError when the grid exceeds GL_MAX_TEXTURE_SIZE (or 32767, the seed code
  /// limit) or is empty.
  DistanceField Compute(const OccupancyGrid& occupancy) override;

  /// The number of jump steps (without init/final/refine) for a grid and this configuration.
  int JumpPasses(const GridGeometry& g) const;
  void set_timing(bool on) { timing_ = on; }
  const JfaTimings& last_timings() const { return timings_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  JfaOptions options_;
  bool timing_ = false;
  JfaTimings timings_;
};

/// Factory entries for backends.cpp: "gles-jfa" (options.max_distance_m ignored: full flood),
/// "gles-jfa-bounded" (needs max_distance_m > 0, else InputError), and their "+1"/"+2"
/// refinement variants.
std::unique_ptr<DistanceTransform> MakeGlesJfa(GlContext* ctx, double max_distance_m,
                                               int refine_passes);
std::unique_ptr<DistanceTransform> MakeGlesJfaBounded(GlContext* ctx, double max_distance_m,
                                                      int refine_passes);

}  // namespace articover::gpu
