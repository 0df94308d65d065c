// The closed loop (experiments/closed_loop.h) end to end on the cupboard world:
//  - in process, with a scripted test planner (fixed steps; the loop's execution, logging,
//    recount and "plan from the simulated state" contract, independent of any planner; the
//    spent cost, Eq. 1's prices of what the simulation executed);
//  - through the `articover run` CLI with the real planner: the smoke test (door opened,
//    coverage close to what the world allows, a spent cost that differs from the planned
//    one), a run killed with SIGKILL mid-way, SIGTERM, and
//    byte-identical steps.csv for the same seed.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "../common/cli_util.h"
#include "articover/core/error.h"
#include "articover/experiments/closed_loop.h"
#include "articover/experiments/npy.h"
#include "articover/experiments/run_log.h"
#include "articover/gpu/context.h"
#include "articover/gpu/costmap.h"
#include "articover/gpu/info_gain.h"
#include "articover/gpu/occupancy.h"
#include "articover/sim/loader.h"

namespace articover::experiments {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::string kCupboard = std::string(ARTICOVER_SOURCE_DIR) + "/worlds/cupboard/cupboard.yaml";

// ---------------------------------------------------------------------------------------------
// Helpers
// ---------------------------------------------------------------------------------------------

fs::path TempDir(const std::string& name) {
  return articover::testing::FreshDir("closed_loop_" + name);
}
using articover::testing::Slurp;
using articover::testing::Wait;

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::stringstream ss(text);
  std::string l;
  while (std::getline(ss, l)) lines.push_back(l);
  return lines;
}

// RFC 4180 fields of one line (quotes doubled inside quoted fields).
std::vector<std::string> CsvFields(const std::string& line) {
  std::vector<std::string> out;
  std::string f;
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        f.push_back('"');
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        f.push_back(c);
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.push_back(f);
      f.clear();
    } else {
      f.push_back(c);
    }
  }
  out.push_back(f);
  return out;
}

struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::string at(size_t row, const std::string& col) const {
    for (size_t i = 0; i < header.size(); ++i) {
      if (header[i] == col) return rows.at(row).at(i);
    }
    ADD_FAILURE() << "no column " << col;
    return "";
  }
};

// Reads a log table and checks that it is complete: ends with a newline, every row has as many
// fields as the header.
Table ReadCompleteCsv(const fs::path& p) {
  const std::string text = Slurp(p);
  EXPECT_FALSE(text.empty()) << p;
  EXPECT_EQ(text.back(), '\n') << p << ": the last line is incomplete";
  Table t;
  const auto lines = Lines(text);
  if (lines.empty()) return t;
  t.header = CsvFields(lines[0]);
  for (size_t i = 1; i < lines.size(); ++i) {
    t.rows.push_back(CsvFields(lines[i]));
    EXPECT_EQ(t.rows.back().size(), t.header.size()) << p << " line " << i + 1;
  }
  return t;
}

std::vector<json> ReadJsonl(const fs::path& p) {
  const std::string text = Slurp(p);
  if (!text.empty()) {
    EXPECT_EQ(text.back(), '\n') << p;
  }
  std::vector<json> out;
  for (const auto& l : Lines(text)) out.push_back(json::parse(l));  // throws on a partial line
  return out;
}

// The observed-mask files of a finished run, recounted (1 = observed ROI texel).
int64_t RecountObserved(const fs::path& dir, const json& manifest) {
  int64_t n = 0;
  for (const auto& m : manifest.at("files").at("observed_masks")) {
    const NpyArray a = ReadNpy((dir / m.at("file").get<std::string>()).string());
    for (uint8_t v : a.As<uint8_t>()) n += v ? 1 : 0;
  }
  return n;
}

// Checks what every run directory must satisfy, finished or not: complete rows, parseable
// JSON lines, a parseable manifest. A run that ended by itself (finished / interrupted) has one
// JSON line and one timings row per steps.csv row and the manifest counts them; a killed one may
// have each file at most one step ahead of the next (write order: jsonl, timings, steps.csv,
// manifest; docs/closed_loop.md). Returns the manifest.
json CheckRunDirectory(const fs::path& dir, bool ended_by_itself = true) {
  const Table steps = ReadCompleteCsv(dir / "steps.csv");
  const Table timings = ReadCompleteCsv(dir / "timings.csv");
  EXPECT_EQ(steps.header, StepsCsvColumns());
  EXPECT_EQ(timings.header, TimingsCsvColumns());
  const std::vector<json> jl = ReadJsonl(dir / "steps.jsonl");
  for (size_t i = 0; i < jl.size() && i < steps.rows.size(); ++i) {
    EXPECT_EQ(std::to_string(jl[i].at("step").get<int>()), steps.at(i, "step"));
  }
  const json manifest = json::parse(Slurp(dir / "manifest.json"));
  const size_t counted = manifest.at("steps_completed").get<size_t>();
  if (ended_by_itself) {
    EXPECT_EQ(timings.rows.size(), steps.rows.size());
    EXPECT_EQ(jl.size(), steps.rows.size());
    EXPECT_EQ(counted, steps.rows.size());
  } else {
    EXPECT_GE(jl.size(), timings.rows.size());
    EXPECT_LE(jl.size(), timings.rows.size() + 1);
    EXPECT_GE(timings.rows.size(), steps.rows.size());
    EXPECT_LE(timings.rows.size(), steps.rows.size() + 1);
    EXPECT_GE(steps.rows.size(), counted);
    EXPECT_LE(steps.rows.size(), counted + 1);
  }
  for (const char* key : {"world", "planner", "seed", "simulation", "observation", "build", "host",
                          "gl", "start_time_utc", "status"}) {
    EXPECT_TRUE(manifest.contains(key)) << key;
  }
  EXPECT_FALSE(manifest.at("gl").at("describe").get<std::string>().empty());
  return manifest;
}

