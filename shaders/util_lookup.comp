#version 320 es
// Alg. 6 step 3: every reachable-surface pixel (class 3, cell c >= 0) reads the integral at the
// antipodal pixel (col + W/2, H - 1 - row) (or the cyclic window sum around it when
// u_window > 0) as a fraction of the row's total ROI pixels (x 65536) and keeps the max per cell
// (atomicMax; gains start at -1).
#include "common.glsl"
layout(local_size_x = 256) in;
layout(std430, binding = 0) readonly buffer Classes { int classes[]; };
layout(std430, binding = 1) readonly buffer Cells { int cells[]; };
layout(std430, binding = 2) readonly buffer Prefix { int prefix[]; };
layout(std430, binding = 3) buffer Gains { int gains[]; };
uniform int u_width;
uniform int u_height;
uniform int u_start;
uniform int u_direction;
uniform int u_window;
uniform int u_cell_count;

int RangeSum(int base, int lo, int hi) {
  return prefix[base + hi] - (lo > 0 ? prefix[base + lo - 1] : 0);
}

void main() {
  int i = int(gl_GlobalInvocationID.x);
  if (i >= u_width * u_height) return;
  if (classes[i] != 3) return;
  int cell = cells[i];
  if (cell < 0 || cell >= u_cell_count) return;
  int row = i / u_width, col = i - row * u_width;
  int ra = u_height - 1 - row;
  int ca = (col + u_width / 2) % u_width;
  int ja = u_direction > 0 ? (ca - u_start + u_width) % u_width
                           : (u_start - ca + u_width) % u_width;
  int base = ra * u_width;
  int v;
  if (u_window <= 0) {
    v = prefix[base + ja];
  } else if (2 * u_window + 1 >= u_width) {
    v = prefix[base + u_width - 1];
  } else {
    int lo = ja - u_window, hi = ja + u_window;
    if (lo < 0) {
      v = RangeSum(base, 0, hi) + RangeSum(base, lo + u_width, u_width - 1);
    } else if (hi >= u_width) {
      v = RangeSum(base, lo, u_width - 1) + RangeSum(base, 0, hi - u_width);
    } else {
      v = RangeSum(base, lo, hi);
    }
  }
  // Fraction of the row's ROI pixels, in units of 1/65536 (integer division: exact on the CPU).
  int total = prefix[base + u_width - 1];
  int f = total > 0 ? (v * 65536) / total : 0;
  atomicMax(gains[cell], f);
}
