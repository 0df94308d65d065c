// `articover bench` (bench.h): times Alg. 1-6 at the paper's and articover's default sizes, the
// NBV step on the kitchen and the cupboard, a closed-loop kitchen run and peak memory, into one
// JSON report.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "articover/core/error.h"
#include "articover/experiments/auto_world.h"
#include "articover/experiments/bench.h"
#include "articover/experiments/build_info.h"
#include "articover/experiments/closed_loop.h"
#include "articover/experiments/embree_info_gain.h"
#include "articover/gpu/context.h"
#include "articover/gpu/costmap.h"
#include "articover/gpu/info_gain.h"
#include "articover/gpu/navigation.h"
#include "articover/gpu/occupancy.h"
#include "articover/gpu/panorama.h"
#include "articover/gpu/shortest_path.h"
#include "articover/gpu/utility.h"
#include "articover/planner/planner.h"
#include "articover/sim/loader.h"
#include "bench_internal.h"

#if defined(ARTICOVER_HAVE_OPENCV)
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#endif

namespace articover::experiments {

namespace {

using Clock = std::chrono::steady_clock;
using nlohmann::json;

json CalibrationJson(const bench::Calibration& c) {
  return {{"ok", c.ok},
          {"note", c.note},
          {"size", c.size},
          {"reps", c.reps},
          {"sync_ms", c.sync_ms},
          {"pass0_ms", c.pass0_ms},
          {"pass1_ms", c.pass1_ms},
          {"pass9_ms", c.pass9_ms},
          {"ns_per_fragment_0_taps", c.ns_per_frag_0},
          {"ns_per_fragment_1_tap", c.ns_per_frag_1},
          {"ns_per_fragment_9_taps", c.ns_per_frag_9},
          {"triangles", c.triangles},
          {"triangles_ms", c.triangles_ms},
          {"ns_per_triangle", c.ns_per_triangle},
          {"us_per_draw", c.us_per_draw}};
}
namespace fs = std::filesystem;

const std::set<std::string> kSections = {"alg1", "alg2", "alg3", "alg4",   "alg5",
                                         "alg6", "nbv",  "run",  "process"};
const std::set<std::string> kSizeSets = {"paper", "default", "tiny"};
// Passes of each kind in the calibrations before and after every GLES case (the fastest kept).
constexpr int kLocalCalibrationReps = 5;
// The rasterisation bound's runs (bench::RasterBound::Measure): at least kLocalCalibrationReps,
// more while they took under this many ms in all.
constexpr int kRasterBoundMaxRuns = 40;
constexpr double kRasterBoundBudgetMs = 400.0;

std::vector<std::string> SplitComma(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

double MsSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

json StatsJson(const std::vector<double>& v) {
  if (v.empty()) return nullptr;
  double mean = 0.0;
  for (double x : v) mean += x;
  mean /= double(v.size());
  double var = 0.0;
  for (double x : v) var += (x - mean) * (x - mean);
  const double sd = v.size() > 1 ? std::sqrt(var / double(v.size() - 1)) : 0.0;
  return {{"n", v.size()},
          {"mean_ms", mean},
          {"sd_ms", sd},
          {"min_ms", *std::min_element(v.begin(), v.end())},
          {"max_ms", *std::max_element(v.begin(), v.end())}};
}

// The notes' line for a Bellman-Ford variant's work floor ({ms, ratio, formula}).
std::string WorkFloorNote(const json& w) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), " %.3g ms: %.3gx", w["ms"].get<double>(),
                w["ratio"].get<double>());
  return "work floor (" + w["formula"].get<std::string>() + ")" + buf;
}

// The notes' line for a rasterisation bound ({ms, over_floor, mean_over_bound, formula}).
std::string RasterBoundNote(const json& b) {
  char buf[160];
  std::snprintf(buf, sizeof(buf), " %.3g ms, %.3gx the floor; the mean is %.3gx it",
                b["ms"].get<double>(), b["over_floor"].get<double>(),
                b["mean_over_bound"].get<double>());
  return "rasterisation bound (" + b["formula"].get<std::string>() + ")" + buf;
}

double Median(std::vector<double> v) {
  ARTICOVER_CHECK(!v.empty());
  std::sort(v.begin(), v.end());
  const size_t h = v.size() / 2;
  return v.size() % 2 ? v[h] : 0.5 * (v[h - 1] + v[h]);
}

// One row per case from the rows of several rounds of the same cases (the case list is the
// same in every round): the frames of all rounds pooled (Table II's mean +- sd), each round's
// mean, floor and ratios under "rounds", and as the row's floor and ratios the medians of the
// rounds' (each round's ratio is its mean over the floor priced around it, a like-for-like
// pair; a pooled mean over one round's floor would mix the machine's speeds of different
// minutes). A round in which the case failed makes the merged row that round's failure: a
// failure is never averaged away.
json MergeRounds(const std::vector<json>& rounds) {
  json merged = json::array();
  const json& first = rounds.front();
  for (size_t i = 0; i < first.size(); ++i) {
    json r = first[i];
    std::vector<double> wall, gl, floors, ratios, best_ratios, work_floors, work_ratios;
    std::vector<double> bounds, bounds_over_floor, means_over_bound;
    bool gl_all = true;
    json per = json::array();
    for (const json& round : rounds) {
      ARTICOVER_CHECK(round.size() == first.size());
      const json& x = round[i];
      ARTICOVER_CHECK(x["backend"] == r["backend"] && x["size"] == r["size"] &&
                      x["size_set"] == r["size_set"] && x["alg"] == r["alg"]);
      if (x["status"] != "ok" || !x["timing"].is_object()) {
        if (r["status"] == "ok") r = x;
        continue;
      }
      const json& t = x["timing"];
      for (double v : t["wall_frames_ms"]) wall.push_back(v);
      if (t.contains("gl_timer_frames_ms")) {
        for (double v : t["gl_timer_frames_ms"]) gl.push_back(v);
      } else {
        gl_all = false;
      }
      json one = {{"mean_ms", t["wall"]["mean_ms"]}, {"min_ms", t["wall"]["min_ms"]}};
      if (x["floor"].is_object()) {
        one["floor_ms"] = x["floor"]["ms"];
        one["ratio_to_floor"] = x["ratio_to_floor"];
        one["ratio_to_floor_best_frame"] = x["ratio_to_floor_best_frame"];
        floors.push_back(x["floor"]["ms"].get<double>());
        ratios.push_back(x["ratio_to_floor"].get<double>());
        best_ratios.push_back(x["ratio_to_floor_best_frame"].get<double>());
      }
      if (x.contains("work_floor")) {
        one["work_floor_ms"] = x["work_floor"]["ms"];
        one["work_floor_ratio"] = x["work_floor"]["ratio"];
        work_floors.push_back(x["work_floor"]["ms"].get<double>());
        work_ratios.push_back(x["work_floor"]["ratio"].get<double>());
      }
      if (x.contains("raster_bound") && x["raster_bound"].contains("over_floor")) {
        const json& b = x["raster_bound"];
        one["raster_bound_ms"] = b["ms"];
        one["raster_bound_over_floor"] = b["over_floor"];
        one["mean_over_raster_bound"] = b["mean_over_bound"];
        bounds.push_back(b["ms"].get<double>());
        bounds_over_floor.push_back(b["over_floor"].get<double>());
        means_over_bound.push_back(b["mean_over_bound"].get<double>());
      }
      per.push_back(one);
    }
    if (r["status"] != "ok" || wall.empty()) {
      merged.push_back(r);
      continue;
    }
    json& t = r["timing"];
    t["frames"] = wall.size();
    t["wall"] = StatsJson(wall);
    t["wall_frames_ms"] = wall;
    if (gl_all && gl.size() == wall.size()) {
      t["gl_timer"] = StatsJson(gl);
      t["gl_timer_frames_ms"] = gl;
    } else {
      t["gl_timer"] = nullptr;
      t.erase("gl_timer_frames_ms");
    }
    if (!floors.empty() && r["floor"].is_object()) {
      r["floor"]["ms"] = Median(floors);
      r["floor"]["priced"] = "median of the rounds' floors, each priced around its case";
      r["floor"].erase("ms_at_start_prices");
      r.erase("calibration_local");  // each round's prices differ; the rounds keep their floors
      r["ratio_to_floor"] = Median(ratios);
      r["ratio_to_floor_best_frame"] = Median(best_ratios);
    }
    if (!work_floors.empty() && r.contains("work_floor")) {
      const std::string old_note = WorkFloorNote(r["work_floor"]);
      r["work_floor"]["ms"] = Median(work_floors);
      r["work_floor"]["ratio"] = Median(work_ratios);
      for (json& n : r["notes"])
        if (n == old_note) n = WorkFloorNote(r["work_floor"]);
    }
    if (!bounds.empty() && r.contains("raster_bound")) {
      const std::string old_note = RasterBoundNote(r["raster_bound"]);
      json& b = r["raster_bound"];
      b["ms"] = Median(bounds);
      b["over_floor"] = Median(bounds_over_floor);
      b["mean_over_bound"] = Median(means_over_bound);
      for (json& n : r["notes"])
        if (n == old_note) n = RasterBoundNote(b);
    }
    r["rounds"] = per;
    merged.push_back(r);
  }
  return merged;
}