// Checks a finished run's spent cost against a recomputation from its steps.jsonl: per step
// travel_cost_per_m x the metres driven (the drive to the viewpoint and every approach, the
// metres whose sum is cum_driven_m) plus each moved object's own articulation cost from p_before
// to p_achieved; cum_spent_cost their running sum; steps.csv the same at its printed precision.
// Returns how many planned steps spent another cost than the one their planner priced.
int CheckSpentCost(const World& world, const fs::path& dir) {
  const Table t = ReadCompleteCsv(dir / "steps.csv");
  const std::vector<json> lines = ReadJsonl(dir / "steps.jsonl");
  EXPECT_EQ(lines.size(), t.rows.size());
  double cum = 0.0, driven_sum = 0.0;
  int differs = 0;
  for (size_t i = 0; i < lines.size() && i < t.rows.size(); ++i) {
    SCOPED_TRACE("row " + std::to_string(i));
    const json& ex = lines[i].at("execution");
    double driven = ex.at("path_driven_m").get<double>(), articulation = 0.0;
    for (const json& m : ex.at("moves")) {
      driven += m.at("approach_driven_m").get<double>();
      articulation += world.objects.at(m.at("object").get<size_t>())
                          .cost(m.at("p_before").get<double>(), m.at("p_achieved").get<double>());
    }
    driven_sum += driven;
    const double expect = world.costs.travel_cost_per_m * driven + articulation;
    const double spent = ex.at("cost_spent").get<double>();
    EXPECT_NEAR(spent, expect, 1e-9 * std::abs(expect));
    cum += spent;
    EXPECT_NEAR(ex.at("cum_spent_cost").get<double>(), cum, 1e-12 * cum);
    EXPECT_NEAR(std::stod(t.at(i, "cost_spent")), spent, 5e-7);
    EXPECT_NEAR(std::stod(t.at(i, "cum_spent_cost")), cum, 5e-7);
    EXPECT_NEAR(std::stod(t.at(i, "cum_driven_m")), driven_sum, 1e-4);
    if (lines[i].at("initial").get<bool>()) {
      EXPECT_EQ(spent, 0.0);
      continue;
    }
    const json& c = lines[i].at("plan").at("chosen").at("cost");
    const double planned = c.at("travel").get<double>() + c.at("articulation").get<double>() +
                           c.at("inflation").get<double>();
    differs += std::abs(planned - spent) > 1e-6 ? 1 : 0;
  }
  return differs;
}

// The CLI with stdout/stderr to dir/cli.out and dir/cli.err.
pid_t SpawnCli(const std::vector<std::string>& args, const fs::path& dir) {
  return articover::testing::Spawn(ARTICOVER_CLI, args, dir, "cli");
}

// Polls until steps.csv holds a row of a planned step (step >= 1), or the child ended.
bool WaitForFirstPlannedStep(pid_t pid, const fs::path& out) {
  for (int i = 0; i < 120000; ++i) {  // 10 minutes at most (a hang fails the test, not CTest)
    const std::string text = Slurp(out / "steps.csv");
    if (Lines(text).size() >= 3 && text.back() == '\n') return true;
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) == pid) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

// The CLI arguments of the cupboard runs: the planner's default Alg. 4 resolution (160x120; at
// 80x60 its confirmed gains undercount so much that the door never pays off) and a 320x240
// observation keep a run within a few seconds on llvmpipe.
std::vector<std::string> CupboardArgs(const fs::path& out, int max_steps) {
  return {"run",         kCupboard, "--planner",    "greedy-panorama",
          "--seed",      "1",       "--max-steps",  std::to_string(max_steps),
          "--obs-width", "320",     "--obs-height", "240",
          "--quiet",     "--out",   out.string()};
}

// ---------------------------------------------------------------------------------------------
// In process, scripted planner
// ---------------------------------------------------------------------------------------------

// A test-only planner that returns fixed steps and records the states it was asked to plan from.
class ScriptedPlanner final : public planner::Planner {
 public:
  std::vector<planner::StepPlan> script;
  std::vector<WorldState> seen;
  std::string name() const override { return "scripted-test"; }
  planner::StepPlan Plan(const WorldState& state, const CoverageState&) override {
    seen.push_back(state);
    if (next_ < script.size()) return script[next_++];
    planner::StepPlan stop;
    stop.stop = true;
    stop.stop_reason = "script ended";
    return stop;
  }

 private:
  size_t next_ = 0;
};

planner::StepPlan ScriptedStep(std::vector<int> objects, double p, Pose2 base, double pitch,
                               std::vector<Vec2> path) {
  planner::StepPlan s;
  s.chosen.objects = std::move(objects);
  s.chosen.articulation = {p};
  s.chosen.base = base;
  s.chosen.camera_height_m = 1.2;
  s.chosen.camera_yaw_rad = base.yaw;
  s.chosen.camera_pitch_rad = pitch;
  s.chosen.mode = "scripted";
  s.path_m = std::move(path);
  for (size_t i = 1; i < s.path_m.size(); ++i) {
    s.path_length_m += (s.path_m[i] - s.path_m[i - 1]).norm();
  }
  return s;
}

// 1: open the sliding door and look into the cupboard from the front; 2: a "planned" straight
// path through the cupboard, where the simulation stops the base. Both priced at 0.
std::vector<planner::StepPlan> DoorThenBlockedDrive() {
  return {
      ScriptedStep({0}, 1.0, {0.0, -1.0, std::numbers::pi / 2}, 0.55, {{0.0, -1.5}, {0.0, -1.0}}),
      ScriptedStep({}, 1.0, {0.0, 1.3, std::numbers::pi / 2}, 0.3, {{0.0, -1.0}, {0.0, 1.3}})};
}

