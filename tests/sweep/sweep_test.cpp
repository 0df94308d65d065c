// `articover sweep` and `articover report` end to end on the cupboard (llvmpipe suffices):
//  - 2 worlds (the cupboard, and the cupboard with a 3 m sensing range) x 2 planners x 2 seeds
//    complete; the report writes the tables, the plots (PNG + SVG) and a self-contained HTML, and
//    every number of summary.csv checked here equals a recomputation from the runs' steps.csv;
//  - a sweep SIGKILLed while runs are in flight, then resumed, ends with exactly the folders and
//    steps.csv of the uninterrupted sweep, one finished row per run in runs.csv, and the report
//    of the killed state counts only finished runs;
//  - 3 shards into 3 folders, merged by the report = the unsharded report; the shards are a
//    second execution of the same spec, and their steps.csv are byte-identical (determinism);
//  - the emitted Slurm array script of experiments/smoke.yaml, run locally once per array task
//    (Slurm itself is not installed in CI), completes every job, and the report merges them;
//  - an exec: planner (a Python script) beside static: both finish and both are reported.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/file.h>

#include <chrono>
#include <cmath>
#include <map>
#include <set>
#include <thread>

#include "../common/cli_util.h"
#include "../common/external_planners.h"
#include "articover/experiments/report.h"

namespace {

using namespace articover::testing;
using articover::experiments::ReadCsvFile;

const fs::path kCupboard = fs::path(ARTICOVER_SOURCE_DIR) / "worlds/cupboard/cupboard.yaml";

std::string MainSpec() {
  return "name: sweep_test\n"
         "worlds:\n"
         "  - " +
         kCupboard.string() +
         "\n"
         "  - {file: " +
         kCupboard.string() +
         ", name: cupboard_far3, params: {far_m: 3}}\n"
         "planners: [greedy-panorama, open-all-first]\n"
         "seeds: [1, 2]\n"
         "limits: {max_steps: 2, max_no_gain_steps: 1}\n"
         "observation: {width_px: 160, height_px: 120}\n"
         "params: {grid_resolution_m: 0.1, panorama_width_px: 128}\n";
}

// Folders of a sweep dir that hold a job (sweep_run.json).
std::set<std::string> JobFolders(const fs::path& dir) {
  std::set<std::string> s;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.is_directory() && fs::exists(e.path() / "sweep_run.json")) {
      s.insert(e.path().filename().string());
    }
  }
  return s;
}

struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  size_t Col(const std::string& n) const {
    for (size_t i = 0; i < header.size(); ++i) {
      if (header[i] == n) return i;
    }
    ADD_FAILURE() << "no column " << n;
    return 0;
  }
};

CsvTable Csv(const fs::path& p) {
  auto all = ReadCsvFile(p);
  CsvTable t;
  if (all.empty()) return t;
  t.header = all[0];
  t.rows.assign(all.begin() + 1, all.end());
  return t;
}

