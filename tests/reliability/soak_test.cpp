// Long-run soak (docs/reliability.md): a long closed loop on a small generated kitchen with
// fast settings, sampling the process's resources when the planner is asked for step
// kWarmupSteps and again at the last step: no growth in live GL objects (textures, buffers,
// framebuffers, renderbuffers, vertex arrays, programs, queries, transform feedbacks: a name
// scan with glIs*), in open file descriptors (/proc/self/fd) or, beyond allocator noise, in
// resident memory (/proc/self/statm). The loop writes its files (fsync'd appends, atomic
// manifest) as a real run does.
#include <GLES3/gl32.h>
#include <gtest/gtest.h>
#include <malloc.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "articover/experiments/closed_loop.h"
#include "articover/gpu/context.h"
#include "articover/sim/generator.h"
#include "articover/sim/loader.h"

namespace articover::experiments {
namespace {

namespace fs = std::filesystem;

constexpr int kSteps = ARTICOVER_SOAK_STEPS;
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kAddressSanitizer = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kAddressSanitizer = true;
#else
constexpr bool kAddressSanitizer = false;
#endif
#else
constexpr bool kAddressSanitizer = false;
#endif
constexpr int kWarmupSteps = 20;

struct Resources {
  int64_t gl_objects = 0;
  int64_t fds = 0;
  int64_t rss_bytes = 0;
};

constexpr GLuint kMaxName = 65536;
int64_t max_name = 0;  // the highest GL name seen by any scan

int64_t CountGlObjects() {
  // Mesa hands out small names per object type, reusing freed ones; the scan covers far more
  // than the highest name in use (checked: max_name), so a leak cannot hide above it.
  int64_t n = 0;
  for (GLuint i = 1; i <= kMaxName; ++i) {
    const int here = glIsTexture(i) + glIsBuffer(i) + glIsFramebuffer(i) + glIsRenderbuffer(i) +
                     glIsVertexArray(i) + glIsProgram(i) + glIsQuery(i) + glIsTransformFeedback(i) +
                     glIsShader(i);
    if (here > 0) max_name = std::max(max_name, int64_t(i));
    n += here;
  }
  return n;
}

Resources Sample() {
  // Hand freed heap pages back first (glibc keeps them otherwise): the resident size then
  // follows the live allocations, not the allocator's history (a CI run once read 5.6 MiB of
  // growth without it where runs here read 0.5-2.2 MiB).
  ::malloc_trim(0);
  Resources r;
  r.gl_objects = CountGlObjects();
  for (const auto& e : fs::directory_iterator("/proc/self/fd")) {
    (void)e;
    ++r.fds;
  }
  std::ifstream statm("/proc/self/statm");
  int64_t size = 0, resident = 0;
  statm >> size >> resident;
  r.rss_bytes = resident * ::sysconf(_SC_PAGESIZE);
  return r;
}

// The real "static" planner; when it would stop (everything it can see is seen) the loop is
// kept going with a turn on the spot, so that the run reaches kSteps and every step still calls
// the planner (its navigation, utility maps and Alg. 4 renders are what the soak exercises).
class KeepGoing final : public planner::Planner {
 public:
  KeepGoing(std::unique_ptr<planner::Planner> inner, const World& world)
      : inner_(std::move(inner)), world_(world) {}
  std::string name() const override { return "soak(" + inner_->name() + ")"; }
  planner::StepPlan Plan(const WorldState& state, const CoverageState& coverage) override {
    ++calls_;
    if (calls_ == kWarmupSteps) warm = Sample();
    if (calls_ == (kWarmupSteps + kSteps) / 2) middle = Sample();
    if (calls_ == kSteps) last = Sample();
    planner::StepPlan p = inner_->Plan(state, coverage);
    if (!p.stop) return p;
    planner::StepPlan turn;
    turn.chosen.articulation = state.articulation;
    turn.chosen.base = state.base;
    turn.chosen.camera_height_m = state.camera_height_m;
    turn.chosen.camera_yaw_rad = state.base.yaw + 0.7 * calls_;
    turn.chosen.camera_pitch_rad = 0.3;
    turn.chosen.mode = "turn";
    turn.path_m = {Eigen::Vector2d(state.base.x, state.base.y)};
    return turn;
  }
  Resources warm, middle, last;

 private:
  std::unique_ptr<planner::Planner> inner_;
  const World& world_;
  int calls_ = 0;
};

TEST(Soak, NoGrowthInGlObjectsFileDescriptorsOrMemory) {
  const fs::path dir = fs::temp_directory_path() / ("articover_soak_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  WriteGeneratedWorld(GenerateKitchen(7), dir / "world");
  const World world = LoadWorld(dir / "world" / "kitchen.yaml");
  auto gl = gpu::GlContext::Create();  // a GL test fails (never skips) without a context

  planner::PlannerParams pp;
  pp.seed = 1;
  pp.ig_width_px = 32;
  pp.ig_height_px = 24;
  pp.panorama_width_px = 64;
  pp.top_cells = 2;
  pp.cells_per_config = 0;
  pp.height_samples = 1;
  pp.yaw_step_deg = 90.0;
  pp.pitch_step_deg = 60.0;
  pp.ompl_time_s = 0.05;
  pp.max_ompl_attempts = 2;
  KeepGoing planner(planner::MakePlanner("static", world, gl.get(), pp), world);

  ClosedLoopOptions opt;
  opt.out_dir = dir / "run";
  opt.max_steps = kSteps;
  opt.max_no_gain_steps = 0;  // never stop for lack of progress: the soak needs its steps
  opt.observation.width_px = 64;
  opt.observation.height_px = 48;
  opt.progress = false;
  opt.planner_name = "soak";
  const ClosedLoopResult r = RunClosedLoop(world, *gl, planner, opt);
  ASSERT_EQ(r.status, "finished") << r.stop_reason;
  ASSERT_EQ(r.stop_reason, "max steps");
  gl->MakeCurrent();
  ASSERT_GT(planner.warm.gl_objects, 0) << "the scan must see the loop's GL objects";
  ASSERT_LT(max_name, int64_t(kMaxName) / 4) << "GL names close to the scan's end";
  EXPECT_EQ(planner.last.gl_objects, planner.warm.gl_objects) << "GL objects leaked";
  EXPECT_EQ(planner.last.fds, planner.warm.fds) << "file descriptors leaked";
  // Resident memory: allocator and driver caches settle during the warm-up; a per-step leak of
  // a grid-sized buffer (the utility map kept per step was one: 4.7 MiB over the run) shows
  // above this bound.
  // Under ASan freed memory sits in its quarantine and RSS grows by design: the bound applies
  // to uninstrumented builds only (GL objects and descriptors are checked in every build).
  // Measured on llvmpipe: 0.5 MiB over 180 steps (the StepRecords kept in the result).
  if (!kAddressSanitizer) {
    EXPECT_LT(planner.last.rss_bytes - planner.warm.rss_bytes, int64_t(4) << 20)
        << "resident memory grew from " << planner.warm.rss_bytes << " to "
        << planner.last.rss_bytes << " bytes";
  }
  std::printf(
      "soak: %d steps, GL objects %lld -> %lld (max name %lld), fds %lld -> %lld, RSS %.1f -> "
      "%.1f -> %.1f MiB\n",
      kSteps, (long long)planner.warm.gl_objects, (long long)planner.last.gl_objects,
      (long long)max_name, (long long)planner.warm.fds, (long long)planner.last.fds,
      planner.warm.rss_bytes / 1048576.0, planner.middle.rss_bytes / 1048576.0,
      planner.last.rss_bytes / 1048576.0);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace articover::experiments