TEST(ClosedLoop, ScriptedStepsExecuteObserveAndLog) {
  const World world = LoadWorld(kCupboard);
  auto gl = gpu::GlContext::Create();  // a GL test fails (never skips) without a context
  ScriptedPlanner planner;
  planner.script = DoorThenBlockedDrive();

  const fs::path out = TempDir("scripted");
  ClosedLoopOptions opt;
  opt.out_dir = out;
  opt.max_steps = 10;
  opt.observation.width_px = 160;
  opt.observation.height_px = 120;
  opt.snapshots = true;
  opt.snapshot_width_px = 160;
  opt.snapshot_height_px = 120;
  opt.progress = false;
  opt.planner_name = "scripted-test";
  const ClosedLoopResult r = RunClosedLoop(world, *gl, planner, opt);

  EXPECT_EQ(r.status, "finished");
  EXPECT_EQ(r.stop_reason, "script ended");
  ASSERT_EQ(r.steps.size(), 3u);  // step 0 (initial view) + the two scripted steps
  EXPECT_TRUE(r.steps[0].initial);

  // Step 1: the door was opened by the simulation and the robot saw inside.
  const StepRecord& s1 = r.steps[1];
  ASSERT_EQ(s1.moves.size(), 1u);
  EXPECT_EQ(s1.moves[0].name, "sliding_door");
  std::string events;
  for (const auto& e : s1.events) events += e + "\n";
  events += "manipulation pose " + std::to_string(s1.moves[0].manipulation_pose.x) + " " +
            std::to_string(s1.moves[0].manipulation_pose.y) + " " +
            std::to_string(s1.moves[0].manipulation_pose.yaw);
  EXPECT_GE(s1.moves[0].p_achieved, 0.95) << events;
  EXPECT_TRUE(s1.moves[0].has_manipulation_pose);
  EXPECT_GT(s1.sim_approach_s, 0.0);
  EXPECT_GT(s1.sim_articulate_s, 0.0);
  EXPECT_EQ(s1.path_source, "grid");  // re-planned from the manipulation pose
  EXPECT_GT(s1.ig_achieved, 0);
  EXPECT_GT(s1.coverage, r.steps[0].coverage);

  // Step 2: blocked drive, recorded, and the loop carried on from where the base stopped.
  const StepRecord& s2 = r.steps[2];
  EXPECT_EQ(s2.path_source, "planner");
  EXPECT_TRUE(s2.drive_blocked);
  EXPECT_TRUE(s2.blocked);
  EXPECT_LT(s2.path_driven_m, s2.path_planned_m - 0.5);
  EXPECT_LT(s2.achieved.base.y, -0.2);  // stopped in front of the cupboard

  // The planner always planned from the state the simulation reported.
  ASSERT_EQ(planner.seen.size(), 3u);
  for (size_t i = 1; i < planner.seen.size(); ++i) {
    EXPECT_DOUBLE_EQ(planner.seen[i].base.x, r.steps[i].achieved.base.x);
    EXPECT_DOUBLE_EQ(planner.seen[i].base.y, r.steps[i].achieved.base.y);
    EXPECT_DOUBLE_EQ(planner.seen[i].articulation[0], r.steps[i].achieved.articulation[0]);
  }
  // Simulated time: cumulative, and every phase of a step accounted for.
  for (size_t i = 1; i < r.steps.size(); ++i) {
    const StepRecord& s = r.steps[i];
    EXPECT_NEAR(s.sim_time_s - r.steps[i - 1].sim_time_s,
                s.sim_approach_s + s.sim_articulate_s + s.sim_drive_s + s.sim_camera_s, 1e-9);
  }

  // Files: complete, consistent, recountable.
  const json manifest = CheckRunDirectory(out);
  EXPECT_EQ(manifest.at("status"), "finished");
  EXPECT_TRUE(fs::exists(out / "FINISHED"));
  const Table steps = ReadCompleteCsv(out / "steps.csv");
  ASSERT_EQ(steps.rows.size(), 3u);
  const int64_t total = world.TotalRoiTexels();
  for (size_t i = 0; i < steps.rows.size(); ++i) {
    const int64_t observed = std::stoll(steps.at(i, "observed_texels"));
    EXPECT_EQ(observed, r.steps[i].observed_texels);
    EXPECT_NEAR(std::stod(steps.at(i, "coverage")), double(observed) / double(total), 1e-6);
  }
  EXPECT_EQ(steps.at(2, "blocked"), "1");
  EXPECT_EQ(RecountObserved(out, manifest), r.steps.back().observed_texels);

  // Replaying the logged achieved camera poses on a fresh evaluator gives the same counts: the
  // log holds everything the coverage came from.
  gpu::InfoGain replay(*gl, world, gpu::InfoGainParams{160, 120}.Resolve(world));
  int64_t sum = 0;
  for (const json& line : ReadJsonl(out / "steps.jsonl")) {
    const json& a = line.at("execution").at("achieved");
    WorldState s = WorldState::Initial(world);
    s.articulation = a.at("articulation").get<std::vector<double>>();
    s.base = {a.at("base").at("x").get<double>(), a.at("base").at("y").get<double>(),
              a.at("base").at("yaw").get<double>()};
    s.camera_pan_rad = a.at("camera_pan_rad").get<double>();
    s.camera_tilt_rad = a.at("camera_tilt_rad").get<double>();
    s.camera_height_m = a.at("camera_height_m").get<double>();
    replay.SetState(s);
    sum += replay.Commit(CameraPose(s));
    EXPECT_EQ(sum, line.at("observation").at("observed_texels").get<int64_t>());
  }

  for (const char* f :
       {"step_000_camera.png", "step_001_top.png", "step_002_camera.png", "final_top.png"}) {
    EXPECT_TRUE(fs::exists(out / "snapshots" / f)) << f;
  }
  fs::remove_all(out);
}

