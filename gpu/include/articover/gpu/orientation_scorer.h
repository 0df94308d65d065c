#pragma once
// Beyond the paper: the estimated information gain of EVERY sampled camera orientation at one
// position from ONE cube map rendered there, so that only the best few orientations need the
// exact Alg. 4 render (Sec. IV-F samples yaw x pitch and renders Alg. 4 for each sample).
//
// Method (docs/orientation-scoring.md):
//  1. Id cube: six depth-tested cube faces of side face_px around the position (the world axes
//     are the cube axes; face order and (s, t) texel layout of CubeFaceLookup /
//     CubeTexelDirection). Every visual geometry and every ROI (both sides) occludes. A pixel
//     holds the GLOBAL texel id of the front-facing ROI texel it sees (each ROI's texels at an
//     offset in one index space, World::rois order, texel j * W + i), or IdCube::kNone: no ROI,
//     an ROI's back face, a texel that is not an ROI texel or already observed, or a fragment
//     farther than far_m (Euclidean) from the position. Integer target, never blended.
//  2. Counting (CPU; deterministic, for a given id cube): the estimate for camera orientation
//     (yaw, pitch) is taken over the DISTINCT ids among the pixels whose centre direction lies
//     in that camera's frustum (horizontal FOV fov_h_rad, vertical fov_v_rad; the same tests as
//     InfoGainRaycast): their number (OrientationEstimate::kDistinct), or the expected number
//     that Alg. 4's pixel grid samples (kSampled, the default). Pixels are grouped in square
//     tiles with a bounding cone each; a tile is skipped, taken whole or tested per pixel
//     against the frustum's four side planes. Ids are collected with a stamp array over the
//     global id space.
// What differs from Alg. 4 (the estimate's error, measured in docs/orientation-scoring.md): the
// sampling pattern (cube pixel centres instead of camera pixel centres: texels smaller than a
// pixel or cut by a silhouette may be caught by one and missed by the other) and the near plane
// (the cube clips at near_m along the face axis, the camera along its own axis).
//
// Two id-cube sources with one counting step: PanoramaOrientationScorer (OpenGL ES 3.2) and
// PanoramaOrientationScorerRaycast (CPU ray casting, the GL one's test oracle; agreement up to
// pixels on silhouettes, see tests/orientation_scorer).
// Not thread-safe; the GL scorer needs its GlContext current on the calling thread.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "articover/core/world.h"
#include "articover/gpu/info_gain.h"

namespace articover::gpu {

class GlContext;

/// Per-pixel global ROI texel ids of a cube map around one position.
struct IdCube {
  static constexpr uint32_t kNone = 0xFFFFFFFFu;
  int face_px = 0;
  Vec3 position_W = Vec3::Zero();
  /// 6 * face_px^2 ids; pixel (face, i, j) at (face * face_px + j) * face_px + i, i.e. texel
  /// (i, j) of CubeTexelDirection(face, i, j, face_px).
  std::vector<uint32_t> ids;
  uint32_t at(int face, int i, int j) const {
    return ids[(size_t(face) * size_t(face_px) + size_t(j)) * size_t(face_px) + size_t(i)];
  }
  /// Pixels that hold an id.
  int64_t Valid() const;
};

/// What the counting step reports per orientation.
enum class OrientationEstimate {
  /// The number of distinct ids in the frustum: the texels the camera could see, however
  /// small. Alg. 4 at a coarse resolution misses texels smaller than its pixels, so this
  /// over-ranks views of many small (distant, oblique) texels.
  kDistinct,
  /// The expected Alg. 4 count: a texel counts min(1, sum over its cube pixels in the frustum
  /// of (pixel solid angle) x (Alg. 4 pixels per steradian in that direction)), i.e. the
  /// chance that an Alg. 4 pixel centre of width_px x height_px lands on it. The solid angle
  /// of a face pixel is (2/n)^2 cos^3 (to its face axis); the camera's pixel density is
  /// W H / (4 tan(fov_h/2) tan(fov_v/2) cos^3 (to the optical axis)). Rounded to an integer.
  kSampled,
};

struct OrientationScorerParams {
  /// Cube face side; 0 = DefaultFacePx(the resolved InfoGainParams).
  int face_px = 0;
  /// Side of the culling tiles of the counting step (face pixels); any value >= 1 gives the
  /// same counts, only the speed changes.
  int tile_px = 16;
  OrientationEstimate estimate = OrientationEstimate::kSampled;
  /// Id cubes the GLES scorer keeps between calls (least recently used dropped first; 0 =
  /// none), keyed by (position, articulation vector); a cube missing from it is updated from
  /// one at the same position and another articulation where that redraws fewer faces. Each
  /// holds only the pixels with an id (kitchen: about 0.5 % of them, some 25 KB a cube). The
  /// cubes equal fresh renders exactly (tests/orientation_scorer).
  int cache_entries = 1024;
  /// Throws InputError naming the field (face_px < 0 or > 4096, tile_px < 1, cache_entries < 0).
  void Validate() const;
};

/// "distinct" / "sampled"; ParseOrientationEstimate throws InputError for other names.
const char* OrientationEstimateName(OrientationEstimate e);
OrientationEstimate ParseOrientationEstimate(const std::string& name);

/// The face side at which a face pixel at the face centre subtends the same angle as a pixel
/// at the centre of the Alg. 4 camera (width_px over fov_h_rad): ceil(width_px / tan(fov_h/2)),
/// rounded up to a multiple of 16. Face pixels shrink towards the face corners, so every face
/// pixel is at most that large. (160 px at 58 degrees: 289 -> 304.)
int DefaultFacePx(const InfoGainParams& resolved);

/// The counting step shared by every id-cube source (CPU; integer, exact).
class OrientationCounter {
 public:
  /// `resolved`: the Alg. 4 camera (FOVs; width/height for kSampled). `total_texels`: size of
  /// the global id space (sum of the ROI atlas sizes).
  OrientationCounter(int face_px, int tile_px, const InfoGainParams& resolved, size_t total_texels,
                     OrientationEstimate estimate);
  ~OrientationCounter();
  OrientationCounter(const OrientationCounter&) = delete;
  OrientationCounter& operator=(const OrientationCounter&) = delete;

