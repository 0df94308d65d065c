// articover_bench, part 2: Alg. 4-6 of the paper's Table II on the cupboard world.
//
//   ig/<backend>/<W>x<H>        InfoGainEvaluator::EvaluateBatch of the 144 orientations of one
//                               position (BestOrientation's batch, one readback); the counter
//                               ms_per_pose = time / 144. gles at 320x240 (our default) and
//                               1280x960 (the paper's); cpu-raycast (BVH ray casting, the CPU
//                               baseline) at 320x240 on 16 of the poses.
//   panorama/gles/<W>/face<F>   PanoramaRenderer::Render (6 cube passes + equirectangular
//                               projection + readback): 1024 x 512 with 1024^2 faces (the
//                               paper's) and 512 x 256 with 256^2 faces (our default).
//   utility/<integrator>/<method>/<W>
//                               PanoramaIntegrator::CellGains of one rendered panorama (upload,
//                               integral, antipodal lookup, readback): the Hillis-Steele scan
//                               (log2 W passes) vs the paper's neighbour propagation (W - 1
//                               passes), gles and cpu.
// Every case: its own GL context (made current; bench_grid's backends make theirs current
// again), one untimed warm-up, each timed iteration synchronised (readback + glFinish) and
// measured with steady_clock as manual time.
#include <benchmark/benchmark.h>

#include <chrono>
#include <memory>
#include <string>

#include "articover/core/error.h"
#include "articover/gpu/context.h"
#include "articover/gpu/grid.h"
#include "articover/gpu/info_gain.h"
#include "articover/gpu/occupancy.h"
#include "articover/gpu/panorama.h"
#include "articover/gpu/utility.h"
#include "articover/sim/loader.h"

