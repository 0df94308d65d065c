// articover_bench: the grid stages of the paper's Table II on whatever renderer EGL gives.
//
//   costmap/<backend>/<map>/<n>   DistanceTransform::Compute (occupancy -> distance field,
//                                 upload and readback included): cpu-edt, gles-jfa,
//                                 gles-jfa-bounded (cut-off = inflation radius)
//   sssp/<solver>/<map>/<n>       ShortestPathSolver::Solve (weights -> distances, upload and
//                                 readback included): cpu-dijkstra, cpu-dial, gles-bf-flags,
//                                 gles-bf-xfb, gles-bf-tiles
// Maps (experiments/bench.h, shared with `articover bench`): "clutter" (random boxes) and
// "rooms" (rooms with doors), n x n cells at 5 cm, nav2
// inflation defaults, inflation_weight 1. Every GL iteration ends with a readback (a full
// synchronisation), timed with steady_clock as manual time; one untimed warm-up run per case
// (shader compilation and allocation happen before it). Counters: passes (= PathField::
// iterations / DistanceField::passes), fixpoint_pass (first pass that changed nothing), work.
// Backends the factory rejects (unknown name, missing GL feature) are skipped with a message.
//
// Bounding the run: the Alg. 3 fragment solver needs hop-depth full-screen passes; at 1024^2 it
// takes minutes per solve on llvmpipe, so that case is left out unless ARTICOVER_BENCH_FULL=1;
// GL Bellman-Ford cases from 512^2 up run 1 iteration per repetition without warm-up (IsSlow),
// and the ones that take tens of seconds on llvmpipe (flags from 512^2, tiles at 1024^2) run a
// single repetition.
//
// Output: --articover_out=DIR (or env ARTICOVER_BENCH_OUT=DIR) writes DIR/bench.json
// (Google Benchmark JSON; scripts/bench_table.py turns it into docs/benchmarks.md's table).
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "articover/core/error.h"
#include "articover/experiments/bench.h"
#include "articover/gpu/context.h"
#include "articover/gpu/costmap.h"
#include "articover/gpu/shortest_path.h"
#include "gles_bellman_ford.h"

