#version 320 es
// JFA init (Alg. 1 lines 3-4): every obstacle cell becomes its own seed.
// u_occupancy: R8 (normalised); any value > 0 is an obstacle (uploads store 1/255, renders 1.0).
precision highp float;
precision highp int;
#include "jfa_common.glsl"

uniform highp sampler2D u_occupancy;
layout(location = 0) out highp int o_seed;

void main() {
  highp ivec2 p = ivec2(gl_FragCoord.xy);
  o_seed = texelFetch(u_occupancy, p, 0).r > 0.0 ? PackCell(p) : kNoSeed;
}