// The uninterrupted reference sweep (+ its report) that several tests compare with. CTest runs
// every test in its own process, so the reference is made once per build of the executable and
// spec: in the test's working directory, under a lock, keyed by the spec text and the
// executable's size and modification time (a rebuilt articover makes a new reference).
fs::path Reference(const fs::path& logs, int* sweep_code, int* report_code) {
  const fs::path ref = fs::absolute("sweep_test_ref");
  const fs::path lock_path = fs::absolute("sweep_test_ref.lock");
  const int lock = ::open(lock_path.c_str(), O_RDWR | O_CREAT, 0644);
  ::flock(lock, LOCK_EX);
  const fs::path exe = ARTICOVER_CLI;
  const std::string key = MainSpec() + "\n" + std::to_string(fs::file_size(exe)) + " " +
                          std::to_string(fs::last_write_time(exe).time_since_epoch().count()) +
                          "\n";
  if (!(fs::exists(ref / "COMPLETE") && Slurp(ref / "KEY") == key)) {
    fs::remove_all(ref);
    fs::create_directories(ref);
    WriteText(ref / "spec.yaml", MainSpec());
    const int a = Cli(
        {"sweep", (ref / "spec.yaml").string(), "--jobs", "2", "--out", (ref / "sweep").string()},
        ref, "sweep");
    const int b = a == 0 ? Cli({"report", (ref / "sweep").string(), "--out",
                                (ref / "sweep" / "report").string()},
                               ref, "report")
                         : -1;
    WriteText(ref / "codes", std::to_string(a) + " " + std::to_string(b));
    WriteText(ref / "KEY", key);
    WriteText(ref / "COMPLETE", "");
  }
  std::istringstream codes(Slurp(ref / "codes"));
  codes >> *sweep_code >> *report_code;
  ::flock(lock, LOCK_UN);
  ::close(lock);
  if (*sweep_code != 0) ADD_FAILURE() << Slurp(ref / "sweep.err") << Slurp(ref / "sweep.out");
  if (*report_code != 0) ADD_FAILURE() << Slurp(ref / "report.err");
  return ref / "sweep";
}

class SweepTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (base_.empty()) {
      base_ = FreshDir("sweep_test");
      spec_ = base_ / "spec.yaml";
      WriteText(spec_, MainSpec());
    }
  }
  static void TearDownTestSuite() {
    if (!::testing::Test::HasFailure() && !base_.empty()) fs::remove_all(base_);
  }
  // The reference sweep, made (or found) on first use.
  static void NeedReference() {
    if (ref_.empty()) ref_ = Reference(base_, &ref_code_, &report_code_);
  }
  static fs::path base_, spec_, ref_;
  static int ref_code_, report_code_;
};
fs::path SweepTest::base_, SweepTest::spec_, SweepTest::ref_;
int SweepTest::ref_code_ = -1, SweepTest::report_code_ = -1;

double MeanOf(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return s / v.size();
}
double SdOf(const std::vector<double>& v) {
  if (v.size() < 2) return 0.0;
  const double m = MeanOf(v);
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / (v.size() - 1));
}

