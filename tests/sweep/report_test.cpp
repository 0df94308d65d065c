// `articover report` on hand-made run folders (CPU only, no plots):
//  - runs of a group whose logs are byte-identical are reported as identical across the seeds
//    (no "± 0"); runs that differ get their mean ± sd;
//  - coverage of the coverable texels is shown beside coverage when the logs have it, and logs
//    without the column (older ones) are still read;
//  - the run options of a bare run's command line (--stop) name its group;
//  - cost and simulated time to 50 / 80 / 90 % of the coverable texels count only the runs that
//    reached each level;
//  - the spent cost (cum_spent_cost) to those levels and at the end is reported beside the
//    planned one, and logs without it are read;
//  - heuristic-quality jobs are summarised per object kind.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <tuple>
#include <vector>

#include "../common/cli_util.h"
#include "articover/experiments/report.h"

namespace articover::experiments {
namespace {

namespace fs = std::filesystem;
using articover::testing::FreshDir;
using articover::testing::Slurp;
using articover::testing::WriteText;
using nlohmann::json;

const std::string kCupboard = std::string(ARTICOVER_SOURCE_DIR) + "/worlds/cupboard/cupboard.yaml";

// A finished bare run folder: manifest, FINISHED, timings.csv and a steps.csv of (step,
// coverage[, coverage of coverable]) rows with the cost columns the report needs: planned cost
// = step, and with spent_column a spent cost (cum_spent_cost) of 1.5 x step.
void WriteRun(const fs::path& dir, const std::string& planner, int seed,
              const std::vector<std::vector<double>>& rows, bool coverable_columns,
              const std::vector<std::string>& extra_args = {}, bool spent_column = false) {
  fs::create_directories(dir);
  json cmd = {"articover", "run", kCupboard, "--planner", planner, "--seed", std::to_string(seed)};
  for (const auto& a : extra_args) cmd.push_back(a);
  const json m = {{"format", "articover-run/1"},
                  {"status", "finished"},
                  {"world", {{"name", "cupboard"}, {"path_absolute", kCupboard}}},
                  {"planner", {{"name", planner}}},
                  {"seed", seed},
                  {"command_line", cmd}};
  WriteText(dir / "manifest.json", m.dump(2));
  WriteText(dir / "FINISHED", "finished\n");
  std::string csv = "step,sim_time_s,coverage,";
  if (coverable_columns) csv += "coverable_texels,coverage_of_coverable,";
  csv += "cum_travel_cost,cum_articulation_cost,cum_inflation_cost,cum_driven_m";
  csv += spent_column ? ",cost_spent,cum_spent_cost\n" : "\n";
  for (const auto& r : rows) {
    csv += std::to_string(int(r[0])) + "," + std::to_string(r[0] * 10.0) + "," +
           std::to_string(r[1]) + ",";
    if (coverable_columns) {
      csv += r.size() > 2 ? "4000," + std::to_string(r[2]) + "," : ",,";
    }
    csv += std::to_string(r[0]) + ",0,0," + std::to_string(r[0]);
    csv += spent_column ? ",1.5," + std::to_string(1.5 * r[0]) + "\n" : "\n";
  }
  WriteText(dir / "steps.csv", csv);
  // Wall-clock times differ between runs and are not part of steps.csv.
  WriteText(dir / "timings.csv", "step,plan_wall_ms\n0,0\n1," + std::to_string(seed * 7) + "\n");
}

ReportResult Report(const fs::path& in, const fs::path& out) {
  ReportOptions o;
  o.inputs = {in};
  o.out_dir = out;
  o.plots = false;
  o.placements = 10;
  return MakeReport(o);
}

// The summary.csv row of a planner (and group parameters), by column name.
std::map<std::string, std::string> SummaryRow(const fs::path& csv, const std::string& planner,
                                              const std::string& params = "") {
  const auto rows = ReadCsvFile(csv);
  for (size_t i = 1; i < rows.size(); ++i) {
    std::map<std::string, std::string> r;
    for (size_t k = 0; k < rows[0].size() && k < rows[i].size(); ++k) r[rows[0][k]] = rows[i][k];
    if (r["planner"] == planner && (params.empty() || r["params"] == params)) return r;
  }
  ADD_FAILURE() << "no summary row for " << planner << " " << params;
  return {};
}

TEST(Report, IdenticalRunsAreSaidToBeIdenticalAndDifferentOnesGetTheirSpread) {
  const fs::path dir = FreshDir("report_identical");
  const std::vector<std::vector<double>> same = {{0, 0.1}, {1, 0.4}, {2, 0.5}};
  for (int seed : {1, 2, 3})
    WriteRun(dir / (std::string("g") += std::to_string(seed)), "static", seed, same, true);
  WriteRun(dir / "r1", "random", 1, {{0, 0.1}, {1, 0.3}}, true);
  WriteRun(dir / "r2", "random", 2, {{0, 0.1}, {1, 0.5}}, true);
  const ReportResult r = Report(dir, dir / "report");
  EXPECT_EQ(r.runs, 5);
  EXPECT_EQ(SummaryRow(dir / "report" / "summary.csv", "static")["identical"], "1");
  EXPECT_EQ(SummaryRow(dir / "report" / "summary.csv", "random")["identical"], "0");
  const std::string md = Slurp(dir / "report" / "summary.md");
  EXPECT_NE(md.find("cupboard / static: identical across 3 seeds"), std::string::npos) << md;
  EXPECT_NE(md.find("| 3 (identical) | 0.500 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 2 | 0.400 ± 0.141 |"), std::string::npos) << md;
  EXPECT_EQ(md.find("random: identical"), std::string::npos) << md;
  const json data = json::parse(Slurp(dir / "report" / "report_data.json"));
  for (const auto& g : data.at("groups")) {
    EXPECT_EQ(g.at("identical").get<bool>(), g.at("planner") == "static") << g.dump();
  }
}

TEST(Report, CoverageOfCoverableBesideCoverageAndOlderLogsRead) {
  const fs::path dir = FreshDir("report_coverable");
  // Known coverable count in every row, in two runs of one planner.
  WriteRun(dir / "a1", "static", 1, {{0, 0.1, 0.2}, {1, 0.3, 0.6}}, true);
  WriteRun(dir / "a2", "static", 2, {{0, 0.1, 0.2}, {1, 0.35, 0.7}}, true);
  // Unknown (empty cells) and a log from before the columns existed.
  WriteRun(dir / "b1", "random", 1, {{0, 0.1}, {1, 0.2}}, true);
  WriteRun(dir / "c1", "open-all-first", 1, {{0, 0.1}, {1, 0.25}}, false);
  const ReportResult r = Report(dir, dir / "report");
  EXPECT_EQ(r.runs, 4);
  EXPECT_TRUE(r.excluded.empty());
  const fs::path csv = dir / "report" / "summary.csv";
  EXPECT_NEAR(std::stod(SummaryRow(csv, "static")["final_coverage_of_coverable_mean"]), 0.65, 1e-9);
  EXPECT_EQ(SummaryRow(csv, "random")["final_coverage_of_coverable_mean"], "");
  EXPECT_EQ(SummaryRow(csv, "open-all-first")["final_coverage_of_coverable_mean"], "");
  EXPECT_NEAR(std::stod(SummaryRow(csv, "open-all-first")["final_coverage_mean"]), 0.25, 1e-9);
  const std::string md = Slurp(dir / "report" / "summary.md");
  EXPECT_NE(md.find("| final coverage | coverage of coverable |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 0.325 ± 0.035 | 0.650 ± 0.071 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 0.250 | n/a |"), std::string::npos) << md;
  // Without any coverable count the column is left out.
  const fs::path old = FreshDir("report_old");
  WriteRun(old / "c1", "open-all-first", 1, {{0, 0.1}, {1, 0.25}}, false);
  Report(old, old / "report");
  EXPECT_EQ(Slurp(old / "report" / "summary.md").find("coverage of coverable |"),
            std::string::npos);
}

TEST(Report, RunOptionsOfABareRunNameItsGroup) {
  const fs::path dir = FreshDir("report_options");
  WriteRun(dir / "u", "static", 1, {{0, 0.1}, {1, 0.4}}, true, {"--stop", "utility"});
  WriteRun(dir / "c", "static", 1, {{0, 0.1}, {1, 0.6}}, true, {"--stop", "coverage:0.6"});
  const ReportResult r = Report(dir, dir / "report");
  EXPECT_EQ(r.groups, 2);
  EXPECT_TRUE(r.duplicates.empty()) << "two rules, two runs";
  const fs::path csv = dir / "report" / "summary.csv";
  EXPECT_NEAR(std::stod(SummaryRow(csv, "static", "stop=coverage:0.6")["final_coverage_mean"]), 0.6,
              1e-9);
  EXPECT_NEAR(std::stod(SummaryRow(csv, "static", "stop=utility")["final_coverage_mean"]), 0.4,
              1e-9);
}

// Cost and simulated time to 50 / 80 / 90 % of the coverable texels: at the first row that
// reaches the level, means over the runs that reached it, (k/n) in the markdown.
TEST(Report, CostAndTimeToTheCoverableLevelsCountTheRunsThatReachThem) {
  const fs::path dir = FreshDir("report_reach");
  // Row cost = step, simulated time = 10 x step (WriteRun).
  WriteRun(dir / "s1", "static", 1, {{0, 0.1, 0.2}, {1, 0.3, 0.55}, {2, 0.4, 0.85}, {3, 0.5, 0.92}},
           true);
  WriteRun(dir / "s2", "static", 2, {{0, 0.1, 0.2}, {1, 0.3, 0.5}, {2, 0.4, 0.7}}, true);
  Report(dir, dir / "report");
  auto row = SummaryRow(dir / "report" / "summary.csv", "static");
  EXPECT_NEAR(std::stod(row["cost_to_50_mean"]), 1.0, 1e-9);  // 0.5 itself reaches 50 %
  EXPECT_NEAR(std::stod(row["reached_50_mean"]), 1.0, 1e-9);
  EXPECT_NEAR(std::stod(row["cost_to_80_mean"]), 2.0, 1e-9);  // s1 only
  EXPECT_NEAR(std::stod(row["reached_80_mean"]), 0.5, 1e-9);
  EXPECT_NEAR(std::stod(row["time_to_90_mean"]), 30.0, 1e-9);
  const std::string md = Slurp(dir / "report" / "summary.md");
  EXPECT_NE(md.find("| cupboard | static | default | 1.00 ± 0.00 (2/2) | 2.00 (1/2) | 3.00 (1/2) "
                    "| 10 ± 0 (2/2) | 20 (1/2) | 30 (1/2) |"),
            std::string::npos)
      << md;
  // A run whose coverable count is unknown reaches no level: its group has no row there.
  const fs::path unknown = FreshDir("report_reach_unknown");
  WriteRun(unknown / "u", "random", 1, {{0, 0.1}, {1, 0.9}}, true);
  Report(unknown, unknown / "report");
  EXPECT_EQ(SummaryRow(unknown / "report" / "summary.csv", "random")["reached_50_mean"], "");
  EXPECT_EQ(Slurp(unknown / "report" / "summary.md").find("Cost and simulated time"),
            std::string::npos);
  // Logs without the spent cost: no spent columns, no spent values.
  EXPECT_EQ(md.find("spent to"), std::string::npos) << md;
  EXPECT_EQ(md.find("spent cost |"), std::string::npos) << md;
  EXPECT_EQ(row["spent_to_50_mean"], "");
  EXPECT_EQ(row["final_spent_cost_mean"], "");
}

// The spent cost (cum_spent_cost) to 50 / 80 / 90 % of the coverable texels is its value at the
// first row that reaches the level, beside the planned cost of the same row; a log written
// before the column has none (n/a), and the planned metrics stay as they were.
TEST(Report, SpentCostToTheCoverableLevelsBesideThePlannedCost) {
  const fs::path dir = FreshDir("report_spent");
  // Row cost = step, spent = 1.5 x step, simulated time = 10 x step (WriteRun).
  WriteRun(dir / "s1", "static", 1, {{0, 0.1, 0.2}, {1, 0.3, 0.55}, {2, 0.4, 0.85}, {3, 0.5, 0.92}},
           true, {}, true);
  WriteRun(dir / "s2", "static", 2, {{0, 0.1, 0.2}, {1, 0.3, 0.5}, {2, 0.4, 0.7}}, true, {}, true);
  WriteRun(dir / "old", "random", 1, {{0, 0.1, 0.2}, {1, 0.3, 0.6}}, true);
  const ReportResult r = Report(dir, dir / "report");
  EXPECT_EQ(r.runs, 3);
  EXPECT_TRUE(r.excluded.empty());
  auto row = SummaryRow(dir / "report" / "summary.csv", "static");
  EXPECT_NEAR(std::stod(row["spent_to_50_mean"]), 1.5, 1e-9);  // both runs at step 1
  EXPECT_NEAR(std::stod(row["spent_to_80_mean"]), 3.0, 1e-9);  // s1 at step 2
  EXPECT_NEAR(std::stod(row["spent_to_90_mean"]), 4.5, 1e-9);  // s1 at step 3
  EXPECT_NEAR(std::stod(row["final_spent_cost_mean"]), 3.75, 1e-9);
  EXPECT_NEAR(std::stod(row["cost_to_80_mean"]), 2.0, 1e-9);  // the planned cost, unchanged
  EXPECT_NEAR(std::stod(row["total_cost_mean"]), 2.5, 1e-9);
  auto old = SummaryRow(dir / "report" / "summary.csv", "random");
  EXPECT_NEAR(std::stod(old["cost_to_50_mean"]), 1.0, 1e-9);
  EXPECT_EQ(old["spent_to_50_mean"], "");
  EXPECT_EQ(old["final_spent_cost_mean"], "");
  // Per run: each run's own first row at the level.
  for (const auto& rr : r.metrics) {
    SCOPED_TRACE(rr.folder);
    const double s80 = rr.values.at("spent_to_80");
    if (rr.folder.find("s1") != std::string::npos) {
      EXPECT_DOUBLE_EQ(s80, 3.0);
      EXPECT_DOUBLE_EQ(rr.values.at("spent_to_50"), 1.5);
    } else {
      EXPECT_TRUE(std::isnan(s80));
    }
  }
  const std::string md = Slurp(dir / "report" / "summary.md");
  EXPECT_NE(md.find("| world | planner | params | cost to 50 % | cost to 80 % | cost to 90 % | "
                    "spent to 50 % | spent to 80 % | spent to 90 % | time to 50 % |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| cupboard | static | default | 1.00 ± 0.00 (2/2) | 2.00 (1/2) | 3.00 (1/2) "
                    "| 1.50 ± 0.00 (2/2) | 3.00 (1/2) | 4.50 (1/2) | 10 ± 0 (2/2) |"),
            std::string::npos)
      << md;
  EXPECT_NE(
      md.find("| cupboard | random | default | 1.00 (1/1) | — (0/1) | — (0/1) | n/a | — (0/1) "
              "| — (0/1) | 10 (1/1) |"),
      std::string::npos)
      << md;
  const std::string legend =
      "cost: the Eq. 1 cost the planner priced for its steps; spent: Eq. 1's prices applied to "
      "what the simulation executed (travel_cost_per_m per metre driven, approaches included, "
      "plus each moved object's articulation cost to its achieved articulation)";
  EXPECT_NE(md.find(legend), std::string::npos) << md;
  EXPECT_NE(md.find("| articulation cost | spent cost |"), std::string::npos) << md;
  // The HTML's data: the same table and its legend.
  const json data = json::parse(Slurp(dir / "report" / "report_data.json"));
  const auto header = data.at("reach_table_header").get<std::vector<std::string>>();
  EXPECT_NE(std::find(header.begin(), header.end(), "spent to 80 %"), header.end());
  EXPECT_EQ(data.at("reach_table").size(), 2u);
  EXPECT_NE(data.at("reach_note").get<std::string>().find(legend), std::string::npos);
}

// Heuristic-quality jobs are summarised per object kind.
TEST(Report, UtilityQualityIsSummarisedPerObjectKind) {
  const fs::path dir = FreshDir("report_kinds");
  // door_c holds no ROI of its own (object_rois empty): left out of the per-kind means.
  const std::vector<std::tuple<std::string, std::string, double>> jobs = {
      {"door_a", "door", 0.8},
      {"door_b", "door", 0.6},
      {"door_c", "door", -0.9},
      {"drawer_a", "drawer", 0.3}};
  for (const auto& [object, kind, spearman] : jobs) {
    const fs::path d = dir / object;
    fs::create_directories(d);
    WriteText(d / "FINISHED", "finished\n");
    WriteText(d / "utility.json", json({{"world", "cupboard"}, {"object", object}}).dump());
    WriteText(d / "comparison.json", json({{"object_kind", kind},
                                           {"cells", 100},
                                           {"spearman", spearman},
                                           {"pearson", spearman},
                                           {"ig_spearman", spearman},
                                           {"top10_overlap", 0.5},
                                           {"regret_relative", 0.1}})
                                         .dump());
    if (object == "door_c") {
      json c = json::parse(Slurp(d / "comparison.json"));
      c["object_rois"] = json::array();
      WriteText(d / "comparison.json", c.dump());
    }
  }
  const ReportResult r = Report(dir, dir / "report");
  EXPECT_EQ(r.utility_jobs, 4);
  const std::string md = Slurp(dir / "report" / "summary.md");
  EXPECT_NE(md.find("1 job of objects with no ROI on their own links left out"), std::string::npos)
      << md;
  EXPECT_NE(md.find("| door | 2 | 0.700 ± 0.141 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| drawer | 1 | 0.300 ± 0.000 |"), std::string::npos) << md;
}

}  // namespace
}  // namespace articover::experiments
