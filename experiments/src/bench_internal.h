#pragma once
// Internal to `articover bench` (bench_*.cpp): GL timer queries and the llvmpipe/GPU
// calibration passes that the floors are computed from. The GL calls assume the context that
// the caller made current.
#include <memory>
#include <optional>
#include <string>

namespace articover::experiments::bench {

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

/// Calibrator(size).Measure(reps).
Calibration Calibrate(int size, int reps);

/// The cheaper of each price of a and b (b alone when a is not ok, and vice versa); reps is
/// their sum. A floor is a best case, so two calibrations around one case give the lower.
Calibration CheapestPrices(const Calibration& a, const Calibration& b);

}  // namespace articover::experiments::bench
