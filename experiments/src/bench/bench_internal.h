#pragma once
// Internal to `articover bench` (bench_*.cpp): GL timer queries and the llvmpipe/GPU
// calibration passes that the floors are computed from. The GL calls assume the context that
// the caller made current.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "articover/core/world.h"
#include "articover/gpu/info_gain.h"
#include "articover/gpu/panorama.h"

namespace articover::experiments::bench {

/// Wall time in ms of `exe args...` run as a child process, stdin, stdout and stderr on
/// /dev/null. Throws std::runtime_error when it cannot be started or does not exit with 0.
double TimeChildProcess(const std::string& exe, const std::vector<std::string>& args);

/// A GL_TIME_ELAPSED_EXT query (GL_EXT_disjoint_timer_query). Without the extension every
/// result is empty. Begin/End must not nest, and no other time-elapsed query may be active
/// in between (the algorithms timed run none: gles-jfa's own timer is off unless asked for).
class GlTimeQuery {
 public:
  explicit GlTimeQuery(bool available);
  ~GlTimeQuery();
  GlTimeQuery(const GlTimeQuery&) = delete;
  GlTimeQuery& operator=(const GlTimeQuery&) = delete;
  bool available() const { return query_ != 0; }
  void Begin();
  void End();
  /// Milliseconds between Begin and End (blocks until known); empty when unavailable or the
  /// GPU reported a disjoint event (the value is then meaningless).
  std::optional<double> ResultMs();

 private:
  unsigned query_ = 0;
  bool active_ = false;
};

/// Throughput of this renderer for trivial full-screen fragment passes (R32I -> R32I), measured
/// in-process: the floor of every GLES formulation is built from these numbers.
struct Calibration {
  bool ok = false;
  std::string note;              // why not, when !ok
  int size = 0;                  // n of the n x n calibration target
  int reps = 0;                  // timed passes per kind (the fastest is kept)
  double sync_ms = 0.0;          // a 1x1 pass + glFinish: the fixed cost of one synchronised pass
  double pass0_ms = 0.0;         // one n^2 pass writing a constant (every pixel touched once)
  double pass1_ms = 0.0;         // one n^2 pass with 1 texelFetch per fragment (+ glFinish)
  double pass9_ms = 0.0;         // the same with 9 texelFetches (a 3x3 neighbourhood)
  double ns_per_frag_0 = 0.0;    // (pass0_ms - sync_ms) / n^2
  double ns_per_frag_1 = 0.0;    // (pass1_ms - sync_ms) / n^2
  double ns_per_frag_9 = 0.0;    // (pass9_ms - sync_ms) / n^2
  int triangles = 0;             // of the triangle pass: tiny triangles that cover no pixel centre
  double triangles_ms = 0.0;     // one draw of them (+ glFinish)
  double ns_per_triangle = 0.0;  // (triangles_ms - sync_ms) / triangles: vertex, setup, binning
  double us_per_draw = 0.0;      // one draw call of 2 such triangles after a uniform change (not
                                 // part of any floor: an implementation may merge its draws)
  /// Floor of `passes` synchronised passes over `pixels` fragments with `taps` fetches each
  /// (taps = 0: the fragment only writes).
  double PassesMs(double passes, double pixels, int taps) const;
  /// Floor of submitting `triangles` triangles that reach the clip volume (without their
  /// fragments): a renderer must at least set each of them up.
  double TrianglesMs(double triangles) const;
  /// Floor of `pixels` fragments of `taps` fetches without synchronisation cost.
  double WorkMs(double pixels, int taps) const;
};

/// The calibration passes' programs and targets, made once on the current context so that the
/// bench can price its floors next to every case (a shared machine's speed drifts by tens of
/// percent within a run). The context must be current at construction, at every Measure and at
/// destruction.
class Calibrator {
 public:
  explicit Calibrator(int size);  // n of the n x n target
  ~Calibrator();
  Calibrator(const Calibrator&) = delete;
  Calibrator& operator=(const Calibrator&) = delete;
  /// Runs the calibration passes, each reps + 1 times (the first is dropped), keeping the
  /// fastest. Never throws for GL problems: returns ok = false with the reason.
  Calibration Measure(int reps);

