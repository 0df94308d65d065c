#version 320 es
// Alg. 6 step 2, one pass of the integral along each row (rotated layout, see util_init.comp).
//  SCAN (Hillis-Steele, pass k, u_step = 2^k): dst[j] = src[j] + (j >= step ? src[j - step] : 0);
//    ceil(log2 W) passes give the inclusive prefix.
//  PROPAGATION (the original's method, the benchmark baseline): dst[j] = roi[j] + src[j - 1];
//    one column per pass, W - 1 passes.
#include "common.glsl"
layout(local_size_x = 256) in;
layout(std430, binding = 0) readonly buffer Src { int src[]; };
layout(std430, binding = 1) writeonly buffer Dst { int dst[]; };
layout(std430, binding = 2) readonly buffer Roi { int roi[]; };
uniform int u_width;
uniform int u_height;
uniform int u_step;
void main() {
  int i = int(gl_GlobalInvocationID.x);
  if (i >= u_width * u_height) return;
  int j = i % u_width;
#ifdef PROPAGATION
  dst[i] = roi[i] + (j >= 1 ? src[i - 1] : 0);
#else
  dst[i] = src[i] + (j >= u_step ? src[i - u_step] : 0);
#endif
}