TEST_F(SweepTest, CompletesAndReportMatchesStepsCsv) {
  NeedReference();
  ASSERT_EQ(ref_code_, 0);
  ASSERT_EQ(report_code_, 0);
  const CsvTable runs = Csv(ref_ / "runs.csv");
  ASSERT_EQ(runs.rows.size(), 8u);
  std::set<std::string> folders;
  for (const auto& r : runs.rows) {
    EXPECT_EQ(r[runs.Col("status")], "finished") << r[runs.Col("folder")];
    folders.insert(r[runs.Col("folder")]);
    EXPECT_TRUE(fs::exists(ref_ / r[runs.Col("folder")] / "FINISHED"));
  }
  EXPECT_EQ(folders.size(), 8u);
  EXPECT_EQ(folders, JobFolders(ref_));
  EXPECT_TRUE(folders.count("cupboard_far3__open-all-first__default__s2"));
  // Per-world parameter in the index and in the run's manifest (effective world parameters).
  const size_t far_col = runs.Col("far_m");
  for (const auto& r : runs.rows) {
    EXPECT_EQ(r[far_col], r[runs.Col("world")] == "cupboard_far3" ? "3" : "");
  }

  const fs::path rep = ref_ / "report";
  for (const char* f :
       {"summary.csv", "summary.md", "report.html", "report_runs.csv", "coverage_cupboard.png",
        "coverage_cupboard.svg", "coverage_cupboard_far3.png", "coverage_cupboard_far3.svg"}) {
    EXPECT_TRUE(fs::exists(rep / f)) << f;
    if (fs::exists(rep / f)) {
      EXPECT_GT(fs::file_size(rep / f), 100u) << f;
    }
  }
  const std::string html = Slurp(rep / "report.html");
  EXPECT_NE(html.find("src='data:image/png;base64,"), std::string::npos);
  EXPECT_EQ(html.find("src='/"), std::string::npos);  // self-contained: no file references
  EXPECT_EQ(html.find("src='http"), std::string::npos);
  EXPECT_NE(html.find("<table>"), std::string::npos);
  const std::string md = Slurp(rep / "summary.md");
  EXPECT_NE(md.find("| cupboard_far3 | open-all-first | far_m=3 | 2"), std::string::npos) << md;

  // Recompute the table from steps.csv.
  struct Final {
    double coverage, steps, sim_time, travel, articulation, total, spent;
    std::vector<double> x_cost, x_time, cov;
  };
  std::map<std::string, Final> fin;        // by folder
  std::map<std::string, double> max_cost;  // by world
  for (const auto& r : runs.rows) {
    const std::string folder = r[runs.Col("folder")];
    const CsvTable s = Csv(ref_ / folder / "steps.csv");
    ASSERT_FALSE(s.rows.empty());
    Final f{};
    for (const auto& row : s.rows) {
      const double c = std::stod(row[s.Col("cum_travel_cost")]) +
                       std::stod(row[s.Col("cum_articulation_cost")]) +
                       std::stod(row[s.Col("cum_inflation_cost")]);
      f.x_cost.push_back(c);
      f.x_time.push_back(std::stod(row[s.Col("sim_time_s")]));
      f.cov.push_back(std::stod(row[s.Col("coverage")]));
    }
    const auto& last = s.rows.back();
    f.coverage = std::stod(last[s.Col("coverage")]);
    f.steps = std::stod(last[s.Col("step")]);
    f.sim_time = std::stod(last[s.Col("sim_time_s")]);
    f.travel = std::stod(last[s.Col("cum_travel_cost")]);
    f.articulation = std::stod(last[s.Col("cum_articulation_cost")]);
    f.spent = std::stod(last[s.Col("cum_spent_cost")]);
    f.total = f.x_cost.back();
    const std::string world = r[runs.Col("world")];
    max_cost[world] = std::max(max_cost[world], f.total);
    fin[folder] = f;
  }
  auto auc = [](const std::vector<double>& x, const std::vector<double>& y, double extent) {
    if (!(extent > 0)) return y.back();
    double a = 0;
    for (size_t i = 0; i < x.size(); ++i) {
      const double lo = std::min(x[i], extent);
      const double hi = i + 1 < x.size() ? std::min(x[i + 1], extent) : extent;
      a += y[i] * std::max(0.0, hi - lo);
    }
    return a / extent;
  };
  const CsvTable sum = Csv(rep / "summary.csv");
  ASSERT_EQ(sum.rows.size(), 4u);
  bool some_coverage = false;
  for (const auto& row : sum.rows) {
    const std::string world = row[sum.Col("world")], planner = row[sum.Col("planner")];
    SCOPED_TRACE(world + " / " + planner);
    EXPECT_EQ(row[sum.Col("runs")], "2");
    std::map<std::string, std::vector<double>> v;
    for (const auto& r : runs.rows) {
      if (r[runs.Col("world")] != world || r[runs.Col("planner")] != planner) continue;
      const Final& f = fin[r[runs.Col("folder")]];
      v["final_coverage"].push_back(f.coverage);
      v["steps"].push_back(f.steps);
      v["sim_time_s"].push_back(f.sim_time);
      v["travel_cost"].push_back(f.travel);
      v["articulation_cost"].push_back(f.articulation);
      v["total_cost"].push_back(f.total);
      v["final_spent_cost"].push_back(f.spent);
      v["auc_cost"].push_back(auc(f.x_cost, f.cov, max_cost[world]));
    }
    ASSERT_EQ(v["final_coverage"].size(), 2u);
    // Identical: the group's two logs are byte-identical (then the table shows no spread).
    std::vector<std::string> logs;
    for (const auto& r : runs.rows) {
      if (r[runs.Col("world")] == world && r[runs.Col("planner")] == planner) {
        logs.push_back(Slurp(ref_ / r[runs.Col("folder")] / "steps.csv"));
      }
    }
    const bool identical = logs.size() == 2 && logs[0] == logs[1];
    EXPECT_EQ(row[sum.Col("identical")], identical ? "1" : "0");
    const std::string cell = "| " + world + " | " + planner + " | ";
    const size_t at = md.find(cell);
    ASSERT_NE(at, std::string::npos) << cell;
    const std::string line = md.substr(at, md.find('\n', at) - at);
    EXPECT_EQ(line.find("2 (identical)") != std::string::npos, identical) << line;
    EXPECT_EQ(line.find("±") == std::string::npos, identical) << line;
    for (const auto& [metric, values] : v) {
      EXPECT_NEAR(std::stod(row[sum.Col(metric + "_mean")]), MeanOf(values), 1e-6) << metric;
      EXPECT_NEAR(std::stod(row[sum.Col(metric + "_sd")]), SdOf(values), 1e-6) << metric;
    }
    some_coverage |= MeanOf(v["final_coverage"]) > 0.5;
    // Object search: found fractions are fractions, and a run that saw >= 1 target has a time.
    const double found = std::stod(row[sum.Col("search_found_mean")]);
    EXPECT_GE(found, 0.0);
    EXPECT_LE(found, 1.0);
    if (found > 0) {
      EXPECT_FALSE(row[sum.Col("search_time_s_mean")].empty());
    }
  }
  EXPECT_TRUE(some_coverage) << "the runs should see the cupboard's inside";
}