 private:
  struct Gl;
  int size_ = 0;
  bool ok_ = false;
  std::string note_;
  std::unique_ptr<Gl> gl_;
};

/// A view for counting triangles: frame rows R (world -> x forward, y, z), origin, half-FOV
/// tangents, near and far along x.
struct CountView {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Vec3 origin = Vec3::Zero();
  double tan_y = 1.0, tan_z = 1.0, near_m = 0.01, far_m = 100.0;
};

/// Triangles of the visual geometry and the ROIs not entirely outside the view's frustum (all
/// three corners beyond one of its six planes): the triangles any rasteriser has to set up.
/// With `clip`, the corners of those of them that face the eye (counter-clockwise, the meshes'
/// outside) are appended in clip space (x, y, z, w; x right, y up, OpenGL's depth range from
/// near_m to far_m), as RasterBound takes them: a back face is behind a front face of a closed
/// mesh, so the bound leaves them all out (it then lies below what even a renderer that culls
/// them perfectly does).
double TrianglesInView(const World& world, const WorldState& state, const CountView& v,
                       std::vector<float>* clip = nullptr);

/// Triangles in clip-space lists of TrianglesInView (12 floats each).
double Triangles(const std::vector<std::vector<float>>& clip);

/// The information-gain camera at X_WC (x forward, y left, z up: CameraPoseYawPitch).
CountView IgView(const gpu::InfoGainParams& resolved, const Iso3& X_WC);

/// Cube face f (0..5: +X, -X, +Y, -Y, +Z, -Z) around c: 90 degrees each way.
CountView FaceView(int f, const Vec3& c, const gpu::PanoramaParams& p);

/// The rasterisation bound of a rendering case (Alg. 4, Alg. 5): the case's own triangles, put
/// in clip space on the CPU beforehand, rasterised into a 32-bit float depth buffer of the case's
/// resolution (depth test and write, an empty fragment shader, no colour, no side effects), one
/// depth clear and one draw per view, one glFinish after the last view. Any rasterising
/// implementation has to find the nearest surface at every pixel of every view, so it can not
/// run much below this on the same renderer; unlike the floors (pixels x a full-screen pass's
/// price + triangles x a no-pixel triangle's), it prices the scene's triangles as they are:
/// small triangles that cover pixels cost a tiled rasteriser more than either term.
class RasterBound {
 public:
  /// views[k]: view k's triangles, 3 corners (x, y, z, w in clip space) of 4 floats each.
  RasterBound(int width, int height, const std::vector<std::vector<float>>& views);
  ~RasterBound();
  RasterBound(const RasterBound&) = delete;
  RasterBound& operator=(const RasterBound&) = delete;
  struct Result {
    bool ok = false;
    std::string note;  // why not, when !ok
    double ms = 0.0;   // all the views, the fastest of the runs (a bound is a best case)
    int runs = 0;
  };
  /// Renders all the views once untimed, then at least min_runs times and on while the timed
  /// runs took under budget_ms in all (at most max_runs): the minimum of a few ms-long runs on
  /// a shared machine moves by tens of percent, more runs settle it. The context must be
  /// current. Never throws for GL problems: returns ok = false with the reason.
  Result Measure(int min_runs, int max_runs, double budget_ms);

 private:
  struct Gl;
  int width_ = 0, height_ = 0;
  std::vector<int> first_, count_;  // each view's vertex range
  bool ok_ = false;
  std::string note_;
  std::unique_ptr<Gl> gl_;
};

/// Calibrator(size).Measure(reps).
Calibration Calibrate(int size, int reps);

/// The cheaper of each price of a and b (b alone when a is not ok, and vice versa); reps is
/// their sum. A floor is a best case, so two calibrations around one case give the lower.
Calibration CheapestPrices(const Calibration& a, const Calibration& b);

}  // namespace articover::experiments::bench
