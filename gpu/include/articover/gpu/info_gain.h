#pragma once
// Alg. 4: the information gain IG(v) of a camera viewpoint v = the number of ROI texels that are
// visible from v and have not been observed before (Sec. III).
//
// What "observed" means is the sensing model of docs/observation.md, chosen by
// InfoGainParams::mode:
//  - "texels" (the default): a texel t of ROI r counts for camera pose X_WC if
//     1. t is an ROI texel (RoiSurface::texel_mask) and not yet observed (CoverageState);
//     2. its centre (mapped through its atlas triangle onto the surface) lies in the view
//        frustum: horizontal FOV fov_h_rad, vertical FOV fov_v_rad (the camera's own aspect,
//        never the render resolution), in front of the near plane, and within the sensing range
//        (Euclidean distance from the camera centre <= far_m);
//     3. the surface faces the camera at an incidence angle (between its normal and the
//        direction to the camera) below max_incidence_deg; back faces never count;
//     4. nothing occludes the centre: no surface (obstacles, the floor, visual-only geometry,
//        other ROIs, the ROI itself) crosses the segment to the camera closer than
//        distance - (occlusion_abs_m + occlusion_rel * distance).
//    The render resolution (width_px x height_px) is then only the resolution of the depth
//    buffer that the GLES backend decides occlusion with: it changes which texels count only
//    along occlusion edges, never in the open. The CPU backend casts one exact ray per texel.
//  - "pixels" (the paper's counting): the texels that some pixel centre of a width_px x
//    height_px render lands on (front-facing, in range, unoccluded); the count then grows with
//    the resolution wherever pixels are larger than texels. GLES only; the CPU backend in this
//    mode tests texel centres as in "texels" without the incidence limit, its closest
//    resolution-free approximation.
//
// Camera frame: +X forward, +Y left, +Z up; X_WC is the camera pose in the world.
// Evaluate() never changes the coverage; Commit() marks the texels it sees as observed.
// The GLES backend evaluates a batch of poses with one readback at the end (the paper read its
// counters through a ring buffer a few frames late to avoid pipeline stalls; one readback per
// batch serves the same purpose).
// Not thread-safe; the GLES backend needs its GlContext current on the calling thread.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "articover/core/world.h"

namespace articover::gpu {

class GlContext;

/// How a texel is decided to be observed (see above and docs/observation.md).
enum class IgMode : uint8_t { kTexels, kPixels };
std::string IgModeName(IgMode mode);  // "texels" | "pixels"
/// Throws InputError naming `element` for anything but "texels" or "pixels".
IgMode ParseIgMode(const std::string& name, const std::string& element = "ig_mode");

/// Parameters of the information-gain camera. Zero-valued optics mean "the world's robot
/// camera" (World::robot.camera); see Resolve().
struct InfoGainParams {
  int width_px = 320;  // render resolution (320x240 for ranking; 1280x960 is the original's)
  int height_px = 240;
  double fov_h_rad = 0.0;  // 0 = World::robot.camera.fov_h_rad
  double fov_v_rad = 0.0;  // 0 = World::robot.camera.fov_v_rad() (the camera's own aspect)
  double near_m = 0.0;     // 0 = World::robot.camera.near_m
  double far_m = 0.0;      // 0 = World::robot.camera.far_m (maximum sensing range)
  IgMode mode = IgMode::kTexels;
  double max_incidence_deg = 75.0;  // texels mode: steeper views of a surface observe nothing
  double occlusion_abs_m = 0.002;   // occlusion tolerance: a surface within abs + rel * distance
  double occlusion_rel = 0.002;     //   in front of a texel centre does not hide it
  /// GLES texels mode (compute pass): skip the blocks of samples (8 x 8 texel tiles) that cannot
  /// count: every texel observed (at the last SetCoverage), or no view test passable (bounding
  /// sphere outside the frustum or the range, normals beyond the incidence limit). The counts are
  /// the same either way; false tests every sample of an ROI in view (the reference the culling is
  /// tested against).
  bool cull_sample_blocks = true;

