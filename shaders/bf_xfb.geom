#version 320 es
// Alg. 2, one wavefront pass (rasterizer discarded; everything happens here). For a queued cell
// q, relax its 8 out-edges: d = dist_q + step + cost_p; imageAtomicMin is the only write to
// dist_p (no load-then-store race). A neighbour whose distance this pass lowered is queued for
// the next pass -- once: the per-cell stamp image keeps the number of the last pass that queued
// it, and only the invocation whose imageAtomicMax raised the stamp emits it to transform
// feedback. The queued cell reads its distance when it is processed, so later decreases in the
// same pass are never lost (they raise the stamp of the next pass).
//
// BF_COLLECT: instead re-emit every cell whose stamp equals u_pass (vertices: all cells). Used
// after a pass that overflowed the feedback buffer: its dist/stamp side effects are complete,
// only its list was truncated, so the list is rebuilt from the stamps into a larger buffer.
precision highp float;
precision highp int;
#include "bf_common.glsl"

layout(points) in;
#ifdef BF_COLLECT
layout(points, max_vertices = 1) out;
#else
layout(points, max_vertices = 8) out;
#endif
flat in highp int v_cell[];
flat out highp int g_cell;  // captured by transform feedback

layout(r32i, binding = 0) uniform highp iimage2D u_dist;
layout(r32i, binding = 1) uniform highp iimage2D u_stamp;
uniform highp isampler2D u_cost;
uniform highp int u_pass;  // >= 1

void Emit(ivec2 p) {
  g_cell = p.y * u_size.x + p.x;
  gl_Position = vec4(0.0, 0.0, 0.0, 1.0);
  EmitVertex();
  EndPrimitive();
}

void main() {
  int qi = v_cell[0];
  ivec2 q = ivec2(qi % u_size.x, qi / u_size.x);
#ifdef BF_COLLECT
  if (imageLoad(u_stamp, q).r == u_pass) Emit(q);
#else
  int dq = imageLoad(u_dist, q).r;
  if (dq >= kBfUnreachable) return;
  for (int i = 0; i < 8; ++i) {
    ivec2 p = q + kBfOffsets[i];
    if (!BfInside(p)) continue;
    int c = texelFetch(u_cost, p, 0).r;
    if (c < 0) continue;
    int d = BfCandidate(dq, BfStep(kBfOffsets[i]) + c);
    // Cheap pre-test; the atomic below decides.
    if (d >= imageLoad(u_dist, p).r) continue;
    int old = imageAtomicMin(u_dist, p, d);
    if (d < old && imageAtomicMax(u_stamp, p, u_pass) < u_pass) Emit(p);
  }
#endif
}