// The spent cost prices what the simulation did, whatever the planner priced: step 1's approach
// to the door, its drive and the door's achieved opening; step 2's drive up to where the base
// was stopped; the script priced nothing, so both differ from the planned cost.
TEST(ClosedLoop, SpentCostPricesWhatTheSimulationExecuted) {
  const World world = LoadWorld(kCupboard);
  auto gl = gpu::GlContext::Create();
  ScriptedPlanner planner;
  planner.script = DoorThenBlockedDrive();
  const fs::path out = TempDir("spent");
  ClosedLoopOptions opt;
  opt.out_dir = out;
  opt.observation.width_px = 160;
  opt.observation.height_px = 120;
  opt.progress = false;
  opt.planner_name = "scripted-test";
  const ClosedLoopResult r = RunClosedLoop(world, *gl, planner, opt);
  ASSERT_EQ(r.steps.size(), 3u);
  EXPECT_EQ(CheckSpentCost(world, out), 2);
  const StepRecord &s1 = r.steps[1], &s2 = r.steps[2];
  ASSERT_EQ(s1.moves.size(), 1u);
  EXPECT_GT(s1.approach_driven_m, 0.0);
  EXPECT_GT(s2.path_driven_m, 0.0);
  const double price = world.costs.travel_cost_per_m;
  const double door = world.objects[0].cost(s1.moves[0].p_before, s1.moves[0].p_achieved);
  EXPECT_GT(door, 0.0);
  EXPECT_NEAR(s1.cost_spent, price * (s1.path_driven_m + s1.approach_driven_m) + door,
              1e-9 * s1.cost_spent);
  EXPECT_NEAR(s2.cost_spent, price * s2.path_driven_m, 1e-9 * s2.cost_spent);
  EXPECT_EQ(r.steps[0].cost_spent, 0.0);
  EXPECT_EQ(s1.cum_spent_cost, s1.cost_spent);
  EXPECT_EQ(s2.cum_spent_cost, s1.cost_spent + s2.cost_spent);
  EXPECT_NEAR(s2.cum_driven_m, s1.path_driven_m + s1.approach_driven_m + s2.path_driven_m, 1e-12);
  fs::remove_all(out);
}

// ---------------------------------------------------------------------------------------------
// Stop rules, the minimum gain and the coverable texels (in process, scripted planner)
// ---------------------------------------------------------------------------------------------

// Open the door and look into the cupboard's right half, then its left half, then its middle
// twice (shallow and steep): each view adds fewer texels than the one before. Each step's
// planned travel cost is 1.
std::vector<planner::StepPlan> FourViews() {
  std::vector<planner::StepPlan> s;
  s.push_back(ScriptedStep({0}, 1.0, {0.0, -1.0, std::numbers::pi / 2 - 0.75}, 0.6,
                           {{0.0, -1.5}, {0.0, -1.0}}));
  s.push_back(ScriptedStep({}, 1.0, {0.0, -1.0, std::numbers::pi / 2 + 0.75}, 0.6,
                           {{0.0, -1.0}, {0.0, -1.0}}));
  s.push_back(
      ScriptedStep({}, 1.0, {0.0, -1.1, std::numbers::pi / 2}, 0.2, {{0.0, -1.0}, {0.0, -1.1}}));
  s.push_back(
      ScriptedStep({}, 1.0, {0.0, -1.1, std::numbers::pi / 2}, 0.7, {{0.0, -1.1}, {0.0, -1.1}}));
  for (planner::StepPlan& p : s) p.chosen.cost.travel = 1.0;
  return s;
}

ClosedLoopOptions ScriptedOptions(const fs::path& out) {
  ClosedLoopOptions opt;
  opt.out_dir = out;
  opt.max_steps = 10;
  opt.max_no_gain_steps = 0;
  opt.min_gain_fraction = 0.0;
  opt.observation.width_px = 160;
  opt.observation.height_px = 120;
  opt.progress = false;
  opt.planner_name = "scripted-test";
  return opt;
}

ClosedLoopResult RunScript(const World& world, gpu::GlContext& gl, ClosedLoopOptions opt,
                           bool counts_for_no_progress = true) {
  ScriptedPlanner planner;
  planner.script = FourViews();
  for (planner::StepPlan& p : planner.script) p.counts_for_no_progress = counts_for_no_progress;
  opt.planner_params.stop_on_negative_utility = opt.stop.StopsOnNegativeUtility();
  return RunClosedLoop(world, gl, planner, opt);
}