namespace articover::gpu {
namespace {

constexpr double kInflationWeight = 1.0;

std::unique_ptr<GlContext> g_ctx;
std::string g_renderer = "no GL context";

struct Case {
  OccupancyGrid occupancy;
  EdgeWeights weights;
  int source = -1;
};

const Case& GetCase(const std::string& map, int n) {
  static std::map<std::pair<std::string, int>, Case> cache;
  auto it = cache.find({map, n});
  if (it != cache.end()) return it->second;
  Case c;
  c.occupancy =
      map == "rooms" ? experiments::BenchRoomsMap(n, 7) : experiments::BenchClutterMap(n, 7);
  const InflationParams inflation;
  Costmap cm = MakeCostmap(MakeDistanceTransform("cpu-edt", nullptr)->Compute(c.occupancy),
                           inflation, "cpu-edt");
  c.weights = MakeEdgeWeights(cm.nav2, kInflationWeight);
  // Source: the passable cell nearest to the centre of the first room / the map centre.
  const int cx = map == "rooms" ? 24 : n / 2;
  c.source = experiments::NearestPassableCell(c.weights.cell_cost, c.weights.geometry, cx, cx);
  return cache.emplace(std::make_pair(map, n), std::move(c)).first->second;
}

double Seconds(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

void BM_Costmap(benchmark::State& state, std::string backend, std::string map, int n) {
  const Case& c = GetCase(map, n);
  std::unique_ptr<DistanceTransform> dt;
  try {
    const bool gl = backend.rfind("gles", 0) == 0;
    if (gl && !g_ctx) throw EnvironmentError(g_renderer);
    dt = MakeDistanceTransform(backend, gl ? g_ctx.get() : nullptr,
                               InflationParams{}.inflation_radius_m);
  } catch (const std::exception& e) {
    state.SkipWithError(("backend unavailable: " + std::string(e.what())).c_str());
    for (auto _ : state) {
    }
    return;
  }
  const bool gl = backend.rfind("gles", 0) == 0;
  DistanceField f = dt->Compute(c.occupancy);  // warm-up
  for (auto _ : state) {
    if (gl) g_ctx->Finish();
    const auto t0 = std::chrono::steady_clock::now();
    f = dt->Compute(c.occupancy);
    const auto t1 = std::chrono::steady_clock::now();
    state.SetIterationTime(Seconds(t0, t1));
  }
  state.counters["passes"] = f.passes;
  state.SetLabel(gl ? g_renderer : "cpu");
}

// Slow cases (a GL Bellman-Ford solve of seconds): a fixed iteration count and no separate
// warm-up run (shaders are compiled when the solver is made; the first Solve's allocation is
// negligible next to seconds of passes).
bool IsSlow(const std::string& solver, int n) {
  return solver.rfind("gles-bf", 0) == 0 && n >= 512;
}

void BM_Sssp(benchmark::State& state, std::string solver_name, std::string map, int n) {
  const Case& c = GetCase(map, n);
  const bool gl = solver_name.rfind("gles", 0) == 0;
  std::unique_ptr<ShortestPathSolver> solver;
  try {
    if (gl && !g_ctx) throw EnvironmentError(g_renderer);
    solver = MakeShortestPathSolver(solver_name, gl ? g_ctx.get() : nullptr);
  } catch (const std::exception& e) {
    state.SkipWithError(("backend unavailable: " + std::string(e.what())).c_str());
    for (auto _ : state) {
    }
    return;
  }
  PathField f;
  if (!IsSlow(solver_name, n)) f = solver->Solve(c.weights, c.source);  // warm-up
  for (auto _ : state) {
    if (gl) g_ctx->Finish();
    const auto t0 = std::chrono::steady_clock::now();
    f = solver->Solve(c.weights, c.source);
    const auto t1 = std::chrono::steady_clock::now();
    state.SetIterationTime(Seconds(t0, t1));
  }
  state.counters["passes"] = f.iterations;
  if (auto* bf = dynamic_cast<GlesBellmanFord*>(solver.get())) {
    state.counters["fixpoint_pass"] = bf->last_stats().fixpoint_pass;
    state.counters["work"] = static_cast<double>(bf->last_stats().work);
  }
  int64_t reached = 0;
  for (int32_t d : f.dist.data) reached += d != kUnreachable;
  state.counters["reached_cells"] = static_cast<double>(reached);
  state.SetLabel(gl ? g_renderer : "cpu");
}

void RegisterAll() {
  const bool full = std::getenv("ARTICOVER_BENCH_FULL") != nullptr;
  const std::vector<int> sizes = {256, 512, 1024};
  const std::vector<std::string> maps = {"clutter", "rooms"};
  for (const std::string& map : maps) {
    for (int n : sizes) {
      for (const char* b : {"cpu-edt", "gles-jfa", "gles-jfa-bounded"}) {
        auto* r = benchmark::RegisterBenchmark(
            ("costmap/" + std::string(b) + "/" + map + "/" + std::to_string(n)).c_str(), BM_Costmap,
            std::string(b), map, n);
        r->UseManualTime()->Unit(benchmark::kMillisecond)->MinTime(n >= 1024 ? 0.5 : 0.2);
      }
      for (const char* s :
           {"cpu-dijkstra", "cpu-dial", "gles-bf-flags", "gles-bf-xfb", "gles-bf-tiles"}) {
        const std::string name = s;
        // The fragment-shader Alg. 3 needs ~hop-depth full-screen passes: minutes per 1024^2
        // solve on llvmpipe.
        if (name == "gles-bf-flags" && n >= 1024 && !full) continue;
        auto* r = benchmark::RegisterBenchmark(
            ("sssp/" + name + "/" + map + "/" + std::to_string(n)).c_str(), BM_Sssp, name, map, n);
        r->UseManualTime()->Unit(benchmark::kMillisecond);
        if (IsSlow(name, n)) {
          r->Iterations(1);
          // Tens of seconds per solve on llvmpipe: one repetition (no sd) keeps the run short.
          if ((name == "gles-bf-flags" && n >= 512) || (name == "gles-bf-tiles" && n >= 1024)) {
            r->Repetitions(1);
          }
        } else if (name.rfind("gles-bf", 0) == 0) {
          r->Iterations(3);
        } else {
          r->MinTime(0.2);
        }
      }
    }
  }
}

}  // namespace
}  // namespace articover::gpu

int main(int argc, char** argv) {
  std::vector<char*> args(argv, argv + argc);
  std::string out_dir;
  if (const char* e = std::getenv("ARTICOVER_BENCH_OUT")) out_dir = e;
  for (auto it = args.begin(); it != args.end();) {
    const std::string a = *it;
    if (a.rfind("--articover_out=", 0) == 0) {
      out_dir = a.substr(16);
      it = args.erase(it);
    } else {
      ++it;
    }
  }
  std::string out_flag, fmt_flag = "--benchmark_out_format=json";
  if (!out_dir.empty()) {
    std::filesystem::create_directories(out_dir);
    out_flag = "--benchmark_out=" + (std::filesystem::path(out_dir) / "bench.json").string();
    args.push_back(out_flag.data());
    args.push_back(fmt_flag.data());
  }
  try {
    articover::gpu::g_ctx = articover::gpu::GlContext::Create();
    const auto& caps = articover::gpu::g_ctx->caps();
    articover::gpu::g_renderer = caps.renderer + " | " + caps.version;
    benchmark::AddCustomContext("gl_renderer", caps.renderer);
    benchmark::AddCustomContext("gl_version", caps.version);
    benchmark::AddCustomContext("gl_caps", caps.Describe());
  } catch (const std::exception& e) {
    articover::gpu::g_renderer = std::string("no GL context: ") + e.what();
    std::fprintf(stderr, "articover_bench: %s (GL cases are skipped)\n", e.what());
  }
  articover::gpu::RegisterAll();
  int n = static_cast<int>(args.size());
  benchmark::Initialize(&n, args.data());
  if (benchmark::ReportUnrecognizedArguments(n, args.data())) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  // Destroy the context before static destruction (context.cpp keeps static EGL bookkeeping that
  // may be gone by then).
  articover::gpu::g_ctx.reset();
  return 0;
}
