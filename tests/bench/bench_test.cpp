// Smoke test of `articover bench` (experiments/bench.h) at tiny sizes with 2 frames: every
// section produces the JSON fields and markdown tables docs/performance.md is built from. No
// timing thresholds: only structure, counts and consistency.
#include <gtest/gtest.h>

#include <cmath>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "../common/cli_util.h"
#include "articover/core/error.h"
#include "articover/experiments/bench.h"

namespace articover::experiments {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

BenchOptions Tiny() {
  BenchOptions o;
  o.sizes = {"tiny"};
  o.frames = 2;
  o.warmup = 0;
  o.budget_s = 30.0;
  o.nbv_steps = 2;  // the cupboard: one step and the stop plan
  o.nbv_worlds = {"worlds/cupboard/cupboard.yaml"};
  o.closed_loop = false;  // the full kitchen run takes about a minute
  o.source_dir = ARTICOVER_SOURCE_DIR;
  o.progress = nullptr;
  return o;
}

// One report for all tests (a few seconds on llvmpipe).
const json& Report() {
  static const json r = [] {
    BenchOptions o = Tiny();
    o.only = "alg1,alg2,alg3,alg4,alg5,alg6,nbv,run";
    return RunBench(o).json;
  }();
  return r;
}

std::string ReadFile(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

TEST(BenchTest, MachineAndRendererAreRecorded) {
  const json& m = Report()["machine"];
  EXPECT_FALSE(m["cpu_model"].get<std::string>().empty());
  EXPECT_GE(m["cpu_count"].get<int>(), 1);
  ASSERT_TRUE(m["gl"]["renderer"].is_string()) << m.dump();  // GL tests need a context
  EXPECT_FALSE(m["gl"]["renderer"].get<std::string>().empty());
  EXPECT_TRUE(m["gl"]["timer_query"].is_boolean());
  EXPECT_FALSE(m["timer_query_note"].get<std::string>().empty());
  EXPECT_TRUE(Report()["calibration"]["ok"].get<bool>()) << Report()["calibration"].dump();
  // The calibration is repeated after the cases (how much the machine's speed moved).
  const json& end = Report()["calibration_end"];
  ASSERT_TRUE(end.is_object());
  EXPECT_TRUE(end["ok"].get<bool>()) << end.dump();
  EXPECT_GT(end["sync_ms"].get<double>(), 0.0);
  EXPECT_GT(end["ns_per_fragment_9_taps"].get<double>(), 0.0);
}

TEST(BenchTest, EveryAlgorithmHasTimedRowsWithIterationsAndFloors) {
  const json& rows = Report()["algorithms"];
  std::set<int> algs_ok;
  std::set<std::string> backends;
  for (const auto& r : rows) {
    SCOPED_TRACE(r.dump());
    EXPECT_EQ(r["size_set"], "tiny");
    backends.insert(r["backend"].get<std::string>());
    if (r["status"] != "ok") continue;
    algs_ok.insert(r["alg"].get<int>());
    const json& t = r["timing"];
    EXPECT_EQ(t["frames"].get<int>(), 2);
    EXPECT_EQ(t["wall"]["n"].get<int>(), 2);
    EXPECT_GE(t["wall"]["mean_ms"].get<double>(), 0.0);
    EXPECT_GE(t["wall"]["sd_ms"].get<double>(), 0.0);
    EXPECT_LE(t["wall"]["min_ms"].get<double>(), t["wall"]["max_ms"].get<double>());
    if (r["kind"] == "gles") {
      // A floor for every GLES formulation, and the ratio is the mean over it.
      ASSERT_TRUE(r["floor"].is_object());
      const double floor_ms = r["floor"]["ms"].get<double>();
      EXPECT_GT(floor_ms, 0.0);
      EXPECT_NEAR(r["ratio_to_floor"].get<double>(), t["wall"]["mean_ms"].get<double>() / floor_ms,
                  1e-9);
      EXPECT_NEAR(r["ratio_to_floor_best_frame"].get<double>(),
                  t["wall"]["min_ms"].get<double>() / floor_ms, 1e-9);
      // Priced by the calibration passes run around this case, kept in the row; the floor at
      // the start-of-run prices beside it.
      EXPECT_EQ(r["floor"]["priced"], "around the case");
      const json& local = r["calibration_local"];
      ASSERT_TRUE(local.is_object());
      EXPECT_TRUE(local["ok"].get<bool>());
      EXPECT_GT(r["floor"]["ms_at_start_prices"].get<double>(), 0.0);
      if (r["alg"] == 1) {
        // passes x (sync + grid cells x 9-tap price), at the local prices.
        const std::string size = r["size"].get<std::string>();
        const double cells =
            std::stod(size.substr(0, size.find('x'))) * std::stod(size.substr(size.find('x') + 1));
        const double expect = r["iterations"].get<int>() *
                              (local["sync_ms"].get<double>() +
                               cells * local["ns_per_fragment_9_taps"].get<double>() * 1e-6);
        EXPECT_NEAR(floor_ms, expect, 1e-9 * expect);
      }
      // Timer-query frames are reported exactly when the context has the extension.
      EXPECT_EQ(t["gl_timer"].is_object(), Report()["machine"]["gl"]["timer_query"].get<bool>());
    } else {
      EXPECT_TRUE(t["gl_timer"].is_null());
    }
  }
  EXPECT_EQ(algs_ok, (std::set<int>{1, 2, 3, 4, 5, 6}));
  for (const char* b :
       {"cpu-edt", "gles-jfa", "gles-jfa-bounded", "opencv-distanceTransform", "cpu-dial",
        "cpu-dijkstra", "gles-bf-xfb", "gles-bf-flags", "gles-bf-tiles", "gles", "cpu-raycast",
        "embree-raycast", "cpu-scan", "gles-scan", "gles-propagation"}) {
    EXPECT_TRUE(backends.count(b)) << b;
  }
  for (const auto& r : rows) {
    const std::string b = r["backend"].get<std::string>();
    if (b == "gles-jfa" || b == "gles-bf-flags" || b == "gles-bf-xfb" || b == "gles-propagation") {
      ASSERT_TRUE(r["iterations"].is_number()) << b;
      EXPECT_GT(r["iterations"].get<int>(), 1) << b;
    }
    if ((b == "gles-bf-flags" || b == "gles-bf-xfb" || b == "gles-bf-tiles") &&
        r["status"] == "ok") {
      // Judged against the Bellman-Ford floor: hop depth x (9-tap pass + sync).
      ASSERT_TRUE(r["hop_depth"].is_number()) << b;
      EXPECT_GE(r["hop_depth"].get<int>(), 1) << b;
      EXPECT_NE(r["floor"]["formula"].get<std::string>().find(
                    "hop depth " + std::to_string(r["hop_depth"].get<int>())),
                std::string::npos)
          << b;
      // The frontier / tile variants also carry their tighter work floor.
      if (b != "gles-bf-flags") {
        ASSERT_TRUE(r["work_floor"].is_object()) << b;
        const double w = r["work_floor"]["ms"].get<double>();
        EXPECT_GT(w, 0.0) << b;
        EXPECT_NEAR(r["work_floor"]["ratio"].get<double>(),
                    r["timing"]["wall"]["mean_ms"].get<double>() / w, 1e-9)
            << b;
      }
    }
    if (b == "gles-propagation") {
      // The paper's propagation needs W - 1 passes over the 64-wide tiny panorama.
      EXPECT_EQ(r["iterations"].get<int>(), 63);
      // Beside the algorithm's floor, its own: init + W - 1 passes + lookup, 1 tap per pixel.
      ASSERT_TRUE(r["work_floor"].is_object());
      EXPECT_NE(r["work_floor"]["formula"].get<std::string>().find("65 x 64x32"),
                std::string::npos);
      EXPECT_NEAR(
          r["work_floor"]["ratio"].get<double>(),
          r["timing"]["wall"]["mean_ms"].get<double>() / r["work_floor"]["ms"].get<double>(), 1e-9);
    }
    if ((r["alg"] == 4 || r["alg"] == 5) && r["kind"] == "gles" && r["status"] == "ok") {
      // Beside the floor, the rasterisation bound: the view's front-facing triangles alone, in
      // one depth-only draw per view, measured right after the case.
      ASSERT_TRUE(r["raster_bound"].is_object()) << b;
      const json& bound = r["raster_bound"];
      EXPECT_GT(bound["ms"].get<double>(), 0.0);
      EXPECT_GE(bound["runs"].get<int>(), 5);
      EXPECT_NEAR(bound["over_floor"].get<double>(),
                  bound["ms"].get<double>() / r["floor"]["ms"].get<double>(), 1e-9);
      EXPECT_NEAR(bound["mean_over_bound"].get<double>(),
                  r["timing"]["wall"]["mean_ms"].get<double>() / bound["ms"].get<double>(), 1e-9);
      // "the N front-facing triangles in the view(s)": some, and no more than reach the view.
      const std::string f = bound["formula"].get<std::string>();
      ASSERT_EQ(f.rfind("the ", 0), 0u) << f;
      const double front = std::stod(f.substr(4));
      EXPECT_GT(front, 0.0) << f;
      EXPECT_LE(front, r["triangles_in_view"].get<double>() + 0.5) << f;
      bool noted = false;
      for (const auto& n : r["notes"])
        noted = noted || n.get<std::string>().rfind("rasterisation bound (" + f + ")", 0) == 0;
      EXPECT_TRUE(noted);
    }
    if (b == "embree-raycast") {
#if defined(ARTICOVER_HAVE_EMBREE)
      // Measured whenever the build found Embree, and checked against the GLES backend on the
      // same poses (both sample the pixel centres).
      ASSERT_EQ(r["status"], "ok");
      EXPECT_EQ(r["kind"], "external");
      EXPECT_FALSE(r["auto"].get<bool>());
      ASSERT_TRUE(r["relative_difference_to_gles"].is_number());
      EXPECT_LE(std::abs(r["relative_difference_to_gles"].get<double>()), 0.05);
#else
      EXPECT_EQ(r["status"], "not installed");
#endif
    }
    if (b == "opencv-distanceTransform") {
#if defined(ARTICOVER_HAVE_OPENCV)
      // Measured whenever the build found OpenCV (scripts/setup.sh installs it), and exact:
      // both it and cpu-edt are exact Euclidean transforms (float rounding apart).
      ASSERT_EQ(r["status"], "ok");
      EXPECT_TRUE(r["timing"]["wall"].is_object());
      EXPECT_LE(r["max_abs_diff_to_cpu_edt_m"].get<double>(), 1e-5);
      EXPECT_FALSE(r["auto"].get<bool>());
#else
      EXPECT_EQ(r["status"], "not installed");
#endif
    }
  }
}

TEST(BenchTest, AutoChoicesAreNamedAndMarked) {
  const json& a = Report()["auto"];
  for (const char* k : {"distance", "path", "info_gain", "integrator"}) {
    EXPECT_FALSE(a[k].get<std::string>().empty()) << k;
  }
  int marked_alg1 = 0;
  for (const auto& r : Report()["algorithms"]) {
    if (r["alg"] == 1 && r["auto"].get<bool>()) {
      ++marked_alg1;
      EXPECT_EQ(a["distance"].get<std::string>().rfind(r["backend"].get<std::string>() + ":", 0),
                0u);
    }
  }
  EXPECT_EQ(marked_alg1, 1);
}

TEST(BenchTest, NbvStepHasStageBreakdownAndRunIsSkipped) {
  const json& nbv = Report()["nbv"];
  ASSERT_EQ(nbv.size(), 1u);
  EXPECT_EQ(nbv[0]["world"], "cupboard");
  EXPECT_EQ(nbv[0]["steps_timed"].get<int>(), 2);
  EXPECT_GT(nbv[0]["plan_wall"]["mean_ms"].get<double>(), 0.0);
  bool total = false;
  for (const auto& s : nbv[0]["stages"]) total |= s["stage"] == "plan/total";
  EXPECT_TRUE(total) << nbv[0]["stages"].dump();
  EXPECT_TRUE(Report()["closed_loop"].contains("skipped"));
  EXPECT_GT(Report()["memory"]["peak_rss_mib_end"].get<double>(), 0.0);
  EXPECT_GE(Report()["memory"]["peak_rss_mib_end"].get<double>(),
            Report()["memory"]["peak_rss_mib_after_nbv_and_run"].get<double>());
}

TEST(BenchTest, MarkdownHasTableTwoLayoutAndSections) {
  const std::string md = BenchMarkdown(Report());
  for (const char* s :
       {"| Algorithm | backend | Smartphone (Adreno 530) | Notebook (HD 4600) | "
        "Desktop (GTX 660 Ti) | Server (GTX 1080) | this machine, tiny sizes |",
        "| Alg. 1: costmap | cpu-edt", "| Alg. 2: Bellman-Ford XFB |", "| Alg. 3: Bellman-Ford |",
        "| Alg. 4: information gain |", "| Alg. 5: panorama rendering |", "| Alg. 6: utility map |",
        "575.2 ± 32.17", "opencv-distanceTransform (external)", "#### What `auto` picks here",
        "#### NBV step", "| plan/total |", "#### Closed-loop run", "#### Targets in this run",
        "within 3x of its floor", "Peak resident memory", "| best frame × floor |", "(best frame ",
        "priced by the same passes run right before and right after"}) {
    EXPECT_NE(md.find(s), std::string::npos) << s << "\n" << md;
  }
  // The markdown of the JSON round trip is identical: a stored report regenerates the doc.
  EXPECT_EQ(BenchMarkdown(json::parse(Report().dump())), md);
}

TEST(BenchTest, MarkdownSectionReplacesOnlyBetweenMarkers) {
  const fs::path dir = fs::temp_directory_path() / "articover_bench_test";
  fs::create_directories(dir);
  const fs::path doc = dir / "doc.md";
  {
    std::ofstream f(doc);
    // Prose may quote the markers inline; only markers on lines of their own count.
    f << "# Prose with `<!-- articover-bench:begin -->` quoted\n\n<!-- articover-bench:begin "
         "-->\nold table\n<!-- articover-bench:end -->\n\nMore prose.\n";
  }
  WriteMarkdownSection(doc.string(), "new table\n");
  WriteMarkdownSection(doc.string(), "newer table\n");
  const std::string text = ReadFile(doc);
  EXPECT_EQ(text,
            "# Prose with `<!-- articover-bench:begin -->` quoted\n\n<!-- articover-bench:begin "
            "-->\nnewer table\n<!-- articover-bench:end -->\n\nMore prose.\n");
  // Without markers the whole file is the generated section.
  const fs::path fresh = dir / "fresh.md";
  fs::remove(fresh);
  WriteMarkdownSection(fresh.string(), "t\n");
  EXPECT_EQ(ReadFile(fresh), "<!-- articover-bench:begin -->\nt\n<!-- articover-bench:end -->\n");
  fs::remove_all(dir);
}

// The targets judge the mean over ALL plan calls of the closed-loop run in every round (with
// the max shown) and every run of the whole `plan` process; the time to the first step is
// reported without a limit. A synthetic report: no timing is measured here.
TEST(BenchTest, TargetsJudgeAllStepsEveryRoundAndThePlanProcess) {
  const auto stats = [](double mean, double max, int n) {
    return json{{"n", n}, {"mean_ms", mean}, {"sd_ms", 1.0}, {"min_ms", 1.0}, {"max_ms", max}};
  };
  json r;
  r["algorithms"] = json::array();
  r["closed_loop"] = {
      {"world", "kitchen"},
      {"wall_s", 9.0},
      {"planned_steps", 7},
      {"status", "finished"},
      {"stop_reason", "utility below zero"},
      {"coverage", 0.5},
      {"sim_time_s", 90.0},
      {"plan_wall_all_steps", stats(450.0, 900.0, 24)},
      {"rounds", {stats(420.0, 800.0, 8), stats(480.0, 900.0, 8), stats(450.0, 850.0, 8)}}};
  r["processes"] = {{"plan", stats(800.0, 950.0, 3)},
                    {"plan_command", "articover plan K"},
                    {"run_first_step", stats(1200.0, 1300.0, 3)},
                    {"run_command", "articover run K --max-steps 1"}};
  std::string md = BenchMarkdown(r);
  for (const char* s :
       {"| NBV step on the kitchen, mean over all plan calls of the closed-loop run, < 0.5 s in "
        "every round | 450.0 ± 1.00 ms (n 24, max 900.0 ms); 3 of 3 rounds within (420.0-480.0 "
        "ms) | yes |",
        "| a whole `articover plan` process on the kitchen < 1 s, every run | 800.0 ± 1.00 ms (n "
        "3, max 950.0 ms) | yes |",
        "| time to the first step of `articover run` on the kitchen (reported) | 1200 ± 1.00 ms (n "
        "3, max 1300 ms) | – |",
        "#### Whole processes", "(time to the first step)"}) {
    EXPECT_NE(md.find(s), std::string::npos) << s << "\n" << md;
  }
  // One round over the limit, one run of the process over 1 s: both not met.
  r["closed_loop"]["rounds"][1] = stats(510.0, 900.0, 8);
  r["processes"]["plan"] = stats(800.0, 1010.0, 3);
  md = BenchMarkdown(r);
  EXPECT_NE(md.find("2 of 3 rounds within (420.0-510.0 ms) | **no** |"), std::string::npos) << md;
  EXPECT_NE(md.find("(n 3, max 1010 ms) | **no** |"), std::string::npos) << md;
}

// `articover bench` runs the harness beside it, and the harness times the `articover` beside
// itself (it has no `plan` or `run` of its own): section "process" through the command line.
TEST(BenchTest, ProcessSectionTimesTheCommandLineBesideTheHarness) {
  const fs::path dir = articover::testing::FreshDir("bench_process");
  const fs::path out = dir / "bench.json";
  ASSERT_EQ(articover::testing::Cli({"bench", "--only", "process", "--rounds", "1", "--json",
                                     out.string(), "--source-dir", ARTICOVER_SOURCE_DIR},
                                    dir, "bench"),
            0)
      << articover::testing::Slurp(dir / "bench.err");
  std::ifstream f(out);
  const json r = json::parse(f);
  ASSERT_TRUE(r["processes"].contains("plan")) << r["processes"].dump();
  EXPECT_EQ(r["processes"]["plan"]["n"].get<int>(), 1);
  EXPECT_GT(r["processes"]["plan"]["mean_ms"].get<double>(), 0.0);
  EXPECT_EQ(r["processes"]["run_first_step"]["n"].get<int>(), 1);
}

TEST(BenchTest, BadOptionsAreInputErrors) {
  BenchOptions o = Tiny();
  o.sizes = {"huge"};
  EXPECT_THROW(o.Validate(), InputError);
  o = Tiny();
  o.only = "alg7";
  EXPECT_THROW(o.Validate(), InputError);
  o.only = "nbv,process";
  EXPECT_NO_THROW(o.Validate());
  o = Tiny();
  o.frames = 0;
  EXPECT_THROW(o.Validate(), InputError);
  o = Tiny();
  o.rounds = 0;
  EXPECT_THROW(o.Validate(), InputError);
  o = Tiny();
  o.only = "alg1,nbv";
  EXPECT_NO_THROW(o.Validate());
  EXPECT_TRUE(o.Selected("alg1"));
  EXPECT_FALSE(o.Selected("alg2"));
  EXPECT_TRUE(o.Selected("nbv"));
}

// --rounds: every case measured in each round, the frames pooled, each round's numbers kept,
// the row's floor and ratios the medians of the rounds'; the NBV steps likewise.
TEST(BenchTest, RoundsPoolFramesAndKeepEachRound) {
  BenchOptions o = Tiny();
  o.only = "alg1,alg2,alg4,nbv";
  o.rounds = 2;
  o.nbv_steps = 1;
  const json r = RunBench(o).json;
  EXPECT_EQ(r["options"]["rounds"].get<int>(), 2);
  int gles_rows = 0;
  for (const auto& row : r["algorithms"]) {
    SCOPED_TRACE(row.dump());
    if (row["status"] != "ok") continue;
    const json& t = row["timing"];
    ASSERT_TRUE(row["rounds"].is_array());
    ASSERT_EQ(row["rounds"].size(), 2u);
    EXPECT_EQ(t["frames"].get<int>(), 4);  // 2 frames in each round
    ASSERT_EQ(t["wall_frames_ms"].size(), 4u);
    double sum = 0.0, lo = 1e300;
    for (double v : t["wall_frames_ms"]) {
      sum += v;
      lo = std::min(lo, v);
    }
    EXPECT_NEAR(t["wall"]["mean_ms"].get<double>(), sum / 4.0, 1e-9);
    EXPECT_NEAR(t["wall"]["min_ms"].get<double>(), lo, 1e-12);
    if (row["kind"] != "gles") continue;
    ++gles_rows;
    // The row's floor and ratios: the medians of the rounds' (2 rounds: their means).
    const json& a = row["rounds"][0];
    const json& b = row["rounds"][1];
    for (const json* one : {&a, &b}) {
      EXPECT_NEAR((*one)["ratio_to_floor"].get<double>(),
                  (*one)["mean_ms"].get<double>() / (*one)["floor_ms"].get<double>(), 1e-9);
    }
    EXPECT_NEAR(row["floor"]["ms"].get<double>(),
                0.5 * (a["floor_ms"].get<double>() + b["floor_ms"].get<double>()), 1e-12);
    EXPECT_NEAR(row["ratio_to_floor"].get<double>(),
                0.5 * (a["ratio_to_floor"].get<double>() + b["ratio_to_floor"].get<double>()),
                1e-9);
    if (row.contains("work_floor")) {
      EXPECT_NEAR(row["work_floor"]["ratio"].get<double>(),
                  0.5 * (a["work_floor_ratio"].get<double>() + b["work_floor_ratio"].get<double>()),
                  1e-9);
    }
    if (row["alg"] == 4) {
      ASSERT_TRUE(row["raster_bound"].is_object());
      EXPECT_NEAR(row["raster_bound"]["ms"].get<double>(),
                  0.5 * (a["raster_bound_ms"].get<double>() + b["raster_bound_ms"].get<double>()),
                  1e-12);
      EXPECT_NEAR(row["raster_bound"]["over_floor"].get<double>(),
                  0.5 * (a["raster_bound_over_floor"].get<double>() +
                         b["raster_bound_over_floor"].get<double>()),
                  1e-9);
    }
  }
  EXPECT_GE(gles_rows, 4);  // gles-jfa, gles-jfa-bounded, gles-bf-xfb, gles (Alg. 4)
  ASSERT_EQ(r["nbv"].size(), 1u);
  const json& w = r["nbv"][0];
  EXPECT_EQ(w["steps_timed"].get<int>(), 2);  // one per round
  ASSERT_EQ(w["rounds"].size(), 2u);
  const std::string md = BenchMarkdown(r);
  for (const char* s : {"- Rounds: 2, one after the other", " of 2 rounds within (", "; rounds ",
                        "priced by the same passes run right before and right after"}) {
    EXPECT_NE(md.find(s), std::string::npos) << s << "\n" << md;
  }
  // The auto target of Alg. 2-3 counts the rounds in which auto (cpu-dial) was at most every
  // other CPU baseline (cpu-dijkstra) of the same round.
  const json* dial = nullptr;
  const json* dijkstra = nullptr;
  for (const auto& row : r["algorithms"]) {
    if (row["backend"] == "cpu-dial") dial = &row;
    if (row["backend"] == "cpu-dijkstra") dijkstra = &row;
  }
  ASSERT_TRUE(dial && dijkstra);
  ASSERT_TRUE((*dial)["auto"].get<bool>());
  int faster = 0;
  for (size_t k = 0; k < 2; ++k) {
    faster += (*dial)["rounds"][k]["mean_ms"].get<double>() <=
              (*dijkstra)["rounds"][k]["mean_ms"].get<double>();
  }
  const size_t line = md.find("| Alg. 3: Bellman-Ford, ");
  ASSERT_NE(line, std::string::npos) << md;
  const std::string target = md.substr(line, md.find('\n', line) - line);
  EXPECT_NE(target.find("at most every CPU baseline's mean in " + std::to_string(faster) +
                        " of 2 rounds"),
            std::string::npos)
      << target;
}

}  // namespace
}  // namespace articover::experiments