TEST(ClosedLoopRules, CoverageBudgetAndMinimumGainStopWhereTheyShould) {
  const World world = LoadWorld(kCupboard);
  auto gl = gpu::GlContext::Create();
  const fs::path dir = TempDir("rules");
  const ClosedLoopResult ref = RunScript(world, *gl, ScriptedOptions(dir / "ref"));
  ASSERT_EQ(ref.stop_reason, "script ended");
  ASSERT_EQ(ref.steps.size(), 5u);
  for (size_t i = 1; i < ref.steps.size(); ++i) {
    ASSERT_GT(ref.steps[i].ig_achieved, 0) << "every scripted view adds texels, step " << i;
  }
  const int64_t total = world.TotalRoiTexels();

  // coverage:F between the coverage after step 1 and after step 2: the run ends after step 2.
  {
    ClosedLoopOptions o = ScriptedOptions(dir / "coverage");
    o.stop = ParseStopRule("coverage:" +
                           std::to_string(0.5 * (ref.steps[1].coverage + ref.steps[2].coverage)));
    const ClosedLoopResult r = RunScript(world, *gl, o);
    EXPECT_EQ(r.steps.size(), 3u) << r.stop_reason;
    EXPECT_EQ(r.stop_reason.rfind("coverage ", 0), 0u) << r.stop_reason;
    EXPECT_EQ(r.status, "finished");
  }
  // coverage:1 of a coverable count equal to what step 3 observed: ends after step 3, where
  // coverage of coverable is exactly 1 (of the total texels it would never be reached).
  {
    ClosedLoopOptions o = ScriptedOptions(dir / "coverable");
    o.stop = ParseStopRule("coverage:1");
    o.coverable_texels = ref.steps[3].observed_texels;
    const ClosedLoopResult r = RunScript(world, *gl, o);
    ASSERT_EQ(r.steps.size(), 4u) << r.stop_reason;
    EXPECT_NE(r.stop_reason.find("of the coverable texels"), std::string::npos) << r.stop_reason;
    EXPECT_DOUBLE_EQ(r.steps[3].coverage_of_coverable, 1.0);
    EXPECT_LT(r.steps[3].coverage, 1.0);
  }
  // budget:2.5 with a cost of 1 per step: steps 1-3 (cumulative 3 >= 2.5), not step 4.
  {
    ClosedLoopOptions o = ScriptedOptions(dir / "budget");
    o.stop = ParseStopRule("budget:2.5");
    const ClosedLoopResult r = RunScript(world, *gl, o);
    ASSERT_EQ(r.steps.size(), 4u) << r.stop_reason;
    EXPECT_DOUBLE_EQ(r.steps[2].cum_travel_cost, 2.0);
    EXPECT_DOUBLE_EQ(r.steps[3].cum_travel_cost, 3.0);
    EXPECT_EQ(r.stop_reason.rfind("budget reached", 0), 0u) << r.stop_reason;
  }
  // The minimum gain: a threshold between step 1's and step 2's gain makes step 2 a step
  // without progress; with one such step allowed the run ends after it. With the threshold at
  // 0 the same run goes to the end of the script.
  {
    ASSERT_LT(ref.steps[2].ig_achieved, ref.steps[1].ig_achieved);
    ClosedLoopOptions o = ScriptedOptions(dir / "min_gain");
    o.stop = ParseStopRule("gain");
    o.max_no_gain_steps = 1;
    const double threshold = 0.5 * double(ref.steps[1].ig_achieved + ref.steps[2].ig_achieved);
    o.min_gain_fraction = threshold / double(total);
    const ClosedLoopResult r = RunScript(world, *gl, o);
    EXPECT_EQ(r.steps.size(), 3u) << r.stop_reason;
    EXPECT_EQ(r.stop_reason.rfind("no progress (1 steps observing fewer than", 0), 0u)
        << r.stop_reason;
    // Steps the planner marks as a schedule that ends by itself (open-all-first opening its
    // objects) do not count as steps without progress: the script runs to its end.
    o.out_dir = dir / "min_gain_schedule";
    const ClosedLoopResult scheduled = RunScript(world, *gl, o, false);
    EXPECT_EQ(scheduled.stop_reason, "script ended");
    EXPECT_EQ(scheduled.steps.size(), 5u);
    o.out_dir = dir / "min_gain_0";
    o.min_gain_fraction = 0.0;
    EXPECT_EQ(RunScript(world, *gl, o).stop_reason, "script ended");
  }
  // A rule other than utility with a planner that stops on U < 0 is refused.
  {
    ClosedLoopOptions o = ScriptedOptions(dir / "mismatch");
    o.stop = ParseStopRule("gain");
    ScriptedPlanner planner;
    EXPECT_THROW(RunClosedLoop(world, *gl, planner, o), InputError);
  }
}

TEST(ClosedLoopRules, CoverableColumnsAreEmptyWhenUnknownAndExactWhenSet) {
  const World world = LoadWorld(kCupboard);
  auto gl = gpu::GlContext::Create();
  const fs::path dir = TempDir("coverable");
  const int64_t coverable = world.TotalRoiTexels() - 1000;
  for (const int64_t known : {int64_t(-1), int64_t(0), coverable}) {
    SCOPED_TRACE("coverable_texels " + std::to_string(known));
    ClosedLoopOptions o = ScriptedOptions(dir / ("c" + std::to_string(known)));
    o.coverable_texels = known;
    RunScript(world, *gl, o);
    const Table t = ReadCompleteCsv(o.out_dir / "steps.csv");
    const std::vector<json> lines = ReadJsonl(o.out_dir / "steps.jsonl");
    ASSERT_EQ(t.rows.size(), 5u);
    ASSERT_EQ(lines.size(), 5u);
    for (size_t i = 0; i < t.rows.size(); ++i) {
      const json& obs = lines[i].at("observation");
      if (known <= 0) {
        EXPECT_EQ(t.at(i, "coverable_texels"), "");
        EXPECT_EQ(t.at(i, "coverage_of_coverable"), "");
        EXPECT_TRUE(obs.at("coverable_texels").is_null());
        EXPECT_TRUE(obs.at("coverage_of_coverable").is_null());
        continue;
      }
      const int64_t observed = std::stoll(t.at(i, "observed_texels"));
      EXPECT_EQ(t.at(i, "coverable_texels"), std::to_string(known));
      EXPECT_NEAR(std::stod(t.at(i, "coverage_of_coverable")), double(observed) / double(known),
                  1e-6);
      EXPECT_EQ(obs.at("coverable_texels").get<int64_t>(), known);
      EXPECT_DOUBLE_EQ(obs.at("coverage_of_coverable").get<double>(),
                       double(observed) / double(known));
    }
    const json m = json::parse(Slurp(o.out_dir / "manifest.json"));
    EXPECT_EQ(m.at("loop").at("coverable_texels").is_null(), known <= 0);
  }
  // More coverable texels than the world has is an input error.
  ClosedLoopOptions o = ScriptedOptions(dir / "too_many");
  o.coverable_texels = world.TotalRoiTexels() + 1;
  EXPECT_THROW(RunScript(world, *gl, o), InputError);
}