TEST_F(SweepTest, KilledAndResumedEqualsUninterrupted) {
  NeedReference();
  ASSERT_EQ(ref_code_, 0);
  const fs::path dir = base_ / "killed";
  const pid_t pid =
      Spawn(ARTICOVER_CLI, {"sweep", spec_.string(), "--jobs", "2", "--out", dir.string()}, base_,
            "killed");
  // Kill once a run is in flight: its folder exists, steps.csv has started, no FINISHED.
  std::string in_flight;
  bool ended = false;
  for (int i = 0; i < 60000 && in_flight.empty(); ++i) {
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) == pid) {
      ended = true;
      break;
    }
    if (fs::exists(dir)) {
      std::error_code ec;
      for (const auto& e : fs::directory_iterator(dir, ec)) {
        if (e.is_directory(ec) && fs::exists(e.path() / "steps.csv", ec) &&
            !fs::exists(e.path() / "FINISHED", ec) && fs::exists(ref_ / e.path().filename())) {
          in_flight = e.path().filename().string();
        }
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_FALSE(ended) << "the sweep finished before it could be killed";
  ASSERT_FALSE(in_flight.empty());
  ::kill(pid, SIGKILL);
  EXPECT_EQ(Wait(pid), 128 + SIGKILL);

  // The killed state: the report counts only finished runs.
  int finished_before = 0, unfinished_before = 0;
  for (const auto& f : JobFolders(dir)) {
    (fs::exists(dir / f / "FINISHED") ? finished_before : unfinished_before)++;
  }
  EXPECT_GE(unfinished_before, 1);
  EXPECT_LT(finished_before, 8);
  ASSERT_EQ(Cli({"report", dir.string(), "--no-plots", "--out", (base_ / "killed_report").string()},
                base_, "killed_report"),
            0)
      << Slurp(base_ / "killed_report.err");
  const std::string out = Slurp(base_ / "killed_report.out");
  EXPECT_NE(out.find("report: " + std::to_string(finished_before) + " runs"), std::string::npos)
      << out;
  const CsvTable partial = Csv(base_ / "killed_report" / "report_runs.csv");
  EXPECT_EQ(partial.rows.size(), size_t(finished_before));
  for (const auto& r : partial.rows) {
    EXPECT_NE(r[partial.Col("folder")], (dir / in_flight).string());
  }

  // Resume.
  ASSERT_EQ(Cli({"sweep", spec_.string(), "--jobs", "2", "--resume", "--out", dir.string()}, base_,
                "resumed"),
            0)
      << Slurp(base_ / "resumed.err");
  EXPECT_NE(Slurp(base_ / "resumed.out").find(std::to_string(finished_before) + " skipped"),
            std::string::npos);
  const auto folders = JobFolders(ref_);
  EXPECT_EQ(JobFolders(dir), folders);
  for (const auto& f : folders) {
    EXPECT_TRUE(fs::exists(dir / f / "FINISHED")) << f;
    EXPECT_EQ(Slurp(dir / f / "steps.csv"), Slurp(ref_ / f / "steps.csv")) << f;
  }
  EXPECT_EQ(Slurp(dir / "runs.csv"), Slurp(ref_ / "runs.csv"));  // every run once, finished
  // Nothing else was left behind (no half-written duplicates).
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string n = e.path().filename().string();
    if (e.is_directory()) {
      EXPECT_TRUE(folders.count(n)) << n;
    }
  }
}