std::string ReadFirstLine(const std::string& path) {
  std::ifstream f(path);
  std::string line;
  std::getline(f, line);
  return line;
}

std::string UtcNow() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof(buf), "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string SizeName(int w, int h) { return std::to_string(w) + "x" + std::to_string(h); }

// The Table II row an entry belongs to (the paper's names).
const char* AlgName(int alg) {
  switch (alg) {
    case 1:
      return "Alg. 1: costmap";
    case 2:
      return "Alg. 2: Bellman-Ford XFB";
    case 3:
      return "Alg. 3: Bellman-Ford";
    case 4:
      return "Alg. 4: information gain";
    case 5:
      return "Alg. 5: panorama rendering";
    case 6:
      return "Alg. 6: utility map";
  }
  return "?";
}

// Inputs of one size set.
struct SizeSet {
  std::string name;
  std::string grid_source;  // "synthetic clutter 256x256", "kitchen navigation grid"
  gpu::OccupancyGrid occupancy;
  gpu::EdgeWeights weights;
  int source = -1;
  int ig_w = 0, ig_h = 0, ig_poses = 144, raycast_poses = 16;
  int embree_poses = 16;  // one ray per pixel: fewer poses at 1280x960
  int pano_w = 0, pano_face = 0;
};

// Records the wall time and stage timings of every Plan call, the stop plan included (the
// closed loop keeps no record of the plan that stopped it).
class TimedPlanner final : public planner::Planner {
 public:
  struct Call {
    double ms = 0.0;
    bool stop = false;
    std::vector<std::pair<std::string, double>> timings_ms;
  };
  explicit TimedPlanner(std::unique_ptr<planner::Planner> inner) : inner_(std::move(inner)) {}
  std::string name() const override { return inner_->name(); }
  planner::StepPlan Plan(const WorldState& state, const CoverageState& coverage) override {
    const auto t0 = Clock::now();
    planner::StepPlan p = inner_->Plan(state, coverage);
    calls.push_back({MsSince(t0), p.stop, p.timings_ms});
    return p;
  }
  std::vector<Call> calls;

 private:
  std::unique_ptr<planner::Planner> inner_;
};

class Runner {
 public:
  explicit Runner(const BenchOptions& o) : o_(o) {}

  BenchReport Run();

 private:
  void Log(const char* fmt, ...) {
    if (!o_.progress) return;
    va_list ap;
    va_start(ap, fmt);
    std::fprintf(o_.progress, "bench: ");
    std::vfprintf(o_.progress, fmt, ap);
    std::fprintf(o_.progress, "\n");
    std::fflush(o_.progress);
    va_end(ap);
  }

  std::string Resolve(const std::string& p) const {
    if (fs::path(p).is_absolute() || fs::exists(p)) return p;
    return (fs::path(o_.source_dir) / p).string();
  }

  const World& Kitchen() {
    if (!kitchen_) {
      kitchen_ = std::make_unique<World>(ResolveWorld(LoadWorld(Resolve(o_.kitchen)), ctx_.get()));
    }
    return *kitchen_;
  }

  json Machine();
  ClosedLoopResult TimedRun(const World& world, const std::string& path, int max_steps,
                            std::vector<TimedPlanner::Call>* calls, double* wall_s);
  void Nbv(json* report);
  void Processes(json* report);
  // What every case of one size set shares.
  struct SetCases {
    SetCases(const SizeSet& set, const World& kitchen)
        : s(set),
          world(kitchen),
          state0(WorldState::Initial(kitchen)),
          at(state0.base.x, state0.base.y, state0.camera_height_m) {}
    const SizeSet& s;
    const World& world;            // the kitchen
    WorldState state0;             // its initial state
    Vec3 at;                       // the camera at the robot's start
    std::string grid;              // "WxH" of the set's navigation grid
    double px = 0.0;               // its cells
    std::string auto_dt, auto_sp;  // the auto distance and path backends' names
    gpu::GridGeometry world_grid;  // the kitchen's grid at its resolution (Alg. 6's cells)
    int face = 0;                  // Alg. 5's cube face side
    gpu::Panorama pano;            // rendered by Alg. 5's case, the input of Alg. 6's
  };
  // One case of Table II per size set: the sections that select it and its rows.
  struct AlgCase {
    std::vector<const char*> sections;
    void (Runner::*run)(SetCases&);
  };
  static const AlgCase kAlgCases[];

  void Algorithms(json* report);
  void SetAutoChoices();
  json SizeSetJson(const SizeSet& s) const;
  void DistanceCases(SetCases& c);
  void DistanceCase(const SetCases& c, const std::string& name);
  void PathCases(SetCases& c);
  void PathCase(const SetCases& c, const std::string& name, int hop);
  void InfoGainCases(SetCases& c);
  void InfoGainCase(const SetCases& c, const std::string& name, const std::vector<Iso3>& poses);
  void CompareEmbreeWithGles(const SetCases& c, const gpu::InfoGainParams& p,
                             const std::vector<Iso3>& batch, int64_t sum, json& r);
  void FinishGlesInfoGain(const SetCases& c, const gpu::InfoGainParams& p,
                          const std::vector<Iso3>& batch, const json& t, json& r);
  void PanoramaCase(SetCases& c);
  void UtilityCases(SetCases& c);
  void UtilityCase(const SetCases& c, const std::string& integrator, gpu::IntegralMethod method,
                   const std::string& label);
  SizeSet MakeSizeSet(const std::string& name);
  void OpenCvDistanceRow(const SizeSet& s, const std::string& grid);

  // Times `fn` (one frame) o_.frames times after o_.warmup untimed runs; per-frame values are
  // divided by `divide` (a batch of poses -> per view). gl: bracket with glFinish and the timer
  // query.
  template <typename Fn>
  json TimeFrames(bool gl, double divide, Fn&& fn) {
    local_cal_ = cal_;
    local_priced_ = false;
    // The prices before the case: before its warm-up, which re-warms what the calibration's
    // 512^2 targets evicted (measured after the warm-up, Alg. 5's mean rose by half).
    bench::Calibration before;
    if (gl && calibrator_) {
      ctx_->MakeCurrent();
      before = calibrator_->Measure(kLocalCalibrationReps);
    }
    const auto warm = Clock::now();
    for (int i = 0; i < o_.warmup; ++i) {
      // A case of seconds per frame is warm after one frame; more would only eat the budget.
      if (i >= 1 && MsSince(warm) > 0.25e3 * o_.budget_s) break;
      if (gl) ctx_->MakeCurrent();
      fn();
    }
    std::optional<bench::GlTimeQuery> query;
    if (gl) {
      ctx_->MakeCurrent();
      query.emplace(timer_);
    }
    std::vector<double> wall, gpu;
    const auto start = Clock::now();
    for (int i = 0; i < o_.frames; ++i) {
      if (i >= 2 && MsSince(start) > 1e3 * o_.budget_s) break;
      if (gl) {
        ctx_->MakeCurrent();
        ctx_->Finish();
      }
      const auto t0 = Clock::now();
      if (query) query->Begin();
      fn();
      if (query) query->End();
      if (gl) ctx_->Finish();
      wall.push_back(MsSince(t0) / divide);
      if (query) {
        if (auto ms = query->ResultMs()) gpu.push_back(*ms / divide);
      }
    }
    json t;
    t["frames"] = wall.size();
    t["warmup"] = o_.warmup;
    t["wall"] = StatsJson(wall);
    t["gl_timer"] = gl && gpu.size() == wall.size() ? StatsJson(gpu) : json(nullptr);
    t["wall_frames_ms"] = wall;  // every timed frame, in order (rounds pool these)
    if (gl && gpu.size() == wall.size()) t["gl_timer_frames_ms"] = gpu;
    if (!gl) {
      t["gl_timer_note"] = "CPU backend";
    } else if (!timer_) {
      t["gl_timer_note"] = timer_note_;
    } else if (gpu.size() != wall.size()) {
      t["gl_timer_note"] = "disjoint event during some frames: GPU time not reported";
    } else if (!wall.empty() &&
               t["gl_timer"]["mean_ms"].get<double>() < 0.05 * t["wall"]["mean_ms"].get<double>()) {
      // llvmpipe's time-elapsed query covers rasterisation, not compute dispatches or the
      // CPU-side waits of readbacks.
      t["gl_timer_note"] =
          "the GL timer saw under 5 % of the wall time (work outside the "
          "query's reach, e.g. compute dispatches on llvmpipe)";
    }
    budget_note_ = int(wall.size()) < o_.frames;
    if (gl && calibrator_) {
      ctx_->MakeCurrent();
      local_cal_ = bench::CheapestPrices(before, calibrator_->Measure(kLocalCalibrationReps));
      local_priced_ = local_cal_.ok;
      if (!local_priced_) local_cal_ = cal_;
    }
    return t;
  }