// With the bound's mask, coverage of coverable counts only the observed texels inside it (never
// above 1) and the rest are logged as outside the bound.
TEST(ClosedLoopRules, CoverableMaskCountsOnlyTheTexelsInsideIt) {
  const World world = LoadWorld(kCupboard);
  auto gl = gpu::GlContext::Create();
  const fs::path dir = TempDir("coverable_mask");
  ClosedLoopOptions o = ScriptedOptions(dir / "mask");
  o.coverable_mask = CoverageState::Empty(world);
  int64_t count = 0;
  for (size_t r = 0; r < world.rois.size(); ++r) {
    const std::vector<uint8_t>& roi = world.rois[r].texel_mask;
    for (size_t k = 0; k < roi.size() / 2; ++k) {  // the first half of each ROI's rows
      o.coverable_mask.observed[r][k] = roi[k];
      count += roi[k] ? 1 : 0;
    }
  }
  ASSERT_GT(count, 0);
  o.coverable_texels = count;
  const ClosedLoopResult r = RunScript(world, *gl, o);
  int64_t outside_max = 0;
  for (const StepRecord& s : r.steps) {
    ASSERT_GE(s.outside_bound_texels, 0) << "step " << s.step;
    EXPECT_LE(s.coverage_of_coverable, 1.0);
    const int64_t inside = s.observed_texels - s.outside_bound_texels;
    EXPECT_DOUBLE_EQ(s.coverage_of_coverable, double(inside) / double(count)) << "step " << s.step;
    outside_max = std::max(outside_max, s.outside_bound_texels);
  }
  EXPECT_GT(outside_max, 0) << "the views see both halves of the cupboard";
  const Table t = ReadCompleteCsv(o.out_dir / "steps.csv");
  EXPECT_EQ(t.at(t.rows.size() - 1, "outside_bound_texels"),
            std::to_string(r.steps.back().outside_bound_texels));

  // A count that is not the mask's, or a mask of another layout, is an input error.
  ClosedLoopOptions bad = o;
  bad.out_dir = dir / "bad_count";
  bad.coverable_texels = count + 1;
  EXPECT_THROW(RunScript(world, *gl, bad), InputError);
  bad.coverable_texels = count;
  bad.coverable_mask.observed.pop_back();
  EXPECT_THROW(RunScript(world, *gl, bad), InputError);
}

// ---------------------------------------------------------------------------------------------
// Through the CLI with the real planner
// ---------------------------------------------------------------------------------------------

// Brute-force upper bound of what the cupboard allows: the union of the ROI texels visible (CPU
// ray-cast oracle) from every collision-free base cell of a 0.3 m lattice over the reachable
// plane, at the mast height, from 12 yaws x 5 pitches, with the door closed and fully open.
double CupboardCoverageCeiling(const World& world) {
  gpu::InfoGainRaycast ig(world, gpu::InfoGainParams{320, 240});
  const ReachableSurface& plane = world.reachable.at(0);
  for (double p : {0.0, 1.0}) {
    WorldState s = WorldState::Initial(world);
    s.articulation[0] = p;
    ig.SetState(s);
    const gpu::GridGeometry geo = gpu::MakeGridGeometry(world, world.grid.resolution_m);
    const gpu::DistanceField d =
        gpu::MakeDistanceTransform("cpu-edt", nullptr)
            ->Compute(gpu::ComputeOccupancyCpu(world, s, geo, gpu::RobotHeightBand(world)));
    for (double x = plane.region.min().x() + 0.15; x < plane.region.max().x(); x += 0.3) {
      for (double y = plane.region.min().y() + 0.15; y < plane.region.max().y(); y += 0.3) {
        const Eigen::Vector2i c = geo.CellOf(Vec2(x, y));
        if (!geo.Contains(c.x(), c.y())) continue;
        if (d.distance_m.at(c.x(), c.y()) <= world.robot.footprint_radius_m) continue;
        for (int k = 0; k < 12; ++k) {
          for (double pitch_deg : {-10.0, 10.0, 30.0, 50.0, 70.0}) {
            ig.Commit(gpu::CameraPoseYawPitch(Vec3(x, y, plane.z_min), k * std::numbers::pi / 6.0,
                                              pitch_deg * std::numbers::pi / 180.0));
          }
        }
      }
    }
  }
  return ig.Coverage().Fraction(world);
}

// The documented fraction of the brute-force ceiling the greedy planner must reach on the
// cupboard (docs/closed_loop.md): the observation renders at 320x240, so texels seen only at
// grazing angles or far away are sampled less densely than by the ray-cast ceiling.
constexpr double kMinFractionOfCeiling = 0.75;

