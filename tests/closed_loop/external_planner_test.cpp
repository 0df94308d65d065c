// External planners over the exec: protocol (experiments/external_planner.h,
// docs/external-planners.md) on the cupboard, with small Python scripts as the planners:
//  - the conversation: hello, every query answered with what planner::Toolkit computes
//    (info_gain equal to Toolkit::InfoGain, arrays of the grid's shape and values), an error
//    reply that the planner survives, the action as the step the loop executes, stop, end; the
//    child reaped and the query files removed;
//  - `articover run --planner exec:...` finishes with the planner's steps logged and its name in
//    the manifest; python:MODULE:CLASS runs the host command with PYTHONPATH set;
//  - failures end the run "planner_failed" with the finished steps logged: a crash after the
//    first step (exit 3 through the CLI), a hang past the timeout (the child killed, well under
//    a minute), garbage, an unknown message type, an unknown object, a viewpoint off the grid,
//    and a broken hello.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "../common/cli_util.h"
#include "../common/external_planners.h"
#include "../common/gl_suite.h"
#include "articover/experiments/closed_loop.h"
#include "articover/experiments/external_planner.h"
#include "articover/experiments/npy.h"
#include "articover/planner/toolkit.h"
#include "articover/sim/loader.h"

namespace articover::experiments {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace articover::testing;

const std::string kCupboard = std::string(ARTICOVER_SOURCE_DIR) + "/worlds/cupboard/cupboard.yaml";

json ReadJsonFile(const fs::path& p) { return json::parse(Slurp(p)); }

std::vector<std::string> Lines(const fs::path& p) {
  std::vector<std::string> out;
  std::stringstream ss(Slurp(p));
  for (std::string l; std::getline(ss, l);) out.push_back(l);
  return out;
}

// Whether a process still runs (a zombie that nobody reaped yet does not).
bool Alive(int pid) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/stat");
  std::string stat;
  if (!std::getline(f, stat)) return false;
  const size_t paren = stat.rfind(')');
  return paren != std::string::npos && paren + 2 < stat.size() && stat[paren + 2] != 'Z';
}

planner::PlannerParams Params() {
  planner::PlannerParams p;
  p.stop_on_negative_utility = false;  // the rule "gain", external planners' default
  return p;
}

ExternalPlannerOptions Options(const fs::path& out, double timeout_s = 60.0) {
  ExternalPlannerOptions o;
  o.out_dir = out;
  o.timeout_s = timeout_s;
  o.world_path = kCupboard;
  return o;
}

ClosedLoopOptions LoopOptions(const fs::path& out) {
  ClosedLoopOptions o;
  o.out_dir = out;
  o.max_steps = 3;
  o.max_no_gain_steps = 0;
  o.min_gain_fraction = 0.0;
  o.observation.width_px = 160;
  o.observation.height_px = 120;
  o.progress = false;
  o.stop = ParseStopRule("gain");
  o.planner_params = Params();
  o.world_path = kCupboard;
  return o;
}

planner::Viewpoint DoorView(double y = -1.0, double pitch = 0.55) {
  return {0.0, y, 1.2, std::numbers::pi / 2, pitch};
}

class ExternalPlannerTest : public GlSuite {
 protected:
  void SetUp() override { world_ = LoadWorld(kCupboard); }

  // A run of the loop in process with the script `body` as the planner.
  struct Outcome {
    ClosedLoopResult result;
    json manifest;
    fs::path dir;
    double wall_s = 0.0;
  };
  Outcome RunScript(const std::string& test, const std::string& body, double timeout_s = 60.0) {
    Outcome o;
    o.dir = FreshDir("external_" + test);
    const std::string name = ExecPlanner(o.dir, "planner.py", PlannerScript(test, body));
    ExternalPlanner planner(name, world_, ctx_, Params(), Options(o.dir / "run", timeout_s));
    ClosedLoopOptions opt = LoopOptions(o.dir / "run");
    opt.planner_name = planner.name();
    const auto t0 = std::chrono::steady_clock::now();
    o.result = RunClosedLoop(world_, *ctx_, planner, opt);
    o.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    o.manifest = ReadJsonFile(o.dir / "run" / "manifest.json");  // parseable whatever was quoted
    return o;
  }

