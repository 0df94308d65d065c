#version 320 es
// Alg. 3, one Jacobi pass: every passable cell p takes the minimum over the 8 neighbours q that
// changed in the previous pass of dist_q + step(q, p) + cost_p. The "changed" flag is the sign
// bit: a cell that changed holds ~dist (= -dist - 1, negative for every dist >= 0), one that did
// not holds dist. Changed cells are counted in an atomic counter (or an SSBO counter) (read back a few passes late).
precision highp float;
precision highp int;
#include "bf_common.glsl"

uniform highp isampler2D u_prev;  // R32I, previous pass (sign = changed, see above)
uniform highp isampler2D u_cost;  // R32I cell cost, < 0 impassable
#ifdef BF_COUNTER_SSBO
// Fallback where fragment shaders have no atomic counters: an SSBO counter (same buffer role).
layout(std430, binding = 0) buffer Changed { highp uint changed_cells; };
#define BF_COUNT_CHANGED() atomicAdd(changed_cells, 1u)
#else
layout(binding = 0, offset = 0) uniform atomic_uint u_changed;
#define BF_COUNT_CHANGED() atomicCounterIncrement(u_changed)
#endif
layout(location = 0) out highp int o_value;

void main() {
  ivec2 p = ivec2(gl_FragCoord.xy);
  int v = texelFetch(u_prev, p, 0).r;
  int d = v < 0 ? ~v : v;
  int c = texelFetch(u_cost, p, 0).r;
  int best = d;
  if (c >= 0) {
    for (int i = 0; i < 8; ++i) {
      ivec2 q = p + kBfOffsets[i];
      if (!BfInside(q)) continue;
      int vq = texelFetch(u_prev, q, 0).r;
      if (vq < 0) best = min(best, BfCandidate(~vq, BfStep(kBfOffsets[i]) + c));
    }
  }
  if (best < d) {
    o_value = ~best;
    BF_COUNT_CHANGED();
  } else {
    o_value = d;
  }
}
