#pragma once
// Alg. 6 on one world (`articover utility`): the utility map estimated from panoramas at the
// opening edges of the object under test, optionally against the exhaustive ground truth
// (Alg. 4 best orientation at every stride-th reachable cell), as in the paper's Fig. 4.
// Writes utility_estimated.npy (float32, -inf where unreachable), ig_estimated.npy, with
// exhaustive utility_exhaustive.npy (NaN where not evaluated, -inf unreachable),
// ig_exhaustive.npy and comparison.json, heat-map PNGs on a shared colour scale (unreachable
// grey) and utility.json (anchors, parameters, renderer, timings).
#include <string>

namespace articover::experiments {

struct UtilityComparisonOptions {
  std::string world_file;
  std::string object;  // the articulated object under test ("": none)
  double open = 1.0;   // its tested p in [0,1]
  bool exhaustive = false;
  int stride = 1;                           // exhaustive: every stride-th cell in x and y
  double resolution_m = 0.0;                // cell size (0: the world's)
  int panorama_width = 512;                 // equirectangular width (px)
  std::string integrator = "auto";          // auto, cpu or gles
  std::string method = "scan";              // scan or propagation
  bool inside = false;                      // also a windowed anchor inside the opening
  int ig_width = 160, ig_height = 120;      // exhaustive: IG camera (px)
  int yaw_samples = 18, pitch_samples = 8;  // exhaustive: orientations
  // Only ROIs whose centroid lies within this distance of an anchor count, for both maps
  // (0: all ROIs).
  double roi_scope_m = 0.0;
};

/// Computes the maps and writes them into out_dir (created); returns the summary line
/// ("utility WxH, N anchors, integrator NAME -> out_dir\n"). InputError for bad options (named
/// as the CLI's --object, --open, --stride, --method, --out); needs an OpenGL ES context for
/// the panoramas (EnvironmentError without one).
std::string WriteUtilityComparison(const UtilityComparisonOptions& o, const std::string& out_dir);

}  // namespace articover::experiments
