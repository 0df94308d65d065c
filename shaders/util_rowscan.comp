#version 320 es
// Alg. 6 step 2 in one pass: the inclusive prefix, in walking order, of the unobserved-ROI
// indicator (class 1) of every row, written in the rotated layout of util_init.comp (entry j of
// a row = walking position j; col(j) = start + j for direction +1, start - j for -1). One
// invocation per row walks it; rows are independent, so this is one dispatch of H invocations
// instead of an indicator pass plus ceil(log2 W) Hillis-Steele passes over W H entries
// (measured slower on llvmpipe at every size; so was a workgroup-per-row scan in shared
// memory, whose barriers cost more than they save there). Integer sums: exact.
#include "common.glsl"
layout(local_size_x = 64) in;
layout(std430, binding = 0) readonly buffer Classes { int classes[]; };
layout(std430, binding = 1) writeonly buffer Dst { int dst[]; };
uniform int u_width;
uniform int u_height;
uniform int u_start;
uniform int u_direction;
void main() {
  int row = int(gl_GlobalInvocationID.x);
  if (row >= u_height) return;
  int base = row * u_width;
  int acc = 0;
  for (int j = 0; j < u_width; ++j) {
    int col = u_direction > 0 ? (u_start + j) % u_width : (u_start - j + u_width) % u_width;
    acc += classes[base + col] == 1 ? 1 : 0;
    dst[base + j] = acc;
  }
}
