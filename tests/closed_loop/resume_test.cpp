// Crash safety and resume of `articover run` (docs/closed_loop.md, docs/reliability.md), through
// the CLI as a child process on the cupboard world at small resolutions:
//  - first_seen_<i>.npy: int32, the observed mask's shape, the step that first observed each
//    texel; per step, the texels first seen at it are exactly the row's ig_achieved; written at
//    an interrupted end too;
//  - SIGKILL at seeded random moments (some during a resumed run): every finished row is intact
//    (byte-identical to the uninterrupted run's row), and `--resume` continues to a steps.csv
//    (and first_seen masks) byte-identical to the uninterrupted run's;
//  - `--resume` rejects: a parameter that differs from the manifest, a finished run, a folder
//    that is not a run, and a log that the re-execution does not reproduce.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "../common/cli_util.h"
#include "articover/experiments/npy.h"
#include "articover/sim/loader.h"

namespace articover::experiments {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::string kCupboard = std::string(ARTICOVER_SOURCE_DIR) + "/worlds/cupboard/cupboard.yaml";

fs::path TempDir(const std::string& name) { return articover::testing::FreshDir("resume_" + name); }
using articover::testing::Slurp;
using articover::testing::Wait;

// Complete lines only (a killed writer's tail without '\n' is not a line).
std::vector<std::string> CompleteLines(const std::string& text) {
  std::vector<std::string> out;
  size_t b = 0;
  for (size_t nl = text.find('\n'); nl != std::string::npos; nl = text.find('\n', b)) {
    out.push_back(text.substr(b, nl - b));
    b = nl + 1;
  }
  return out;
}

// The CLI with stdout/stderr to log_dir/TAG.out and TAG.err.
pid_t Spawn(const std::vector<std::string>& args, const fs::path& log_dir, const std::string& tag) {
  return articover::testing::Spawn(ARTICOVER_CLI, args, log_dir, tag);
}

int RunCli(const std::vector<std::string>& args, const fs::path& log_dir, const std::string& tag) {
  return Wait(Spawn(args, log_dir, tag));
}

// Small resolutions keep a run at a few seconds on llvmpipe; --max-no-gain-steps 0 and the
// static planner's small Alg. 4 resolution are not used: the real planner (greedy-panorama)
// with its OMPL seeds is what resume must reproduce.
std::vector<std::string> Args(const fs::path& out) {
  return {"run",         kCupboard, "--planner",    "greedy-panorama",
          "--seed",      "3",       "--max-steps",  "6",
          "--obs-width", "160",     "--obs-height", "120",
          "--quiet",     "--out",   out.string()};
}

// Kills `pid` with SIGKILL once steps.csv of `out` holds at least `rows` complete data rows,
// after a further `delay_ms` (so that the kill lands anywhere inside a step). False when the
// child ended first.
bool KillAfterRows(pid_t pid, const fs::path& out, size_t rows, int delay_ms) {
  for (int i = 0; i < 60000; ++i) {  // 5 minutes at most: a hang fails the test, not CTest
    if (CompleteLines(Slurp(out / "steps.csv")).size() >= rows + 1) {
      std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
      ::kill(pid, SIGKILL);
      Wait(pid);
      return true;
    }
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) == pid) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ::kill(pid, SIGKILL);
  Wait(pid);
  return false;
}

// Every complete row of a killed run equals the uninterrupted run's row of the same index.
void ExpectRowsArePrefix(const fs::path& out, const std::vector<std::string>& ref,
                         const std::string& what) {
  const std::vector<std::string> rows = CompleteLines(Slurp(out / "steps.csv"));
  ASSERT_LE(rows.size(), ref.size()) << what;
  for (size_t i = 0; i < rows.size(); ++i) EXPECT_EQ(rows[i], ref[i]) << what << " row " << i;
  for (const std::string& line : CompleteLines(Slurp(out / "steps.jsonl"))) {
    EXPECT_TRUE(json::accept(line)) << what << ": " << line;
  }
  EXPECT_TRUE(json::accept(Slurp(out / "manifest.json"))) << what;
  EXPECT_FALSE(fs::exists(out / "FINISHED")) << what;
}