  // The run ended planner_failed after `steps` planned steps, its message containing `what`.
  static void ExpectPlannerFailed(const Outcome& o, size_t steps, const std::string& what) {
    EXPECT_EQ(o.result.status, "planner_failed");
    EXPECT_NE(o.result.stop_reason.find(what), std::string::npos) << o.result.stop_reason;
    EXPECT_EQ(o.manifest.value("status", ""), "planner_failed");
    EXPECT_EQ(o.manifest.value("error", ""), o.result.stop_reason);
    EXPECT_EQ(o.manifest.value("stop_reason", ""), o.result.stop_reason);
    EXPECT_EQ(o.result.steps.size(), steps + 1);  // step 0 observed first
    EXPECT_EQ(Lines(o.dir / "run" / "steps.csv").size(), steps + 2);
    EXPECT_TRUE(fs::exists(o.dir / "run" / "observed_0.npy"));
    EXPECT_FALSE(fs::exists(o.dir / "run" / "FINISHED"));
    const int pid = ReadJsonFile(o.dir / "pid.json").at("pid").get<int>();
    EXPECT_FALSE(Alive(pid)) << "the planner " << pid << " still runs";
  }

  World world_;
};

TEST_F(ExternalPlannerTest, QueriesAreAnsweredAsTheToolkitComputesThem) {
  const fs::path dir = FreshDir("external_queries");
  const std::string name =
      ExecPlanner(dir, "planner.py", PlannerScript("fixed-door", FixedDoorBody()));
  ExternalPlanner planner(name, world_, ctx_, Params(), Options(dir / "run"));
  EXPECT_EQ(planner.name(), "fixed-door");
  EXPECT_TRUE(fs::exists(dir / "run" / "planner.err"));
  const json hello = ReadJsonFile(dir / "hello.json");
  EXPECT_EQ(hello.at("protocol"), "articover-planner/1");
  EXPECT_EQ(hello.at("world"), fs::absolute(kCupboard).string());
  EXPECT_EQ(hello.at("objects").at(0).at("name"), "sliding_door");
  EXPECT_EQ(hello.at("objects").at(0).at("index"), 0);
  EXPECT_DOUBLE_EQ(hello.at("camera").at("z_min_m").get<double>(), 1.2);

  const WorldState state = WorldState::Initial(world_);
  const CoverageState coverage = CoverageState::Empty(world_);
  const planner::StepPlan plan = planner.Plan(state, coverage);
  ASSERT_FALSE(plan.stop) << plan.stop_reason;
  EXPECT_EQ(plan.planner, "fixed-door");
  EXPECT_EQ(plan.chosen.objects, std::vector<int>{0});
  EXPECT_EQ(plan.chosen.mode, "external");
  EXPECT_GT(plan.chosen.ig_confirmed, 0);
  EXPECT_GE(plan.path_m.size(), 2u);

  // What the planner was told and what it got back, against the toolkit's own answers.
  planner::Toolkit toolkit(world_, ctx_, Params());
  const gpu::GridGeometry& g = toolkit.grid();
  EXPECT_EQ(hello.at("grid").at("width"), g.width);
  EXPECT_EQ(hello.at("grid").at("height"), g.height);
  EXPECT_DOUBLE_EQ(hello.at("grid").at("origin_m").at(0).get<double>(), g.origin_m.x());
  const json first = json::parse(Lines(dir / "messages.jsonl").at(0));
  EXPECT_EQ(first.at("type"), "plan");
  EXPECT_EQ(first.at("step"), 1);
  EXPECT_DOUBLE_EQ(first.at("state").at("base").at(1).get<double>(), state.base.y);
  EXPECT_DOUBLE_EQ(first.at("state").at("articulation").at("sliding_door").get<double>(), 0.0);
  EXPECT_TRUE(first.at("coverage_of_coverable").is_null());
  EXPECT_EQ(first.at("total_texels"), world_.TotalRoiTexels());

  const json r = ReadJsonFile(dir / "replies.json");
  const std::vector<int64_t> gains =
      toolkit.InfoGain(state, coverage, {}, {DoorView(), DoorView(-1.2, 0.3)});
  ASSERT_EQ(r.at("info_gain").at("type"), "info_gain") << r.dump();
  EXPECT_EQ(r.at("info_gain").at("gains").get<std::vector<int64_t>>(), gains);
  EXPECT_EQ(r.at("info_gain_open").at("gains").get<std::vector<int64_t>>(),
            toolkit.InfoGain(state, coverage, {1.0}, {DoorView()}));
  EXPECT_GT(r.at("info_gain_open").at("gains").at(0).get<int64_t>(), gains[0]);

  const NpyArray path = ReadNpy(r.at("path_cost").at("npy").get<std::string>());
  EXPECT_EQ(path.dtype, NpyDtype::kFloat32);
  EXPECT_EQ(path.rows, g.height);
  EXPECT_EQ(path.cols, g.width);
  EXPECT_EQ(path.As<float>(), toolkit.PathCost(state, {}).data);
  const NpyArray cm = ReadNpy(r.at("costmap").at("npy").get<std::string>());
  EXPECT_EQ(cm.dtype, NpyDtype::kUInt8);
  EXPECT_EQ(cm.As<uint8_t>(), toolkit.Costmap(state, {}).data);
  const NpyArray um = ReadNpy(r.at("utility_map").at("npy").get<std::string>());
  EXPECT_EQ(um.dtype, NpyDtype::kFloat32);
  EXPECT_EQ(um.rows * um.cols, g.size());
  ASSERT_EQ(r.at("observed").at("npy").size(), world_.rois.size());
  const NpyArray obs = ReadNpy(r.at("observed").at("npy").at(0).get<std::string>());
  EXPECT_EQ(obs.rows, world_.rois[0].texture_height);
  EXPECT_EQ(obs.cols, world_.rois[0].texture_width);

  // Queries it could not have answered: an error reply, and the planner went on.
  EXPECT_EQ(r.at("bad_object").at("type"), "error");
  EXPECT_NE(r.at("bad_object").at("message").get<std::string>().find("no_such_object"),
            std::string::npos);
  EXPECT_EQ(r.at("bad_pose").at("type"), "error");
  EXPECT_NE(r.at("bad_pose").at("message").get<std::string>().find("5 numbers"), std::string::npos);

  // Step 2: stop; the arrays of step 1 are gone once the next plan was sent.
  const planner::StepPlan stop = planner.Plan(state, coverage);
  EXPECT_TRUE(stop.stop);
  EXPECT_EQ(stop.stop_reason, "done after one step");
  const fs::path tmp = fs::path(r.at("path_cost").at("npy").get<std::string>()).parent_path();
  EXPECT_FALSE(fs::exists(r.at("path_cost").at("npy").get<std::string>()));

  const int pid = planner.pid();
  ASSERT_GT(pid, 0);
  planner.OnRunEnd("finished", "done after one step");
  const std::vector<std::string> messages = Lines(dir / "messages.jsonl");
  const json end = json::parse(messages.back());
  EXPECT_EQ(end.at("type"), "end");
  EXPECT_EQ(end.at("status"), "finished");
  EXPECT_EQ(end.at("reason"), "done after one step");
  EXPECT_EQ(planner.pid(), -1);
  EXPECT_FALSE(Alive(pid));
  EXPECT_FALSE(fs::exists(tmp));
}

