#version 320 es
// One jump flood pass (Alg. 1 lines 8-11) with step u_step: each cell keeps the nearest of the
// seeds stored at its 9 taps p + (x, y) * u_step, x, y in {-1, 0, 1}. Ties go to the smaller
// seed code so the result does not depend on the tap order.
//
// The first and the last pass of a flood are fused with the init and the final step of Alg. 1
// (gpu/src/gles_jfa.cpp): on llvmpipe every pass costs a synchronisation, so 2 passes fewer.
//  JFA_FROM_OCCUPANCY (lines 3-4 fused in): the taps read the occupancy grid u_occupancy (R8,
//    normalised; any value > 0 is an obstacle) and an obstacle tap q is the seed q itself.
//  JFA_FINAL (line 14 fused in): instead of the seed code, write the Euclidean distance in
//    metres between cell centres (as float bits in .r) and the nearest obstacle's cell index
//    y * width + x (.g) to one RG32I texel; no seed: +inf and -1. Radius-bounded variant: seeds
//    farther than u_keep_d2 (squared cells; < 0 = unbounded) are dropped the same way, since the
//    bounded flood does not guarantee them.
precision highp float;
precision highp int;
#include "jfa_common.glsl"

#ifdef JFA_FROM_OCCUPANCY
uniform highp sampler2D u_occupancy;
#else
uniform highp isampler2D u_seeds;
#endif
uniform highp int u_step;
#ifdef JFA_FINAL
uniform highp float u_resolution_m;
uniform highp int u_keep_d2;
layout(location = 0) out highp ivec2 o_result;
#else
layout(location = 0) out highp int o_seed;
#endif

void main() {
  highp ivec2 p = ivec2(gl_FragCoord.xy);
#ifdef JFA_FROM_OCCUPANCY
  highp ivec2 size = textureSize(u_occupancy, 0);
#else
  highp ivec2 size = textureSize(u_seeds, 0);
#endif
  highp int best = kNoSeed;
  highp int best_d2 = 0x7FFFFFFF;
  for (highp int dy = -1; dy <= 1; ++dy) {
    for (highp int dx = -1; dx <= 1; ++dx) {
      highp ivec2 q = p + ivec2(dx, dy) * u_step;
      if (any(lessThan(q, ivec2(0))) || any(greaterThanEqual(q, size))) continue;
#ifdef JFA_FROM_OCCUPANCY
      highp int s = texelFetch(u_occupancy, q, 0).r > 0.0 ? PackCell(q) : kNoSeed;
#else
      highp int s = texelFetch(u_seeds, q, 0).r;
#endif
      if (s == kNoSeed) continue;
      highp int d2 = SeedDistance2(p, s);
      if (d2 < best_d2 || (d2 == best_d2 && s < best)) {
        best = s;
        best_d2 = d2;
      }
    }
  }
#ifdef JFA_FINAL
  if (best == kNoSeed || (u_keep_d2 >= 0 && best_d2 > u_keep_d2)) {
    o_result = ivec2(0x7F800000, -1);  // +inf
  } else {
    highp ivec2 c = UnpackCell(best);
    o_result = ivec2(floatBitsToInt(sqrt(float(best_d2)) * u_resolution_m), c.y * size.x + c.x);
  }
#else
  o_seed = best;
#endif
}