  std::string BudgetText() const {
    char buf[32];
    std::snprintf(buf, sizeof(buf), "%g", o_.budget_s);
    return buf;
  }

  json Row(int alg, const std::string& set, const std::string& size, const std::string& backend,
           const std::string& kind) {
    json r;
    r["alg"] = alg;
    r["algorithm"] = AlgName(alg);
    r["size_set"] = set;
    r["size"] = size;
    r["backend"] = backend;
    r["kind"] = kind;
    r["status"] = "ok";
    r["auto"] = false;
    r["iterations"] = nullptr;
    r["floor"] = nullptr;
    r["ratio_to_floor"] = nullptr;
    return r;
  }

  // A floor in terms of the calibration's prices.
  using FloorFn = std::function<double(const bench::Calibration&)>;

  // Records the timing and, for a GLES case, its floor priced with local_cal_ (the prices
  // measured around the case's frames by TimeFrames) and the ratios of the mean and of the
  // best frame to it; the floor at the start-of-run prices is kept beside for comparison.
  void Finish(json& r, const json& timing, const FloorFn& floor = {},
              const std::string& floor_formula = "") {
    r["timing"] = timing;
    if (budget_note_) {
      r["notes"].push_back("stopped after " + std::to_string(timing["frames"].get<int>()) +
                           " frames: the per-case budget of " + BudgetText() + " s ran out");
    }
    if (floor && local_cal_.ok && timing["wall"].is_object()) {
      const double floor_ms = std::max(1e-9, floor(local_cal_));
      r["floor"] = {{"ms", floor_ms},
                    {"formula", floor_formula},
                    {"priced", local_priced_ ? "around the case" : "at the start of the cases"},
                    {"ms_at_start_prices", floor(cal_)}};
      r["ratio_to_floor"] = timing["wall"]["mean_ms"].get<double>() / floor_ms;
      r["ratio_to_floor_best_frame"] = timing["wall"]["min_ms"].get<double>() / floor_ms;
      r["calibration_local"] = CalibrationJson(local_cal_);
      if (r.contains("raster_bound")) {
        json& b = r["raster_bound"];
        b["over_floor"] = b["ms"].get<double>() / floor_ms;
        b["mean_over_bound"] = timing["wall"]["mean_ms"].get<double>() / b["ms"].get<double>();
        r["notes"].push_back(RasterBoundNote(b));
      }
    }
    const json& w = timing["wall"];
    Log("%-28s %-8s %-10s %-18s %9.3f ms (n=%d)%s", r["algorithm"].get<std::string>().c_str(),
        r["size_set"].get<std::string>().c_str(), r["size"].get<std::string>().c_str(),
        r["backend"].get<std::string>().c_str(), w.is_object() ? w["mean_ms"].get<double>() : 0.0,
        timing["frames"].get<int>(),
        r["iterations"].is_null()
            ? ""
            : (" [" + std::to_string(r["iterations"].get<int>()) + " passes]").c_str());
    rows_.push_back(r);
  }

  // Measures the rasterisation bound (bench::RasterBound) of `views` at w x h right after a
  // case's frames, per `divide` views, into r["raster_bound"]; Finish adds its ratios.
  void MeasureRasterBound(json& r, int w, int h, const std::vector<std::vector<float>>& views,
                          double divide, const std::string& formula) {
    ctx_->MakeCurrent();
    bench::RasterBound bound(w, h, views);
    const bench::RasterBound::Result b =
        bound.Measure(kLocalCalibrationReps, kRasterBoundMaxRuns, kRasterBoundBudgetMs);
    if (!b.ok) {
      r["notes"].push_back("rasterisation bound not measured: " + b.note);
      return;
    }
    r["raster_bound"] = {{"ms", b.ms / divide}, {"formula", formula}, {"runs", b.runs}};
  }

  void Unavailable(json r, const std::string& status, const std::string& why) {
    r["status"] = status;
    r["notes"].push_back(why);
    r["timing"] = nullptr;
    Log("%-28s %-8s %-10s %-18s %s: %s", r["algorithm"].get<std::string>().c_str(),
        r["size_set"].get<std::string>().c_str(), r["size"].get<std::string>().c_str(),
        r["backend"].get<std::string>().c_str(), status.c_str(), why.c_str());
    rows_.push_back(std::move(r));
  }

  const BenchOptions& o_;
  std::unique_ptr<gpu::GlContext> ctx_;
  std::string no_gl_;
  bool timer_ = false;
  std::string timer_note_;
  bench::Calibration cal_;  // at the start of the cases (the run's header line)
  // Prices the floors next to every GLES case: calibrated right before and right after the
  // case's frames, the cheaper of each price kept (local_cal_).
  std::unique_ptr<bench::Calibrator> calibrator_;
  bench::Calibration local_cal_;
  bool local_priced_ = false;  // local_cal_ was measured around the case (else it is cal_)
  std::unique_ptr<World> kitchen_;
  json rows_ = json::array();
  bool budget_note_ = false;
  std::string auto_distance_, auto_path_, auto_ig_, auto_integrator_;
};

json Runner::Machine() {
  json m;
  m["cpu_model"] = CpuModel();
  m["cpu_count"] = CpuCount();
  m["hardware_concurrency"] = std::thread::hardware_concurrency();
  m["load_average_at_start"] = ReadFirstLine("/proc/loadavg");
  m["date_utc"] = UtcNow();
  if (const char* lp = std::getenv("LP_NUM_THREADS")) m["LP_NUM_THREADS"] = lp;
  const BuildInfo b = GetBuildInfo();
  m["build"] = {{"version", b.version},
                {"git_revision", b.git_revision},
                {"build_type", b.build_type},
                {"host", b.host}};
  if (ctx_) {
    const gpu::Capabilities& c = ctx_->caps();
    m["gl"] = {{"renderer", c.renderer}, {"version", c.version},   {"vendor", c.vendor},
               {"platform", c.platform}, {"software", c.software}, {"timer_query", c.timer_query},
               {"caps", c.Describe()}};
  } else {
    m["gl"] = {{"renderer", nullptr}, {"error", no_gl_}};
  }
  m["timer_query_note"] = timer_ ? "GL_EXT_disjoint_timer_query present: the GL column is "
                                   "GL_TIME_ELAPSED of the commands of one frame"
                                 : timer_note_;
  return m;
}