  /// A copy with every zero filled in from `world`. Throws InputError naming the bad field
  /// (width_px/height_px < 1, FOVs outside (0, pi), near_m <= 0, far_m <= near_m,
  /// max_incidence_deg outside (0, 90], negative occlusion tolerances).
  InfoGainParams Resolve(const World& world) const;
};

/// What backends share: a world, its articulation state, a coverage state.
class InfoGainEvaluator {
 public:
  virtual ~InfoGainEvaluator() = default;
  virtual std::string name() const = 0;
  /// The resolved parameters in use.
  virtual const InfoGainParams& params() const = 0;
  /// Link poses for the articulations (LinkPoses(world, state)). Coverage is kept.
  virtual void SetState(const WorldState& state) = 0;
  /// Replaces the observed-texel masks (one per World::rois entry, same layout as texel_mask).
  /// Throws InputError if the shapes do not match the world.
  virtual void SetCoverage(const CoverageState& coverage) = 0;
  virtual CoverageState Coverage() const = 0;
  /// IG of one pose; leaves the coverage unchanged.
  virtual int64_t Evaluate(const Iso3& X_WC);
  /// IG of each pose, each against the current coverage (poses do not affect each other).
  virtual std::vector<int64_t> EvaluateBatch(const std::vector<Iso3>& X_WC) = 0;
  /// IG of poses in several articulation states: pose k in *states[state_of[k]], each against
  /// the current coverage, as EvaluateBatch. Leaves the evaluator in states.back() (none given:
  /// unchanged). The default sets each state and evaluates its poses in turn; the GLES backend
  /// evaluates them all in one batch (one synchronisation instead of one per state). Throws
  /// InputError for a state_of entry out of range or sizes that differ.
  virtual std::vector<int64_t> EvaluateBatchInStates(const std::vector<const WorldState*>& states,
                                                     const std::vector<int>& state_of,
                                                     const std::vector<Iso3>& X_WC);
  /// Marks the texels visible from X_WC observed and returns how many were newly observed.
  virtual int64_t Commit(const Iso3& X_WC) = 0;
};

/// Alg. 4 on OpenGL ES 3.2. Both modes start with a depth pre-pass of ALL geometry
/// (obstacles, floor, visual-only, ROI surfaces on both sides) at width_px x height_px, then:
///  - texels mode: a compute pass over the texel samples of every ROI whose bounding sphere
///    meets the view (shaders/ig_texels.comp): frustum, range and incidence per texel centre,
///    then occlusion against the depth buffer: the pixel the centre projects to is unprojected
///    and the texel's tangent plane intersected with that pixel's ray; the texel is hidden when
///    the buffer's surface lies in front of the plane by more than the occlusion tolerance.
///    Comparing with the plane, not with the texel's own depth, keeps the depth slope of an
///    obliquely seen surface across one pixel from hiding it behind itself.
///  - pixels mode: ROI surfaces again, back faces culled, depth test LEQUAL, depth writes off;
///    per fragment: uv -> texel -> global texel index (shaders/ig_roi.frag).
/// Either way a texel's state word holds bit 31 "blocked" (not an ROI texel, or observed) and
/// bits 0..30 "seen by evaluation slot k": atomicOr sets this evaluation's bit and, if neither
/// it nor bit 31 was set before, atomicAdd counts it. Each texel counts once per evaluation,
/// independently of the order in which the work of a batch executes. A batch runs in
/// sub-batches of 31 evaluations; a compute pass clears the bits between them. Commit sets
/// bit 31. Needs shader storage blocks in fragment shaders (pixels) or compute shaders
/// (texels); otherwise the constructor throws EnvironmentError naming the missing limit.
class InfoGain final : public InfoGainEvaluator {
 public:
  InfoGain(GlContext& ctx, const World& world, const InfoGainParams& params = {});
  ~InfoGain() override;
  InfoGain(const InfoGain&) = delete;
  InfoGain& operator=(const InfoGain&) = delete;