namespace articover::gpu {
namespace {

using Clock = std::chrono::steady_clock;

const World& Cupboard() {
  static const World w =
      LoadWorld(std::string(ARTICOVER_SOURCE_DIR) + "/worlds/cupboard/cupboard.yaml");
  return w;
}

WorldState Open(const World& w) {
  WorldState s = WorldState::Initial(w);
  for (double& p : s.articulation) p = 1.0;
  return s;
}

std::unique_ptr<GlContext> Context(benchmark::State& state) {
  try {
    return GlContext::Create();
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return nullptr;
  }
}

double Seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

void BM_InfoGain(benchmark::State& state, std::string backend, int w, int h, int poses) {
  const World& world = Cupboard();
  std::unique_ptr<GlContext> ctx;
  if (backend == "gles" && !(ctx = Context(state))) return;
  InfoGainParams p;
  p.width_px = w;
  p.height_px = h;
  auto ig = MakeInfoGain(backend, ctx.get(), world, p);
  ig->SetState(Open(world));
  const OrientationSamples samples = OrientationSamples::ForRobot(world.robot);
  std::vector<Iso3> X;
  const Vec3 at(0.0, -0.9, 1.2);
  for (double yaw : samples.Yaws()) {
    for (double pitch : samples.Pitches()) X.push_back(CameraPoseYawPitch(at, yaw, pitch));
  }
  if (poses < int(X.size())) X.resize(size_t(poses));
  ig->EvaluateBatch(X);  // warm-up
  int64_t sum = 0;
  double total_s = 0.0;
  int64_t iterations = 0;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    const auto g = ig->EvaluateBatch(X);
    if (ctx) ctx->Finish();
    const double s = Seconds(t0, Clock::now());
    state.SetIterationTime(s);
    total_s += s;
    ++iterations;
    sum = 0;
    for (int64_t v : g) sum += v;
  }
  state.counters["poses"] = double(X.size());
  state.counters["ms_per_pose"] =
      iterations > 0 ? 1e3 * total_s / (double(iterations) * double(X.size())) : 0.0;
  state.counters["gain_sum"] = double(sum);
  state.SetLabel(ctx ? ctx->caps().renderer : "cpu");
}

void BM_Panorama(benchmark::State& state, int width, int face) {
  const World& world = Cupboard();
  auto ctx = Context(state);
  if (!ctx) return;
  PanoramaParams pp;
  pp.width_px = width;
  pp.face_px = face;
  PanoramaRenderer r(*ctx, world, MakeGridGeometry(world, world.grid.resolution_m), pp);
  r.SetState(Open(world));
  const Vec3 at(-0.34, -0.3, 0.5);
  r.Render(at);  // warm-up
  for (auto _ : state) {
    const auto t0 = Clock::now();
    const Panorama p = r.Render(at);
    ctx->Finish();
    state.SetIterationTime(Seconds(t0, Clock::now()));
    benchmark::DoNotOptimize(p.classes.data());
  }
  state.SetLabel(ctx->caps().renderer);
}

void BM_Utility(benchmark::State& state, std::string integrator, IntegralMethod method, int width) {
  const World& world = Cupboard();
  auto ctx = Context(state);
  if (!ctx) return;
  const GridGeometry grid = MakeGridGeometry(world, world.grid.resolution_m);
  PanoramaParams pp;
  pp.width_px = width;
  Panorama pano;
  {
    PanoramaRenderer r(*ctx, world, grid, pp);
    r.SetState(Open(world));
    pano = r.Render(Vec3(-0.34, -0.3, 0.5));
  }
  auto in = MakePanoramaIntegrator(integrator, ctx.get());
  const ScanSpec spec{width / 4, -1, 0};
  int passes = 0;
  in->CellGains(pano, spec, int(grid.size()), method, &passes);  // warm-up
  for (auto _ : state) {
    const auto t0 = Clock::now();
    const auto g = in->CellGains(pano, spec, int(grid.size()), method, &passes);
    ctx->Finish();
    state.SetIterationTime(Seconds(t0, Clock::now()));
    benchmark::DoNotOptimize(g.data());
  }
  state.counters["passes"] = passes;
  state.SetLabel(integrator == "gles" ? ctx->caps().renderer : "cpu");
}

const bool kRegistered = [] {
  auto ms = [](benchmark::internal::Benchmark* b) {
    return b->UseManualTime()->Unit(benchmark::kMillisecond);
  };
  ms(benchmark::RegisterBenchmark("ig/gles/320x240", BM_InfoGain, std::string("gles"), 320, 240,
                                  144))
      ->MinTime(0.5);
  ms(benchmark::RegisterBenchmark("ig/gles/1280x960", BM_InfoGain, std::string("gles"), 1280, 960,
                                  144))
      ->Iterations(3);
  ms(benchmark::RegisterBenchmark("ig/cpu-raycast/320x240", BM_InfoGain, std::string("cpu-raycast"),
                                  320, 240, 16))
      ->Iterations(2);
  ms(benchmark::RegisterBenchmark("panorama/gles/1024/face1024", BM_Panorama, 1024, 1024))
      ->Iterations(5);
  ms(benchmark::RegisterBenchmark("panorama/gles/512/face256", BM_Panorama, 512, 0))->MinTime(0.5);
  for (int w : {512, 1024}) {
    const std::string sw = std::to_string(w);
    ms(benchmark::RegisterBenchmark(("utility/gles/scan/" + sw).c_str(), BM_Utility,
                                    std::string("gles"), IntegralMethod::kScan, w))
        ->MinTime(0.3);
    ms(benchmark::RegisterBenchmark(("utility/gles/propagation/" + sw).c_str(), BM_Utility,
                                    std::string("gles"), IntegralMethod::kPropagation, w))
        ->Iterations(2);
    ms(benchmark::RegisterBenchmark(("utility/cpu/scan/" + sw).c_str(), BM_Utility,
                                    std::string("cpu"), IntegralMethod::kScan, w))
        ->MinTime(0.3);
  }
  return true;
}();

}  // namespace
}  // namespace articover::gpu