SizeSet Runner::MakeSizeSet(const std::string& name) {
  SizeSet s;
  s.name = name;
  if (name == "default") {
    // articover's defaults: the kitchen's navigation grid (world resolution), PlannerParams'
    // Alg. 4 and Alg. 5 resolutions.
    const World& w = Kitchen();
    gpu::Navigator nav(ctx_.get(), w);
    const WorldState st = WorldState::Initial(w);
    const gpu::NavigationMaps m =
        nav.Compute(st, Eigen::Vector2d(st.base.x, st.base.y), gpu::SourceMode::kSnap);
    s.grid_source = "kitchen navigation grid (" + w.name + ", initial state)";
    s.occupancy = m.occupancy;
    s.weights = m.weights;
    s.source = m.weights.geometry.Index(m.source_cell.x(), m.source_cell.y());
    if (auto_distance_.empty()) {
      auto_distance_ = m.distance_backend + ": " + m.distance_reason;
      auto_path_ = m.path_backend + ": " + m.backend_reason;
    }
    const planner::PlannerParams pp;
    s.ig_w = pp.ig_width_px;
    s.ig_h = pp.ig_height_px;
    s.pano_w = pp.panorama_width_px;
    s.pano_face = 0;
    return s;
  }
  const int n = name == "paper" ? 256 : 32;
  s.grid_source = "synthetic clutter map (random boxes, 8 %, seed " + std::to_string(o_.seed) +
                  "), " + SizeName(n, n);
  s.occupancy = BenchClutterMap(n, uint32_t(o_.seed));
  const gpu::InflationParams inflation;
  gpu::Costmap cm = gpu::MakeCostmap(
      gpu::MakeDistanceTransform("cpu-edt", nullptr)->Compute(s.occupancy), inflation, "cpu-edt");
  s.weights = gpu::MakeEdgeWeights(cm.nav2, 1.0);
  s.source = NearestPassableCell(s.weights.cell_cost, s.weights.geometry, n / 2, n / 2);
  if (name == "paper") {
    s.ig_w = 1280;
    s.ig_h = 960;
    s.pano_w = 1024;
    s.pano_face = 1024;
    s.embree_poses = 4;
  } else {
    s.ig_w = 64;
    s.ig_h = 48;
    s.ig_poses = 8;
    s.raycast_poses = 2;
    s.embree_poses = 2;
    s.pano_w = 64;
    s.pano_face = 32;
  }
  return s;
}

// OpenCV's exact distance transform beside Alg. 1 (the usual CPU baseline of a distance
// transform). Timed is
// cv::distanceTransform alone: the grid is converted to OpenCV's layout (0 = obstacle) before the
// frames, and the result stays in cells, both in OpenCV's favour. It computes the distance only;
// cpu-edt also returns each cell's nearest obstacle cell. Checked against cpu-edt (both exact).
void Runner::OpenCvDistanceRow(const SizeSet& s, const std::string& grid) {
  json r = Row(1, s.name, grid, "opencv-distanceTransform", "external");
  r["auto"] = false;
#if defined(ARTICOVER_HAVE_OPENCV)
  const gpu::GridGeometry& g = s.occupancy.geometry;
  cv::Mat free_cells(g.height, g.width, CV_8UC1);
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x)
      free_cells.at<uint8_t>(y, x) = s.occupancy.at(x, y) != 0 ? 0 : 255;
  cv::Mat dist;
  const json t = TimeFrames(false, 1.0, [&] {
    cv::distanceTransform(free_cells, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  });
  const gpu::DistanceField exact =
      gpu::MakeDistanceTransform("cpu-edt", nullptr)->Compute(s.occupancy);
  double max_diff_m = 0.0;
  bool any_obstacle = false;
  for (uint8_t o : s.occupancy.data) any_obstacle = any_obstacle || o != 0;
  for (int y = 0; y < g.height && any_obstacle; ++y) {
    for (int x = 0; x < g.width; ++x) {
      const double d = double(dist.at<float>(y, x)) * g.resolution_m;
      max_diff_m = std::max(max_diff_m, std::abs(d - double(exact.distance_m.at(x, y))));
    }
  }
  r["iterations"] = 2;
  r["iterations_kind"] = "separable EDT passes (Felzenszwalb-Huttenlocher, DIST_MASK_PRECISE)";
  r["max_abs_diff_to_cpu_edt_m"] = max_diff_m;
  r["threads"] = cv::getNumThreads();
  char diff[32];
  std::snprintf(diff, sizeof diff, "%.3g", max_diff_m);
  r["notes"].push_back("external baseline: OpenCV " CV_VERSION
                       " cv::distanceTransform(DIST_L2, DIST_MASK_PRECISE, CV_32F) with " +
                       std::to_string(cv::getNumThreads()) +
                       " thread(s); timed alone (grid converted before the frames); distance "
                       "only, where cpu-edt also returns the nearest obstacle cell; max |d - "
                       "cpu-edt| = " +
                       std::string(diff) + " m");
  Finish(r, t);
#else
  Unavailable(r, "not installed",
              "OpenCV's distanceTransform(DIST_L2, DIST_MASK_PRECISE) is the usual CPU "
              "baseline; this build has no OpenCV imgproc (scripts/setup.sh installs "
              "libopencv-imgproc-dev; cmake/ExternalBaselines.cmake finds it)");
#endif
}

// The cases in the report's order; Alg. 5's renders the panorama that Alg. 6's integrate.
const Runner::AlgCase Runner::kAlgCases[] = {
    {{"alg1"}, &Runner::DistanceCases}, {{"alg2", "alg3"}, &Runner::PathCases},
    {{"alg4"}, &Runner::InfoGainCases}, {{"alg5", "alg6"}, &Runner::PanoramaCase},
    {{"alg6"}, &Runner::UtilityCases},
};

void Runner::Algorithms(json* report) {
  const World& world = Kitchen();
  SetAutoChoices();
  // The auto choices of Alg. 1-3 as the planner's navigator makes them on the kitchen (a
  // software renderer decides without measuring; hardware measures at the kitchen grid).
  MakeSizeSet("default");
  json sets = json::array();
  for (const std::string& set_name : o_.sizes) {
    const SizeSet s = MakeSizeSet(set_name);
    const gpu::GridGeometry& g = s.weights.geometry;
    SetCases c(s, world);
    c.grid = SizeName(g.width, g.height);
    c.px = double(g.size());
    c.auto_dt = auto_distance_.substr(0, auto_distance_.find(':'));
    c.auto_sp = auto_path_.substr(0, auto_path_.find(':'));
    c.world_grid = gpu::MakeGridGeometry(world, world.grid.resolution_m);
    c.face = s.pano_face > 0 ? s.pano_face : s.pano_w / 2;
    sets.push_back(SizeSetJson(s));
    for (const AlgCase& a : kAlgCases) {
      bool selected = false;
      for (const char* section : a.sections) selected = selected || o_.Selected(section);
      if (selected) (this->*a.run)(c);
    }
  }
  (*report)["size_sets"] = sets;
  (*report)["auto"] = {{"distance", auto_distance_},
                       {"path", auto_path_},
                       {"info_gain", auto_ig_},
                       {"integrator", auto_integrator_},
                       {"panorama", "gles (the only backend)"}};
  (*report)["auto"]["note"] =
      "Alg. 1-3: the choice of the planner's Navigator on the kitchen (NavigationParams "
      "\"auto\"); rows marked auto at other sizes use the same name";
}

void Runner::SetAutoChoices() {
  const bool gl = ctx_ != nullptr;
  auto_ig_ = gl ? "gles: PlannerParams::ig_backend \"auto\" = gles when a GL context exists"
                : "cpu-raycast: no GL context";
  auto_integrator_ =
      gl && ctx_->caps().compute && !ctx_->caps().software
          ? "gles: UtilityParams::integrator \"auto\" = gles on a hardware renderer with compute"
          : "cpu: UtilityParams::integrator \"auto\" = cpu on a software renderer or without "
            "compute shaders";
}

json Runner::SizeSetJson(const SizeSet& s) const {
  const gpu::GridGeometry& g = s.weights.geometry;
  return {{"name", s.name},
          {"grid", SizeName(g.width, g.height)},
          {"grid_source", s.grid_source},
          {"ig_camera", SizeName(s.ig_w, s.ig_h)},
          {"ig_poses_per_frame", s.ig_poses},
          {"raycast_poses_per_frame", s.raycast_poses},
          {"embree_poses_per_frame", s.embree_poses},
          {"panorama", SizeName(s.pano_w, s.pano_w / 2)},
          {"cube_face", s.pano_face > 0 ? s.pano_face : s.pano_w / 2}};
}

// ---- Alg. 1 ----
void Runner::DistanceCases(SetCases& c) {
  for (const char* b : {"gles-jfa", "gles-jfa-bounded", "cpu-edt"}) DistanceCase(c, b);
  OpenCvDistanceRow(c.s, c.grid);
}

