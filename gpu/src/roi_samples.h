#pragma once
// The texel centres of an ROI, mapped back to its surface: the points that the observation
// model of docs/observation.md tests for visibility. Both Alg. 4 backends (GLES in texels mode
// and the CPU ray-casting oracle) test the same samples, so that they can only differ in how
// they decide occlusion, never in where they look.
#include <cstdint>
#include <vector>

#include "articover/core/world.h"

namespace articover::gpu::detail {

struct TexelSample {
  int32_t texel = 0;  // j * W + i in the ROI's atlas
  Vec3 p_L;           // texel centre on the surface, link frame
  Vec3 n_L;           // geometric normal of its triangle (from the winding), unit
};

/// One sample for every texel of roi.texel_mask, in texel order. A texel's centre is mapped
/// through the atlas triangle that contains it (inclusive edges, the rule of RasterizeRoiMask);
/// a mask texel whose centre lies in no triangle (a hand-painted mask, such as the original's
/// red texture) is mapped through the nearest point of the nearest triangle in atlas space, so
/// that every texel that counts in the coverage denominator can be observed.
std::vector<TexelSample> SampleRoi(const RoiSurface& roi);

}  // namespace articover::gpu::detail
