#version 320 es
// Alg. 4 in texels mode without compute shaders: one point per texel sample, rasterisation
// discarded (shaders/ig_texels.glsl).
#include "common.glsl"
#include "ig_texels.glsl"
void main() {
  TestAndMark(uint(gl_VertexID));
  gl_Position = vec4(2.0, 2.0, 2.0, 1.0);
  gl_PointSize = 1.0;
}