void Runner::DistanceCase(const SetCases& c, const std::string& name) {
  const bool is_gl = name.rfind("gles", 0) == 0;
  json r = Row(1, c.s.name, c.grid, name, is_gl ? "gles" : "cpu");
  r["auto"] = name == c.auto_dt;
  if (is_gl && !ctx_) {
    Unavailable(r, "n/a", no_gl_);
    return;
  }
  try {
    auto dt = gpu::MakeDistanceTransform(name, is_gl ? ctx_.get() : nullptr,
                                         gpu::InflationParams{}.inflation_radius_m);
    gpu::DistanceField f;
    // Into one field kept across the frames (buffers reused where the backend can), as
    // OpenCV's row reuses its output matrix: like for like.
    const json t = TimeFrames(is_gl, 1.0, [&] { dt->ComputeInto(c.s.occupancy, f); });
    r["iterations"] = f.passes;
    r["iterations_kind"] =
        is_gl ? "JFA shader passes (jumps; init and final fused in)" : "separable EDT passes";
    if (is_gl) {
      Finish(
          r, t, [&](const bench::Calibration& cal) { return cal.PassesMs(f.passes, c.px, 9); },
          std::to_string(f.passes) + " 9-tap passes over " + c.grid);
    } else {
      Finish(r, t);
    }
  } catch (const std::exception& e) {
    Unavailable(r, "n/a", e.what());
  }
}

// ---- Alg. 2 / 3 ----
void Runner::PathCases(SetCases& c) {
  // The Bellman-Ford floor (docs/performance.md, "Floors"): hop depth x (one 9-tap pass over
  // the grid + one synchronisation), the hop depth from the exact CPU field. It is the floor
  // of both Bellman-Ford algorithms; gles-bf-xfb and gles-bf-tiles touch only the frontier /
  // the active tiles, ways past this floor, so their tighter work floor (passes x sync +
  // reached cells x 9 taps) is reported beside it.
  const int hop = std::max(
      1, gpu::HopDepth(
             gpu::MakeShortestPathSolver("cpu-dial", nullptr)->Solve(c.s.weights, c.s.source),
             c.s.weights));
  for (const char* b :
       {"gles-bf-xfb", "gles-bf-flags", "gles-bf-tiles", "cpu-dial", "cpu-dijkstra"}) {
    PathCase(c, b, hop);
  }
}

void Runner::PathCase(const SetCases& c, const std::string& name, int hop) {
  const bool is_gl = name.rfind("gles", 0) == 0;
  const int alg = name == "gles-bf-xfb" ? 2 : 3;
  if (!o_.Selected(alg == 2 ? "alg2" : "alg3") && is_gl) return;
  json r = Row(alg, c.s.name, c.grid, name, is_gl ? "gles" : "cpu");
  r["auto"] = name == c.auto_sp;
  if (!is_gl) r["notes"].push_back("CPU baseline of Alg. 2-3");
  if (name == "gles-bf-tiles") {
    r["notes"].push_back("compute-shader variant: tiles relaxed to convergence");
  }
  if (is_gl && !ctx_) {
    Unavailable(r, "n/a", no_gl_);
    return;
  }
  try {
    auto solver = gpu::MakeShortestPathSolver(name, is_gl ? ctx_.get() : nullptr);
    gpu::PathField f;
    const json t = TimeFrames(is_gl, 1.0, [&] { f = solver->Solve(c.s.weights, c.s.source); });
    int64_t reached = 0;
    for (int32_t d : f.dist.data) reached += d != gpu::kUnreachable;
    r["reached_cells"] = reached;
    if (!is_gl) {
      Finish(r, t);
      return;
    }
    r["iterations"] = f.iterations;
    r["iterations_kind"] = "Bellman-Ford passes";
    r["global_passes"] = f.global_passes;
    r["hop_depth"] = hop;
    if (name != "gles-bf-flags" && local_cal_.ok && t["wall"].is_object()) {
      const int passes =
          name == "gles-bf-tiles" && f.global_passes > 0 ? f.global_passes : f.iterations;
      const double work_ms = passes * local_cal_.sync_ms + local_cal_.WorkMs(double(reached), 9);
      const double mean = t["wall"]["mean_ms"].get<double>();
      r["work_floor"] = {{"ms", work_ms},
                         {"ratio", work_ms > 0.0 ? mean / work_ms : 0.0},
                         {"formula", std::to_string(passes) + " synchronised passes + " +
                                         std::to_string(reached) + " reached cells x 9 taps"}};
      r["notes"].push_back(WorkFloorNote(r["work_floor"]));
    }
    Finish(
        r, t, [&](const bench::Calibration& cal) { return cal.PassesMs(hop, c.px, 9); },
        "hop depth " + std::to_string(hop) + " x 9-tap pass over " + c.grid);
  } catch (const std::exception& e) {
    Unavailable(r, "n/a", e.what());
  }
}

// ---- Alg. 4 ----
void Runner::InfoGainCases(SetCases& c) {
  const gpu::OrientationSamples samples = gpu::OrientationSamples::ForRobot(c.world.robot);
  std::vector<Iso3> poses;
  for (double yaw : samples.Yaws())
    for (double pitch : samples.Pitches())
      poses.push_back(gpu::CameraPoseYawPitch(c.at, yaw, pitch));
  for (const char* b : {"gles", "cpu-raycast", "embree-raycast"}) InfoGainCase(c, b, poses);
}

void Runner::InfoGainCase(const SetCases& c, const std::string& name,
                          const std::vector<Iso3>& poses) {
  const SizeSet& s = c.s;
  const bool is_gl = name == "gles";
  const bool is_embree = name == "embree-raycast";
  json r = Row(4, s.name, SizeName(s.ig_w, s.ig_h), name,
               is_gl ? "gles" : (is_embree ? "external" : "cpu"));
  r["auto"] = name == auto_ig_.substr(0, auto_ig_.find(':'));
  if (is_gl && !ctx_) {
    Unavailable(r, "n/a", no_gl_);
    return;
  }
  if (is_embree && !EmbreeInfoGainAvailable()) {
    Unavailable(r, "not installed",
                "Embree ray casting (one ray per pixel) is the usual ray-casting IG "
                "baseline; this build has no Embree (scripts/setup.sh installs "
                "libembree-dev; cmake/ExternalBaselines.cmake finds it)");
    return;
  }
  // Ray casting costs per ROI texel (cpu-raycast) or per pixel (Embree), so both
  // evaluate a spread subset of the poses.
  std::vector<Iso3> batch;
  const int want = is_gl ? s.ig_poses : (is_embree ? s.embree_poses : s.raycast_poses);
  for (int k = 0; k < want; ++k) {
    batch.push_back(poses[size_t(k) * poses.size() / size_t(want)]);
  }
  r["poses_per_frame"] = batch.size();
  r["notes"].push_back("time per view: one EvaluateBatch of " + std::to_string(batch.size()) +
                       " orientations at the robot's start "
                       "position / " +
                       std::to_string(batch.size()));
  if (name == "cpu-raycast")
    r["notes"].push_back(
        "CPU baseline: articover's ray casting (BVH), one ray per "
        "unobserved ROI texel");
  try {
    gpu::InfoGainParams p;
    p.width_px = s.ig_w;
    p.height_px = s.ig_h;
    std::unique_ptr<gpu::InfoGainEvaluator> ig;
    if (is_embree) {
      auto e = std::make_unique<EmbreeInfoGain>(c.world, p);
      r["threads"] = e->threads();
      r["notes"].push_back("external baseline: Embree " + EmbreeVersion() +
                           " ray casting, one ray per pixel centre (rtcIntersect1, "
                           "rtcOccluded1 for the ROI hits) on " +
                           std::to_string(e->threads()) + " thread(s)");
      ig = std::move(e);
    } else {
      ig = gpu::MakeInfoGain(name, is_gl ? ctx_.get() : nullptr, c.world, p);
    }
    ig->SetState(c.state0);
    int64_t sum = 0;
    const json t = TimeFrames(is_gl, double(batch.size()), [&] {
      sum = 0;
      for (int64_t v : ig->EvaluateBatch(batch)) sum += v;
    });
    r["gain_sum"] = sum;
    if (is_embree && ctx_) CompareEmbreeWithGles(c, p, batch, sum, r);
    if (is_gl) {
      FinishGlesInfoGain(c, p, batch, t, r);
    } else {
      Finish(r, t);
    }
  } catch (const std::exception& e) {
    Unavailable(r, "n/a", e.what());
  }
}