struct Reference {
  fs::path dir;
  std::string csv;
  std::vector<std::string> rows;
};

const Reference& Uninterrupted() {
  static const Reference ref = [] {
    Reference r;
    r.dir = TempDir("reference");
    const int code = RunCli(Args(r.dir / "run"), r.dir, "run");
    EXPECT_EQ(code, 0) << Slurp(r.dir / "run.err");
    r.csv = Slurp(r.dir / "run" / "steps.csv");
    r.rows = CompleteLines(r.csv);
    return r;
  }();
  return ref;
}

TEST(FirstSeen, MasksRecordTheStepThatFirstObservedEachTexel) {
  const Reference& ref = Uninterrupted();
  ASSERT_GE(ref.rows.size(), 3u) << "the reference run needs planned steps";
  const World world = LoadWorld(kCupboard);
  const json manifest = json::parse(Slurp(ref.dir / "run" / "manifest.json"));
  const json& listed = manifest.at("files").at("first_seen_masks");
  ASSERT_EQ(listed.size(), world.rois.size());
  // ig_achieved per step, from steps.csv (column 27).
  std::vector<int64_t> gained;
  for (size_t i = 1; i < ref.rows.size(); ++i) {
    std::stringstream ss(ref.rows[i]);
    std::string f;
    std::vector<std::string> fields;
    while (std::getline(ss, f, ',')) fields.push_back(f);
    ASSERT_GT(fields.size(), 27u);
    ASSERT_EQ(std::stoi(fields[0]), int(i - 1));
    gained.push_back(std::stoll(fields[27]));
  }
  std::vector<int64_t> first_seen_per_step(gained.size(), 0);
  for (size_t r = 0; r < world.rois.size(); ++r) {
    EXPECT_EQ(listed[r].at("roi"), world.rois[r].name);
    const std::string file = listed[r].at("file").get<std::string>();
    EXPECT_EQ(file, "first_seen_" + std::to_string(r) + ".npy");
    const NpyArray seen = ReadNpy((ref.dir / "run" / file).string());
    const NpyArray obs =
        ReadNpy((ref.dir / "run" / ("observed_" + std::to_string(r) + ".npy")).string());
    ASSERT_EQ(seen.dtype, NpyDtype::kInt32);
    EXPECT_EQ(seen.rows, obs.rows);
    EXPECT_EQ(seen.cols, obs.cols);
    const std::vector<int32_t> s = seen.As<int32_t>();
    const std::vector<uint8_t> o = obs.As<uint8_t>();
    ASSERT_EQ(s.size(), o.size());
    for (size_t k = 0; k < s.size(); ++k) {
      ASSERT_EQ(s[k] >= 0, o[k] == 1) << "roi " << r << " texel " << k;
      if (!world.rois[r].texel_mask[k]) {
        ASSERT_EQ(s[k], -1);
      }
      if (s[k] >= 0) {
        ASSERT_LT(size_t(s[k]), first_seen_per_step.size());
        ++first_seen_per_step[size_t(s[k])];
      }
    }
  }
  // The texels first seen at a step are exactly the ones that step's commit newly observed.
  EXPECT_EQ(first_seen_per_step, gained);
  int64_t total = 0;
  for (int64_t g : gained) total += g;
  EXPECT_GT(total, 0) << "the run observes something";
}

