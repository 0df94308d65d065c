#pragma once
// Alg. 6: the utility map estimated from spherical panoramas (paper Sec. IV-E, Fig. 3-4), priced
// by Eq. 1 (core/pricing.h, shared with the planner), and the exhaustive ground truth (Alg. 4 at
// every reachable cell). Rules and their reasons: docs/utility.md.
//
// Per anchor (a panorama centre at an opening edge of an articulated object):
//  1. Alg. 5 panorama (PanoramaRenderer) of the TESTED state (object at p_new) and coverage.
//  2. Integral image along azimuth, per elevation row: I(col, row) = number of unobserved-ROI
//     pixels (class 1) from the anchor's start column to col inclusive, walking the row
//     cyclically in the anchor's direction (+1: increasing columns = clockwise seen from above,
//     -1: decreasing columns = counter-clockwise). The start column is the azimuth of the
//     occluding edge (the object's frame / side) seen from the anchor, the direction the one
//     that leaves the occluder away from the ROI first, so that the ROI sector is entered from
//     its far end and I(d) counts the ROI pixels on the far side of the ray d from the edge:
//     exactly the part a camera at the antipode of d sees past the edge (docs/utility.md).
//     Computed by a real prefix scan (one pass: a workgroup per row) or, as the paper-
//     faithful baseline, by neighbour propagation (one column per pass, W - 1 passes). Both
//     give the same integers.
//  3. Antipodal lookup: every reachable-surface pixel p = (col, row) with cell index c reads
//     I((col + W/2) mod W, H - 1 - row) as a FRACTION of that row's ROI pixels, in integer units
//     of 1/kUtilityGainOne: f = (I * 65536) / I(last) (integer division; 0 for a row without
//     ROI); the anchor's gain of cell c is the MAX of f over its pixels (-1 where no pixel of c
//     is visible from the anchor).
//  4. Cell gain in texels = sum over anchors of weight_a * T_a * max_a(c) / 65536 (max_a < 0
//     counts 0), T_a = the ROI texels the anchor's panorama shows (each ROI pixel's solid angle
//     times r^2 times texels_per_m^2, r = anchor to the nearest ROI centroid), then
//     U = alpha * gain_per_texel * gain - beta * ViewpointCost.
// Steps 2-3 run on "cpu" (the oracle) or "gles" (compute shaders) with identical integers;
// step 4 is the same CPU code for both.
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "articover/core/fields.h"
#include "articover/core/pricing.h"
#include "articover/core/world.h"
#include "articover/gpu/grid.h"
#include "articover/gpu/info_gain.h"
#include "articover/gpu/navigation.h"
#include "articover/gpu/panorama.h"