// The same poses through the GLES backend in pixels mode: both sample the pixel centres, so
// the counts agree up to texels on silhouettes and coplanar ties.
void Runner::CompareEmbreeWithGles(const SetCases& c, const gpu::InfoGainParams& p,
                                   const std::vector<Iso3>& batch, int64_t sum, json& r) {
  gpu::InfoGainParams pixels = p;
  pixels.mode = gpu::IgMode::kPixels;
  auto gles = gpu::MakeInfoGain("gles", ctx_.get(), c.world, pixels);
  gles->SetState(c.state0);
  int64_t gles_sum = 0;
  for (int64_t v : gles->EvaluateBatch(batch)) gles_sum += v;
  const double rel = gles_sum > 0 ? double(sum - gles_sum) / double(gles_sum) : double(sum != 0);
  r["gles_gain_sum_same_poses"] = gles_sum;
  r["relative_difference_to_gles"] = rel;
  char buf[160];
  std::snprintf(buf, sizeof buf,
                "gain over its %zu poses %lld vs the GLES backend's %lld (%+.2f %%)", batch.size(),
                static_cast<long long>(sum), static_cast<long long>(gles_sum), 100.0 * rel);
  r["notes"].push_back(buf);
}

// Alg. 4's floor: every camera pixel touched once (the ROI pass only adds ROI fragments), every
// triangle that reaches the view set up once; and its rasterisation bound.
void Runner::FinishGlesInfoGain(const SetCases& c, const gpu::InfoGainParams& p,
                                const std::vector<Iso3>& batch, const json& t, json& r) {
  const SizeSet& s = c.s;
  const double pixels = double(s.ig_w) * s.ig_h;
  double tris = 0.0;
  const gpu::InfoGainParams resolved = p.Resolve(c.world);
  std::vector<std::vector<float>> clip(batch.size());
  for (size_t k = 0; k < batch.size(); ++k)
    tris += bench::TrianglesInView(c.world, c.state0, bench::IgView(resolved, batch[k]), &clip[k]);
  tris /= double(batch.size());
  r["triangles_in_view"] = tris;
  const double views = double(batch.size());
  MeasureRasterBound(r, s.ig_w, s.ig_h, clip, double(batch.size()),
                     "the " + std::to_string(std::llround(bench::Triangles(clip) / views)) +
                         " front-facing triangles in the view, in clip space, one "
                         "draw into a " +
                         SizeName(s.ig_w, s.ig_h) + " depth buffer per view");
  Finish(
      r, t,
      [&](const bench::Calibration& cal) {
        return cal.WorkMs(pixels, 0) + cal.TrianglesMs(tris) + cal.sync_ms / views;
      },
      SizeName(s.ig_w, s.ig_h) + " pixels written once + " + std::to_string(std::llround(tris)) +
          " triangles in the view set up once + 1 sync per batch");
}

// ---- Alg. 5 ----
// Renders the panorama of Alg. 6's cases (whether or not Alg. 5 is reported).
void Runner::PanoramaCase(SetCases& c) {
  const SizeSet& s = c.s;
  if (!ctx_) {
    if (o_.Selected("alg5")) {
      Unavailable(Row(5, s.name, SizeName(s.pano_w, s.pano_w / 2), "gles", "gles"), "n/a", no_gl_);
    }
    return;
  }
  gpu::PanoramaParams pp;
  pp.width_px = s.pano_w;
  pp.face_px = s.pano_face;
  gpu::PanoramaRenderer renderer(*ctx_, c.world, c.world_grid, pp);
  renderer.SetState(c.state0);
  json r = Row(5, s.name, SizeName(s.pano_w, s.pano_w / 2) + " face " + std::to_string(c.face),
               "gles", "gles");
  r["auto"] = true;
  r["notes"].push_back("no CPU backend (rasterisation only)");
  const json t = TimeFrames(true, 1.0, [&] { renderer.Render(c.at, &c.pano); });
  if (!o_.Selected("alg5")) return;
  const int face = c.face;
  const double work = 6.0 * face * face + double(s.pano_w) * (s.pano_w / 2);
  double tris = 0.0;
  std::vector<std::vector<float>> clip(6);
  for (int f = 0; f < 6; ++f)
    tris +=
        bench::TrianglesInView(c.world, c.state0, bench::FaceView(f, c.at, pp), &clip[size_t(f)]);
  r["triangles_in_view"] = tris;
  MeasureRasterBound(r, face, face, clip, 1.0,
                     "the " + std::to_string(std::llround(bench::Triangles(clip))) +
                         " front-facing triangles in the 6 faces, in clip space, one "
                         "draw into a " +
                         SizeName(face, face) + " depth buffer per face");
  Finish(
      r, t,
      [&](const bench::Calibration& cal) {
        return cal.WorkMs(work, 0) + cal.TrianglesMs(tris) + cal.sync_ms;
      },
      "6 x " + SizeName(face, face) + " + " + SizeName(s.pano_w, s.pano_w / 2) +
          " pixels written once + " + std::to_string(std::llround(tris)) +
          " triangles in the 6 faces set up once + 1 sync");
}

// ---- Alg. 6 ----
void Runner::UtilityCases(SetCases& c) {
  struct Variant {
    const char* integrator;
    gpu::IntegralMethod method;
    const char* label;
  };
  for (const Variant& v : {Variant{"gles", gpu::IntegralMethod::kPropagation, "gles-propagation"},
                           Variant{"gles", gpu::IntegralMethod::kScan, "gles-scan"},
                           Variant{"cpu", gpu::IntegralMethod::kScan, "cpu-scan"}}) {
    UtilityCase(c, v.integrator, v.method, v.label);
  }
}

void Runner::UtilityCase(const SetCases& c, const std::string& integrator,
                         gpu::IntegralMethod method, const std::string& label) {
  const SizeSet& s = c.s;
  const bool is_gl = integrator == "gles";
  json r = Row(6, s.name, SizeName(s.pano_w, s.pano_w / 2), label, is_gl ? "gles" : "cpu");
  r["auto"] = integrator == auto_integrator_.substr(0, auto_integrator_.find(':')) &&
              method == gpu::IntegralMethod::kScan;
  if (method == gpu::IntegralMethod::kPropagation) {
    r["notes"].push_back("the paper's neighbour propagation (W - 1 passes)");
  }
  if (!ctx_) {
    Unavailable(r, "n/a", "needs a panorama (Alg. 5, GLES): " + no_gl_);
    return;
  }
  try {
    auto in = gpu::MakePanoramaIntegrator(integrator, is_gl ? ctx_.get() : nullptr);
    const gpu::ScanSpec spec{s.pano_w / 4, -1, 0};
    int passes = 0;
    const json t = TimeFrames(is_gl, 1.0, [&] {
      in->CellGains(c.pano, spec, int(c.world_grid.size()), method, &passes);
    });
    r["iterations"] = passes;
    r["iterations_kind"] = "integral passes";
    const double pixels = double(s.pano_w) * (s.pano_w / 2);
    if (method == gpu::IntegralMethod::kPropagation && local_cal_.ok && t["wall"].is_object()) {
      // The formulation's own floor: its init pass, W - 1 propagation passes and the
      // lookup, each one fetch per pixel, and one synchronisation. Against it the row shows
      // how well the paper's formulation is implemented; against the algorithm's floor,
      // what the formulation costs.
      const double work_ms = local_cal_.WorkMs((passes + 2) * pixels, 1) + local_cal_.sync_ms;
      const double mean = t["wall"]["mean_ms"].get<double>();
      r["work_floor"] = {
          {"ms", work_ms},
          {"ratio", work_ms > 0.0 ? mean / work_ms : 0.0},
          {"formula", std::to_string(passes + 2) + " x " + SizeName(s.pano_w, s.pano_w / 2) +
                          " x 1 tap (init, W - 1 passes, lookup) + 1 sync"}};
      r["notes"].push_back(WorkFloorNote(r["work_floor"]));
    }
    if (is_gl) {
      Finish(
          r, t,
          [&](const bench::Calibration& cal) { return cal.WorkMs(3.0 * pixels, 1) + cal.sync_ms; },
          "3 x " + SizeName(s.pano_w, s.pano_w / 2) +
              " (2-pass summed-area scan + lookup) + 1 sync");
    } else {
      Finish(r, t);
    }
  } catch (const std::exception& e) {
    Unavailable(r, "n/a", e.what());
  }
}

