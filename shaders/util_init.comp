#version 320 es
// Alg. 6 step 2, pass 0: one invocation per panorama pixel of the ROTATED layout (row, j):
// dst = 1 where the pixel at walking position j of its row is an unobserved ROI pixel (class 1).
// Walking order (as gpu/src/cpu/utility_cpu.h): col(j) = start + j (direction +1) or start - j.
#include "common.glsl"
layout(local_size_x = 256) in;
layout(std430, binding = 0) readonly buffer Classes { int classes[]; };
layout(std430, binding = 1) writeonly buffer Dst { int dst[]; };
uniform int u_width;
uniform int u_height;
uniform int u_start;
uniform int u_direction;
void main() {
  int i = int(gl_GlobalInvocationID.x);
  if (i >= u_width * u_height) return;
  int row = i / u_width, j = i - row * u_width;
  int col = u_direction > 0 ? (u_start + j) % u_width : (u_start - j + u_width) % u_width;
  dst[i] = classes[row * u_width + col] == 1 ? 1 : 0;
}