TEST(ClosedLoopCli, CupboardSmokeOpensTheDoorAndCovers) {
  const fs::path out = TempDir("smoke");
  const pid_t pid = SpawnCli(CupboardArgs(out / "run", 8), out);
  ASSERT_EQ(Wait(pid), 0) << Slurp(out / "cli.err");
  const fs::path run = out / "run";
  const json manifest = CheckRunDirectory(run);
  EXPECT_EQ(manifest.at("status"), "finished");
  EXPECT_TRUE(fs::exists(run / "FINISHED"));
  EXPECT_EQ(manifest.at("planner").at("name"), "greedy-panorama");

  const Table steps = ReadCompleteCsv(run / "steps.csv");
  ASSERT_GE(steps.rows.size(), 2u);
  bool opened = false;
  for (size_t i = 0; i < steps.rows.size(); ++i) {
    if (steps.at(i, "objects") == "sliding_door" &&
        std::stod(steps.at(i, "opening_achieved")) >= 0.9) {
      opened = true;
    }
  }
  EXPECT_TRUE(opened) << "the sliding door was never opened";

  // greedy-panorama prices the path from the base in the opened configuration, not the
  // approach to the door that the loop drives first: the spent cost of that step differs.
  const World world = LoadWorld(kCupboard);
  EXPECT_GE(CheckSpentCost(world, run), 1);
  bool approached = false;
  for (size_t i = 0; i < steps.rows.size(); ++i) {
    approached |=
        !steps.at(i, "objects").empty() && std::stod(steps.at(i, "approach_driven_m")) > 0;
  }
  EXPECT_TRUE(approached) << "no step drove to the door first";

  // One observation model for the planner (160x120) and the observation (640x480): with the
  // simulation's noise off, the gain the planner confirmed is the gain the step observed,
  // within 2 % on every step that observes at least 200 texels (docs/observation.md).
  int compared = 0;
  for (size_t i = 0; i < steps.rows.size(); ++i) {
    if (steps.at(i, "ig_confirmed").empty()) continue;
    const double confirmed = std::stod(steps.at(i, "ig_confirmed"));
    const double achieved = std::stod(steps.at(i, "ig_achieved"));
    if (achieved < 200) continue;
    ++compared;
    EXPECT_LE(std::abs(confirmed - achieved), 0.02 * achieved)
        << "step " << steps.at(i, "step") << ": confirmed " << confirmed << ", achieved "
        << achieved;
  }
  EXPECT_GE(compared, 1);

  const int64_t total = world.TotalRoiTexels();
  const size_t last = steps.rows.size() - 1;
  const int64_t observed = std::stoll(steps.at(last, "observed_texels"));
  EXPECT_EQ(RecountObserved(run, manifest), observed);
  EXPECT_NEAR(std::stod(steps.at(last, "coverage")), double(observed) / double(total), 1e-6);

  // The run computed (or loaded) the coverable bound: its count is logged on every row and
  // coverage of coverable is observed / coverable (every texel seen lies inside the bound).
  const int64_t coverable = manifest.at("loop").at("coverable_texels").get<int64_t>();
  EXPECT_GT(coverable, 0);
  EXPECT_LE(coverable, total);
  EXPECT_FALSE(manifest.at("loop").at("bound").at("key").get<std::string>().empty());
  EXPECT_EQ(steps.at(last, "coverable_texels"), std::to_string(coverable));
  EXPECT_EQ(steps.at(last, "outside_bound_texels"), "0");
  EXPECT_NEAR(std::stod(steps.at(last, "coverage_of_coverable")),
              double(observed) / double(coverable), 1e-6);

  const double ceiling = CupboardCoverageCeiling(world);
  const double coverage = double(observed) / double(total);
  std::printf("cupboard: coverage %.4f after %zu rows, brute-force ceiling %.4f\n", coverage,
              steps.rows.size(), ceiling);
  EXPECT_GE(coverage, kMinFractionOfCeiling * ceiling);
  EXPECT_LE(coverage, ceiling + 0.02);  // the ceiling bounds what any run sees (sampling aside)
  fs::remove_all(out);
}

// --no-bound leaves the coverable columns empty; a world whose ROI no pose can sense (a camera
// that senses 6 cm) runs with the bound's message instead of a division by zero.
TEST(ClosedLoopCli, NoBoundAndAnUncoverableWorldLeaveCoverageOfCoverableEmpty) {
  const fs::path out = TempDir("no_bound");
  std::vector<std::string> skip = CupboardArgs(out / "skip", 1);
  skip.insert(skip.end() - 2, "--no-bound");
  std::vector<std::string> blind = CupboardArgs(out / "blind", 1);
  blind.insert(blind.end() - 2, {"--set", "far_m=0.06"});
  for (const auto& [name, args] : {std::pair{"skip", skip}, std::pair{"blind", blind}}) {
    SCOPED_TRACE(name);
    ASSERT_EQ(Wait(SpawnCli(args, out)), 0) << Slurp(out / "cli.err");
    const json m = CheckRunDirectory(out / name);
    EXPECT_TRUE(m.at("loop").at("coverable_texels").is_null());
    const Table t = ReadCompleteCsv(out / name / "steps.csv");
    ASSERT_GE(t.rows.size(), 1u);
    for (size_t i = 0; i < t.rows.size(); ++i) {
      EXPECT_EQ(t.at(i, "coverable_texels"), "");
      EXPECT_EQ(t.at(i, "coverage_of_coverable"), "");
    }
    const bool message =
        Slurp(out / "cli.err").find("coverage_of_coverable is undefined") != std::string::npos;
    EXPECT_EQ(message, std::string(name) == "blind");
    EXPECT_EQ(m.at("loop").at("bound").is_null(), std::string(name) == "skip");
  }
  fs::remove_all(out);
}

// With the opening priced above what it shows, the paper's rule stops without opening the door;
// the rule "gain" opens it (a step of negative utility) and sees inside.
TEST(ClosedLoopCli, GainRuleTakesTheStepTheUtilityRuleRefuses) {
  const fs::path out = TempDir("gain_rule");
  std::map<std::string, Table> runs;
  for (const char* rule : {"utility", "gain"}) {
    std::vector<std::string> args = CupboardArgs(out / rule, 4);
    args.insert(args.end() - 2, {"--stop", rule, "--set", "articulation_cost_scale=10"});
    ASSERT_EQ(Wait(SpawnCli(args, out)), 0) << Slurp(out / "cli.err");
    const json m = CheckRunDirectory(out / rule);
    EXPECT_EQ(m.at("loop").at("stop"), rule);
    EXPECT_EQ(m.at("planner").at("params").at("stop_on_negative_utility"),
              std::string(rule) == "utility");
    if (std::string(rule) == "utility") {
      EXPECT_EQ(m.at("stop_reason"), "utility below zero");
    }
    runs[rule] = ReadCompleteCsv(out / rule / "steps.csv");
  }
  auto opened = [](const Table& t, bool* negative) {
    bool any = false;
    for (size_t i = 0; i < t.rows.size(); ++i) {
      if (t.at(i, "objects") != "sliding_door") continue;
      any = true;
      *negative = *negative || std::stod(t.at(i, "utility")) < 0.0;
    }
    return any;
  };
  bool negative = false;
  EXPECT_FALSE(opened(runs["utility"], &negative));
  EXPECT_TRUE(opened(runs["gain"], &negative));
  EXPECT_TRUE(negative) << "the door was opened at a negative utility";
  const Table& g = runs["gain"];
  const Table& u = runs["utility"];
  EXPECT_GT(std::stod(g.at(g.rows.size() - 1, "coverage")),
            std::stod(u.at(u.rows.size() - 1, "coverage")) + 0.3);
  fs::remove_all(out);
}