// The closed-loop run's record: its outcome and the wall time of every plan call (its steps
// and the stop plan).
json ClosedLoopJson(const World& world, const std::string& wpath, uint64_t seed, double wall_s,
                    const ClosedLoopResult& res, const std::vector<TimedPlanner::Call>& calls) {
  std::vector<double> all;
  for (const auto& c : calls) all.push_back(c.ms);
  int planned = 0;
  for (const StepRecord& step : res.steps) planned += step.initial ? 0 : 1;
  json run;
  run["world"] = world.name;
  run["world_file"] = wpath;
  run["planner"] = "greedy-panorama";
  run["seed"] = seed;
  run["wall_s"] = wall_s;
  run["loop_wall_s"] = res.wall_s;
  run["planned_steps"] = planned;
  run["plan_calls"] = calls.size();
  run["status"] = res.status;
  run["stop_reason"] = res.stop_reason;
  run["coverage"] = res.coverage_fraction;
  run["sim_time_s"] = res.sim_time_s;
  run["plan_wall_all_steps"] = StatsJson(all);
  run["peak_rss_mib_after_run"] = PeakRssMiB();
  return run;
}

// The NBV section's record of one world: the pooled plan calls, their stage means, the rounds.
json NbvWorldJson(const World& world, const std::string& wpath, const BenchOptions& o,
                  const std::vector<TimedPlanner::Call>& calls, const json& round_stats, int runs) {
  std::vector<double> plan_ms;
  std::vector<std::string> order;
  std::map<std::string, std::vector<double>> stages;
  int stops = 0;
  for (const auto& c : calls) {
    plan_ms.push_back(c.ms);
    stops += c.stop;
    std::map<std::string, double> sum;
    for (const auto& [stage, ms] : c.timings_ms) {
      // Per-object utility maps are summed into one line.
      const std::string key =
          stage.rfind("plan/utility/", 0) == 0 ? "plan/utility/* (sum over objects)" : stage;
      if (std::find(order.begin(), order.end(), key) == order.end()) order.push_back(key);
      sum[key] += ms;
    }
    for (const auto& [k, v] : sum) stages[k].push_back(v);
  }
  json w;
  w["world"] = world.name;
  w["world_file"] = wpath;
  w["planner"] = "greedy-panorama";
  w["steps_timed"] = calls.size();
  w["stop_plans"] = stops;
  w["runs"] = runs;
  w["plan_wall"] = StatsJson(plan_ms);
  if (o.rounds > 1) w["rounds"] = round_stats;
  json st = json::array();
  for (const std::string& k : order) {
    // Stages missing from some calls (a stop plan skips OMPL) average over the calls that
    // have them.
    const json s = StatsJson(stages[k]);
    st.push_back({{"stage", k}, {"mean_ms", s["mean_ms"]}, {"sd_ms", s["sd_ms"]}});
  }
  w["stages"] = st;
  w["note"] = "wall time of the first Planner::Plan calls of " + std::to_string(runs) +
              " closed-loop run(s)" +
              (o.rounds > 1 ? " in " + std::to_string(o.rounds) + " rounds" : std::string()) +
              ", seed " + std::to_string(o.seed) + "; " + std::to_string(stops) +
              " of them the planner's stop plan";
  return w;
}

// One closed-loop run of greedy-panorama (seed o_.seed) with a fresh planner, at most
// max_steps steps; its plan calls appended to *calls.
ClosedLoopResult Runner::TimedRun(const World& world, const std::string& path, int max_steps,
                                  std::vector<TimedPlanner::Call>* calls, double* wall_s) {
  planner::PlannerParams pp;
  pp.seed = o_.seed;
  TimedPlanner planner(planner::MakePlanner("greedy-panorama", world, ctx_.get(), pp));
  ClosedLoopOptions opt;
  opt.max_steps = max_steps;
  opt.progress = false;
  opt.seed = o_.seed;
  opt.sim.noise_seed = o_.seed;
  opt.world_path = path;
  opt.planner_name = "greedy-panorama";
  opt.planner_params = pp;
  const auto t0 = Clock::now();
  ClosedLoopResult res = RunClosedLoop(world, *ctx_, planner, opt);
  *wall_s = MsSince(t0) * 1e-3;
  calls->insert(calls->end(), planner.calls.begin(), planner.calls.end());
  return res;
}

void Runner::Nbv(json* report) {
  if (!ctx_) {
    throw EnvironmentError(
        "articover bench: the NBV step and the closed loop need an OpenGL ES 3.2 context (Mesa "
        "llvmpipe works without a GPU): " +
        no_gl_);
  }
  const bool want_nbv = o_.Selected("nbv");
  const bool want_run = o_.Selected("run") && o_.closed_loop;
  json nbv = json::array();
  std::vector<std::string> worlds;
  if (want_nbv) worlds = o_.nbv_worlds;
  const std::string kitchen_path = Resolve(o_.kitchen);
  if (want_run && std::find_if(worlds.begin(), worlds.end(), [&](const std::string& w) {
                    return Resolve(w) == kitchen_path;
                  }) == worlds.end()) {
    worlds.insert(worlds.begin(), o_.kitchen);
  }
  for (const std::string& wpath : worlds) {
    const std::string path = Resolve(wpath);
    const bool full = want_run && path == kitchen_path;
    const World world = ResolveWorld(LoadWorld(path), ctx_.get());
    // The first nbv_steps Plan calls of closed-loop runs (seeded: every run repeats the same
    // steps). A world whose run stops earlier (the cupboard: one step, then the stop plan) is
    // run again with a fresh planner until enough calls are timed, at most 3 runs. With
    // o_.rounds > 1 that is repeated per round, the calls of all rounds pooled and each round's
    // mean kept. On the kitchen with the closed loop wanted, each round's first run goes to
    // the planner's stop: its calls are the all-steps figure, pooled over the rounds.
    std::vector<TimedPlanner::Call> calls, all_steps;
    json round_stats = json::array(), loop_rounds = json::array();
    int runs = 0;
    for (int round = 0; round < o_.rounds; ++round) {
      std::vector<TimedPlanner::Call> round_calls;
      for (int round_runs = 0;
           round_runs < 3 && (round_runs == 0 || int(round_calls.size()) < o_.nbv_steps);
           ++round_runs, ++runs) {
        const bool this_full = full && round_runs == 0;
        const int max_steps = this_full ? o_.closed_loop_max_steps : o_.nbv_steps;
        Log("closed loop on %s (%s, %d steps at most)...", world.name.c_str(),
            this_full ? "to the planner's stop" : "NBV steps", max_steps);
        std::vector<TimedPlanner::Call> run_calls;
        double wall_s = 0.0;
        const ClosedLoopResult res = TimedRun(world, path, max_steps, &run_calls, &wall_s);
        for (size_t i = 0; i < run_calls.size() && int(round_calls.size()) < o_.nbv_steps; ++i) {
          round_calls.push_back(run_calls[i]);
        }
        if (!this_full) continue;
        const json run = ClosedLoopJson(world, wpath, o_.seed, wall_s, res, run_calls);
        loop_rounds.push_back(run["plan_wall_all_steps"]);
        all_steps.insert(all_steps.end(), run_calls.begin(), run_calls.end());
        if (round == 0) (*report)["closed_loop"] = run;
        Log("closed loop on %s: %.1f s wall, %d steps, %s, coverage %.2f, NBV step %.0f ms mean "
            "over all %zu plan calls",
            world.name.c_str(), wall_s, run["planned_steps"].get<int>(), res.stop_reason.c_str(),
            res.coverage_fraction, run["plan_wall_all_steps"]["mean_ms"].get<double>(),
            run_calls.size());
      }
      std::vector<double> round_ms;
      for (const auto& c : round_calls) round_ms.push_back(c.ms);
      round_stats.push_back(StatsJson(round_ms));
      calls.insert(calls.end(), round_calls.begin(), round_calls.end());
      if (!want_nbv && !full) break;
    }
    if (full && o_.rounds > 1) {
      std::vector<double> ms;
      for (const auto& c : all_steps) ms.push_back(c.ms);
      (*report)["closed_loop"]["plan_wall_all_steps"] = StatsJson(ms);
      (*report)["closed_loop"]["rounds"] = loop_rounds;
    }
    const json w = NbvWorldJson(world, wpath, o_, calls, round_stats, runs);
    if (want_nbv) nbv.push_back(w);
    Log("NBV step on %s: %.0f ms mean over %zu plan calls", world.name.c_str(),
        calls.empty() ? 0.0 : w["plan_wall"]["mean_ms"].get<double>(), calls.size());
  }
  if (want_nbv) (*report)["nbv"] = nbv;
  if (o_.Selected("run") && !o_.closed_loop) {
    (*report)["closed_loop"] = {{"skipped", "--quick (or closed_loop off)"}};
  }
}