TEST_F(ExternalPlannerTest, RunThroughTheCliFinishesWithThePlannersSteps) {
  const fs::path dir = FreshDir("external_cli");
  const std::string name =
      ExecPlanner(dir, "planner.py", PlannerScript("fixed-door", FixedDoorBody()));
  const fs::path out = dir / "run";
  const int code = Cli({"run", kCupboard, "--planner", name, "--max-steps", "3", "--obs-width",
                        "160", "--obs-height", "120", "--quiet", "--out", out.string()},
                       dir, "run");
  ASSERT_EQ(code, 0) << Slurp(dir / "run.err");
  const json m = ReadJsonFile(out / "manifest.json");
  EXPECT_EQ(m.at("status"), "finished");
  EXPECT_EQ(m.at("stop_reason"), "done after one step");
  EXPECT_EQ(m.at("planner").at("name"), "fixed-door");
  EXPECT_EQ(m.at("planner").at("external").at("spec"), name);
  EXPECT_EQ(m.at("planner").at("external").at("command"), name.substr(5));
  EXPECT_EQ(m.at("planner").at("external").at("protocol"), "articover-planner/1");
  EXPECT_EQ(m.at("loop").at("stop"), "gain");
  EXPECT_TRUE(fs::exists(out / "FINISHED"));
  EXPECT_TRUE(fs::exists(out / "planner.err"));
  const std::vector<std::string> rows = Lines(out / "steps.csv");
  ASSERT_EQ(rows.size(), 3u);  // header, step 0, step 1
  EXPECT_NE(rows[2].find("sliding_door"), std::string::npos) << rows[2];
  EXPECT_NE(rows[2].find("external"), std::string::npos) << rows[2];
  EXPECT_GT(m.at("final").at("coverage").get<double>(), 0.0);
  const json step1 = json::parse(Lines(out / "steps.jsonl").at(1));
  EXPECT_EQ(step1.at("plan").at("planner"), "fixed-door");
  EXPECT_GT(step1.at("observation").at("ig_achieved").get<int64_t>(), 0);
  // The plan of step 2 carries the loop's clock and the coverage of the coverable texels.
  const std::vector<std::string> msgs = Lines(dir / "messages.jsonl");
  ASSERT_EQ(msgs.size(), 3u);  // plan 1, plan 2, end
  const json plan2 = json::parse(msgs[1]);
  EXPECT_EQ(plan2.at("step"), 2);
  EXPECT_GT(plan2.at("state").at("sim_time_s").get<double>(), 0.0);
  EXPECT_GT(plan2.at("state").at("articulation").at("sliding_door").get<double>(), 0.9);
  EXPECT_GT(plan2.at("coverage_of_coverable").get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(plan2.at("coverage").get<double>(),
                   step1.at("observation").at("coverage").get<double>());
  EXPECT_EQ(json::parse(msgs[2]).at("status"), "finished");
}

TEST_F(ExternalPlannerTest, PythonNamesRunTheHostWithThePythonPath) {
  // ARTICOVER_PYTHON stands in for the interpreter: the fixed planner, which logs its argv.
  const fs::path dir = FreshDir("external_python");
  const fs::path fake = dir / "fake_python";
  WriteText(fake, "#!/usr/bin/python3\n" + PlannerScript("hosted", FixedDoorBody()));
  fs::permissions(fake, fs::perms::owner_all);
  ::setenv("ARTICOVER_PYTHON", fake.c_str(), 1);
  ExternalPlanner planner("python:my_pkg.planners:Nearest", world_, ctx_, Params(), Options(dir));
  ::unsetenv("ARTICOVER_PYTHON");
  EXPECT_EQ(planner.name(), "hosted");
  const json pid = ReadJsonFile(dir / "pid.json");
  EXPECT_EQ(pid.at("argv"),
            (json{fake.string(), "-m", "articover.host", "my_pkg.planners:Nearest"}));
  const std::string path = pid.at("pythonpath");
  EXPECT_EQ(path.find(ARTICOVER_BINARY_DIR "/python:" + fs::current_path().string()), 0u) << path;
  planner.OnRunEnd("finished", "test");
}

TEST_F(ExternalPlannerTest, CrashAfterTheFirstStepKeepsItAndExitsThree) {
  const fs::path dir = FreshDir("external_crash");
  const std::string name =
      ExecPlanner(dir, "planner.py", PlannerScript("crasher", DoorThenBody("        sys.exit(1)")));
  const fs::path out = dir / "run";
  const int code = Cli({"run", kCupboard, "--planner", name, "--max-steps", "3", "--obs-width",
                        "160", "--obs-height", "120", "--quiet", "--out", out.string()},
                       dir, "run");
  EXPECT_EQ(code, 3) << Slurp(dir / "run.err");
  const std::string err = Slurp(dir / "run.err");
  EXPECT_NE(err.find("planner failed: external planner 'crasher' exited with status 1"),
            std::string::npos)
      << err;
  const json m = ReadJsonFile(out / "manifest.json");
  EXPECT_EQ(m.at("status"), "planner_failed");
  EXPECT_NE(m.at("error").get<std::string>().find("exited with status 1"), std::string::npos);
  EXPECT_EQ(m.at("stop_reason"), m.at("error"));
  EXPECT_EQ(m.at("steps_completed"), 2);
  EXPECT_FALSE(fs::exists(out / "FINISHED"));
  EXPECT_TRUE(fs::exists(out / "observed_0.npy"));
  const std::vector<std::string> rows = Lines(out / "steps.csv");
  ASSERT_EQ(rows.size(), 3u);  // header, step 0, the finished step 1
  EXPECT_EQ(rows[2].rfind("1,step,", 0), 0u) << rows[2];
  EXPECT_EQ(Lines(out / "steps.jsonl").size(), 2u);
}

TEST_F(ExternalPlannerTest, HangIsKilledAtTheTimeout) {
  // 5 s: the timeout also bounds the hello, which a cold Python on a loaded runner (or under
  // ASan) may need a few seconds for.
  const Outcome o = RunScript("hang", "for m in plans():\n    time.sleep(3600)\n", 5.0);
  ExpectPlannerFailed(o, 0, "did not answer the plan of step 1 within 5 s (--planner-timeout-s)");
  EXPECT_LT(o.wall_s, 30.0);
}

TEST_F(ExternalPlannerTest, GarbageIsQuotedPrintably) {
  const Outcome o = RunScript(
      "garbage",
      DoorThenBody(
          "        sys.stdout.buffer.write(b'this is not JSON \\x01\\xff' + b'x' * 500 + b'\\n')\n"
          "        sys.stdout.flush()\n"
          "        time.sleep(3600)"));
  ExpectPlannerFailed(o, 1,
                      "answered the plan of step 2 with a line that is not JSON: "
                      "'this is not JSON \\x01\\xffxxx");
  EXPECT_NE(o.result.stop_reason.find("... (519 bytes)"), std::string::npos)
      << o.result.stop_reason;
  EXPECT_LT(o.result.stop_reason.size(), 400u);
}

TEST_F(ExternalPlannerTest, UnknownMessageTypeFails) {
  const Outcome o = RunScript("teleporter", "for m in plans():\n    send({'type': 'teleport'})\n");
  ExpectPlannerFailed(o, 0, "unknown message type 'teleport'");
}

TEST_F(ExternalPlannerTest, UnknownObjectIsAnInvalidAction) {
  const Outcome o = RunScript("wrong-object",
                              "for m in plans():\n"
                              "    send({'type': 'action', 'articulation': {'no_such_door': 1.0},\n"
                              "          'viewpoint': [0.0, -1.0, 1.2, 1.57, 0.5]})\n");
  ExpectPlannerFailed(o, 0, "gave an invalid action for step 1");
  EXPECT_NE(o.result.stop_reason.find("unknown object 'no_such_door' (known: sliding_door)"),
            std::string::npos)
      << o.result.stop_reason;
}

TEST_F(ExternalPlannerTest, ViewpointOffTheGridIsAnInvalidAction) {
  const Outcome o = RunScript(
      "far-away",
      DoorThenBody("        send({'type': 'action', 'viewpoint': [50.0, 50.0, 1.2, 0.0, 0.0]})"));
  ExpectPlannerFailed(o, 1, "gave an invalid action for step 2");
  EXPECT_NE(o.result.stop_reason.find("off the navigation grid"), std::string::npos)
      << o.result.stop_reason;
}

TEST_F(ExternalPlannerTest, BrokenHelloFailsBeforeTheRun) {
  const fs::path dir = FreshDir("external_hello");
  const std::string silent = ExecPlanner(dir, "silent.py", "import sys\nsys.exit(2)\n");
  std::string what;
  try {
    ExternalPlanner p(silent, world_, ctx_, Params(), Options(dir / "a"));
  } catch (const planner::PlannerFailed& e) {
    what = e.what();
  }
  EXPECT_NE(what.find("exited with status 2 instead of answering the hello"), std::string::npos)
      << what;
  const std::string badname = ExecPlanner(dir, "badname.py", PlannerScript("bad name", ""));
  what.clear();
  try {
    ExternalPlanner p(badname, world_, ctx_, Params(), Options(dir / "b"));
  } catch (const planner::PlannerFailed& e) {
    what = e.what();
  }
  EXPECT_NE(what.find("without a valid name"), std::string::npos) << what;
  EXPECT_THROW(ExternalPlanner("exec:  ", world_, ctx_, Params(), Options(dir / "c")), InputError);
}

}  // namespace
}  // namespace articover::experiments