  int face_px() const;
  /// The estimate (see OrientationEstimate) of every sample, index yaw_index * pitch_samples +
  /// pitch_index (OrientationResult::gains order). Throws InputError when the cube's face_px
  /// differs from this counter's, or yaw_samples / pitch_samples < 1; ARTICOVER_CHECKs ids.
  std::vector<int64_t> Count(const IdCube& cube, const OrientationSamples& samples);
  /// The same for one orientation given as a camera rotation R_WC (+X forward, +Y left).
  int64_t CountOne(const IdCube& cube, const Eigen::Matrix3d& R_WC);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Wall time of the parts of ScoreBatch and ConfirmTopOrientations, added to (not reset), so that
/// callers can sum them over calls.
struct ConfirmTimings {
  double id_cubes_ms = 0.0;  // RenderIdsInto of every position (render and readback)
  double count_ms = 0.0;     // waiting for the counting step (it runs beside the next render)
  double confirm_ms = 0.0;   // the one EvaluateBatch of the top k
};

/// The scorer interface: state, coverage, id cubes and estimates.
class OrientationScorer {
 public:
  virtual ~OrientationScorer();
  virtual std::string name() const = 0;
  /// The resolved Alg. 4 parameters whose frustum and range are scored (width/height unused
  /// except for the default face size).
  const InfoGainParams& params() const { return params_; }
  int face_px() const { return counter_->face_px(); }
  /// Link poses for the articulations (LinkPoses(world, state)). Coverage is kept.
  virtual void SetState(const WorldState& state) = 0;
  /// Observed texels (they never count). Throws InputError if the shapes do not match.
  virtual void SetCoverage(const CoverageState& coverage) = 0;
  /// One id cube per position.
  virtual std::vector<IdCube> RenderIds(const std::vector<Vec3>& positions_W) = 0;
  /// The id cube at position_W into *cube (its storage reused: ScoreBatch renders every cube
  /// into one scratch cube, as a fresh 6 n^2 buffer per cube costs page faults). The default
  /// calls RenderIds.
  virtual void RenderIdsInto(const Vec3& position_W, IdCube* cube);
  IdCube RenderIds(const Vec3& position_W) {
    return RenderIds(std::vector<Vec3>{position_W}).front();
  }
  /// The counting step on a cube of this scorer.
  std::vector<int64_t> Count(const IdCube& cube, const OrientationSamples& samples) {
    return counter_->Count(cube, samples);
  }
  /// Estimated IG of every (yaw, pitch) sample at position_W (OrientationResult::gains order).
  std::vector<int64_t> Score(const Vec3& position_W, const OrientationSamples& samples);
  /// Score for several positions (e.g. the camera heights of one cell); `timings`, when given,
  /// gets the id cubes' and the counting's wall times added.
  std::vector<std::vector<int64_t>> ScoreBatch(const std::vector<Vec3>& positions_W,
                                               const OrientationSamples& samples,
                                               ConfirmTimings* timings = nullptr);

