#version 320 es
// Alg. 4 in texels mode, one invocation per texel sample that the CPU did not cull
// (gpu/src/info_gain.cpp, BlockMayBeSeen), in one dispatch per view (shaders/ig_texels.glsl):
// the surviving blocks of samples form many short ranges, too many for a dispatch each.
#include "common.glsl"
layout(local_size_x = 64) in;
#include "ig_texels.glsl"
// The ROIs in view, their samples concatenated: invocation start .. start + count - 1 tests
// samples first .. first + count - 1 in the ROI's link frame (model_view: link -> eye).
struct Range {
  mat4 model_view;
  uint first;
  uint count;
  uint start;
  uint pad;
};
layout(std430, binding = 3) readonly buffer Ranges { Range ranges[]; };
uniform uint u_ranges;  // entries of ranges
uniform uint u_base;    // invocation offset of this dispatch (dispatches of at most 65535 groups)
uniform uint u_total;   // invocations of the view: the sum of the ranges' counts
void main() {
  uint i = u_base + gl_GlobalInvocationID.x;
  if (i >= u_total) return;
  // The last range starting at or before i (starts ascend).
  uint lo = 0u, hi = u_ranges;
  while (hi - lo > 1u) {
    uint mid = (lo + hi) / 2u;
    if (ranges[mid].start <= i) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  TestAndMarkSample(ranges[lo].first + (i - ranges[lo].start), ranges[lo].model_view);
}
