#pragma once
// `articover bench`: the paper's Table II on the machine it runs on, plus the next-best-view
// step time, a closed-loop kitchen run and peak memory (docs/performance.md).
//
// What is timed (one "frame" each; mean +- sd over the timed frames after warm-up):
//   Alg. 1  DistanceTransform::Compute (upload, passes, readback) of an occupancy grid
//   Alg. 2/3 ShortestPathSolver::Solve (upload, passes, readback) from one source cell
//   Alg. 4  InfoGainEvaluator::EvaluateBatch of the 144 orientations of one position, divided
//           by the batch size (time per view, the paper's unit; the planner batches like this)
//   Alg. 5  PanoramaRenderer::Render (6 cube passes, projection, readback)
//   Alg. 6  PanoramaIntegrator::CellGains of one panorama (integral, antipodal lookup, readback)
// Every GL frame is bracketed by glFinish (wall clock, steady_clock) and, where the context has
// GL_EXT_disjoint_timer_query, a GL_TIME_ELAPSED query (GPU time); both are reported.
// Sizes: "paper" (256^2 grid, 1280x960 IG camera, 1024x512 panorama with 1024^2 faces),
// "default" (articover's defaults: the kitchen's navigation grid, PlannerParams' 160x120 IG
// camera and 256-wide panorama with 128^2 faces), "tiny" (smoke tests only).
//
// The report is one JSON document (BenchReport::json); BenchMarkdown renders it (Table II
// layout with the paper's columns beside ours, floors and ratios, NBV and run tables), so a
// stored JSON regenerates the markdown.
#include <cstdio>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "articover/gpu/grid.h"

namespace articover::experiments {

struct BenchOptions {
  int frames = 10;        // timed frames per case (fewer if budget_s runs out, at least 2)
  int warmup = 2;         // untimed frames before
  double budget_s = 8.0;  // per case: stop timing once this much wall time passed (>= 2 frames)
  /// Times every case, the NBV steps, the closed loop and the processes are measured, one
  /// round after the other. With more than one, a row pools the frames of all rounds, prices its
  /// floor at the cheapest of the rounds' prices and keeps each round's numbers ("rounds"), so
  /// a shared machine's drift shows as a range instead of a single lucky or unlucky run.
  int rounds = 1;
  std::vector<std::string> sizes = {"paper", "default"};  // "paper", "default", "tiny"
  /// "" = everything; else one of "alg1".."alg6", "nbv", "run" (the closed loop), "process"
  /// (whole `articover plan` and `articover run` processes), or a comma list of those.
  std::string only;
  bool closed_loop = true;  // the full kitchen run (--quick turns it off)
  int nbv_steps = 3;        // planned steps per world for the NBV step statistics
  int closed_loop_max_steps = 20;
  std::vector<std::string> nbv_worlds = {"worlds/kitchen/kitchen.yaml",
                                         "worlds/cupboard/cupboard.yaml"};
  std::string kitchen = "worlds/kitchen/kitchen.yaml";  // Alg. 1-6 "default" inputs, the run
  std::string source_dir = ".";  // relative world paths are resolved against this
  uint64_t seed = 1;
  int gpu_device = -1;  // EGL device index (ContextOptions::device_index); -1 = first that works
  /// The `articover` executable that section "process" times as child processes (`plan` and
  /// `run --max-steps 1` on the kitchen, once per round); empty: the section is skipped.
  std::string executable;
  std::FILE* progress = stderr;  // one line per case; nullptr = silent
  /// --quick: 3 frames, 1 warm-up, 2 s per case, 2 NBV steps, no closed loop.
  void ApplyQuick();
  /// Throws InputError naming the option.
  void Validate() const;
  /// True if `what` ("alg1".."alg6", "nbv", "run", "process") is selected by `only`.
  bool Selected(const std::string& what) const;
};

struct BenchReport {
  nlohmann::json json;
};

/// Runs everything selected. Needs a GL context for the GLES rows (without one they are
/// reported "n/a" with the reason; the NBV and closed-loop sections then fail with
/// EnvironmentError as `articover run` does).
BenchReport RunBench(const BenchOptions& options);

/// The markdown of a report (machine, Table II layout, floors, auto choices, NBV, run, memory).
std::string BenchMarkdown(const nlohmann::json& report);

/// Writes `markdown` to `path`. If the file exists and holds the markers
/// "<!-- articover-bench:begin -->" and "<!-- articover-bench:end -->", only the text between
/// them is replaced (so a hand-written document keeps its prose); otherwise the whole file is
/// written. Throws InputError when it cannot write.
void WriteMarkdownSection(const std::string& path, const std::string& markdown);

// ---- Synthetic maps (shared with the Google Benchmark target articover_bench) ----

/// Random boxes 2..12 cells covering about 8 % of an n x n map (5 cm cells), plus the outer
/// wall. Deterministic for a seed.
gpu::OccupancyGrid BenchClutterMap(int n, uint32_t seed);
/// Rooms on a 2.4 m pitch, 10 cm walls, one 1.1 m door per wall at a random place.
gpu::OccupancyGrid BenchRoomsMap(int n, uint32_t seed);
/// The passable cell (cell_cost >= 0) nearest to (cx, cy); -1 if none.
int NearestPassableCell(const std::vector<int32_t>& cell_cost, const gpu::GridGeometry& g, int cx,
                        int cy);

// ---- Machine facts ----

/// "model name" of /proc/cpuinfo (or "unknown"), and the logical processors listed there.
std::string CpuModel();
int CpuCount();
/// Peak resident set size of this process (getrusage ru_maxrss), MiB.
double PeakRssMiB();

}  // namespace articover::experiments
