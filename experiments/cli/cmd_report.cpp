// articover report DIR... [--out OUT] [--placements N] [--search-seed S] [--no-plots]
// Aggregates any set of run folders and sweep folders (merged; a run found twice counts once):
// summary.csv, summary.md, report_runs.csv, plots (PNG + SVG) and a self-contained report.html
// (docs/experiments.md). The plots come from scripts/report.py with Debian's matplotlib.
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "articover/core/error.h"
#include "articover/experiments/report.h"
#include "command.h"

namespace articover::cli {
namespace cmd_report {

struct ReportArgs {
  std::vector<std::string> dirs;
  std::string out;
  int placements = 200;
  uint64_t search_seed = 1;
  bool no_plots = false;
};

void Run(const ReportArgs& a) {
  if (a.placements < 1) throw InputError("", "--placements", "must be >= 1");
  experiments::ReportOptions o;
  for (const auto& d : a.dirs) o.inputs.push_back(d);
  // Default: the report of one sweep goes into it; of several folders, into ./report.
  o.out_dir = !a.out.empty()       ? std::filesystem::path(a.out)
              : a.dirs.size() == 1 ? std::filesystem::path(a.dirs[0]) / "report"
                                   : std::filesystem::path("report");
  o.placements = a.placements;
  o.search_seed = a.search_seed;
  o.plots = !a.no_plots;
  const experiments::ReportResult r = experiments::MakeReport(o);
  std::printf("report: %d runs in %d groups, %d heuristic-quality jobs", r.runs, r.groups,
              r.utility_jobs);
  if (!r.excluded.empty()) std::printf(", %zu unfinished not counted", r.excluded.size());
  if (!r.duplicates.empty()) std::printf(", %zu duplicates ignored", r.duplicates.size());
  std::printf(" -> %s (", o.out_dir.c_str());
  for (size_t i = 0; i < r.files.size(); ++i) {
    std::printf("%s%s", i ? ", " : "", r.files[i].c_str());
  }
  std::printf(")\n");
}

const Registrar kReg{
    "report", "aggregate run/sweep folders: summary.csv/.md, plots, self-contained report.html",
    [](CLI::App& sub) {
      auto a = std::make_shared<ReportArgs>();
      sub.add_option("dirs", a->dirs, "run folders and/or sweep folders (merged)")->required();
      sub.add_option("--out", a->out, "output folder (default: DIR/report for one DIR)");
      sub.add_option("--placements", a->placements,
                     "object search: target placements per world on random ROI texels")
          ->capture_default_str();
      sub.add_option("--search-seed", a->search_seed, "seed of the target placements")
          ->capture_default_str();
      sub.add_flag("--no-plots", a->no_plots, "tables only (no python3/matplotlib needed)");
      sub.callback([a] { Run(*a); });
    }};

}  // namespace cmd_report
}  // namespace articover::cli
