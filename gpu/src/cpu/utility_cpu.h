#pragma once
// Internal: the CPU oracle of Alg. 6 steps 2-3 (integral image along azimuth, antipodal lookup)
// and the index helpers the GLES backend mirrors in its shaders (shaders/util_*.comp).
#include <cstdint>
#include <memory>
#include <vector>

#include "articover/gpu/utility.h"

namespace articover::gpu::cpu {

constexpr int32_t kGainOne = kUtilityGainOne;

/// Position j of column col in the anchor's walking order (j = 0 at the start column).
inline int ScanIndex(int col, const ScanSpec& s, int width) {
  return s.direction > 0 ? (col - s.start_col + width) % width
                         : (s.start_col - col + width) % width;
}

/// Sum of the rotated-row prefix P (inclusive, length width) over the cyclic window
/// [j - w, j + w]; the whole row when the window covers it.
inline int32_t WindowSum(const int32_t* prefix, int j, int w, int width) {
  if (2 * w + 1 >= width) return prefix[width - 1];
  auto range = [&](int lo, int hi) { return prefix[hi] - (lo > 0 ? prefix[lo - 1] : 0); };
  const int lo = j - w, hi = j + w;
  if (lo < 0) return range(0, hi) + range(lo + width, width - 1);
  if (hi >= width) return range(lo, width - 1) + range(0, hi - width);
  return range(lo, hi);
}

/// Rotated prefix rows: out[row * W + j] = sum of class-1 pixels over walking positions 0..j.
std::vector<int32_t> RotatedPrefix(const Panorama& pano, const ScanSpec& spec);

std::unique_ptr<PanoramaIntegrator> MakeCpuIntegrator();

}  // namespace articover::gpu::cpu