namespace articover::gpu {

class GlContext;

/// Cell gains of PanoramaIntegrator::CellGains are fractions in units of 1 / kUtilityGainOne.
constexpr int32_t kUtilityGainOne = 65536;

// ------------------------------------------------------------------------------------------
// Anchors
// ------------------------------------------------------------------------------------------

struct UtilityAnchor {
  std::string name;    // e.g. "door/free_edge/1", "world/Camera_001", "roi/shelf/c2"
  std::string source;  // "object", "world", "roi-corner", "inside"
  Vec3 position_W = Vec3::Zero();
  double start_azimuth_rad = 0.0;  // atan2(y, x) of the occluding edge seen from the anchor
  int direction = 1;               // +1 increasing columns (clockwise from above), -1 decreasing
  int window_px = 0;    // > 0: gain = ROI pixels within +-window of the antipode (inside anchors)
  double weight = 1.0;  // 1 / (anchors on the same edge): an edge counts once, not per height
};

struct AnchorOptions {
  double front_offset_m = 0.05;  // in front of the opening plane (outward)
  double edge_inset_m = 0.04;    // from the edge towards the opening's centre
  int points_per_edge = 3;       // heights at (k + 1) / (n + 1) of the opening's height
  bool inside_opening = false;   // also one windowed anchor inside each opening
  bool world_anchors = true;     // also World::panorama_anchors (posed with their link)
  void Validate() const;         // InputError naming the field as anchors.KEY
};

/// Anchors per opening edge: more than 16 adds panoramas, not information (they overlap).
inline constexpr IntRange kAnchorPointsPerEdge{1, 16};

/// AnchorOptions' field table (core/fields.h): Validate and the JSON of the utility command's
/// parameters are its visitors.
template <class A, class V>
requires std::same_as<std::remove_const_t<A>, AnchorOptions>
void VisitFields(A& a, V&& v) {
  const RealRange non_negative{0.0, std::numeric_limits<double>::infinity()};
  v.Real("front_offset_m", a.front_offset_m, "in front of the opening plane (outward)",
         non_negative);
  v.Real("edge_inset_m", a.edge_inset_m, "from the edge towards the opening's centre",
         non_negative);
  v.Int("points_per_edge", a.points_per_edge, "panorama anchors per opening edge",
        kAnchorPointsPerEdge);
  v.Flag("inside_opening", a.inside_opening, "also one windowed anchor inside each opening");
  v.Flag("world_anchors", a.world_anchors, "also the world's panorama_anchors");
}

struct AnchorSet {
  std::vector<UtilityAnchor> anchors;
  std::vector<std::string> notes;  // how they were derived, what was skipped and why
};

/// Anchors for testing `object` at `state` (state.articulation[object] = the tested p; -1 = no
/// object: world anchors, and ROI-corner anchors if there are none). The opening comes from the
/// child link's collision geometry bounds at p = 0 (B0) vs the tested state (Bp) and the parent
/// link's bounds (docs/utility.md):
///   revolute ("door"): the two vertical edges of B0's footprint (hinge edge = the one nearer the
///     joint axis, free edge = the other), in front of B0's outer face;
///   prismatic moving along its thin horizontal axis ("drawer"): points along the cabinet-front
///     line of the open drawer (B0's outer face) just above Bp's top;
///   prismatic moving along its long axis ("sliding_door"): the two vertical edges of the part
///     of B0's extent that Bp no longer covers.
/// Throws InputError for a bad object index or when the tested object leaves no opening (p = 0
/// for a door, a sliding door not moved). A world with neither objects, world anchors nor
/// ROIs yields an empty set with a note.
AnchorSet MakeUtilityAnchors(const World& world, const WorldState& state, int object,
                             const AnchorOptions& options = {});

/// The start column and walking direction of an anchor in a W-wide panorama.
struct ScanSpec {
  int start_col = 0;
  int direction = 1;  // +1 or -1
  int window_px = 0;  // see UtilityAnchor
};
ScanSpec ScanSpecFor(const UtilityAnchor& anchor, int width_px);

// ------------------------------------------------------------------------------------------
// Integral image and antipodal lookup (backends "cpu" and "gles")
// ------------------------------------------------------------------------------------------

enum class IntegralMethod {
  kScan,         // prefix scan in one pass (GLES: one workgroup per row; passes = 1)
  kPropagation,  // the original's neighbour propagation, one column per pass (W - 1 passes)
};

class PanoramaIntegrator {
 public:
  virtual ~PanoramaIntegrator() = default;
  virtual std::string name() const = 0;
  /// I(col, row), row-major (row 0 = top), as in the header comment. *passes: shader passes
  /// (GLES) or the number of the method's passes emulated (CPU).
  virtual std::vector<int32_t> Integral(const Panorama& pano, const ScanSpec& spec,
                                        IntegralMethod method, int* passes = nullptr) = 0;
  /// Per cell (cell_count cells) the max over its reachable pixels of the antipodal integral
  /// (or of the antipodal window sum when spec.window_px > 0) as a fraction of the antipodal
  /// row's ROI pixels x kUtilityGainOne (step 3 above); -1 where no pixel has the cell.
  /// Throws InputError for a panorama cell index >= cell_count or a width > 32767.
  virtual std::vector<int32_t> CellGains(const Panorama& pano, const ScanSpec& spec, int cell_count,
                                         IntegralMethod method, int* passes = nullptr) = 0;
};

/// "cpu" (the oracle) or "gles" (compute shaders; needs ctx with compute, else
/// EnvironmentError). InputError for other names.
std::unique_ptr<PanoramaIntegrator> MakePanoramaIntegrator(const std::string& name, GlContext* ctx);

// ------------------------------------------------------------------------------------------
// The utility map
// ------------------------------------------------------------------------------------------

struct UtilityParams {
  PanoramaParams panorama;  // 512 x 256, faces 256 by default
  AnchorOptions anchors;
  std::string integrator = "auto";  // "auto" (gles when compute, else cpu), ...
  IntegralMethod method = IntegralMethod::kScan;
  double texels_per_pixel = 0.0;  // > 0: T_a = that * ROI pixels; 0: solid angle * r^2 *
                                  // texels_per_m^2 per ROI pixel (step 4; docs/utility.md)
  /// Panoramas kept between calls (least recently used dropped first; 0 = none), keyed by
  /// (anchor position, articulation vector): the geometry of a panorama depends on nothing
  /// else, and its ROI classes are re-derived from its texel ids for each call's coverage
  /// (Reclassify), so a cached panorama equals a fresh render exactly. A panorama missing
  /// from the cache is updated from one at the same position and another articulation where
  /// that redraws fewer cube faces (PanoramaRenderer::RenderUpdate; exact as well). About
  /// 430 KB each at 256 x 128.
  int panorama_cache_entries = 512;
};

/// Maps in the costmap's grid. utility: -inf where the cell is unreachable (impassable or not
/// connected to the robot); ig_texels: 0 there.
struct UtilityMap {
  GridGeometry geometry;
  Grid<float> ig_texels;  // estimated IG (texels) per cell
  Grid<float> utility;    // U per cell, -inf unreachable
  Grid<float> cost;       // ViewpointCost total per cell (utility units), +inf unreachable
  std::vector<UtilityAnchor> anchors;
  std::vector<std::string> notes;
  double articulation_cost = 0.0;
  double camera_height_m = 0.0;  // height of the reachable plane used (its z_min)
  std::string integrator;
  int passes = 0;  // integral passes of the last anchor
  std::vector<std::pair<std::string, double>> timings_ms;
  /// The best reachable cell (-1 if none).
  int BestCell() const;
};

/// Alg. 5-6 for one tested configuration. Needs a GL context for the panoramas.
class UtilityEstimator {
 public:
  /// `grid` must be the navigator's grid (panorama cell indices refer to it).
  UtilityEstimator(GlContext& gl, const World& world, const GridGeometry& grid,
                   const UtilityParams& params = {});
  ~UtilityEstimator();
  UtilityEstimator(const UtilityEstimator&) = delete;
  UtilityEstimator& operator=(const UtilityEstimator&) = delete;

