// The run options that decide when a run ends and what a seed varies
// (experiments/run_options.h), CPU only:
//  - stop rules parse to what they say, print back the same, and malformed ones are InputErrors
//    naming the option, in process and through `articover run` (exit 2 before any GL context);
//  - the planners' default rules (external planners: gain) and the commands of exec: and
//    python: names;
//  - variation "start": the start pose is a free, reachable cell of a reachable surface drawn
//    from the seed: the same for the same seed, different for different seeds.
#include <gtest/gtest.h>

#include <algorithm>

#include <cmath>
#include <functional>
#include <set>
#include <string>

#include "../common/cli_util.h"
#include "articover/core/error.h"
#include "articover/experiments/external_planner.h"
#include "articover/experiments/run_options.h"
#include "articover/gpu/navigation.h"
#include "articover/sim/loader.h"

namespace articover::experiments {
namespace {

namespace fs = std::filesystem;
using articover::testing::Cli;
using articover::testing::ErrorOf;
using articover::testing::FreshDir;
using articover::testing::Slurp;

const std::string kCupboard = std::string(ARTICOVER_SOURCE_DIR) + "/worlds/cupboard/cupboard.yaml";

TEST(StopRule, ParsesEveryFormAndPrintsItBack) {
  EXPECT_EQ(ParseStopRule("utility").kind, StopRule::Kind::kUtility);
  EXPECT_EQ(ParseStopRule("gain").kind, StopRule::Kind::kGain);
  const StopRule c = ParseStopRule("coverage:0.6");
  EXPECT_EQ(c.kind, StopRule::Kind::kCoverage);
  EXPECT_DOUBLE_EQ(c.value, 0.6);
  const StopRule b = ParseStopRule("budget:12.5");
  EXPECT_EQ(b.kind, StopRule::Kind::kBudget);
  EXPECT_DOUBLE_EQ(b.value, 12.5);
  for (const char* text : {"utility", "gain", "coverage:0.6", "coverage:1", "budget:12.5"}) {
    EXPECT_EQ(ParseStopRule(text).ToString(), text);
  }
  EXPECT_TRUE(ParseStopRule("utility").StopsOnNegativeUtility());
  for (const char* text : {"gain", "coverage:0.6", "budget:3"}) {
    EXPECT_FALSE(ParseStopRule(text).StopsOnNegativeUtility()) << text;
  }
}

TEST(StopRule, MalformedRulesAreInputErrorsNamingTheOption) {
  for (const char* text :
       {"coverage:1.5", "coverage:0", "coverage:-0.1", "budget:-1", "budget:0", "budget:inf", "foo",
        "coverage", "coverage:", "coverage:0.5x", "budget:abc", "Utility", ""}) {
    SCOPED_TRACE(text);
    const std::string e = ErrorOf([&] { ParseStopRule(text); });
    EXPECT_NE(e.find("--stop"), std::string::npos) << e;
  }
  EXPECT_NE(ErrorOf([] { ParseStopRule("foo"); }).find("known: utility, gain"), std::string::npos);
  EXPECT_NE(ErrorOf([] { ParseStopRule("x", "grid.stop[1]"); }).find("grid.stop[1]"),
            std::string::npos);
}

TEST(StopRule, PlannersHaveTheirDocumentedDefaults) {
  for (const char* p : {"greedy-panorama", "greedy-exhaustive", "static"}) {
    EXPECT_EQ(DefaultStopRule(p).ToString(), "utility") << p;
  }
  for (const char* p : {"random", "open-all-first", "exec:python3 p.py", "python:m:C"}) {
    EXPECT_EQ(DefaultStopRule(p).ToString(), "gain") << p;
  }
}

TEST(ExternalPlannerNames, ExecAndPythonCommands) {
  EXPECT_TRUE(planner::IsExternalPlannerName("exec:x"));
  EXPECT_TRUE(planner::IsExternalPlannerName("python:m:C"));
  EXPECT_FALSE(planner::IsExternalPlannerName("static"));
  EXPECT_EQ(ParseExternalPlanner("exec:python3 'my planner.py' --fast").shell,
            "python3 'my planner.py' --fast");
  EXPECT_TRUE(ParseExternalPlanner("exec:./p").env.empty());
  const ExternalCommand py = ParseExternalPlanner("python:my_pkg.planners:Nearest_2");
  EXPECT_EQ(py.shell,
            "\"${ARTICOVER_PYTHON:-python3}\" -m articover.host my_pkg.planners:Nearest_2");
  ASSERT_EQ(py.env.size(), 1u);
  EXPECT_EQ(py.env[0].first, "PYTHONPATH");
  // The build's python folder first, then the current directory.
  const std::string& path = py.env[0].second;
  const size_t colon = path.find(':');
  EXPECT_TRUE(path.substr(0, colon).ends_with("/python")) << path;
  EXPECT_EQ(path.substr(colon + 1, fs::current_path().string().size()),
            fs::current_path().string());
  for (const char* bad :
       {"exec:", "exec:   ", "python:", "python:mod", "python::C", "python:m:", "python:1m:C",
        "python:m:C:D", "python:m.:C", "python:m;rm:C", "python:m:C D", "static"}) {
    const std::string e = ErrorOf([&] { ParseExternalPlanner(bad); });
    EXPECT_NE(e.find("--planner"), std::string::npos) << bad << ": " << e;
  }
  EXPECT_NE(ErrorOf([] { ParseExternalPlanner("python:x", "planners[2]"); }).find("planners[2]"),
            std::string::npos);
}

TEST(RunOptions, KeysAndValuesOfSweeps) {
  for (const char* k : {"stop", "variation", "min_gain_fraction", "planner_timeout_s"}) {
    EXPECT_TRUE(IsRunOptionKey(k));
  }
  EXPECT_EQ(RunOptionFlag("planner_timeout_s"), "--planner-timeout-s");
  EXPECT_NO_THROW(CheckRunOption("planner_timeout_s", "2.5", "params.planner_timeout_s"));
  EXPECT_THROW(CheckRunOption("planner_timeout_s", "0", "params.planner_timeout_s"), InputError);
  EXPECT_THROW(CheckRunOption("planner_timeout_s", "x", "params.planner_timeout_s"), InputError);
  EXPECT_FALSE(IsRunOptionKey("alpha"));
  EXPECT_EQ(RunOptionFlag("min_gain_fraction"), "--min-gain-fraction");
  EXPECT_NO_THROW(CheckRunOption("stop", "budget:2", "params.stop"));
  EXPECT_NO_THROW(CheckRunOption("variation", "noise", "params.variation"));
  EXPECT_NO_THROW(CheckRunOption("min_gain_fraction", "0", "params.min_gain_fraction"));
  EXPECT_THROW(CheckRunOption("variation", "seed", "params.variation"), InputError);
  EXPECT_THROW(CheckRunOption("min_gain_fraction", "1", "params.min_gain_fraction"), InputError);
  EXPECT_THROW(CheckRunOption("min_gain_fraction", "-0.1", "params.min_gain_fraction"), InputError);
  EXPECT_THROW(CheckRunOption("stop", "coverage:2", "params.stop"), InputError);
  // One table gives the keys, the checks and the help of `articover run`'s options.
  for (const std::string& k : RunOptionKeys()) EXPECT_FALSE(RunOptionHelp(k).empty()) << k;
  EXPECT_NE(RunOptionHelp("stop").find("coverage:F"), std::string::npos);
  EXPECT_THROW(RunOptionHelp("alpha"), std::logic_error);
  // A spec's timeout and --planner-timeout-s are judged by one rule, in one wording.
  try {
    CheckRunOption("planner_timeout_s", "-1", "params.planner_timeout_s");
    ADD_FAILURE() << "accepted a negative timeout";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "params.planner_timeout_s: must be a finite number of seconds > 0, got -1");
  }
}

TEST(RunOptions, BadValuesStopTheRunBeforeItStarts) {
  const fs::path dir = FreshDir("run_options_cli");
  struct Case {
    std::vector<std::string> args;
    std::string option;
  };
  const std::vector<Case> cases = {
      {{"--stop", "coverage:1.5"}, "--stop"},
      {{"--stop", "budget:-1"}, "--stop"},
      {{"--stop", "foo"}, "--stop"},
      {{"--variation", "everything"}, "--variation"},
      {{"--min-gain-fraction", "1.5"}, "--min-gain-fraction"},
      {{"--stop", "coverage:0.5", "--set", "stop_on_negative_utility=true"},
       "stop_on_negative_utility"},
      {{"--planner", "random", "--set", "stop_on_negative_utility=true"},
       "stop_on_negative_utility"},
      {{"--set", "stop=gain"}, "use --stop"},
      {{"--planner", "exec:"}, "--planner"},
      {{"--planner", "python:no_class"}, "--planner"},
      {{"--planner", "exec:true", "--planner-timeout-s", "0"}, "--planner-timeout-s"},
  };
  for (size_t i = 0; i < cases.size(); ++i) {
    const Case& c = cases[i];
    SCOPED_TRACE(c.option + " case " + std::to_string(i));
    std::vector<std::string> args = {"run", kCupboard};
    args.insert(args.end(), c.args.begin(), c.args.end());
    const fs::path out = dir / ("run" + std::to_string(i));
    args.insert(args.end(), {"--out", out.string()});
    const std::string tag = "case" + std::to_string(i);
    EXPECT_EQ(Cli(args, dir, tag), 2);
    const std::string err = Slurp(dir / (tag + ".err"));
    EXPECT_NE(err.find(c.option), std::string::npos) << err;
    EXPECT_FALSE(fs::exists(out / "manifest.json"));
  }
}

// The cells variation "start" may draw from: free, reached from the initial pose, on a plane.
std::set<int> Candidates(const World& w, gpu::GridGeometry* geometry) {
  gpu::Navigator nav(nullptr, w);
  const WorldState s = WorldState::Initial(w);
  const gpu::NavigationMaps m = nav.Compute(s, Vec2(s.base.x, s.base.y), gpu::SourceMode::kSnap);
  *geometry = m.geometry;
  std::set<int> cells;
  for (int i = 0; i < int(m.geometry.size()); ++i) {
    const Vec2 c = m.geometry.CellCenter(i % m.geometry.width, i / m.geometry.width);
    if (m.Reachable(i) && w.reachable.at(0).region.contains(c)) cells.insert(i);
  }
  return cells;
}

TEST(Variation, StartPoseIsAFreeReachableCellDrawnFromTheSeed) {
  const World w = LoadWorld(kCupboard);
  gpu::GridGeometry g;
  const std::set<int> free = Candidates(w, &g);
  ASSERT_GT(free.size(), 100u);
  std::set<int> drawn;
  for (uint64_t seed = 1; seed <= 8; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const Pose2 p = DrawStartPose(w, seed);
    const Pose2 again = DrawStartPose(w, seed);
    EXPECT_EQ(p.x, again.x);
    EXPECT_EQ(p.y, again.y);
    EXPECT_EQ(p.yaw, again.yaw);
    const Eigen::Vector2i c = g.CellOf(Vec2(p.x, p.y));
    ASSERT_TRUE(g.Contains(c.x(), c.y()));
    const int cell = g.Index(c.x(), c.y());
    EXPECT_TRUE(free.count(cell)) << p.x << " " << p.y;
    EXPECT_NEAR((g.CellCenter(c.x(), c.y()) - Vec2(p.x, p.y)).norm(), 0.0, 1e-9);
    EXPECT_GE(p.yaw, -M_PI);
    EXPECT_LT(p.yaw, M_PI);
    drawn.insert(cell);
  }
  EXPECT_GE(drawn.size(), 7u) << "8 seeds over hundreds of cells draw (nearly) distinct cells";
}

TEST(Variation, UnknownVariationsAndNoiseValues) {
  EXPECT_NO_THROW(CheckVariation("none"));
  EXPECT_NE(ErrorOf([] { CheckVariation("seed"); }).find("--variation"), std::string::npos);
  const SimulationParams n = WithNoise(SimulationParams{}, 42);
  EXPECT_EQ(n.noise_seed, 42u);
  EXPECT_GT(n.base_noise_translation_fraction, 0.0);
  EXPECT_GT(n.base_noise_rotation_fraction, 0.0);
  EXPECT_GT(n.base_noise_yaw_rad_per_sqrt_m, 0.0);
  EXPECT_GT(n.articulation_noise_p, 0.0);
  EXPECT_NO_THROW(n.Validate());
}

// A world without any ROI texel (a bare URDF of a box: nothing marked, no joint, so nothing
// revealed) is refused by every command that measures coverage, with exit 2 and one line naming
// the file and `rois`, before anything runs (tests/auto_world: one whose objects reveal
// nothing).
TEST(NoRoi, RunPlanUtilityAndBoundExitTwoWithOneLine) {
  const fs::path dir = FreshDir("no_roi");
  const std::string urdf = (dir / "box.urdf").string();
  articover::testing::WriteText(
      urdf,
      "<?xml version=\"1.0\"?>\n<robot name=\"box\"><link name=\"box\"><visual><origin "
      "xyz=\"0 0 0.4\"/><geometry><box size=\"0.6 0.6 0.8\"/></geometry></visual></link>"
      "</robot>\n");
  for (const std::string cmd : {"run", "plan", "bound", "utility"}) {
    SCOPED_TRACE(cmd);
    std::vector<std::string> args = {cmd, urdf, "--out", (dir / cmd).string()};
    if (cmd == "utility") args.insert(args.end(), {"--object", "sliding_door"});
    const int rc = articover::testing::Cli(args, dir, cmd);
    EXPECT_EQ(rc, 2);
    const std::string err = articover::testing::Slurp(dir / (cmd + ".err"));
    EXPECT_NE(err.find("box.urdf: rois: the world has no ROI texel"), std::string::npos) << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
    EXPECT_FALSE(fs::exists(dir / cmd / "manifest.json"));
  }
}

// `articover bench` runs the harness beside it with every argument: its own input error (exit 2
// naming the option) comes back, as does its help.
TEST(BenchForward, ArgumentsAndExitStatusAreTheHarnesss) {
  const fs::path dir = FreshDir("bench_forward");
  EXPECT_EQ(Cli({"bench", "--from-json", (dir / "missing.json").string()}, dir, "bad"), 2);
  EXPECT_NE(Slurp(dir / "bad.err").find("--from-json"), std::string::npos)
      << Slurp(dir / "bad.err");
  EXPECT_EQ(Cli({"bench", "--help"}, dir, "help"), 0);
  EXPECT_NE(Slurp(dir / "help.out").find("articover-bench bench"), std::string::npos);
  EXPECT_NE(Slurp(dir / "help.out").find("--quick"), std::string::npos);
}

}  // namespace
}  // namespace articover::experiments
