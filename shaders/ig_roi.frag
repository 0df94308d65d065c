#version 320 es
// Alg. 4, marking and counting in one pass (gpu/src/info_gain.cpp). Runs only for fragments
// that survive the early depth test against the pre-pass depth (LEQUAL, back faces culled), so
// only visible, front-facing ROI fragments reach the atomics.
//  state[t], per global ROI texel t:
//    bit 31     "blocked": not an ROI texel, or already observed (never counts);
//    bits 0..30 "seen by evaluation slot k of the current sub-batch" (cleared between
//               sub-batches by ig_clear.comp).
//  counter[slot]: newly seen texels of the evaluation in this batch slot.
// Order-independent on purpose: draws of one batch run without barriers between them (a tiled
// renderer such as llvmpipe runs different tiles of different draws concurrently), so the test
// must not depend on which evaluation touched a texel first. The fragment whose atomicOr sets
// this evaluation's bit counts; each texel counts once per evaluation. Commit uses
// u_bit = bit 31, which marks the texel observed.
#include "common.glsl"
layout(early_fragment_tests) in;
in vec2 v_uv;
in vec3 v_position_W;
uniform int u_count;      // 0: depth pre-pass (no side effects), 1: mark and count
uniform uint u_bit;       // this evaluation's bit (1 << k, k < 31), or 0x80000000 for a commit
uniform uint u_slot;      // counter index of this evaluation
uniform uint u_offset;    // global index of this ROI's texel (0, 0)
uniform ivec2 u_size;     // the ROI's atlas size W x H
uniform vec3 u_camera_W;  // camera centre
uniform float u_far_m;    // sensing range (Euclidean)
layout(std430, binding = 0) buffer TexelState { uint state[]; };
layout(std430, binding = 1) buffer Counters { uint counter[]; };
const uint kBlocked = 0x80000000u;
void main() {
  if (u_count == 0) return;
  if (distance(v_position_W, u_camera_W) > u_far_m) return;
  ivec2 t = clamp(ivec2(floor(v_uv * vec2(u_size))), ivec2(0), u_size - ivec2(1));
  uint index = u_offset + uint(t.y * u_size.x + t.x);
  // A plain read first: most fragments land on texels this evaluation has already seen (more
  // pixels than texels) or that are blocked; they skip the atomic. A stale read can only miss
  // a bit (bits are only set during a sub-batch), never invent one; the atomic decides.
  if ((state[index] & (kBlocked | u_bit)) != 0u) return;
  uint previous = atomicOr(state[index], u_bit);
  if ((previous & (kBlocked | u_bit)) == 0u) atomicAdd(counter[u_slot], 1u);
}