TEST_F(SweepTest, ThreeShardsMergedEqualUnshardedAndStepsCsvIsDeterministic) {
  NeedReference();
  ASSERT_EQ(ref_code_, 0);
  ASSERT_EQ(report_code_, 0);
  std::vector<std::string> report_args = {"report"};
  std::set<std::string> all;
  size_t total = 0;
  for (int i = 0; i < 3; ++i) {
    const fs::path d = base_ / ("shard" + std::to_string(i));
    const std::string shard = std::to_string(i) + "/3";
    ASSERT_EQ(Cli({"sweep", spec_.string(), "--jobs", "2", "--shard", shard, "--out", d.string()},
                  base_, "shard" + std::to_string(i)),
              0);
    const auto f = JobFolders(d);
    EXPECT_FALSE(f.empty());
    total += f.size();
    all.insert(f.begin(), f.end());
    report_args.push_back(d.string());
  }
  EXPECT_EQ(total, all.size());  // disjoint
  EXPECT_EQ(all, JobFolders(ref_));
  // Determinism: the shards are a second execution of the same spec and seeds, so every
  // steps.csv is byte-identical to the reference sweep's.
  for (int i = 0; i < 3; ++i) {
    const fs::path d = base_ / ("shard" + std::to_string(i));
    for (const auto& f : JobFolders(d)) {
      EXPECT_EQ(Slurp(d / f / "steps.csv"), Slurp(ref_ / f / "steps.csv")) << f;
    }
  }
  report_args.insert(report_args.end(), {"--no-plots", "--out", (base_ / "merged").string()});
  ASSERT_EQ(Cli(report_args, base_, "merged"), 0) << Slurp(base_ / "merged.err");
  // Identical summaries, wall-clock columns (planning time) apart.
  const CsvTable a = Csv(ref_ / "report" / "summary.csv"),
                 b = Csv(base_ / "merged" / "summary.csv");
  ASSERT_EQ(a.header, b.header);
  ASSERT_EQ(a.rows.size(), b.rows.size());
  for (size_t r = 0; r < a.rows.size(); ++r) {
    for (size_t c = 0; c < a.header.size(); ++c) {
      if (a.header[c].rfind("plan_ms", 0) == 0) continue;
      EXPECT_EQ(a.rows[r][c], b.rows[r][c]) << a.header[c];
    }
  }
}