 protected:
  OrientationScorer(const World& world, const InfoGainParams& params,
                    const OrientationScorerParams& scorer);
  const World& world_;
  InfoGainParams params_;
  std::vector<uint32_t> roi_offset_;  // first global id of each ROI
  size_t total_texels_ = 0;
  std::unique_ptr<OrientationCounter> counter_;
  IdCube scratch_[2];  // ScoreBatch's cubes: one renders while the other is counted
};

/// Id cubes on OpenGL ES 3.2: per face an n x n R32UI target, a depth pass of the visual
/// geometry, then the ROIs (both sides, the polygon offset of Alg. 4) writing ids
/// (shaders/oscore_ids.frag), one glReadPixels (face by face measured fastest on llvmpipe; see
/// docs/orientation-scoring.md). Draws are culled per face by world bounding box (outside the
/// face's four side planes, or beyond far_m: such geometry cannot hide anything in range).
class PanoramaOrientationScorer final : public OrientationScorer {
 public:
  PanoramaOrientationScorer(GlContext& ctx, const World& world, const InfoGainParams& params = {},
                            const OrientationScorerParams& scorer = {});
  ~PanoramaOrientationScorer() override;
  std::string name() const override { return "gles"; }
  void SetState(const WorldState& state) override;
  void SetCoverage(const CoverageState& coverage) override;
  std::vector<IdCube> RenderIds(const std::vector<Vec3>& positions_W) override;
  void RenderIdsInto(const Vec3& position_W, IdCube* cube) override;
  using OrientationScorer::RenderIds;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Id cubes by ray casting (one ray per face pixel centre, nearest hit through a BVH over all
/// visual triangles and ROI triangles; an ROI wins a tie within occlusion_epsilon_m against the
/// surface it lies on; hits nearer than near_m along the face axis are ignored, like the GL
/// near plane). The GL scorer's test oracle; slow (seconds per cube on the kitchen).
class PanoramaOrientationScorerRaycast final : public OrientationScorer {
 public:
  PanoramaOrientationScorerRaycast(const World& world, const InfoGainParams& params = {},
                                   const OrientationScorerParams& scorer = {},
                                   double occlusion_epsilon_m = 1e-4);
  ~PanoramaOrientationScorerRaycast() override;
  std::string name() const override { return "cpu-raycast"; }
  void SetState(const WorldState& state) override;
  void SetCoverage(const CoverageState& coverage) override;
  std::vector<IdCube> RenderIds(const std::vector<Vec3>& positions_W) override;
  using OrientationScorer::RenderIds;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Backend by name: "gles" (needs ctx) or "cpu-raycast". Throws InputError for other names,
/// EnvironmentError for "gles" without a context.
std::unique_ptr<OrientationScorer> MakeOrientationScorer(
    const std::string& backend, GlContext* ctx, const World& world,
    const InfoGainParams& params = {}, const OrientationScorerParams& scorer = {});

/// Indices of the k largest estimates, largest first; ties by the lower index (the order in
/// which BestOrientation breaks ties). k is clamped to [1, estimates.size()].
std::vector<int> TopOrientations(const std::vector<int64_t>& estimates, int k);

/// The scorer's top k at one position, confirmed with the exact Alg. 4.
struct ConfirmedOrientation {
  /// The best confirmed sample: X_WC, yaw, pitch, gain = its exact Alg. 4 IG (the first of
  /// equal maxima in estimate order). best.gains is left empty.
  OrientationResult best;
  std::vector<int64_t> estimates;        // the scorer's estimate of every sample
  std::vector<int> confirmed;            // sample indices confirmed (TopOrientations order)
  std::vector<int64_t> confirmed_gains;  // their exact IG
};

/// For each position: scores every sample (one ScoreBatch), then evaluates the top k of every
/// position with `ig` in ONE EvaluateBatch (k * positions renders instead of yaw x pitch x
/// positions). `scorer` and `ig` must hold the same state and coverage. Throws InputError for
/// bad samples or k < 1. `timings`, when given, gets the parts' wall times added.
std::vector<ConfirmedOrientation> ConfirmTopOrientations(OrientationScorer& scorer,
                                                         InfoGainEvaluator& ig,
                                                         const std::vector<Vec3>& positions_W,
                                                         const OrientationSamples& samples, int k,
                                                         ConfirmTimings* timings = nullptr);

/// Positions to score in one articulation state (ConfirmTopOrientationsInStates).
struct StatePositions {
  const WorldState* state = nullptr;
  std::vector<Vec3> positions_W;
};

/// ConfirmTopOrientations over positions in several articulation states: per group the scorer
/// is set to the group's state and scores its positions, then the top k of every position of
/// every group are evaluated with `ig` in ONE EvaluateBatchInStates (one synchronisation for
/// all the groups instead of one per group). The result lists the groups' positions in order,
/// each as ConfirmTopOrientations would give it in that state. Leaves `scorer` and `ig` in the
/// last group's state. Both must hold the same coverage.
std::vector<ConfirmedOrientation> ConfirmTopOrientationsInStates(
    OrientationScorer& scorer, InfoGainEvaluator& ig, const std::vector<StatePositions>& groups,
    const OrientationSamples& samples, int k, ConfirmTimings* timings = nullptr);

}  // namespace articover::gpu
