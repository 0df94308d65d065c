// The CPU oracle of Alg. 6 steps 2-3 (utility.h): sequential prefix sums per panorama row in the
// anchor's walking order, and the antipodal max per cell. Integers, so the GLES backend must
// agree exactly.
#include "cpu/utility_cpu.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "articover/core/error.h"

namespace articover::gpu::cpu {

std::vector<int32_t> RotatedPrefix(const Panorama& pano, const ScanSpec& spec) {
  const int W = pano.width, H = pano.height;
  std::vector<int32_t> out(size_t(W) * H, 0);
  for (int row = 0; row < H; ++row) {
    int32_t acc = 0;
    for (int j = 0; j < W; ++j) {
      const int col =
          spec.direction > 0 ? (spec.start_col + j) % W : (spec.start_col - j % W + W) % W;
      if (pano.ClassAt(col, row) == PanoramaClass::kRoiUnobserved) ++acc;
      out[size_t(row) * W + j] = acc;
    }
  }
  return out;
}

namespace {

void CheckSpec(const Panorama& pano, const ScanSpec& spec) {
  if (pano.width < 2 || pano.height < 1 || pano.width % 2 != 0 || pano.width > 32767 ||
      pano.classes.size() != size_t(pano.width) * pano.height ||
      pano.cells.size() != pano.classes.size()) {
    throw InputError("", "panorama",
                     "malformed panorama (" + std::to_string(pano.width) + " x " +
                         std::to_string(pano.height) + ")");
  }
  if (spec.start_col < 0 || spec.start_col >= pano.width ||
      (spec.direction != 1 && spec.direction != -1) || spec.window_px < 0) {
    throw InputError("", "scan",
                     "bad scan spec (start " + std::to_string(spec.start_col) + ", direction " +
                         std::to_string(spec.direction) + ")");
  }
}

class CpuIntegrator final : public PanoramaIntegrator {
 public:
  std::string name() const override { return "cpu"; }

  std::vector<int32_t> Integral(const Panorama& pano, const ScanSpec& spec, IntegralMethod method,
                                int* passes) override {
    CheckSpec(pano, spec);
    const int W = pano.width, H = pano.height;
    const std::vector<int32_t> rot = RotatedPrefix(pano, spec);
    std::vector<int32_t> out(rot.size());
    for (int row = 0; row < H; ++row) {
      for (int col = 0; col < W; ++col) {
        out[size_t(row) * W + col] = rot[size_t(row) * W + ScanIndex(col, spec, W)];
      }
    }
    if (passes) *passes = method == IntegralMethod::kScan ? 1 : W - 1;
    return out;
  }

  std::vector<int32_t> CellGains(const Panorama& pano, const ScanSpec& spec, int cell_count,
                                 IntegralMethod method, int* passes) override {
    CheckSpec(pano, spec);
    const int W = pano.width, H = pano.height;
    const std::vector<int32_t> rot = RotatedPrefix(pano, spec);
    std::vector<int32_t> gains(size_t(std::max(cell_count, 0)), -1);
    for (int row = 0; row < H; ++row) {
      for (int col = 0; col < W; ++col) {
        if (pano.ClassAt(col, row) != PanoramaClass::kReachable) continue;
        const int32_t cell = pano.CellAt(col, row);
        if (cell < 0) continue;
        if (cell >= cell_count) {
          throw InputError("", "panorama",
                           "cell index " + std::to_string(cell) + " outside the grid of " +
                               std::to_string(cell_count) + " cells");
        }
        const int ra = H - 1 - row, ca = (col + W / 2) % W;
        const int ja = ScanIndex(ca, spec, W);
        const int32_t* prow = rot.data() + size_t(ra) * W;
        const int32_t raw = spec.window_px > 0 ? WindowSum(prow, ja, spec.window_px, W) : prow[ja];
        const int32_t total = prow[W - 1];
        const int32_t v = total > 0 ? int32_t((int64_t(raw) * kGainOne) / total) : 0;
        gains[size_t(cell)] = std::max(gains[size_t(cell)], v);
      }
    }
    if (passes) *passes = method == IntegralMethod::kScan ? 1 : W - 1;
    return gains;
  }
};

}  // namespace

std::unique_ptr<PanoramaIntegrator> MakeCpuIntegrator() {
  return std::make_unique<CpuIntegrator>();
}

}  // namespace articover::gpu::cpu