// Whole processes as a user starts them: `articover plan` on the kitchen (start-up, context,
// world load, the first plan, step.json) and `articover run --max-steps 1` (the same, the
// initial observation, the first step executed and logged: the time to the first step), once
// per round each, the bound not computed.
void Runner::Processes(json* report) {
  json p;
  if (o_.executable.empty()) {
    (*report)["processes"] = {{"skipped", "no articover executable beside articover-bench"}};
    return;
  }
  const std::string kitchen = Resolve(o_.kitchen);
  const std::string seed = std::to_string(o_.seed);
  std::vector<double> plan_ms, first_step_ms;
  std::error_code ec;
  for (int round = 0; round < o_.rounds; ++round) {
    std::string tmpl = (fs::temp_directory_path() / "articover-bench-XXXXXX").string();
    if (::mkdtemp(tmpl.data()) == nullptr) {
      throw EnvironmentError("articover bench: cannot create a temporary directory");
    }
    const fs::path dir = tmpl;
    Log("process: articover plan %s...", kitchen.c_str());
    plan_ms.push_back(bench::TimeChildProcess(
        o_.executable,
        {"plan", kitchen, "--no-png", "--seed", seed, "--out", (dir / "plan").string()}));
    Log("process: articover run %s --max-steps 1...", kitchen.c_str());
    first_step_ms.push_back(bench::TimeChildProcess(
        o_.executable, {"run", kitchen, "--max-steps", "1", "--no-bound", "--quiet", "--seed", seed,
                        "--out", (dir / "run").string()}));
    fs::remove_all(dir, ec);
    Log("process: plan %.0f ms, run to the first step %.0f ms", plan_ms.back(),
        first_step_ms.back());
  }
  p["world_file"] = o_.kitchen;
  p["plan"] = StatsJson(plan_ms);
  p["plan_command"] = "articover plan " + o_.kitchen + " --no-png --seed " + seed + " --out DIR";
  p["run_first_step"] = StatsJson(first_step_ms);
  p["run_command"] = "articover run " + o_.kitchen + " --max-steps 1 --no-bound --quiet --seed " +
                     seed + " --out DIR";
  p["runs"] = o_.rounds;
  (*report)["processes"] = p;
}

BenchReport Runner::Run() {
  o_.Validate();
  json report;
  report["schema"] = "articover-bench/1";
  try {
    gpu::ContextOptions copt;
    copt.device_index = o_.gpu_device;
    ctx_ = gpu::GlContext::Create(copt);
    timer_ = ctx_->caps().timer_query;
    if (!timer_) {
      timer_note_ = "n/a: the context does not expose GL_EXT_disjoint_timer_query";
      if (std::find(ctx_->caps().forced_off.begin(), ctx_->caps().forced_off.end(), "timer") !=
          ctx_->caps().forced_off.end()) {
        timer_note_ += " (turned off by ARTICOVER_GL_DISABLE)";
      }
    }
  } catch (const std::exception& e) {
    no_gl_ = std::string("no GL context: ") + e.what();
    timer_note_ = "n/a: no GL context";
  }
  report["machine"] = Machine();
  report["options"] = {{"frames", o_.frames},       {"rounds", o_.rounds},
                       {"warmup", o_.warmup},       {"budget_s", o_.budget_s},
                       {"sizes", o_.sizes},         {"only", o_.only},
                       {"nbv_steps", o_.nbv_steps}, {"closed_loop", o_.closed_loop},
                       {"seed", o_.seed},           {"gpu_device", o_.gpu_device}};
  const auto t0 = Clock::now();
  // The NBV steps and the run come first so that the peak RSS after them is the kitchen run's
  // (ru_maxrss only grows; the 1280x960 and 1024^2 buffers of Alg. 4-5 come later).
  if (o_.Selected("nbv") || o_.Selected("run")) Nbv(&report);
  report["memory"]["peak_rss_mib_after_nbv_and_run"] = PeakRssMiB();
  if (o_.Selected("process")) Processes(&report);
  bool any_alg = false;
  for (int a = 1; a <= 6; ++a) any_alg |= o_.Selected("alg" + std::to_string(a));
  if (any_alg) {
    if (ctx_) {
      ctx_->MakeCurrent();
      // The tiny sets' prices at 256², not smaller: at 64² a 9-tap pass took less than the
      // synchronised 1x1 pass's jitter, and its price (pass minus sync) could come out 0.
      calibrator_ = std::make_unique<bench::Calibrator>(
          o_.sizes.size() == 1 && o_.sizes[0] == "tiny" ? 256 : 512);
      cal_ = calibrator_->Measure(7);
      Log("calibration: sync %.3f ms, %.2f / %.2f / %.2f ns/fragment (0 / 1 / 9 taps), %.1f "
          "ns/triangle, %.2f us/draw call%s",
          cal_.sync_ms, cal_.ns_per_frag_0, cal_.ns_per_frag_1, cal_.ns_per_frag_9,
          cal_.ns_per_triangle, cal_.us_per_draw, cal_.ok ? "" : (" -- " + cal_.note).c_str());
      report["calibration"] = CalibrationJson(cal_);
    } else {
      report["calibration"] = {{"ok", false}, {"note", no_gl_}};
    }
    std::vector<json> rounds;
    for (int k = 0; k < o_.rounds; ++k) {
      if (o_.rounds > 1) Log("algorithms, round %d of %d", k + 1, o_.rounds);
      rows_ = json::array();
      Algorithms(&report);
      rounds.push_back(std::move(rows_));
    }
    rows_ = o_.rounds > 1 ? MergeRounds(rounds) : rounds.front();
    if (ctx_ && cal_.ok) {
      // The same passes again after every case: how much the machine's speed moved during the
      // run (the floors use the first calibration; the ratios are off by about the drift).
      ctx_->MakeCurrent();
      const bench::Calibration end = calibrator_->Measure(cal_.reps);
      report["calibration_end"] = CalibrationJson(end);
      Log("calibration after the cases: sync %.3f ms, %.2f ns/fragment (9 taps), %.1f "
          "ns/triangle",
          end.sync_ms, end.ns_per_frag_9, end.ns_per_triangle);
    }
  }
  if (ctx_) ctx_->MakeCurrent();
  calibrator_.reset();
  report["algorithms"] = rows_;
  report["memory"]["peak_rss_mib_end"] = PeakRssMiB();
  report["total_wall_s"] = MsSince(t0) * 1e-3;
  ctx_.reset();
  return BenchReport{report};
}

}  // namespace

void BenchOptions::ApplyQuick() {
  frames = 3;
  warmup = 1;
  budget_s = 2.0;
  nbv_steps = 2;
  closed_loop = false;
}

void BenchOptions::Validate() const {
  if (frames < 1) throw InputError("", "--frames", "must be >= 1");
  if (warmup < 0) throw InputError("", "--warmup", "must be >= 0");
  if (!(budget_s > 0.0)) throw InputError("", "--budget-s", "must be > 0");
  if (rounds < 1 || rounds > 100) throw InputError("", "--rounds", "must be in [1, 100]");
  if (nbv_steps < 1) throw InputError("", "--nbv-steps", "must be >= 1");
  if (sizes.empty()) throw InputError("", "--sizes", "needs at least one of paper, default");
  for (const std::string& s : sizes) {
    if (!kSizeSets.count(s)) {
      throw InputError("", "--sizes", "unknown size set '" + s + "' (known: paper, default, tiny)");
    }
  }
  for (const std::string& s : SplitComma(only)) {
    if (!kSections.count(s)) {
      throw InputError("", "--only",
                       "unknown section '" + s + "' (known: alg1..alg6, nbv, run, process)");
    }
  }
}

bool BenchOptions::Selected(const std::string& what) const {
  if (only.empty()) return true;
  for (const std::string& s : SplitComma(only)) {
    if (s == what) return true;
  }
  return false;
}

BenchReport RunBench(const BenchOptions& options) { return Runner(options).Run(); }

}  // namespace articover::experiments
