// Markdown of an `articover bench` report (bench.h): Table II's layout with the paper's four
// devices beside this machine, the per-size details with floors, the auto choices, the NBV step,
// the closed-loop run and memory. Everything comes from the JSON, so a stored report renders the
// same tables again.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "articover/core/error.h"
#include "articover/experiments/bench.h"

namespace articover::experiments {
namespace {

using nlohmann::json;

constexpr const char* kBegin = "<!-- articover-bench:begin -->";
constexpr const char* kEnd = "<!-- articover-bench:end -->";

// The paper's Table II (mean +- sd, ms): smartphone (Adreno 530), notebook (HD 4600), desktop
// (GTX 660 Ti), server (GTX 1080). The original never synchronised before reading its clock, so
// the sub-0.1 ms figures are submission times (docs/performance.md).
struct PaperRow {
  int alg;
  const char* cells[4];
};
const PaperRow kPaper[] = {
    {1, {"2.572 ± 2.492", "0.142 ± 0.010", "0.097 ± 0.013", "0.071 ± 0.002"}},
    {2, {"251.4 ± 26.87", "N/A", "11.08 ± 0.274", "8.694 ± 0.040"}},
    {3, {"272.9 ± 21.05", "52.29 ± 0.987", "10.92 ± 0.103", "9.432 ± 2.191"}},
    {4, {"2.116 ± 7.228", "0.092 ± 0.006", "0.099 ± 0.016", "0.084 ± 0.002"}},
    {5, {"0.667 ± 0.541", "0.103 ± 0.069", "0.083 ± 0.009", "0.060 ± 0.024"}},
    {6, {"575.2 ± 32.17", "245.4 ± 2.284", "30.92 ± 0.745", "12.34 ± 0.723"}},
};

std::string Num(double x) {
  char buf[32];
  const double a = std::fabs(x);
  if (a < 1.0) {
    std::snprintf(buf, sizeof(buf), "%.3f", x);
  } else if (a < 10.0) {
    std::snprintf(buf, sizeof(buf), "%.2f", x);
  } else if (a < 1000.0) {
    std::snprintf(buf, sizeof(buf), "%.1f", x);
  } else {
    std::snprintf(buf, sizeof(buf), "%.0f", x);
  }
  return buf;
}

std::string MeanSd(const json& s) {
  if (!s.is_object()) return "–";
  std::string out = Num(s["mean_ms"].get<double>());
  if (s["n"].get<int>() > 1) out += " ± " + Num(s["sd_ms"].get<double>());
  return out;
}

std::string Str(const json& j, const char* key, const std::string& fallback = "") {
  if (!j.is_object() || !j.contains(key) || j[key].is_null()) return fallback;
  if (j[key].is_string()) return j[key].get<std::string>();
  return j[key].dump();
}

// j[key] when j is an object holding it, else an empty object: a const operator[] on a missing
// key is undefined behaviour in nlohmann::json, and a report may lack whole sections.
const json& Child(const json& j, const char* key) {
  static const json kEmpty = json::object();
  return j.is_object() && j.contains(key) ? j[key] : kEmpty;
}

std::string Notes(const json& r) {
  std::string s;
  if (r.contains("notes") && r["notes"].is_array()) {
    for (const auto& n : r["notes"]) s += (s.empty() ? "" : "; ") + n.get<std::string>();
  }
  if (r.contains("timing") && r["timing"].is_object() && r["kind"] == "gles" &&
      r["timing"].contains("gl_timer_note")) {
    s += (s.empty() ? "" : "; ") + ("GL timer: " + r["timing"]["gl_timer_note"].get<std::string>());
  }
  // Table cells: no pipes or newlines.
  for (char& c : s) {
    if (c == '|' || c == '\n') c = ' ';
  }
  return s;
}

std::string Cell(const json& r) {
  if (r["status"] != "ok") return r["status"].get<std::string>();
  std::string s = MeanSd(r["timing"]["wall"]);
  if (!r["iterations"].is_null()) s += " [" + std::to_string(r["iterations"].get<int>()) + "]";
  return s;
}

// "; k of N rounds within (a-b)": how many of rounds[i][key] are <= limit, and their range
// ("; rounds a-b" when limit is NaN); "" without rounds (one round, or a report from before
// --rounds).
std::string RoundsText(const json& row, const char* key, double limit, const std::string& unit) {
  if (!row.contains("rounds") || !row["rounds"].is_array() || row["rounds"].size() < 2) return "";
  int within = 0, n = 0;
  double lo = 0.0, hi = 0.0;
  for (const auto& r : row["rounds"]) {
    if (!r.contains(key) || !r[key].is_number()) continue;
    const double v = r[key].get<double>();
    lo = n == 0 ? v : std::min(lo, v);
    hi = n == 0 ? v : std::max(hi, v);
    within += v <= limit;
    ++n;
  }
  if (n == 0) return "";
  if (std::isnan(limit)) return "; rounds " + Num(lo) + "-" + Num(hi) + unit;
  return "; " + std::to_string(within) + " of " + std::to_string(n) + " rounds within (" + Num(lo) +
         "-" + Num(hi) + unit + ")";
}

// The rasterisation bound beside a floor target (Alg. 4, Alg. 5): how far even the case's bare
// depth rasterisation is above the floor, and how far the case is above that.
std::string RasterBoundText(const json& row) {
  if (!row.contains("raster_bound") || !row["raster_bound"].contains("over_floor")) return "";
  const json& b = row["raster_bound"];
  std::string s =
      "; its rasterisation bound (the view's front-facing triangles alone, depth "
      "only) is " +
      Num(b["over_floor"].get<double>()) + "x the floor";
  if (row.contains("rounds") && row["rounds"].is_array() && row["rounds"].size() >= 2) {
    s += RoundsText(row, "raster_bound_over_floor", std::nan(""), "x");
  }
  return s + ", the mean " + Num(b["mean_over_bound"].get<double>()) + "x the bound";
}

// With --rounds: in how many rounds the auto row's mean was at most every CPU baseline's mean
// of the same round (the rounds ran one after the other, so round k of every row saw the same
// minutes of the machine).
std::string AutoRoundsText(const json& auto_row, const std::vector<const json*>& baselines) {
  auto round_means = [](const json& r) {
    std::vector<double> v;
    if (!r.contains("rounds") || !r["rounds"].is_array()) return v;
    for (const auto& x : r["rounds"]) {
      if (!x.contains("mean_ms") || !x["mean_ms"].is_number()) return std::vector<double>{};
      v.push_back(x["mean_ms"].get<double>());
    }
    return v;
  };
  const std::vector<double> a = round_means(auto_row);
  if (a.size() < 2) return "";
  std::vector<double> best(a.size(), std::numeric_limits<double>::infinity());
  for (const json* b : baselines) {
    if (b == &auto_row) continue;
    const std::vector<double> v = round_means(*b);
    if (v.size() != a.size()) return "";
    for (size_t k = 0; k < v.size(); ++k) best[k] = std::min(best[k], v[k]);
  }
  int faster = 0;
  for (size_t k = 0; k < a.size(); ++k) faster += a[k] <= best[k];
  return "; at most every CPU baseline's mean in " + std::to_string(faster) + " of " +
         std::to_string(a.size()) + " rounds";
}

// The best frame over the floor (reports of bench versions that did not record it lack it: "–").
std::string BestFrameRatio(const json& r) {
  if (!r.contains("ratio_to_floor_best_frame") || !r["ratio_to_floor_best_frame"].is_number())
    return "–";
  return Num(r["ratio_to_floor_best_frame"].get<double>());
}

// Whether the report's floors were priced around each case rather than by the calibration at
// the start of the cases (reports of older bench versions used the start's prices only).
bool RowsPricedAroundTheCase(const json& report) {
  if (!report.contains("algorithms")) return false;
  for (const auto& r : Child(report, "algorithms")) {
    if (r.contains("floor") && r["floor"].is_object() && r["floor"].contains("priced") &&
        r["floor"]["priced"].get<std::string>().find("around") != std::string::npos)
      return true;
  }
  return false;
}

std::string BackendLabel(const json& r) {
  std::string b = r["backend"].get<std::string>();
  if (r["auto"].get<bool>()) b += " (auto)";
  if (r["kind"] == "external") b += " (external)";
  return b;
}

const char* Yes(bool b) { return b ? "yes" : "**no**"; }

// Where and how the report was measured: machine, renderer, frames, rounds.
void MachineLines(std::ostream& md, const json& report) {
  const json& m = Child(report, "machine");
  md << "_Generated by `articover bench` on " << Str(m, "date_utc") << " (git "
     << Str(Child(m, "build"), "git_revision") << ", " << Str(Child(m, "build"), "build_type")
     << "); rerun the command to regenerate this section._\n\n";
  md << "- CPU: " << Str(m, "cpu_model") << ", " << Str(m, "cpu_count")
     << " logical CPUs; load average at start: " << Str(m, "load_average_at_start") << "\n";
  md << "- Renderer: " << Str(Child(m, "gl"), "caps", Str(Child(m, "gl"), "error", "none")) << "\n";
  md << "- GL timer queries: " << Str(m, "timer_query_note") << "\n";
  const json& o = Child(report, "options");
  md << "- Frames: " << Str(o, "frames") << " timed after " << Str(o, "warmup")
     << " warm-up, at most " << Str(o, "budget_s")
     << " s per case (at least 2 frames); every GL frame between two glFinish calls\n";
  if (o.contains("rounds") && o["rounds"].is_number() && o["rounds"].get<int>() > 1) {
    // Reports of older binaries ran the closed loop in the first round only.
    const bool loop_rounds =
        report.contains("closed_loop") && Child(report, "closed_loop").contains("rounds");
    md << "- Rounds: " << Str(o, "rounds")
       << ", one after the other: every case and the NBV steps were measured in each (the "
       << (loop_rounds ? "closed loop too" : "closed loop once")
       << "); a row pools the frames of all rounds (mean ± sd), its floor and "
          "ratios are "
          "the medians of the rounds' (each round's mean over the floor priced around it), and "
          "the targets say in how many rounds a value was within its limit, with the range of "
          "the rounds' values\n";
  }
}

// The calibration that prices the floors, at the start and again after the cases.
void CalibrationLines(std::ostream& md, const json& report) {
  if (report.contains("calibration") && Child(Child(report, "calibration"), "ok") == true) {
    const json& c = Child(report, "calibration");
    md << "- Calibration (floors): a synchronised 1x1 pass " << Num(c["sync_ms"].get<double>())
       << " ms; full-screen R32I passes at " << Str(c, "size") << "^2: "
       << (c.contains("ns_per_fragment_0_taps") ? Num(c["ns_per_fragment_0_taps"].get<double>()) +
                                                      " ns/fragment writing a constant, "
                                                : std::string())
       << Num(c["ns_per_fragment_1_tap"].get<double>()) << " ns/fragment with 1 texelFetch, "
       << Num(c["ns_per_fragment_9_taps"].get<double>()) << " ns/fragment with 9"
       << (c.contains("ns_per_triangle")
               ? "; one draw of " + Str(c, "triangles") + " tiny triangles (no fragment): " +
                     Num(c["ns_per_triangle"].get<double>()) + " ns/triangle"
               : std::string())
       << (c.contains("us_per_draw")
               ? "; a draw call (2 such triangles, a uniform changed before it) " +
                     Num(c["us_per_draw"].get<double>()) + " us, in no floor"
               : std::string())
       << "\n";
  }
  if (report.contains("calibration_end") && Child(Child(report, "calibration_end"), "ok") == true &&
      report.contains("calibration") && Child(Child(report, "calibration"), "ok") == true) {
    const json& a = Child(report, "calibration");
    const json& b = Child(report, "calibration_end");
    const auto drift = [&](const char* k) {
      const double x = a[k].get<double>(), y = b[k].get<double>();
      return x > 0.0 ? Num(100.0 * (y - x) / x) + " %" : std::string("n/a");
    };
    md << "- Calibration again after the cases: sync " << Num(b["sync_ms"].get<double>()) << " ms ("
       << drift("sync_ms") << "), " << Num(b["ns_per_fragment_9_taps"].get<double>())
       << " ns/fragment with 9 taps (" << drift("ns_per_fragment_9_taps") << "), "
       << Num(b["ns_per_triangle"].get<double>()) << " ns/triangle (" << drift("ns_per_triangle")
       << "): how much this machine's speed moved during the run"
       << (RowsPricedAroundTheCase(report)
               ? "; each GLES case's floor is priced by the same passes run right before and "
                 "right after its frames (the cheaper of each price), not by these two lines"
               : "; the floors use the first calibration, so a ratio to the floor is uncertain "
                 "by about that much")
       << "\n";
  }
}

// Table II: one line per (algorithm, backend), the paper's devices beside this machine's sets.
void TableTwo(std::ostream& md, const json& rows, const std::vector<std::string>& sets) {
  md << "#### Table II on this machine (time per frame in ms, mean ± sd; [n] = passes)\n\n";
  md << "| Algorithm | backend | Smartphone (Adreno 530) | Notebook (HD 4600) | Desktop (GTX "
        "660 Ti) | Server (GTX 1080) |";
  for (const auto& s : sets)
    md << " this machine, " << (s == "default" ? "articover defaults" : s + " sizes") << " |";
  md << "\n|---|---|---|---|---|---|";
  for (size_t i = 0; i < sets.size(); ++i) md << "---|";
  md << "\n";
  // One line per (algorithm, backend), in the order of first appearance.
  std::vector<std::pair<int, std::string>> keys;
  std::map<std::pair<int, std::string>, std::map<std::string, const json*>> cells;
  for (const auto& r : rows) {
    const auto key = std::make_pair(r["alg"].get<int>(), r["backend"].get<std::string>());
    if (!cells.count(key)) keys.push_back(key);
    cells[key][r["size_set"].get<std::string>()] = &r;
  }
  std::stable_sort(keys.begin(), keys.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  int last_alg = 0;
  for (const auto& key : keys) {
    const json& any = *cells[key].begin()->second;
    md << "| " << (key.first != last_alg ? any["algorithm"].get<std::string>() : "") << " | "
       << BackendLabel(any) << " |";
    for (int d = 0; d < 4; ++d) {
      md << " " << (key.first != last_alg ? kPaper[key.first - 1].cells[d] : "") << " |";
    }
    for (const auto& s : sets) {
      auto it = cells[key].find(s);
      md << " " << (it == cells[key].end() ? "–" : Cell(*it->second)) << " |";
    }
    md << "\n";
    last_alg = key.first;
  }
  md << "\nThe paper's columns are its Table II as printed (no synchronisation before its "
        "clock: sub-0.1 ms values are submission times). Alg. 4 is per view (one batch of "
        "orientations / batch size).\n\n";
}

void SizeSetLines(std::ostream& md, const json& report) {
  for (const auto& s : Child(report, "size_sets")) {
    md << "Size set **" << s["name"].get<std::string>() << "**: grid " << Str(s, "grid") << " ("
       << Str(s, "grid_source") << "), IG camera " << Str(s, "ig_camera") << " ("
       << Str(s, "ig_poses_per_frame") << " orientations per batch, ray casting "
       << Str(s, "raycast_poses_per_frame") << "), panorama " << Str(s, "panorama") << " with "
       << Str(s, "cube_face") << "^2 cube faces.\n\n";
  }
}

// One line of the details table.
void DetailsRow(std::ostream& md, const json& r) {
  md << "| " << r["algorithm"].get<std::string>() << " | " << BackendLabel(r) << " | "
     << r["size_set"].get<std::string>() << " | " << r["size"].get<std::string>() << " | ";
  if (r["status"] != "ok") {
    md << "– | " << r["status"].get<std::string>() << " | – | – | – | – | – | – | " << Notes(r)
       << " |\n";
    return;
  }
  const json& t = r["timing"];
  md << t["frames"].get<int>() << " | " << MeanSd(t["wall"]) << " | "
     << (t["gl_timer"].is_object() ? MeanSd(t["gl_timer"]) : "n/a") << " | "
     << (r["iterations"].is_null() ? "–" : std::to_string(r["iterations"].get<int>())) << " | ";
  if (r["floor"].is_object()) {
    md << Num(r["floor"]["ms"].get<double>()) << " | " << Num(r["ratio_to_floor"].get<double>())
       << " | " << BestFrameRatio(r) << " | " << r["floor"]["formula"].get<std::string>() << " | ";
  } else {
    md << "– | – | – | – | ";
  }
  md << Notes(r) << " |\n";
}

// Every row with its wall clock, GL timer and floor, grouped by size set (in the order run),
// then by algorithm.
void DetailsTable(std::ostream& md, const json& rows, const std::vector<std::string>& sets) {
  md << "#### Details: wall clock, GL timer, floor\n\n";
  md << "| Algorithm | backend | sizes | size | frames | wall ms | GL timer ms | passes | floor "
        "ms | × floor | best frame × floor | floor = | notes |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  std::vector<const json*> sorted;
  for (const auto& s : sets) {
    std::vector<const json*> in_set;
    for (const auto& r : rows) {
      if (r["size_set"] == s) in_set.push_back(&r);
    }
    std::stable_sort(in_set.begin(), in_set.end(), [](const json* a, const json* b) {
      return (*a)["alg"].get<int>() < (*b)["alg"].get<int>();
    });
    sorted.insert(sorted.end(), in_set.begin(), in_set.end());
  }
  for (const json* rp : sorted) DetailsRow(md, *rp);
  md << "\n";
}

void AlgorithmSections(std::ostream& md, const json& report) {
  const json& rows = Child(report, "algorithms");
  if (rows.empty()) return;
  std::vector<std::string> sets;
  if (report.contains("size_sets")) {
    for (const auto& s : Child(report, "size_sets")) sets.push_back(s["name"].get<std::string>());
  }
  TableTwo(md, rows, sets);
  SizeSetLines(md, report);
  DetailsTable(md, rows, sets);
  if (report.contains("auto")) {
    md << "#### What `auto` picks here\n\n";
    for (const char* k : {"distance", "path", "info_gain", "integrator", "panorama"}) {
      md << "- " << k << ": " << Str(Child(report, "auto"), k) << "\n";
    }
    md << "\n";
  }
}

// The NBV step per world and its stage breakdown.
void NbvSection(std::ostream& md, const json& report) {
  if (!report.contains("nbv")) return;
  md << "#### NBV step (greedy-panorama, wall clock of Planner::Plan)\n\n";
  md << "| world | plan calls (stop plans) | runs | NBV step ms |\n|---|---|---|---|\n";
  std::vector<std::string> order;
  std::map<std::string, std::map<std::string, std::string>> stage;
  std::vector<std::string> worlds;
  for (const auto& w : Child(report, "nbv")) {
    const std::string name = w["world"].get<std::string>();
    worlds.push_back(name);
    md << "| " << name << " | " << w["steps_timed"].get<int>() << " (" << Str(w, "stop_plans", "0")
       << ") | " << Str(w, "runs", "1") << " | " << MeanSd(w["plan_wall"])
       << RoundsText(w, "mean_ms", std::nan(""), " ms") << " |\n";
    for (const auto& s : w["stages"]) {
      const std::string k = s["stage"].get<std::string>();
      if (std::find(order.begin(), order.end(), k) == order.end()) order.push_back(k);
      stage[k][name] = Num(s["mean_ms"].get<double>());
    }
  }
  md << "\nStage breakdown (StepPlan::timings_ms, mean ms per step; nested stages overlap "
        "their parents):\n\n| stage |";
  for (const auto& w : worlds) md << " " << w << " |";
  md << "\n|---|";
  for (size_t i = 0; i < worlds.size(); ++i) md << "---|";
  md << "\n";
  for (const auto& k : order) {
    md << "| " << k << " |";
    for (const auto& w : worlds) {
      auto it = stage[k].find(w);
      md << " " << (it == stage[k].end() ? "–" : it->second) << " |";
    }
    md << "\n";
  }
  md << "\n";
}

// "mean ± sd ms (n, max M ms)" of a StatsJson object.
std::string MeanSdMax(const json& s) {
  if (!s.is_object()) return "–";
  return MeanSd(s) + " ms (n " + std::to_string(s["n"].get<int>()) + ", max " +
         Num(s["max_ms"].get<double>()) + " ms)";
}

// Whether every round's (or the only) mean is under limit_ms; a row's "rounds" as RoundsText.
bool EveryRoundUnder(const json& row, const json& pooled, double limit_ms) {
  if (row.contains("rounds") && row["rounds"].is_array() && row["rounds"].size() >= 2) {
    for (const auto& r : row["rounds"]) {
      if (!r.is_object() || r["mean_ms"].get<double>() >= limit_ms) return false;
    }
    return true;
  }
  return pooled.is_object() && pooled["mean_ms"].get<double>() < limit_ms;
}

// Whole `articover` processes (section "process").
void ProcessSection(std::ostream& md, const json& report) {
  if (!report.contains("processes")) return;
  const json& p = Child(report, "processes");
  md << "#### Whole processes (kitchen, as started from the command line)\n\n";
  if (p.contains("skipped")) {
    md << "Skipped: " << p["skipped"].get<std::string>() << "\n\n";
    return;
  }
  md << "| process | wall |\n|---|---|\n";
  md << "| `" << p["plan_command"].get<std::string>() << "` | " << MeanSdMax(p["plan"]) << " |\n";
  md << "| `" << p["run_command"].get<std::string>() << "` (time to the first step) | "
     << MeanSdMax(p["run_first_step"]) << " |\n\n";
}

void ClosedLoopSection(std::ostream& md, const json& report) {
  if (!report.contains("closed_loop")) return;
  const json& r = Child(report, "closed_loop");
  md << "#### Closed-loop run\n\n";
  if (r.contains("skipped")) {
    md << "Skipped: " << r["skipped"].get<std::string>() << "\n\n";
    return;
  }
  char buf[512];
  std::snprintf(buf, sizeof(buf),
                "| world | wall s | planned steps | stop | coverage | simulated s | NBV step "
                "(all plan calls) |\n|---|---|---|---|---|---|---|\n| %s | %.1f | %d | %s (%s) | "
                "%.3f | %.1f | %s |\n\n",
                r["world"].get<std::string>().c_str(), r["wall_s"].get<double>(),
                r["planned_steps"].get<int>(), r["status"].get<std::string>().c_str(),
                r["stop_reason"].get<std::string>().c_str(), r["coverage"].get<double>(),
                r["sim_time_s"].get<double>(), MeanSdMax(r["plan_wall_all_steps"]).c_str());
  md << buf;
}

// The targets: auto vs the best CPU baseline, per algorithm and size set.
void AutoTargets(std::ostream& md, const json& rows) {
  std::map<std::pair<int, std::string>, std::pair<const json*, double>> auto_row, best_cpu;
  std::map<std::pair<int, std::string>, std::vector<const json*>> cpu_rows;
  for (const auto& r : rows) {
    if (r["status"] != "ok" || !r["timing"]["wall"].is_object()) continue;
    const auto key = std::make_pair(r["alg"].get<int>() == 2 ? 3 : r["alg"].get<int>(),
                                    r["size_set"].get<std::string>());
    const double ms = r["timing"]["wall"]["mean_ms"].get<double>();
    if (r["auto"].get<bool>()) auto_row[key] = {&r, ms};
    if (r["kind"] != "gles") {
      cpu_rows[key].push_back(&r);
      if (!best_cpu.count(key) || ms < best_cpu[key].second) best_cpu[key] = {&r, ms};
    }
  }
  for (const auto& [key, a] : auto_row) {
    auto it = best_cpu.find(key);
    if (it == best_cpu.end()) continue;  // Alg. 5: no CPU baseline
    md << "| " << (*a.first)["algorithm"].get<std::string>() << ", " << key.second
       << ": auto at least as fast as the best CPU baseline | ";
    if (a.first == it->second.first) {
      md << "auto is " << (*a.first)["backend"].get<std::string>() << ", the fastest CPU baseline ("
         << Num(a.second) << " ms)";
    } else {
      md << "auto " << (*a.first)["backend"].get<std::string>() << " " << Num(a.second) << " ms vs "
         << (*it->second.first)["backend"].get<std::string>() << " " << Num(it->second.second)
         << " ms";
    }
    md << AutoRoundsText(*a.first, cpu_rows[key]);
    md << " | " << Yes(a.second <= it->second.second * 1.0000001) << " |\n";
  }
}

// The targets: every floored row within 3x of its floor.
void FloorTargets(std::ostream& md, const json& rows) {
  for (const auto& r : rows) {
    if (r["status"] != "ok" || !r["ratio_to_floor"].is_number()) continue;
    const double ratio = r["ratio_to_floor"].get<double>();
    md << "| " << r["algorithm"].get<std::string>() << " " << r["backend"].get<std::string>()
       << ", " << r["size_set"].get<std::string>() << ": within 3x of its floor | " << Num(ratio)
       << "x"
       << (r.contains("ratio_to_floor_best_frame") ? " (best frame " + BestFrameRatio(r) + "x)"
                                                   : "")
       << RoundsText(r, "ratio_to_floor", 3.0, "x") << RasterBoundText(r) << " | "
       << Yes(ratio <= 3.0) << " |\n";
  }
}

// The performance targets (docs/performance.md), judged from this report alone (so a rerun
// re-judges them).
void Targets(std::ostream& md, const json& report) {
  md << "\n#### Targets in this run\n\n| target | this run | met |\n|---|---|---|\n";
  if (report.contains("nbv")) {
    for (const auto& w : Child(report, "nbv")) {
      if (w["world"] != "kitchen" || !w["plan_wall"].is_object()) continue;
      const double ms = w["plan_wall"]["mean_ms"].get<double>();
      const int rounds = w.contains("rounds") ? int(w["rounds"].size()) : 1;
      md << "| NBV step on the kitchen, first " << w["steps_timed"].get<int>() / std::max(1, rounds)
         << " plan calls, < 1 s | " << MeanSd(w["plan_wall"]) << " ms"
         << RoundsText(w, "mean_ms", 1000.0, " ms") << " | " << Yes(ms < 1000.0) << " |\n";
    }
  }
  if (report.contains("closed_loop") &&
      Child(report, "closed_loop").contains("plan_wall_all_steps")) {
    const json& r = Child(report, "closed_loop");
    md << "| NBV step on the kitchen, mean over all plan calls of the closed-loop run, < 0.5 s"
       << (r.contains("rounds") ? " in every round" : "") << " | "
       << MeanSdMax(r["plan_wall_all_steps"]) << RoundsText(r, "mean_ms", 500.0, " ms") << " | "
       << Yes(EveryRoundUnder(r, r["plan_wall_all_steps"], 500.0)) << " |\n";
  }
  if (report.contains("processes") && Child(report, "processes").contains("plan")) {
    const json& p = Child(report, "processes");
    // Each run of the process is judged: a user waits for every one.
    const bool all = p["plan"]["max_ms"].get<double>() < 1000.0;
    md << "| a whole `articover plan` process on the kitchen < 1 s, every run | "
       << MeanSdMax(p["plan"]) << " | " << Yes(all) << " |\n";
    md << "| time to the first step of `articover run` on the kitchen (reported) | "
       << MeanSdMax(p["run_first_step"]) << " | – |\n";
  }
  if (report.contains("closed_loop") && Child(report, "closed_loop").contains("wall_s")) {
    const double s_wall = Child(report, "closed_loop")["wall_s"].get<double>();
    md << "| kitchen run to the planner's stop < 60 s | " << Num(s_wall) << " s | "
       << Yes(s_wall < 60.0) << " |\n";
  }
  AutoTargets(md, Child(report, "algorithms"));
  FloorTargets(md, Child(report, "algorithms"));
  if (report.contains("memory") && report.contains("closed_loop") &&
      Child(report, "closed_loop").contains("peak_rss_mib_after_run")) {
    const double mib = Child(report, "closed_loop")["peak_rss_mib_after_run"].get<double>();
    md << "| peak resident memory of a kitchen run < 1 GiB | " << Num(mib) << " MiB | "
       << Yes(mib < 1024.0) << " |\n";
  }
  md << "\n";
}

}  // namespace

std::string BenchMarkdown(const json& report) {
  std::ostringstream md;
  MachineLines(md, report);
  CalibrationLines(md, report);
  md << "\n";
  AlgorithmSections(md, report);
  NbvSection(md, report);
  ClosedLoopSection(md, report);
  ProcessSection(md, report);
  Targets(md, report);
  if (report.contains("memory")) {
    const json& mem = Child(report, "memory");
    md << "Peak resident memory (getrusage ru_maxrss): "
       << Num(mem["peak_rss_mib_after_nbv_and_run"].get<double>())
       << " MiB after the NBV steps and the run (measured first), "
       << Num(mem["peak_rss_mib_end"].get<double>()) << " MiB at the end. Total bench wall time "
       << Num(Child(report, "total_wall_s").get<double>()) << " s.\n";
  }
  return md.str();
}

void WriteMarkdownSection(const std::string& path, const std::string& markdown) {
  std::string text;
  {
    std::ifstream in(path);
    if (in) {
      std::stringstream ss;
      ss << in.rdbuf();
      text = ss.str();
    }
  }
  // Markers count only on lines of their own (prose may quote them).
  auto find_line = [&](const std::string& marker, size_t from) {
    for (size_t p = text.find(marker, from); p != std::string::npos; p = text.find(marker, p + 1)) {
      const size_t end = p + marker.size();
      if ((p == 0 || text[p - 1] == '\n') && (end == text.size() || text[end] == '\n')) return p;
    }
    return std::string::npos;
  };
  const size_t b = find_line(kBegin, 0);
  const size_t e = b == std::string::npos ? std::string::npos : find_line(kEnd, b);
  std::string out;
  if (e != std::string::npos) {
    out = text.substr(0, b + std::string(kBegin).size()) + "\n" + markdown + text.substr(e);
  } else {
    out = std::string(kBegin) + "\n" + markdown + kEnd + "\n";
  }
  std::ofstream f(path);
  f << out;
  if (!f) throw InputError(path, "--markdown", "cannot write the file");
}

}  // namespace articover::experiments
