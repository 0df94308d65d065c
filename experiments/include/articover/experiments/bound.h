#pragma once
// The coverable bound (docs/observation.md, "The coverable bound"): which ROI texels ANY
// reachable camera pose can observe in SOME articulation configuration, under the observation
// model of the run. It is the denominator of `coverage_of_coverable`: a planner that reaches
// 1.0 has seen everything the robot can see, whatever the world hides for good.
//
// Camera positions: a lattice of spacing_m over the free cells (nav2 cost below inscribed) of
// the navigation grid that are reachable from the robot's start in that configuration and lie
// in a reachable surface region, at height_samples heights over the region's camera range.
// Orientations: the six faces of a cube (90 x 90 degrees each, together every direction) when
// the tilt limits let the camera look everywhere; otherwise the robot camera itself at yaw
// steps of fov_h / 2 and pitch steps of fov_v / 2 over the tilt range. Each view is an Alg. 4
// commit in the run's ig_mode at the camera's sensing range and incidence limit.
// Configurations: every object closed; each object alone at each candidate opening; every pair
// of objects whose moving parts come within pair_gap_m of each other, both at their largest
// opening (a door in front of a drawer hides its interior unless both are open).
//
// The lattice also yields the result at twice the spacing (every other lattice point), so
// bound.json states how much the spacing changes the count.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "articover/core/world.h"
#include "articover/gpu/info_gain.h"

namespace articover::gpu {
class GlContext;
}

namespace articover::experiments {

struct BoundParams {
  double spacing_m = 0.25;  // lattice spacing of camera positions
  int height_samples = 3;   // camera heights over [z_min, z_max] (1 if fixed)
  int face_px = 256;        // depth-buffer side of each cube face (occlusion edges only)
  std::vector<double> openings = {1.0};
  double pair_gap_m = 0.3;
  gpu::IgMode mode = gpu::IgMode::kTexels;
  double max_incidence_deg = 75.0;
  void Validate() const;  // InputError naming the field
  nlohmann::json ToJson() const;
};

struct BoundConfiguration {
  std::string label;                 // "closed", "fridge_door=1", "a=1+b=1"
  std::vector<double> articulation;  // p per object
  int positions = 0;                 // lattice positions used
  // In this configuration alone: the closed configuration only (-1 for the others, which
  // render only the views that look at their moved parts).
  int64_t coverable_texels = 0;
  int64_t new_texels = 0;  // not coverable in any configuration rendered before it
};

struct Bound {
  int64_t total_texels = 0;
  int64_t coverable_texels = 0;
  int64_t coverable_texels_coarse = 0;            // at 2 x spacing_m
  std::vector<int64_t> roi_total, roi_coverable;  // per World::rois entry
  std::vector<BoundConfiguration> configurations;
  CoverageState mask;  // per ROI: 1 = coverable
  double wall_s = 0.0;
  std::string key;  // cache key: world content and parameters
  BoundParams params;

  /// coverable / total; NaN when the world has no ROI texel.
  double Fraction() const;
};

/// Computes the bound. Throws InputError for bad params, EnvironmentError without GLES compute.
Bound ComputeBound(const World& world, gpu::GlContext& gl, const BoundParams& params);

/// Hash of everything in the world and params that decides the bound (16 hex digits).
std::string BoundKey(const World& world, const BoundParams& params);

/// bound.json and one PNG mask per ROI (white coverable, grey uncoverable ROI texel, black not
/// an ROI texel) into dir; ReadBound reads them back (InputError naming the file if invalid).
void WriteBound(const std::filesystem::path& dir, const World& world, const Bound& bound);
Bound ReadBound(const std::filesystem::path& dir, const World& world);

/// The bound of world and params from the cache ($ARTICOVER_CACHE_DIR, else
/// $XDG_CACHE_HOME/articover, else ~/.cache/articover; bounds/KEY/), computed and stored when
/// missing. A cached bound whose key, world name or texel counts differ is never used.
/// *cached tells which happened.
Bound CachedBound(const World& world, gpu::GlContext& gl, const BoundParams& params,
                  bool* cached = nullptr);

/// InputError (file: the world, element: rois) when the world has no ROI texel at all: every
/// command that measures coverage refuses such a world instead of reporting a coverage of 0.
void RequireRoiTexels(const World& world);

/// The line every command prints when no ROI texel can be observed at all.
std::string UncoverableMessage(const World& world);

}  // namespace articover::experiments