TEST(FirstSeen, WrittenAtAnInterruptedEnd) {
  const fs::path dir = TempDir("sigterm");
  const pid_t pid = Spawn(Args(dir / "run"), dir, "run");
  // SIGTERM once step 0 is logged: the loop ends after the current step.
  for (int i = 0; i < 60000 && CompleteLines(Slurp(dir / "run" / "steps.csv")).size() < 2; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ::kill(pid, SIGTERM);
  EXPECT_EQ(Wait(pid), 128 + SIGTERM) << Slurp(dir / "run.err");
  const json manifest = json::parse(Slurp(dir / "run" / "manifest.json"));
  EXPECT_EQ(manifest.at("status"), "interrupted");
  ASSERT_TRUE(manifest.at("files").contains("first_seen_masks"));
  for (const auto& f : manifest["files"]["first_seen_masks"]) {
    const NpyArray a = ReadNpy((dir / "run" / f.at("file").get<std::string>()).string());
    EXPECT_EQ(a.dtype, NpyDtype::kInt32);
    const std::vector<int32_t> v = a.As<int32_t>();
    const int64_t steps = int64_t(CompleteLines(Slurp(dir / "run" / "steps.csv")).size()) - 1;
    for (int32_t s : v) ASSERT_LT(s, steps);
  }
}

TEST(Resume, SigkillAtRandomStepsThenResumeGivesTheUninterruptedResult) {
  const Reference& ref = Uninterrupted();
  ASSERT_GE(ref.rows.size(), 4u);
  const size_t data_rows = ref.rows.size() - 1;
  std::mt19937 rng(20261213);  // seeded: the same kill points every time
  const fs::path dir = TempDir("sigkill");
  for (int trial = 0; trial < 2; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    const fs::path out = dir / ("run" + std::to_string(trial));
    // Kill after 1 .. data_rows-2 finished rows, early inside the next step (a step takes a few
    // hundred ms here; at least two more steps remain, so the kill lands before the end).
    const size_t rows = std::uniform_int_distribution<size_t>(1, data_rows - 2)(rng);
    const int delay = std::uniform_int_distribution<int>(0, 100)(rng);
    const pid_t pid = Spawn(Args(out), dir, "run" + std::to_string(trial));
    ASSERT_TRUE(KillAfterRows(pid, out, rows, delay)) << "the run ended before the kill";
    ExpectRowsArePrefix(out, ref.rows, "after the first kill");
    const json killed = json::parse(Slurp(out / "manifest.json"));
    EXPECT_EQ(killed.at("status"), "running");

    std::vector<std::string> resume = {"run", "--resume", "--quiet", "--out", out.string()};
    if (trial == 1) {
      // Kill the resumed run too (right after it logged its first new row), then resume again;
      // options that equal the manifest's are accepted.
      const size_t have = CompleteLines(Slurp(out / "steps.csv")).size() - 1;
      if (have + 1 < data_rows) {
        const pid_t p2 = Spawn(resume, dir, "resume_killed");
        ASSERT_TRUE(KillAfterRows(p2, out, have + 1, 0)) << Slurp(dir / "resume_killed.err");
        ExpectRowsArePrefix(out, ref.rows, "after killing the resumed run");
      }
      resume.insert(resume.end(), {"--seed", "3", "--planner", "greedy-panorama"});
    }
    const int code = RunCli(resume, dir, "resume" + std::to_string(trial));
    ASSERT_EQ(code, 0) << Slurp(dir / ("resume" + std::to_string(trial) + ".err"));
    EXPECT_EQ(Slurp(out / "steps.csv"), ref.csv) << "resume must reproduce the whole steps.csv";
    EXPECT_TRUE(fs::exists(out / "FINISHED"));
    EXPECT_EQ(CompleteLines(Slurp(out / "steps.jsonl")).size(), data_rows);
    EXPECT_EQ(CompleteLines(Slurp(out / "timings.csv")).size(), data_rows + 1);
    for (int r = 0; fs::exists(ref.dir / "run" / ("first_seen_" + std::to_string(r) + ".npy"));
         ++r) {
      const std::string f = "first_seen_" + std::to_string(r) + ".npy";
      EXPECT_EQ(Slurp(out / f), Slurp(ref.dir / "run" / f)) << f;
    }
    const json m = json::parse(Slurp(out / "manifest.json"));
    EXPECT_EQ(m.at("status"), "finished");
    ASSERT_TRUE(m.contains("resumes"));
    EXPECT_GE(m["resumes"].size(), 1u);
    EXPECT_EQ(m.at("command_line"), killed.at("command_line")) << "the original command line";
  }
}

// A run with a stop rule and a minimum gain other than the defaults: killed after its first
// planned step, it resumes to the uninterrupted run, and a resume with another rule is refused.
TEST(Resume, ANonDefaultStopRuleResumesAndMustMatch) {
  const fs::path dir = TempDir("stop_rule");
  std::vector<std::string> args = Args(dir / "ref");
  args.insert(args.end() - 2, {"--stop", "gain", "--min-gain-fraction", "0.002"});
  ASSERT_EQ(RunCli(args, dir, "ref"), 0) << Slurp(dir / "ref.err");
  const std::string ref = Slurp(dir / "ref" / "steps.csv");
  ASSERT_GE(CompleteLines(ref).size(), 4u);
  const json m = json::parse(Slurp(dir / "ref" / "manifest.json"));
  EXPECT_EQ(m.at("loop").at("stop"), "gain");
  EXPECT_DOUBLE_EQ(m.at("loop").at("min_gain_fraction").get<double>(), 0.002);

  const fs::path out = dir / "killed";
  args.at(args.size() - 1) = out.string();
  const pid_t pid = Spawn(args, dir, "killed");
  ASSERT_TRUE(KillAfterRows(pid, out, 2, 20)) << "the run ended before the kill";
  for (const char* other : {"utility", "coverage:0.9"}) {
    EXPECT_EQ(RunCli({"run", "--resume", "--stop", other, "--out", out.string()}, dir, "other"), 2);
    EXPECT_NE(Slurp(dir / "other.err").find("--stop"), std::string::npos)
        << Slurp(dir / "other.err");
  }
  EXPECT_EQ(RunCli({"run", "--resume", "--min-gain-fraction", "0.001", "--out", out.string()}, dir,
                   "fraction"),
            2);
  EXPECT_NE(Slurp(dir / "fraction.err").find("--min-gain-fraction"), std::string::npos);
  ASSERT_EQ(RunCli({"run", "--resume", "--stop", "gain", "--quiet", "--out", out.string()}, dir,
                   "resume"),
            0)
      << Slurp(dir / "resume.err");
  EXPECT_EQ(Slurp(out / "steps.csv"), ref);
}

// The lookahead planner remembers each site's confirmed bound between steps, and which sites a
// step evaluates depends on it: a resumed run that started without that memory chose other
// steps (kitchen, killed after 3 or more steps). Killed after its third step, a resumed
// lookahead run plans the finished steps again and continues to the uninterrupted steps.csv.
TEST(Resume, LookaheadResumesToTheUninterruptedRun) {
  const fs::path dir = TempDir("lookahead");
  const std::string kitchen = std::string(ARTICOVER_SOURCE_DIR) + "/worlds/kitchen/kitchen.yaml";
  auto args = [&](const fs::path& out) {
    return std::vector<std::string>{"run", kitchen,      "--planner",   "lookahead", "--max-steps",
                                    "6",   "--no-bound", "--obs-width", "160",       "--obs-height",
                                    "120", "--quiet",    "--out",       out.string()};
  };
  ASSERT_EQ(RunCli(args(dir / "ref"), dir, "ref"), 0) << Slurp(dir / "ref.err");
  const std::string ref = Slurp(dir / "ref" / "steps.csv");
  ASSERT_EQ(CompleteLines(ref).size(), 8u) << ref;  // header, step 0, six steps
  const fs::path out = dir / "killed";
  const pid_t pid = Spawn(args(out), dir, "killed");
  ASSERT_TRUE(KillAfterRows(pid, out, 4, 0)) << "the run ended before the kill";
  ExpectRowsArePrefix(out, CompleteLines(ref), "after the kill");
  ASSERT_EQ(RunCli({"run", "--resume", "--quiet", "--out", out.string()}, dir, "resume"), 0)
      << Slurp(dir / "resume.err");
  EXPECT_EQ(Slurp(out / "steps.csv"), ref);
}

TEST(Resume, RejectsWhatIsNotTheSameRun) {
  const Reference& ref = Uninterrupted();
  const fs::path dir = TempDir("reject");
  // A finished run: nothing to resume.
  EXPECT_EQ(RunCli({"run", "--resume", "--out", (ref.dir / "run").string()}, dir, "finished"), 2);
  EXPECT_NE(Slurp(dir / "finished.err").find("nothing to resume"), std::string::npos);
  // Not a run folder.
  EXPECT_EQ(RunCli({"run", "--resume", "--out", (dir / "empty").string()}, dir, "empty"), 2);
  EXPECT_NE(Slurp(dir / "empty.err").find("manifest.json"), std::string::npos);

  // A killed run (cut by hand: the first two rows, a half-written third).
  const fs::path out = dir / "cut";
  fs::copy(ref.dir / "run", out, fs::copy_options::recursive);
  fs::remove(out / "FINISHED");
  auto cut = [&](const fs::path& file, size_t keep, bool half) {
    const std::vector<std::string> lines = CompleteLines(Slurp(file));
    std::string text;
    for (size_t i = 0; i < keep && i < lines.size(); ++i) text += lines[i] + "\n";
    if (half && keep < lines.size()) text += lines[keep].substr(0, lines[keep].size() / 2);
    std::ofstream(file, std::ios::binary | std::ios::trunc) << text;
  };
  cut(out / "steps.csv", 3, true);
  cut(out / "steps.jsonl", 3, false);  // one line ahead of steps.csv, as a kill can leave it
  {
    json m = json::parse(Slurp(out / "manifest.json"));
    m["status"] = "running";
    std::ofstream(out / "manifest.json", std::ios::trunc) << m.dump(2);
  }
  const fs::path backup = dir / "cut_backup";
  fs::copy(out, backup, fs::copy_options::recursive);

  // A parameter that differs from the manifest's.
  EXPECT_EQ(RunCli({"run", "--resume", "--seed", "4", "--out", out.string()}, dir, "seed"), 2);
  EXPECT_NE(Slurp(dir / "seed.err").find("--seed"), std::string::npos) << Slurp(dir / "seed.err");
  EXPECT_EQ(RunCli({"run", "--resume", "--max-steps", "9", "--out", out.string()}, dir, "steps"),
            2);
  EXPECT_EQ(Slurp(out / "steps.csv"), Slurp(backup / "steps.csv")) << "a rejection changes nothing";

  // A log the re-execution does not reproduce: the logged achieved base x of step 1 altered.
  {
    std::vector<std::string> lines = CompleteLines(Slurp(out / "steps.jsonl"));
    json j = json::parse(lines[1]);
    j["execution"]["achieved"]["base"]["x"] =
        j["execution"]["achieved"]["base"]["x"].get<double>() + 0.01;
    lines[1] = j.dump();
    std::string text;
    for (const auto& l : lines) text += l + "\n";
    std::ofstream(out / "steps.jsonl", std::ios::binary | std::ios::trunc) << text;
  }
  EXPECT_EQ(RunCli({"run", "--resume", "--out", out.string()}, dir, "tampered"), 2);
  EXPECT_NE(Slurp(dir / "tampered.err").find("re-executing"), std::string::npos)
      << Slurp(dir / "tampered.err");

  // The untampered copy resumes to the reference.
  EXPECT_EQ(RunCli({"run", "--resume", "--out", backup.string()}, dir, "ok"), 0)
      << Slurp(dir / "ok.err");
  EXPECT_EQ(Slurp(backup / "steps.csv"), ref.csv);
}

}  // namespace
}  // namespace articover::experiments
