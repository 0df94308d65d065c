#version 320 es
// One jump flood pass (Alg. 1 lines 8-11) with step u_step: each cell keeps the nearest of the
// seeds stored at its 9 taps p + (x, y) * u_step, x, y in {-1, 0, 1}. Ties go to the smaller
// seed code so the result does not depend on the tap order.
precision highp float;
precision highp int;
#include "jfa_common.glsl"

uniform highp isampler2D u_seeds;
uniform highp int u_step;
layout(location = 0) out highp int o_seed;

void main() {
  highp ivec2 p = ivec2(gl_FragCoord.xy);
  highp ivec2 size = textureSize(u_seeds, 0);
  highp int best = kNoSeed;
  highp int best_d2 = 0x7FFFFFFF;
  for (highp int dy = -1; dy <= 1; ++dy) {
    for (highp int dx = -1; dx <= 1; ++dx) {
      highp ivec2 q = p + ivec2(dx, dy) * u_step;
      if (any(lessThan(q, ivec2(0))) || any(greaterThanEqual(q, size))) continue;
      highp int s = texelFetch(u_seeds, q, 0).r;
      if (s == kNoSeed) continue;
      highp int d2 = SeedDistance2(p, s);
      if (d2 < best_d2 || (d2 == best_d2 && s < best)) {
        best = s;
        best_d2 = d2;
      }
    }
  }
  o_seed = best;
}