TEST_F(SweepTest, EmittedSlurmArrayRunsLocally) {
  // The shipped smoke spec (the one CI runs), 4 jobs in 3 array tasks.
  const fs::path spec = fs::path(ARTICOVER_SOURCE_DIR) / "experiments/smoke.yaml";
  const fs::path dir = base_ / "slurm";
  ASSERT_EQ(Cli({"sweep", spec.string(), "--emit", "slurm", "--shards", "3", "--out", dir.string()},
                base_, "emit"),
            0)
      << Slurp(base_ / "emit.err");
  const fs::path script = dir / "sweep.slurm";
  const std::string text = Slurp(script);
  EXPECT_NE(text.find("#SBATCH --array=0-2"), std::string::npos) << text;
  EXPECT_TRUE(JobFolders(dir).empty());  // emitting runs nothing
  // Slurm is not installed here: run each array task's command as Slurm would.
  for (int i = 0; i < 3; ++i) {
    const int code = Wait(Spawn("/bin/bash", {script.string()}, base_, "task" + std::to_string(i),
                                {{"SLURM_ARRAY_TASK_ID", std::to_string(i)}}));
    EXPECT_EQ(code, 0) << Slurp(base_ / ("task" + std::to_string(i) + ".err"));
  }
  const auto folders = JobFolders(dir);
  EXPECT_EQ(folders.size(), 4u);
  for (const auto& f : folders) EXPECT_TRUE(fs::exists(dir / f / "FINISHED")) << f;
  ASSERT_EQ(Cli({"report", dir.string()}, base_, "slurm_report"), 0)
      << Slurp(base_ / "slurm_report.err");
  EXPECT_NE(Slurp(base_ / "slurm_report.out").find("report: 4 runs in 2 groups"),
            std::string::npos);
  EXPECT_TRUE(fs::exists(dir / "report" / "report.html"));
}

// An external planner (docs/external-planners.md) beside a built-in one: the sweep runs the
// exec: command as any planner, its folder name is the sanitised command, and the report groups
// its run under the name the planner gave in its hello.
TEST(SweepExternalPlanner, ExecPlannerBesideStaticIsReported) {
  const fs::path dir = FreshDir("sweep_external");
  const std::string exec =
      ExecPlanner(dir / "planner", "planner.py", PlannerScript("fixed-door", FixedDoorBody()));
  WriteText(dir / "spec.yaml", "name: external\nworlds: [" + kCupboard.string() +
                                   "]\nplanners: [static, \"" + exec +
                                   "\"]\nseeds: [1]\nlimits: {max_steps: 2}\n"
                                   "observation: {width_px: 160, height_px: 120}\n"
                                   "params: {planner_timeout_s: 120}\n");
  const fs::path out = dir / "sweep";
  ASSERT_EQ(Cli({"sweep", (dir / "spec.yaml").string(), "--jobs", "2", "--out", out.string()}, dir,
                "sweep"),
            0)
      << Slurp(dir / "sweep.err") << Slurp(dir / "sweep.out");
  const CsvTable runs = Csv(out / "runs.csv");
  ASSERT_EQ(runs.rows.size(), 2u);
  for (const auto& r : runs.rows) {
    EXPECT_EQ(r[runs.Col("status")], "finished") << r[runs.Col("folder")];
    for (char ch : r[runs.Col("folder")]) {
      EXPECT_TRUE(std::isalnum(static_cast<unsigned char>(ch)) || ch == '.' || ch == '-' ||
                  ch == '_' || ch == '=' || ch == '+')
          << r[runs.Col("folder")];
    }
  }
  EXPECT_EQ(runs.rows[1][runs.Col("planner")], exec);
  ASSERT_EQ(Cli({"report", out.string(), "--out", (out / "report").string()}, dir, "report"), 0)
      << Slurp(dir / "report.err");
  const CsvTable summary = Csv(out / "report" / "summary.csv");
  std::set<std::string> planners;
  for (const auto& r : summary.rows) planners.insert(r[summary.Col("planner")]);
  EXPECT_EQ(planners, (std::set<std::string>{"static", "fixed-door"}));
  EXPECT_NE(Slurp(out / "report" / "summary.md").find("fixed-door"), std::string::npos);
}

}  // namespace
