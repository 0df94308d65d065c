#pragma once
// `articover report DIR...` (docs/experiments.md): merges any set of run folders and sweep
// folders, aggregates per (world, planner, parameters) mean and sd across seeds, computes the
// object-search metric from first_seen_<i>.npy, writes summary.csv, summary.md, runs.csv-like
// per-run metrics (report_runs.csv), report_data.json, and (through scripts/report.py with
// Debian's matplotlib) the plots as PNG + SVG and one self-contained report.html.
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace articover::experiments {

struct ReportOptions {
  std::vector<std::filesystem::path> inputs;  // run folders or folders holding them
  std::filesystem::path out_dir;
  int placements = 200;      // object-search target placements per world
  uint64_t search_seed = 1;  // seeds the placements (the same for every run of a world)
  bool plots = true;         // run scripts/report.py (plots + report.html)
  std::filesystem::path python = "/usr/bin/python3";
  std::filesystem::path script;  // empty: the installed/source scripts/report.py
};

/// Per-run metrics (report_runs.csv; the summary aggregates them).
struct RunMetrics {
  std::string folder;  // path of the run folder
  std::string kind;    // "run" or "utility"
  std::string world, world_file, planner, object;
  uint64_t seed = 0;
  std::map<std::string, std::string> params;  // overrides (--set) of the run
  std::map<std::string, double> values;       // metric name -> value (NaN: not available)
};

struct ReportResult {
  int runs = 0;          // finished closed-loop runs aggregated
  int utility_jobs = 0;  // finished heuristic-quality jobs
  int groups = 0;
  std::vector<std::string> excluded;    // unfinished folders (not counted), with their status
  std::vector<std::string> duplicates;  // folders of a run already counted
  std::vector<std::string> files;       // written, relative to out_dir
  std::vector<RunMetrics> metrics;
};

/// The metric columns of summary.csv in order (each has _mean and _sd columns there).
const std::vector<std::string>& ReportMetricNames();

ReportResult MakeReport(const ReportOptions& options);

/// A CSV file as rows of fields (RFC 4180 quoting, as run_log.h writes it); row 0 = header.
std::vector<std::vector<std::string>> ReadCsvFile(const std::filesystem::path& path);

}  // namespace articover::experiments