  std::string name() const override { return "gles"; }
  const InfoGainParams& params() const override;
  void SetState(const WorldState& state) override;
  void SetCoverage(const CoverageState& coverage) override;
  CoverageState Coverage() const override;
  std::vector<int64_t> EvaluateBatch(const std::vector<Iso3>& X_WC) override;
  std::vector<int64_t> EvaluateBatchInStates(const std::vector<const WorldState*>& states,
                                             const std::vector<int>& state_of,
                                             const std::vector<Iso3>& X_WC) override;
  int64_t Commit(const Iso3& X_WC) override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The CPU oracle (and CPU backend) of the texels mode: one exact ray per unobserved ROI texel
/// sample (roi_samples.h), tested for frustum, range, incidence and occlusion against every
/// triangle of the scene (ROIs included) through a bounding-volume hierarchy. A hit closer
/// than distance - (occlusion_abs_m + occlusion_rel * distance) occludes; coplanar overlays do
/// not. In pixels mode it drops the incidence limit (see above).
class InfoGainRaycast final : public InfoGainEvaluator {
 public:
  explicit InfoGainRaycast(const World& world, const InfoGainParams& params = {});
  ~InfoGainRaycast() override;

  std::string name() const override { return "cpu-raycast"; }
  const InfoGainParams& params() const override;
  void SetState(const WorldState& state) override;
  void SetCoverage(const CoverageState& coverage) override;
  CoverageState Coverage() const override;
  std::vector<int64_t> EvaluateBatch(const std::vector<Iso3>& X_WC) override;
  int64_t Commit(const Iso3& X_WC) override;

  /// Texels (per ROI, mask layout, 1 = counted) that Evaluate(X_WC) would count. For tests.
  std::vector<std::vector<uint8_t>> VisibleTexels(const Iso3& X_WC) const;

  /// Counts only texels whose segment to the camera meets `box` (grown by 1 mm; a texel inside
  /// it always does); an empty box (the default) counts every texel. The configurations of the
  /// coverable bound's views that move parts (experiments/auto_world.cpp) use it: a texel seen
  /// along a line of sight that misses the moved parts is seen with everything closed as well,
  /// so casting its ray again finds nothing new. Saves the rays, not the frustum tests.
  void SetSightBox(const AlignedBox3& box);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Backend by name: "gles" (needs ctx) or "cpu-raycast". Throws InputError for other names.
std::unique_ptr<InfoGainEvaluator> MakeInfoGain(const std::string& backend, GlContext* ctx,
                                                const World& world,
                                                const InfoGainParams& params = {});

/// Camera pose at position_W with yaw about world +Z and pitch (positive looks down), the same
/// composition as CameraPose(WorldState): Rz(yaw) * Ry(pitch).
Iso3 CameraPoseYawPitch(const Vec3& position_W, double yaw_rad, double pitch_rad);

/// The orientations searched at one position (Sec. IV-F: "we sample orientations ... and use
/// Alg. 4 to determine the orientation with the highest information gain").
struct OrientationSamples {
  int yaw_samples = 18;   // yaw_k = k * 2 pi / yaw_samples (20 degree steps by default)
  int pitch_samples = 8;  // pitch_k = lo + (k + 0.5) (hi - lo) / n: cell centres of [lo, hi]
  double pitch_min_rad = -80.0 * 3.14159265358979323846 / 180.0;  // lo
  double pitch_max_rad = 80.0 * 3.14159265358979323846 / 180.0;   // hi
  /// The robot's tilt limits intersected with [-80, 80] degrees (8 samples of 20 degrees,
  /// -70..70, as the original's 20..160 degree polar angles), 18 yaws.
  static OrientationSamples ForRobot(const Robot& robot);
  std::vector<double> Yaws() const;
  std::vector<double> Pitches() const;
};

struct OrientationResult {
  Iso3 X_WC = Iso3::Identity();
  double yaw_rad = 0.0;
  double pitch_rad = 0.0;
  int64_t gain = 0;            // IG of X_WC (the first of equal maxima, yaw-major order)
  std::vector<int64_t> gains;  // every sample, index = yaw_index * pitch_samples + pitch_index
};

/// Evaluates every orientation at position_W in ONE batch and returns the best.
/// Throws InputError for yaw_samples or pitch_samples < 1.
OrientationResult BestOrientation(InfoGainEvaluator& ig, const Vec3& position_W,
                                  const OrientationSamples& samples);

}  // namespace articover::gpu
