#version 320 es
// Alg. 4 in texels mode, one invocation per texel sample (shaders/ig_texels.glsl).
#include "common.glsl"
layout(local_size_x = 64) in;
#include "ig_texels.glsl"
void main() { TestAndMark(gl_GlobalInvocationID.x); }
