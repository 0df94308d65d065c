#pragma once
// An external baseline of Alg. 4 for `articover bench`: information gain by ray casting through
// Intel Embree 3, one primary ray per camera pixel centre, the ray-casting IG of the NBV
// literature (Embree is usually quoted at about 6.5 M rays/s per core). It is a baseline, not a
// planner backend: the planner never uses it.
//
// It follows the definition of gpu/info_gain.h as the GLES backend samples it (the same pixel
// centres, so the two count the same texels up to edge cases):
//  - the ray of pixel (i, j) goes through its centre (i + 0.5, j + 0.5), from the near plane
//    (camera-frame depth near_m) out to depth far_m * 1.01 (the GLES far plane);
//  - the nearest ROI surface along it (ROI surfaces occlude each other, either side) counts if
//    it is front-facing (counter-clockwise seen from the camera), within far_m of the camera
//    centre (Euclidean), and no visual geometry lies nearer than it by more than
//    occlusion_epsilon_m (plus 1e-6 of the distance): an ROI laid on an obstacle face wins the
//    tie, as the GLES backend's polygon offset makes it win;
//  - its texel is floor(uv * atlas size) (clamped), counted once per evaluation if it is an ROI
//    texel not yet observed.
// Rays are cast on every hardware thread (rows split between them), one rtcIntersect1 per
// pixel and an rtcOccluded1 for the pixels that hit an ROI.
// Built only when CMake found Embree (cmake/ExternalBaselines.cmake); otherwise the
// constructor throws EnvironmentError and EmbreeInfoGainAvailable() is false.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "articover/core/world.h"
#include "articover/gpu/info_gain.h"

namespace articover::experiments {

/// Whether this build has Embree.
bool EmbreeInfoGainAvailable();

/// Embree's version ("3.13.5"), or "" without Embree.
std::string EmbreeVersion();

class EmbreeInfoGain final : public gpu::InfoGainEvaluator {
 public:
  /// threads <= 0: std::thread::hardware_concurrency() (at most 8).
  EmbreeInfoGain(const World& world, const gpu::InfoGainParams& params = {},
                 double occlusion_epsilon_m = 1e-4, int threads = 0);
  ~EmbreeInfoGain() override;
  EmbreeInfoGain(const EmbreeInfoGain&) = delete;
  EmbreeInfoGain& operator=(const EmbreeInfoGain&) = delete;

  std::string name() const override { return "embree-raycast"; }
  const gpu::InfoGainParams& params() const override;
  /// Rebuilds the two Embree scenes (visual geometry, ROI surfaces) at the new link poses.
  void SetState(const WorldState& state) override;
  void SetCoverage(const CoverageState& coverage) override;
  CoverageState Coverage() const override;
  std::vector<int64_t> EvaluateBatch(const std::vector<Iso3>& X_WC) override;
  int64_t Commit(const Iso3& X_WC) override;
  int threads() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace articover::experiments
