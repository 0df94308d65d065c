#version 320 es
// Alg. 6 step 2 as the original computes it (the benchmark baseline `gles-propagation`): one
// column of the integral along each row per pass (rotated layout, see util_init.comp),
// dst[j] = roi[j] + src[j - 1]; W - 1 passes. The scan articover uses is util_rowscan.comp.
#include "common.glsl"
layout(local_size_x = 256) in;
layout(std430, binding = 0) readonly buffer Src { int src[]; };
layout(std430, binding = 1) writeonly buffer Dst { int dst[]; };
layout(std430, binding = 2) readonly buffer Roi { int roi[]; };
uniform int u_width;
uniform int u_height;
void main() {
  int i = int(gl_GlobalInvocationID.x);
  if (i >= u_width * u_height) return;
  int j = i % u_width;
  dst[i] = roi[i] + (j >= 1 ? src[i - 1] : 0);
}