  /// tested: the state with the object at its tested p (paths in `nav` must be computed for it,
  /// from the robot's cell); p_prev: the articulation before (for c(p_prev, p_new)); object:
  /// the object under test (-1: none). An empty anchor set gives ig 0 everywhere and a note.
  UtilityMap Estimate(const WorldState& tested, const std::vector<double>& p_prev,
                      const CoverageState& coverage, const NavigationMaps& nav, int object);
  /// Same, with anchors given by the caller.
  UtilityMap EstimateWithAnchors(const WorldState& tested, const std::vector<double>& p_prev,
                                 const CoverageState& coverage, const NavigationMaps& nav,
                                 const AnchorSet& anchors);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Combination step 4 (CPU, shared by every backend): per-anchor cell gains (CellGains) ->
/// UtilityMap fields ig_texels = sum_a anchor_scale[a] * max(0, gain_a) / kUtilityGainOne,
/// cost, utility. anchor_scale[a] = weight_a * T_a.
void CombineUtility(const World& world, const NavigationMaps& nav,
                    const std::vector<std::vector<int32_t>>& cell_gains,
                    const std::vector<double>& anchor_scale, double articulation_cost,
                    UtilityMap* map);

/// The ground truth: for every reachable cell with x % stride == 0 and y % stride == 0, the best
/// orientation by Alg. 4 (BestOrientation, one batch per cell) at camera_height_m, priced with
/// the same ViewpointCost. Cells not evaluated: NaN; evaluated but unreachable: -inf.
/// ig (optional) receives the best gains (texels; NaN where not evaluated).
Grid<float> ExhaustiveUtility(InfoGainEvaluator& ig, const World& world, const NavigationMaps& nav,
                              double camera_height_m, const OrientationSamples& samples, int stride,
                              double articulation_cost, Grid<float>* ig_out = nullptr);

/// Status of scoring a single pose against a map: a pose inside an obstacle / inscribed, off
/// the map or not connected is reported, never scored.
enum class PoseStatus { kOk, kOffMap, kImpassable, kUnreachable };
const char* PoseStatusName(PoseStatus s);
struct PoseScore {
  PoseStatus status = PoseStatus::kOk;
  int cell = -1;
  double utility = 0.0;  // only for kOk
};
PoseScore ScorePose(const UtilityMap& map, const NavigationMaps& nav, const Eigen::Vector2d& p_m);

/// Comparison of an estimate with the ground truth over the cells where both are finite.
struct UtilityComparison {
  int cells = 0;
  double spearman = 0.0, pearson = 0.0;
  int k10 = 0, k1pct = 0;                             // k values used
  double top10_overlap = 0.0, top1pct_overlap = 0.0;  // |top_k(est) & top_k(true)| / k
  double regret = 0.0;                                // true(best true) - true(argmax est)
  double regret_relative = 0.0;                       // regret / |true(best true)| (0 if that is 0)
  int best_true_cell = -1, best_estimated_cell = -1;
};
UtilityComparison CompareUtility(const Grid<float>& estimated, const Grid<float>& truth);

}  // namespace articover::gpu