// Variation "start": the seed draws the start pose (different seeds start elsewhere, the same
// seed gives the same log); variation "noise": the same seed gives the same log, another seed
// another one.
TEST(ClosedLoopCli, VariationsMakeSeedsDifferAndKeepTheLogOfASeed) {
  const fs::path out = TempDir("variation");
  auto run = [&](const std::string& variation, int seed, const std::string& name, int steps) {
    std::vector<std::string> args = CupboardArgs(out / name, steps);
    args.at(5) = std::to_string(seed);  // the value of "--seed"
    args.insert(args.end() - 2, {"--variation", variation});
    EXPECT_EQ(Wait(SpawnCli(args, out)), 0) << Slurp(out / "cli.err");
    return Slurp(out / name / "steps.csv");
  };
  const std::string s1 = run("start", 1, "start1", 1), s1b = run("start", 1, "start1b", 1);
  const std::string s2 = run("start", 2, "start2", 1);
  EXPECT_EQ(s1, s1b);
  const Table a = ReadCompleteCsv(out / "start1" / "steps.csv");
  const Table b = ReadCompleteCsv(out / "start2" / "steps.csv");
  ASSERT_FALSE(a.rows.empty());
  ASSERT_FALSE(b.rows.empty());
  EXPECT_TRUE(a.at(0, "base_x_m") != b.at(0, "base_x_m") ||
              a.at(0, "base_y_m") != b.at(0, "base_y_m"))
      << "seeds 1 and 2 start at the same place";
  const json m = json::parse(Slurp(out / "start1" / "manifest.json"));
  EXPECT_EQ(m.at("loop").at("variation"), "start");
  EXPECT_NEAR(m.at("loop").at("start_pose").at("x").get<double>(), std::stod(a.at(0, "base_x_m")),
              1e-4);
  const World world = LoadWorld(kCupboard);
  EXPECT_TRUE(Num(world.robot.initial_pose.x, 4) != a.at(0, "base_x_m") ||
              Num(world.robot.initial_pose.y, 4) != a.at(0, "base_y_m"))
      << "not the world's start pose";

  const std::string n1 = run("noise", 1, "noise1", 2), n1b = run("noise", 1, "noise1b", 2);
  const std::string n2 = run("noise", 2, "noise2", 2);
  EXPECT_EQ(n1, n1b);
  EXPECT_NE(n1, n2);
  const json mn = json::parse(Slurp(out / "noise1" / "manifest.json"));
  EXPECT_GT(mn.at("simulation").at("base_noise_translation_fraction").get<double>(), 0.0);
  EXPECT_EQ(mn.at("simulation").at("noise_seed"), 1);
  fs::remove_all(out);
}

TEST(ClosedLoopCli, SameSeedGivesByteIdenticalStepsCsv) {
  const fs::path out = TempDir("determinism");
  for (const char* name : {"a", "b"}) {
    const pid_t pid = SpawnCli(CupboardArgs(out / name, 3), out);
    ASSERT_EQ(Wait(pid), 0) << Slurp(out / "cli.err");
  }
  const std::string a = Slurp(out / "a" / "steps.csv"), b = Slurp(out / "b" / "steps.csv");
  EXPECT_GE(Lines(a).size(), 3u);
  EXPECT_EQ(a, b);
  fs::remove_all(out);
}

TEST(ClosedLoopCli, KilledMidRunLeavesAValidLogOfTheFinishedSteps) {
  const fs::path out = TempDir("kill");
  const pid_t pid = SpawnCli(CupboardArgs(out / "run", 50), out);
  ASSERT_TRUE(WaitForFirstPlannedStep(pid, out / "run")) << Slurp(out / "cli.err");
  ::kill(pid, SIGKILL);
  EXPECT_EQ(Wait(pid), 128 + SIGKILL);
  const json manifest = CheckRunDirectory(out / "run", /*ended_by_itself=*/false);
  EXPECT_EQ(manifest.at("status"), "running");  // nobody could write an end status
  EXPECT_FALSE(fs::exists(out / "run" / "FINISHED"));
  EXPECT_GE(ReadCompleteCsv(out / "run" / "steps.csv").rows.size(), 2u);  // step 0 and step 1
  fs::remove_all(out);
}

TEST(ClosedLoopCli, SigtermEndsTheRunAsInterrupted) {
  const fs::path out = TempDir("term");
  const pid_t pid = SpawnCli(CupboardArgs(out / "run", 50), out);
  ASSERT_TRUE(WaitForFirstPlannedStep(pid, out / "run")) << Slurp(out / "cli.err");
  ::kill(pid, SIGTERM);
  EXPECT_EQ(Wait(pid), 128 + SIGTERM) << Slurp(out / "cli.err");
  const json manifest = CheckRunDirectory(out / "run");
  EXPECT_EQ(manifest.at("status"), "interrupted");
  EXPECT_EQ(manifest.at("stop_reason").get<std::string>().rfind("stop requested", 0), 0u);
  EXPECT_FALSE(manifest.at("end_time_utc").is_null());
  EXPECT_FALSE(fs::exists(out / "run" / "FINISHED"));
  EXPECT_NE(Slurp(out / "cli.out").find("interrupted"), std::string::npos);
  fs::remove_all(out);
}

}  // namespace
}  // namespace articover::experiments
