#pragma once
// How well one id cube per position ranks the camera orientations
// (gpu/include/articover/gpu/orientation_scorer.h) against brute force Alg. 4
// (`articover orientations`, docs/orientation-scoring.md).
// Over N reachable cells (drawn by seed from the navigation grid's reachable cells, as the
// planner defines them) and every camera height the planner samples, it compares
//  (a) brute force: BestOrientation with the exact Alg. 4 (gles, 160 x 120 by default) over all
//      yaw x pitch samples, against
//  (b) the scorer's top k confirmed with the same Alg. 4 (ConfirmTopOrientations):
// the fraction of positions where (b) finds the brute-force best gain, mean and worst relative
// regret, Spearman correlation of the estimates with Alg. 4 over all orientations, and the time
// of each method per position.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "articover/core/world.h"

namespace articover::experiments {

struct OrientationAgreementOptions {
  std::string world_file;  // the world's file, named in the report
  int cells = 10;          // reachable cells drawn by seed
  std::vector<int> top_k = {1, 3, 5};
  uint64_t seed = 1;
  int ig_width = 160, ig_height = 120;  // Alg. 4 (px)
  int face_px = 0;                      // cube face side (0: DefaultFacePx)
  int tile_px = 16;                     // counting tile side (px)
  std::string estimate = "sampled";     // "distinct" or "sampled" (orientation_scorer.h)
  double yaw_step_deg = 20.0, pitch_step_deg = 20.0;
  int height_samples = 3;  // camera heights (the planner's)

  /// InputError naming the option ("--cells", "--top-k", ...) for a value out of range.
  void Validate() const;
};

struct OrientationAgreement {
  nlohmann::json report;  // agreement.json
  std::string summary;    // the summary lines, each ending in '\n'
};

/// Validates `o`, then compares the scorer with brute force on `world` at `state`. Needs an
/// OpenGL ES context (EnvironmentError without one).
OrientationAgreement MeasureOrientationAgreement(const World& world, const WorldState& state,
                                                 const OrientationAgreementOptions& o);

/// Writes `report` to DIR/agreement.json, creating DIR; returns the file's path.
std::filesystem::path WriteOrientationAgreement(const nlohmann::json& report,
                                                const std::string& dir);

}  // namespace articover::experiments
