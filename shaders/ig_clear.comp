#version 320 es
// Alg. 4: clears the per-evaluation "seen" bits (0..30) of every texel state, keeping bit 31
// (blocked = not an ROI texel or observed). One invocation per texel; 2D dispatch for more
// texels than one dimension of work groups allows.
#include "common.glsl"
layout(local_size_x = 256) in;
layout(std430, binding = 0) buffer TexelState { uint state[]; };
uniform uint u_texels;
void main() {
  uint i = gl_GlobalInvocationID.y * (gl_NumWorkGroups.x * 256u) + gl_GlobalInvocationID.x;
  if (i < u_texels) state[i] &= 0x80000000u;
}
