#pragma once
// Alg. 4: the information gain IG(v) of a camera viewpoint v = the number of ROI texels that are
// visible from v and have not been observed before (Sec. III).
//
// Definition shared by both backends (so that they can be compared):
//  A texel t of ROI r counts for camera pose X_WC if
//   1. t is an ROI texel (RoiSurface::texel_mask) and not yet observed (CoverageState);
//   2. the ROI surface is front-facing at t (ROIs are one-sided: counter-clockwise seen from the
//      front; back faces never count);
//   3. t lies in the view frustum: horizontal FOV fov_h_rad, vertical FOV fov_v_rad (from the
//      camera's own aspect ratio, never the render resolution), in front of the near plane, and
//      within the sensing range: Euclidean distance from the camera centre <= far_m;
//   4. nothing occludes it: obstacles, the floor, visual-only geometry AND other ROI surfaces
//      (and the ROI itself) hide what lies behind them. (The original implementation marked ROI
//      texels hidden behind other ROI fragments; we do not.)
//  Sampling: the GLES backend ("gles") marks every texel that some camera pixel centre lands on
//  (rasterisation); the CPU backend ("cpu-raycast") casts one ray to each texel centre. They
//  agree exactly when a texel is either fully visible or fully hidden and pixels are smaller than
//  texels; they differ by at most the texels on silhouette / occlusion boundaries otherwise (see
//  tests/info_gain for the stated tolerance).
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

#include "articover/sim/world.h"

namespace articover::gpu {

class GlContext;

/// Parameters of the information-gain camera. Zero-valued optics mean "the world's robot
/// camera" (World::robot.camera); see Resolve().
struct InfoGainParams {
  int width_px = 320;  // render resolution (320x240 for ranking; 1280x960 is the original's)
  int height_px = 240;
  double fov_h_rad = 0.0;  // 0 = World::robot.camera.fov_h_rad
  double fov_v_rad = 0.0;  // 0 = World::robot.camera.fov_v_rad() (the camera's own aspect)
  double near_m = 0.0;     // 0 = World::robot.camera.near_m
  double far_m = 0.0;      // 0 = World::robot.camera.far_m (maximum sensing range)

  /// A copy with every zero filled in from `world`. Throws InputError naming the bad field
  /// (width_px/height_px < 1, FOVs outside (0, pi), near_m <= 0, far_m <= near_m).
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
  /// Marks the texels visible from X_WC observed and returns how many were newly observed.
  virtual int64_t Commit(const Iso3& X_WC) = 0;
};

/// Alg. 4 on OpenGL ES 3.2, marking and counting in one pass:
///  1. depth pre-pass of ALL geometry (obstacles, floor, visual-only, ROI surfaces; both sides;
///     non-ROI geometry with a small polygon offset so that an ROI laid exactly on an obstacle
///     face wins the tie);
///  2. ROI surfaces again, back faces culled, depth test LEQUAL, depth writes off, early
///     fragment tests; per fragment: uv -> texel -> global texel index t (each ROI's texels at
///     an offset in one index space); if the fragment is within far_m, atomicOr(state[t], bit)
///     with this evaluation's bit and, if neither that bit nor the "blocked" bit 31 (not an ROI
///     texel, or observed) was set before, atomicAdd(counter[slot], 1). Each texel counts once
///     per evaluation however many fragments land on it, independently of the order in which
///     the draws of a batch execute (tiled renderers run tiles of different draws concurrently;
///     an "atomicMax of increasing evaluation ids" scheme is wrong there). A batch runs in
///     sub-batches of 31 evaluations (bits 0..30); a compute pass clears the bits between
///     sub-batches (without compute shaders: a re-upload). Commit sets bit 31 (observed).
/// Needs shader storage blocks in fragment shaders (GL_MAX_FRAGMENT_SHADER_STORAGE_BLOCKS > 0);
/// otherwise the constructor throws EnvironmentError naming that limit.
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
  int64_t Commit(const Iso3& X_WC) override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The CPU oracle (and CPU backend): one ray per unobserved ROI texel centre (the centre is
/// mapped through its atlas triangle back to 3D with barycentrics), tested for front-facing,
/// frustum, range and occlusion against every triangle of the scene (ROIs included) through a
/// bounding-volume hierarchy. A hit closer than the texel's distance minus
/// occlusion_epsilon_m (plus 1e-6 of the distance) occludes; coplanar overlays do not.
class InfoGainRaycast final : public InfoGainEvaluator {
 public:
  InfoGainRaycast(const World& world, const InfoGainParams& params = {},
                  double occlusion_epsilon_m = 1e-4);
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
