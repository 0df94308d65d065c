// `articover report`: aggregation of run folders (docs/experiments.md lists every metric).
#include "articover/experiments/report.h"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <sstream>

#include "articover/core/error.h"
#include "articover/core/numbers.h"
#include "articover/experiments/auto_world.h"
#include "articover/experiments/npy.h"
#include "articover/experiments/run_log.h"
#include "articover/experiments/run_options.h"
#include "articover/sim/loader.h"
#include "json_file.h"

namespace articover::experiments {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

json ReadJson(const fs::path& p) { return detail::ReadJsonOrNull(p); }

// A CSV cell: a finite number, or the "inf", "-inf" and "nan" the step log writes for values
// that are not finite; anything else (an empty cell) is NaN.
double ToDouble(const std::string& s) {
  if (s == "inf") return std::numeric_limits<double>::infinity();
  if (s == "-inf") return -std::numeric_limits<double>::infinity();
  return ParseFinite(s).value_or(kNaN);
}

// Columns of a CSV by name.
struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  int Col(const std::string& name) const {
    for (size_t i = 0; i < header.size(); ++i) {
      if (header[i] == name) return int(i);
    }
    return -1;
  }
  double Num(size_t row, int col) const {
    return col >= 0 && size_t(col) < rows[row].size() ? ToDouble(rows[row][size_t(col)]) : kNaN;
  }
};

Table LoadTable(const fs::path& p) {
  Table t;
  auto all = ReadCsvFile(p);
  if (all.empty()) return t;
  t.header = all[0];
  t.rows.assign(all.begin() + 1, all.end());
  return t;
}

struct Curve {
  std::vector<double> step, coverage, sim_time, cost;
  std::vector<double> coverage_of_coverable;  // empty when the log has none (unknown, older)
  std::vector<double> spent;                  // cum_spent_cost; empty in logs before it
};

// A markdown table's cells, as report_data.json carries them for the HTML.
struct TableCells {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
};

struct RunData {
  RunMetrics m;
  fs::path dir;
  std::string group;         // grouping key
  std::string planner_spec;  // an external planner's --planner text (its name is the hello's)
  Curve curve;
  json comparison;        // utility jobs
  std::string steps_csv;  // the whole log: runs of a group with equal logs are identical
  std::vector<std::string> first_seen_files;
  std::vector<std::string> roi_names;
  bool has_first_seen = false;
};

// The objects of the search metric: placements on ROI texels of one world.
struct Placements {
  bool ok = false;
  std::string note;
  std::vector<std::pair<int, int64_t>> targets;  // (roi, texel index in the texture)
};

Placements MakePlacements(const std::string& world_file, const std::string& label, int count,
                          uint64_t seed) {
  Placements p;
  World world;
  try {
    // The ROIs the runs covered: automatic ones as the runs resolved them (from the cache).
    world = ResolveWorld(LoadWorld(world_file), nullptr);
  } catch (const std::exception& e) {
    p.note = std::string("object search skipped: the world cannot be loaded: ") + e.what();
    return p;
  }
  const int64_t total = world.TotalRoiTexels();
  if (total <= 0) {
    p.note = "object search skipped: the world has no ROI texels";
    return p;
  }
  // Seeded by the world label too, so that two worlds do not share placement indices; the
  // same for every run of the world (every planner and seed searches the same targets).
  uint64_t h = 1469598103934665603ull;
  for (unsigned char c : label) h = (h ^ c) * 1099511628211ull;
  std::mt19937_64 rng(seed ^ h);
  for (int i = 0; i < count; ++i) {
    int64_t k = int64_t(rng() % uint64_t(total));
    for (size_t r = 0; r < world.rois.size(); ++r) {
      const RoiSurface& roi = world.rois[r];
      if (k >= roi.texel_count) {
        k -= roi.texel_count;
        continue;
      }
      for (size_t t = 0; t < roi.texel_mask.size(); ++t) {
        if (roi.texel_mask[t] && k-- == 0) {
          p.targets.push_back({int(r), int64_t(t)});
          break;
        }
      }
      break;
    }
  }
  p.ok = true;
  return p;
}

double Mean(const std::vector<double>& v) {
  double s = 0.0;
  int n = 0;
  for (double x : v) {
    if (std::isfinite(x)) {
      s += x;
      ++n;
    }
  }
  return n ? s / n : kNaN;
}

// Sample standard deviation (n - 1) of the finite values; 0 for a single value.
double Sd(const std::vector<double>& v) {
  const double m = Mean(v);
  double s = 0.0;
  int n = 0;
  for (double x : v) {
    if (std::isfinite(x)) {
      s += (x - m) * (x - m);
      ++n;
    }
  }
  if (n == 0) return kNaN;
  return n > 1 ? std::sqrt(s / (n - 1)) : 0.0;
}

std::string Fmt(double v, int decimals = 6) { return std::isfinite(v) ? Num(v, decimals) : ""; }

// The area under a step curve (y_i holds from x_i to x_{i+1}, the last one to `extent`),
// divided by extent: the mean coverage over [0, extent]. extent 0: the last value.
double NormalisedArea(const std::vector<double>& x, const std::vector<double>& y, double extent) {
  if (x.empty()) return kNaN;
  if (!(extent > 0.0)) return y.back();
  double area = 0.0;
  for (size_t i = 0; i < x.size(); ++i) {
    const double a = std::min(std::max(x[i], 0.0), extent);
    const double b = i + 1 < x.size() ? std::min(std::max(x[i + 1], 0.0), extent) : extent;
    if (b > a) area += y[i] * (b - a);
  }
  return area / extent;
}

// "--set k=v" pairs of a recorded command line, and its run options (--stop, ...) under their
// sweep keys, as a sweep records both in sweep_run.json.
std::map<std::string, std::string> SetArgs(const json& cmd) {
  std::map<std::string, std::string> p;
  if (!cmd.is_array()) return p;
  for (size_t i = 0; i + 1 < cmd.size(); ++i) {
    if (!cmd[i].is_string() || !cmd[i + 1].is_string()) continue;
    const std::string arg = cmd[i], next = cmd[i + 1];
    if (arg == "--set") {
      const size_t eq = next.find('=');
      if (eq != std::string::npos) p[next.substr(0, eq)] = next.substr(eq + 1);
    }
    for (const std::string& key : RunOptionKeys()) {
      if (arg == RunOptionFlag(key)) p[key] = next;
    }
  }
  return p;
}

bool IsJobFolder(const fs::path& d) {
  return fs::exists(d / "sweep_run.json") || fs::exists(d / "manifest.json") ||
         fs::exists(d / "comparison.json");
}

void Discover(const fs::path& dir, int depth, std::vector<fs::path>& out) {
  if (IsJobFolder(dir)) {
    out.push_back(dir);
    return;
  }
  if (depth <= 0) return;
  std::vector<fs::path> subs;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (e.is_directory() && e.path().filename() != "worlds") subs.push_back(e.path());
  }
  std::sort(subs.begin(), subs.end());
  for (const auto& s : subs) Discover(s, depth - 1, out);
}

std::string FolderStatus(const fs::path& d) {
  if (fs::exists(d / "FINISHED")) return "finished";
  const json m = ReadJson(d / "manifest.json");
  if (m.is_object() && m.contains("status") && m["status"].is_string()) {
    return m["status"].get<std::string>() == "running" ? "unfinished (killed?)"
                                                       : m["status"].get<std::string>();
  }
  const json e = ReadJson(d / "sweep_exit.json");
  if (e.is_object() && e.value("exit_code", 0) != 0) {
    return "failed, exit " + std::to_string(e.value("exit_code", 0));
  }
  return "unfinished";
}

// An external planner's run (manifest planner.external, docs/external-planners.md) is named by
// the planner's hello name, as the manifest's planner.name; its --planner text is kept apart.
void ExternalPlannerOf(const json& manifest, RunData& r) {
  if (r.m.kind != "run" || !manifest.is_object() || !manifest.contains("planner")) return;
  const json& p = manifest["planner"];
  if (!p.is_object() || !p.contains("external") || !p["external"].is_object()) return;
  if (p.contains("name") && p["name"].is_string()) r.m.planner = p["name"].get<std::string>();
  r.planner_spec = p["external"].value("spec", "");
}

// The coverage-of-coverable levels at which reports state the cost and the simulated time.
constexpr int kReachLevels[] = {50, 80, 90};

// How the report tells the planned cost from the spent one (steps.csv's cum_spent_cost).
constexpr const char* kCostLegend =
    "cost: the Eq. 1 cost the planner priced for its steps; spent: Eq. 1's prices applied to "
    "what the simulation executed (travel_cost_per_m per metre driven, approaches included, "
    "plus each moved object's articulation cost to its achieved articulation)";

// "cost_to_80", "spent_to_80", "time_to_80", "reached_80".
std::string ReachName(const std::string& what, int level) {
  return what + (what == "reached" ? "_" : "_to_") + std::to_string(level);
}

// The cumulative planned cost, spent cost and simulated time at the first step whose coverage
// of the coverable texels reaches each level; NaN when the run never reached it (or its
// coverable count is unknown; the spent cost also in logs without it), so that means are over
// the runs that reached it.
void ReachMetrics(RunData& r) {
  const std::vector<double>& cc = r.curve.coverage_of_coverable;
  for (int level : kReachLevels) {
    double cost = kNaN, spent = kNaN, time = kNaN;
    for (size_t i = 0; i < cc.size(); ++i) {
      if (cc[i] >= level / 100.0 - 1e-12) {
        cost = r.curve.cost[i];
        if (i < r.curve.spent.size()) spent = r.curve.spent[i];
        time = r.curve.sim_time[i];
        break;
      }
    }
    r.m.values[ReachName("cost", level)] = cost;
    r.m.values[ReachName("spent", level)] = spent;
    r.m.values[ReachName("time", level)] = time;
    r.m.values[ReachName("reached", level)] = cc.empty() ? kNaN : (std::isfinite(cost) ? 1 : 0);
  }
}

// Fills a closed-loop run's curve and metrics from steps.csv, timings.csv and first_seen.
bool LoadRun(RunData& r, std::string* why) {
  const Table t = LoadTable(r.dir / "steps.csv");
  if (t.rows.empty()) {
    *why = "steps.csv has no rows";
    return false;
  }
  const int c_step = t.Col("step"), c_cov = t.Col("coverage"), c_time = t.Col("sim_time_s"),
            c_tr = t.Col("cum_travel_cost"), c_ar = t.Col("cum_articulation_cost"),
            c_in = t.Col("cum_inflation_cost"), c_dr = t.Col("cum_driven_m");
  if (c_step < 0 || c_cov < 0 || c_time < 0 || c_tr < 0 || c_ar < 0 || c_in < 0) {
    *why = "steps.csv lacks a column";
    return false;
  }
  // Coverage of the coverable texels and the spent cost: only when every row has them (logs
  // before the column, or of runs whose coverable count was unknown, leave them out).
  const int c_cc = t.Col("coverage_of_coverable"), c_sp = t.Col("cum_spent_cost");
  bool coverable = c_cc >= 0, spent = c_sp >= 0;
  for (size_t i = 0; i < t.rows.size(); ++i) {
    r.curve.step.push_back(t.Num(i, c_step));
    r.curve.coverage.push_back(t.Num(i, c_cov));
    r.curve.sim_time.push_back(t.Num(i, c_time));
    r.curve.cost.push_back(t.Num(i, c_tr) + t.Num(i, c_ar) + t.Num(i, c_in));
    coverable = coverable && std::isfinite(t.Num(i, c_cc));
    if (coverable) r.curve.coverage_of_coverable.push_back(t.Num(i, c_cc));
    spent = spent && std::isfinite(t.Num(i, c_sp));
    if (spent) r.curve.spent.push_back(t.Num(i, c_sp));
  }
  if (!coverable) r.curve.coverage_of_coverable.clear();
  if (!spent) r.curve.spent.clear();
  const size_t last = t.rows.size() - 1;
  auto& v = r.m.values;
  v["final_coverage"] = t.Num(last, c_cov);
  v["final_coverage_of_coverable"] = coverable ? r.curve.coverage_of_coverable.back() : kNaN;
  {
    std::ifstream in(r.dir / "steps.csv", std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    r.steps_csv = ss.str();
  }
  ReachMetrics(r);
  v["steps"] = t.Num(last, c_step);
  v["sim_time_s"] = t.Num(last, c_time);
  v["travel_cost"] = t.Num(last, c_tr);
  v["articulation_cost"] = t.Num(last, c_ar);
  v["total_cost"] = r.curve.cost.back();
  v["final_spent_cost"] = spent ? r.curve.spent.back() : kNaN;
  v["driven_m"] = t.Num(last, c_dr);
  const Table tm = LoadTable(r.dir / "timings.csv");
  std::vector<double> plan;
  const int c_ts = tm.Col("step"), c_pm = tm.Col("plan_wall_ms");
  for (size_t i = 0; i < tm.rows.size(); ++i) {
    if (tm.Num(i, c_ts) >= 1) plan.push_back(tm.Num(i, c_pm));
  }
  v["plan_ms_per_step"] = Mean(plan);
  const json m = ReadJson(r.dir / "manifest.json");
  if (m.is_object() && m.contains("files") && m["files"].contains("first_seen_masks")) {
    for (const auto& f : m["files"]["first_seen_masks"]) {
      r.first_seen_files.push_back(f.value("file", ""));
      r.roi_names.push_back(f.value("roi", ""));
    }
    r.has_first_seen = !r.first_seen_files.empty();
  }
  return true;
}

// Object search for one run: the mean step / sim time / cost at which the targets were first
// seen (found ones only) and the fraction found.
void SearchMetrics(RunData& r, const Placements& p) {
  auto& v = r.m.values;
  v["search_found"] = v["search_step"] = v["search_time_s"] = v["search_cost"] = kNaN;
  if (!p.ok || !r.has_first_seen) return;
  std::vector<std::vector<int32_t>> seen(r.first_seen_files.size());
  for (size_t i = 0; i < seen.size(); ++i) {
    try {
      seen[i] = ReadNpy((r.dir / r.first_seen_files[i]).string()).As<int32_t>();
    } catch (const InputError&) {
      return;
    }
  }
  std::vector<double> steps, times, costs;
  int found = 0;
  for (const auto& [roi, texel] : p.targets) {
    if (size_t(roi) >= seen.size() || size_t(texel) >= seen[size_t(roi)].size()) return;
    const int32_t s = seen[size_t(roi)][size_t(texel)];
    if (s < 0) continue;
    ++found;
    steps.push_back(s);
    double t = kNaN, c = kNaN;
    for (size_t k = 0; k < r.curve.step.size(); ++k) {
      if (r.curve.step[k] == s) {
        t = r.curve.sim_time[k];
        c = r.curve.cost[k];
      }
    }
    times.push_back(t);
    costs.push_back(c);
  }
  v["search_found"] = p.targets.empty() ? kNaN : double(found) / double(p.targets.size());
  v["search_step"] = Mean(steps);
  v["search_time_s"] = Mean(times);
  v["search_cost"] = Mean(costs);
}

std::string ParamsText(const std::map<std::string, std::string>& params,
                       const std::vector<std::string>& keys) {
  std::string s;
  for (const auto& k : keys) {
    auto it = params.find(k);
    s += (s.empty() ? "" : " ") + k + "=" + (it == params.end() ? "-" : it->second);
  }
  return s.empty() ? "default" : s;
}

fs::path FindScript(const ReportOptions& o) {
  if (!o.script.empty()) return o.script;
  if (const char* env = std::getenv("ARTICOVER_REPORT_SCRIPT")) return env;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  std::vector<fs::path> candidates;
#ifdef ARTICOVER_SOURCE_DIR
  candidates.push_back(fs::path(ARTICOVER_SOURCE_DIR) / "scripts" / "report.py");
#endif
  if (!ec) {
    candidates.push_back(exe.parent_path() / ".." / "share" / "articover" / "report.py");
    candidates.push_back(exe.parent_path() / ".." / ".." / "scripts" / "report.py");
  }
  for (const auto& c : candidates) {
    if (fs::exists(c)) return c;
  }
  throw EnvironmentError(
      "articover report: scripts/report.py not found (set ARTICOVER_REPORT_SCRIPT, or pass "
      "--no-plots for the tables only)");
}

void RunPython(const ReportOptions& o, const fs::path& data, const fs::path& out) {
  if (::access(o.python.c_str(), X_OK) != 0) {
    throw EnvironmentError("articover report: " + o.python.string() +
                           " not found; the plots need Debian's python3 and python3-matplotlib "
                           "(scripts/setup.sh), or pass --no-plots");
  }
  const fs::path script = FindScript(o);
  std::vector<std::string> args = {o.python.string(), script.string(), data.string(), out.string()};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::fflush(stdout);
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error(std::string("fork failed: ") + std::strerror(errno));
  if (pid == 0) {
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  if (code == 3) {
    throw EnvironmentError(
        "articover report: matplotlib is missing (apt install python3-matplotlib, see "
        "scripts/setup.sh), or pass --no-plots");
  }
  if (code != 0) {
    throw std::runtime_error("articover report: " + script.string() + " failed (exit " +
                             std::to_string(code) + ")");
  }
}

}  // namespace

std::vector<std::vector<std::string>> ReadCsvFile(const fs::path& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError(path.string(), "", "cannot read");
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string s = ss.str();
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> row;
  std::string field;
  bool quoted = false, any = false;
  for (size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (quoted) {
      if (c == '"') {
        if (i + 1 < s.size() && s[i + 1] == '"') {
          field.push_back('"');
          ++i;
        } else {
          quoted = false;
        }
      } else {
        field.push_back(c);
      }
      continue;
    }
    if (c == '"') {
      quoted = true;
      any = true;
    } else if (c == ',') {
      row.push_back(field);
      field.clear();
      any = true;
    } else if (c == '\n' || c == '\r') {
      if (c == '\r' && i + 1 < s.size() && s[i + 1] == '\n') ++i;
      if (any || !field.empty()) {
        row.push_back(field);
        rows.push_back(row);
      }
      row.clear();
      field.clear();
      any = false;
    } else {
      field.push_back(c);
      any = true;
    }
  }
  if (any || !field.empty()) {
    row.push_back(field);
    rows.push_back(row);
  }
  return rows;
}

const std::vector<std::string>& ReportMetricNames() {
  static const std::vector<std::string> names = {
      "final_coverage",
      "final_coverage_of_coverable",
      "steps",
      "sim_time_s",
      "travel_cost",
      "articulation_cost",
      "total_cost",
      "final_spent_cost",  // spent: what the simulation executed
      "driven_m",
      "plan_ms_per_step",
      "auc_cost",
      "auc_time",
      "cost_to_50",
      "cost_to_80",
      "cost_to_90",
      "spent_to_50",
      "spent_to_80",
      "spent_to_90",
      "time_to_50",
      "time_to_80",
      "time_to_90",
      "reached_50",
      "reached_80",
      "reached_90",
      "search_found",
      "search_step",
      "search_time_s",
      "search_cost"};
  return names;
}

// "mean ± sd" of a group's metric, its value alone where the runs agree (identical, single).
std::string GroupValue(const json& g, const std::string& n, int d) {
  const json& v = g[n];
  if (v["mean"].is_null()) return "n/a";
  if (g["identical"].get<bool>() || g["runs"].get<int>() == 1)
    return Num(v["mean"].get<double>(), d);
  return Num(v["mean"].get<double>(), d) + " ± " + Num(v["sd"].get<double>(), d);
}

// What the reach table states per level: the planned cost, the spent cost where some log has
// it, the simulated time.
std::vector<std::string> ReachKinds(bool any_spent) {
  if (any_spent) return {"cost", "spent", "time"};
  return {"cost", "time"};
}

std::vector<std::string> ReachTableHeader(bool any_spent) {
  std::vector<std::string> th = {"world", "planner", "params"};
  for (const std::string& what : ReachKinds(any_spent)) {
    for (int level : kReachLevels) th.push_back(what + " to " + std::to_string(level) + " %");
  }
  return th;
}

// One group's row: "mean ± sd (k/n)" per level, over the k runs that reached it.
std::vector<std::string> ReachTableRow(const json& g, bool any_spent) {
  const int n = g["runs"].get<int>();
  std::vector<std::string> cells = {g["world"].get<std::string>(), g["planner"].get<std::string>(),
                                    g["params"].get<std::string>()};
  for (const std::string& what : ReachKinds(any_spent)) {
    for (int level : kReachLevels) {
      const json& reached = g[ReachName("reached", level)]["mean"];
      const int k = reached.is_null() ? 0 : int(std::lround(reached.get<double>() * n));
      const std::string name = ReachName(what, level);
      const int digits = what == "time" ? 0 : 2;
      // One run that reached the level has no spread to show; logs written before the spent
      // cost have none to show.
      const std::string count = " (" + std::to_string(k) + "/" + std::to_string(n) + ")";
      cells.push_back(k == 0                      ? "—" + count
                      : g[name]["mean"].is_null() ? std::string("n/a")
                      : k == 1 ? Num(g[name]["mean"].get<double>(), digits) + count
                               : GroupValue(g, name, digits) + count);
    }
  }
  return cells;
}

// What the reach table states, with the two costs told apart where both are shown.
std::string ReachNote(bool any_spent) {
  std::string note = any_spent ? "Cumulative Eq. 1 cost, spent cost" : "Cumulative Eq. 1 cost";
  note +=
      " and simulated time [s] at the first step whose coverage of the coverable texels reaches "
      "the level; mean ± sd over the runs that reached it, (k/n) how many of the group's runs "
      "did.";
  if (any_spent) note += std::string(" ") + kCostLegend + ".";
  return note;
}

// The cost (planned and spent) and simulated time to 50 / 80 / 90 % of the coverable texels,
// per group, its cells in `table`.
std::string ReachTableMd(const json& groups, bool any_spent, TableCells& table) {
  table.header = ReachTableHeader(any_spent);
  const std::vector<std::string>& th = table.header;
  std::ostringstream md;
  md << "## Cost and simulated time to the coverable texels\n\n" << ReachNote(any_spent) << "\n\n|";
  for (const std::string& h : th) md << " " << h << " |";
  md << "\n|---|---|---|";
  for (size_t i = 3; i < th.size(); ++i) md << "---:|";
  md << "\n";
  for (const json& g : groups) {
    if (g["final_coverage_of_coverable"]["mean"].is_null()) continue;
    table.rows.push_back(ReachTableRow(g, any_spent));
    md << "|";
    for (const std::string& c : table.rows.back()) md << " " << c << " |";
    md << "\n";
  }
  md << "\n";
  return md.str();
}

// The utility quality per object kind (door, drawer, ...): mean ± sd over the jobs.
std::string KindTableMd(const std::vector<RunData>& runs) {
  std::map<std::string, std::vector<const RunData*>> by_kind;
  int hide_nothing = 0;
  for (const RunData& r : runs) {
    if (r.m.kind != "utility") continue;
    // An object with no ROI of its own reveals nothing when opened: its estimate is 0 by
    // design and the comparison says nothing about the estimator (older jobs lack the field).
    const json& rois = r.comparison.contains("object_rois") ? r.comparison["object_rois"] : json();
    if (rois.is_array() && rois.empty()) {
      ++hide_nothing;
      continue;
    }
    std::string kind = r.comparison.value("object_kind", "");
    by_kind[kind.empty() ? "unknown" : kind].push_back(&r);
  }
  if (by_kind.empty() && hide_nothing == 0) return "";
  std::ostringstream md;
  md << "Per object kind (mean ± sd over the jobs of objects that hold an ROI";
  if (hide_nothing > 0) {
    md << "; " << hide_nothing << " job" << (hide_nothing == 1 ? "" : "s")
       << " of objects with no ROI on their own links left out";
  }
  md << "):\n\n"
     << "| object kind | jobs | Spearman | IG Spearman | top-10 overlap | regret (rel.) |\n"
     << "|---|---:|---:|---:|---:|---:|\n";
  for (const auto& [kind, list] : by_kind) {
    md << "| " << kind << " | " << list.size() << " |";
    for (const char* k : {"spearman", "ig_spearman", "top10_overlap", "regret_relative"}) {
      std::vector<double> v;
      for (const RunData* r : list) v.push_back(r->m.values.at(k));
      md << " " << Fmt(Mean(v), 3) << " ± " << Fmt(Sd(v), 3) << " |";
    }
    md << "\n";
  }
  md << "\n";
  return md.str();
}

namespace {

// The job a folder holds (kind, world, planner, seed, parameters): a sweep's sweep_run.json
// when there is one, else a bare `articover run`'s manifest, else a utility job's utility.json.
RunData ReadJobIdentity(const fs::path& d) {
  RunData r;
  r.dir = d;
  r.m.folder = d.string();
  const json sj = ReadJson(d / "sweep_run.json");
  const json man = ReadJson(d / "manifest.json");
  if (sj.is_object()) {
    r.m.kind = sj.value("kind", "run");
    r.m.world = sj.value("world", "");
    r.m.world_file = sj.value("world_file", "");
    r.m.planner = sj.value("planner", "");
    r.m.object = sj.value("object", "");
    r.m.seed = sj.value("seed", uint64_t(0));
    if (sj.contains("params") && sj["params"].is_object()) {
      for (auto it = sj["params"].begin(); it != sj["params"].end(); ++it) {
        r.m.params[it.key()] = it.value().get<std::string>();
      }
    }
  } else if (man.is_object()) {  // a bare `articover run` folder
    r.m.kind = "run";
    r.m.world = man["world"].value("name", "world");
    r.m.world_file = man["world"].value("path_absolute", man["world"].value("path", ""));
    r.m.planner = man["planner"].value("name", "");
    r.m.seed = man.value("seed", uint64_t(0));
    r.m.params = SetArgs(man.value("command_line", json::array()));
  } else {
    const json u = ReadJson(d / "utility.json");
    r.m.kind = "utility";
    r.m.world = u.value("world", "world");
    r.m.world_file = u.value("world_file", "");
    r.m.object = u.value("object", "");
  }
  ExternalPlannerOf(man, r);
  return r;
}

// Two folders with the same identity hold the same run (a sweep given twice, a copied folder).
std::string JobIdentity(const RunData& r) {
  std::string identity = r.m.kind + "|" + r.m.world + "|" + r.m.planner + "|" + r.planner_spec +
                         "|" + r.m.object + "|" + std::to_string(r.m.seed);
  for (const auto& [k, v] : r.m.params) identity += "|" + k + "=" + v;
  return identity;
}

// A utility job's values from comparison.json, a run's from its logs; false (and why) when the
// folder lacks them.
bool LoadJob(RunData& r, std::string* why) {
  if (r.m.kind != "utility") return LoadRun(r, why);
  r.comparison = ReadJson(r.dir / "comparison.json");
  if (!r.comparison.is_object()) {
    *why = "no comparison.json";
    return false;
  }
  for (const char* k : {"spearman", "pearson", "ig_spearman", "ig_pearson", "top10_overlap",
                        "regret_relative", "cells"}) {
    r.m.values[k] = r.comparison.contains(k) && r.comparison[k].is_number()
                        ? r.comparison[k].get<double>()
                        : kNaN;
  }
  return true;
}

// The finished jobs under the inputs, each once; unfinished and unreadable folders go to
// res.excluded, second copies of a job to res.duplicates.
std::vector<RunData> LoadJobs(const ReportOptions& o, ReportResult& res) {
  if (o.inputs.empty()) throw InputError("", "DIR", "no run or sweep folder given");
  std::vector<fs::path> folders;
  for (const auto& in : o.inputs) {
    if (!fs::is_directory(in)) throw InputError(in.string(), "", "not a directory");
    Discover(in, 3, folders);
  }
  std::vector<RunData> runs;
  std::set<std::string> identities;
  for (const auto& d : folders) {
    const std::string status = FolderStatus(d);
    if (status != "finished") {
      res.excluded.push_back(d.string() + " (" + status + ")");
      continue;
    }
    RunData r = ReadJobIdentity(d);
    if (!identities.insert(JobIdentity(r)).second) {
      res.duplicates.push_back(d.string());
      continue;
    }
    std::string why;
    if (!LoadJob(r, &why)) {
      res.excluded.push_back(d.string() + " (" + why + ")");
      continue;
    }
    runs.push_back(std::move(r));
  }
  return runs;
}

struct ParamKeys {
  std::vector<std::string> all;      // every parameter key of any job, sorted
  std::vector<std::string> varying;  // those whose value differs between runs: they name groups
};

// Parameters that differ between runs name the groups; the others are common.
ParamKeys FindParamKeys(const std::vector<RunData>& runs) {
  ParamKeys keys;
  for (const auto& r : runs) {
    for (const auto& [k, v] : r.m.params) {
      if (std::find(keys.all.begin(), keys.all.end(), k) == keys.all.end()) keys.all.push_back(k);
    }
  }
  std::sort(keys.all.begin(), keys.all.end());
  for (const auto& k : keys.all) {
    std::set<std::string> vals;
    for (const auto& r : runs) {
      if (r.m.kind != "run") continue;
      auto it = r.m.params.find(k);
      vals.insert(it == r.m.params.end() ? std::string("\x01") : it->second);
    }
    if (vals.size() > 1) keys.varying.push_back(k);
  }
  return keys;
}

// Per run: the normalised areas, the object search and the group key; `notes` gathers what
// could not be measured.
void DeriveRunMetrics(std::vector<RunData>& runs, const ReportOptions& o,
                      std::vector<std::string>& notes) {
  // Normalisation of the areas: per world, the largest final cost / simulated time in the set.
  std::map<std::string, double> max_cost, max_time;
  for (const auto& r : runs) {
    if (r.m.kind != "run") continue;
    max_cost[r.m.world] = std::max(max_cost[r.m.world], r.curve.cost.back());
    max_time[r.m.world] = std::max(max_time[r.m.world], r.curve.sim_time.back());
  }
  std::map<std::string, Placements> placements;
  for (auto& r : runs) {
    if (r.m.kind != "run") continue;
    r.m.values["auc_cost"] = NormalisedArea(r.curve.cost, r.curve.coverage, max_cost[r.m.world]);
    r.m.values["auc_time"] =
        NormalisedArea(r.curve.sim_time, r.curve.coverage, max_time[r.m.world]);
    if (!placements.count(r.m.world)) {
      placements[r.m.world] =
          MakePlacements(r.m.world_file, r.m.world, o.placements, o.search_seed);
      if (!placements[r.m.world].note.empty()) {
        notes.push_back(r.m.world + ": " + placements[r.m.world].note);
      }
    }
    if (!r.has_first_seen) {
      notes.push_back(r.dir.string() + ": no first_seen_<i>.npy (an older run); no object search");
    }
    SearchMetrics(r, placements[r.m.world]);
    std::string g = r.m.world + "|" + r.m.planner + "|" + r.planner_spec;
    for (const auto& [k, v] : r.m.params) g += "|" + k + "=" + v;
    r.group = g;
  }
}

// Kind, then group, object, seed and folder: every table lists a group's runs together.
void SortJobs(std::vector<RunData>& runs) {
  std::sort(runs.begin(), runs.end(), [](const RunData& a, const RunData& b) {
    if (a.m.kind != b.m.kind) return a.m.kind < b.m.kind;
    if (a.group != b.group) return a.group < b.group;
    if (a.m.object != b.m.object) return a.m.object < b.m.object;
    if (a.m.seed != b.m.seed) return a.m.seed < b.m.seed;
    return a.m.folder < b.m.folder;
  });
}

struct Group {
  std::string world, planner, params_text, key, spec;
  std::vector<const RunData*> runs;
  bool identical = false;  // several runs, byte-identical steps.csv: the seeds varied nothing
};

// The runs' groups in the order of the sorted runs.
std::vector<Group> MakeGroups(const std::vector<RunData>& runs,
                              const std::vector<std::string>& varying) {
  std::vector<Group> groups;
  for (const auto& r : runs) {
    if (r.m.kind != "run") continue;
    if (groups.empty() || groups.back().key != r.group) {
      groups.push_back(
          {r.m.world, r.m.planner, ParamsText(r.m.params, varying), r.group, r.planner_spec, {}});
    }
    groups.back().runs.push_back(&r);
  }
  // Two external commands that give the same hello name are told apart by their text.
  std::map<std::string, std::set<std::string>> specs_of_name;
  for (const Group& g : groups) specs_of_name[g.world + "|" + g.planner].insert(g.spec);
  for (Group& g : groups) {
    if (!g.spec.empty() && specs_of_name[g.world + "|" + g.planner].size() > 1) {
      g.planner += " [" + g.spec + "]";
    }
  }
  for (Group& g : groups) {
    g.identical = g.runs.size() > 1;
    for (const RunData* r : g.runs) g.identical &= r->steps_csv == g.runs.front()->steps_csv;
  }
  return groups;
}

// Writes summary.csv (a group per row, mean and sd of every metric); returns the same as JSON.
json WriteSummaryCsv(const std::vector<Group>& groups, const fs::path& out) {
  const auto& names = ReportMetricNames();
  std::vector<std::string> header = {"world", "planner", "params", "runs", "seeds", "identical"};
  for (const auto& n : names) {
    header.push_back(n + "_mean");
    header.push_back(n + "_sd");
  }
  std::string csv = CsvRow(header) + "\n";
  json jgroups = json::array();
  for (const auto& g : groups) {
    // Appended piecewise: "literal" + std::string&& trips GCC 12's -Wrestrict false positive.
    std::string seeds;
    for (const auto* r : g.runs) {
      if (!seeds.empty()) seeds += ';';
      seeds += std::to_string(r->m.seed);
    }
    std::vector<std::string> row = {g.world,       g.planner,
                                    g.params_text, std::to_string(g.runs.size()),
                                    seeds,         g.identical ? "1" : "0"};
    json jg = {{"world", g.world},      {"planner", g.planner}, {"params", g.params_text},
               {"runs", g.runs.size()}, {"seeds", seeds},       {"identical", g.identical}};
    for (const auto& n : names) {
      std::vector<double> v;
      for (const auto* r : g.runs) v.push_back(r->m.values.at(n));
      const double mean = Mean(v), sd = Sd(v);
      row.push_back(Fmt(mean));
      row.push_back(Fmt(sd));
      jg[n] = {{"mean", std::isfinite(mean) ? json(mean) : json(nullptr)},
               {"sd", std::isfinite(sd) ? json(sd) : json(nullptr)}};
    }
    json folders = json::array();
    for (const auto* r : g.runs) folders.push_back(r->m.folder);
    jg["folders"] = folders;
    jgroups.push_back(jg);
    csv += CsvRow(row) + "\n";
  }
  WriteFileAtomic(out / "summary.csv", csv);
  return jgroups;
}

struct JobsJson {
  json runs = json::array();     // closed-loop runs with their curves
  json utility = json::array();  // utility jobs with their comparison.json
};

// A closed-loop run as report_data.json lists it: its values and its curves.
json RunJson(const RunData& r, const std::vector<std::string>& varying) {
  json params = json::object();
  for (const auto& [k, v] : r.m.params) params[k] = v;
  json vals = json::object();
  for (const auto& [k, v] : r.m.values) vals[k] = std::isfinite(v) ? json(v) : json(nullptr);
  return {{"folder", r.m.folder},
          {"world", r.m.world},
          {"planner", r.m.planner},
          {"seed", r.m.seed},
          {"params", params},
          {"params_text", ParamsText(r.m.params, varying)},
          {"group", r.group},
          {"values", vals},
          {"step", r.curve.step},
          {"coverage", r.curve.coverage},
          {"coverage_of_coverable", r.curve.coverage_of_coverable},
          {"sim_time", r.curve.sim_time},
          {"cost", r.curve.cost}};
}

// Writes report_runs.csv (a job per row); returns the jobs as JSON.
JobsJson WriteRunsCsv(const std::vector<RunData>& runs, const std::vector<std::string>& varying,
                      const fs::path& out) {
  std::vector<std::string> rh = {"kind", "world", "planner", "object", "seed", "params", "folder"};
  for (const auto& n : ReportMetricNames()) rh.push_back(n);
  for (const char* k : {"spearman", "pearson", "ig_spearman", "top10_overlap", "regret_relative"}) {
    rh.push_back(k);
  }
  std::string rcsv = CsvRow(rh) + "\n";
  JobsJson jobs;
  for (const auto& r : runs) {
    std::vector<std::string> row = {r.m.kind,
                                    r.m.world,
                                    r.m.planner,
                                    r.m.object,
                                    r.m.kind == "run" ? std::to_string(r.m.seed) : "",
                                    ParamsText(r.m.params, varying),
                                    r.m.folder};
    for (size_t i = 7; i < rh.size(); ++i) {
      auto it = r.m.values.find(rh[i]);
      row.push_back(it == r.m.values.end() ? "" : Fmt(it->second));
    }
    rcsv += CsvRow(row) + "\n";
    if (r.m.kind == "run") {
      jobs.runs.push_back(RunJson(r, varying));
    } else {
      jobs.utility.push_back({{"folder", r.m.folder},
                              {"world", r.m.world},
                              {"object", r.m.object},
                              {"comparison", r.comparison}});
    }
  }
  WriteFileAtomic(out / "report_runs.csv", rcsv);
  return jobs;
}

// The parameters every run shares (the keys that do not vary), with their value.
json CommonParams(const std::vector<RunData>& runs, const ParamKeys& keys) {
  json common = json::object();
  if (runs.empty()) return common;
  for (const auto& k : keys.all) {
    if (std::find(keys.varying.begin(), keys.varying.end(), k) != keys.varying.end()) continue;
    for (const auto& r : runs) {
      auto it = r.m.params.find(k);
      if (it != r.m.params.end()) {
        common[k] = it->second;
        break;
      }
    }
  }
  return common;
}

// The header of the groups' table; "coverage of coverable" and "spent cost" only where some
// run knows them.
std::vector<std::string> GroupTableHeader(bool any_coverable, bool any_spent) {
  std::vector<std::string> th = {"world",         "planner",          "params",
                                 "runs",          "final coverage",   "steps",
                                 "sim time [s]",  "travel cost",      "articulation cost",
                                 "plan ms/step",  "AUC cov-cost",     "AUC cov-time",
                                 "search: found", "search: time [s]", "search: steps"};
  if (any_spent) th.insert(th.begin() + 9, "spent cost");
  if (any_coverable) th.insert(th.begin() + 5, "coverage of coverable");
  return th;
}

// One row of the groups' table. Identical runs (and a single run) have no spread to show:
// their value alone; the runs column says which.
std::vector<std::string> GroupTableRow(const json& g, bool any_coverable, bool any_spent) {
  const auto& pm = GroupValue;
  const int n = g["runs"].get<int>();
  std::vector<std::string> cells = {
      g["world"].get<std::string>(),
      g["planner"].get<std::string>(),
      g["params"].get<std::string>(),
      std::to_string(n) + (g["identical"].get<bool>() ? " (identical)" : ""),
      pm(g, "final_coverage", 3),
      pm(g, "steps", 1),
      pm(g, "sim_time_s", 1),
      pm(g, "travel_cost", 3),
      pm(g, "articulation_cost", 3),
      pm(g, "plan_ms_per_step", 0),
      pm(g, "auc_cost", 3),
      pm(g, "auc_time", 3),
      pm(g, "search_found", 2),
      pm(g, "search_time_s", 1),
      pm(g, "search_step", 2)};
  if (any_spent) cells.insert(cells.begin() + 9, pm(g, "final_spent_cost", 3));
  if (any_coverable) cells.insert(cells.begin() + 5, pm(g, "final_coverage_of_coverable", 3));
  return cells;
}

// The groups' table (its cells in `table`), then a line per group whose seeds varied nothing.
std::string GroupTableMd(const json& jgroups, bool any_coverable, bool any_spent,
                         TableCells& table) {
  table.header = GroupTableHeader(any_coverable, any_spent);
  if (jgroups.empty()) return "";
  const std::vector<std::string>& th = table.header;
  std::ostringstream md;
  md << "| " << th[0];
  for (size_t i = 1; i < th.size(); ++i) md << " | " << th[i];
  md << " |\n|";
  for (size_t i = 0; i < th.size(); ++i) md << (i < 3 ? "---|" : "---:|");
  md << "\n";
  for (const auto& g : jgroups) {
    table.rows.push_back(GroupTableRow(g, any_coverable, any_spent));
    md << "|";
    for (const auto& c : table.rows.back()) md << " " << c << " |";
    md << "\n";
  }
  md << "\n";
  for (const auto& g : jgroups) {
    if (!g["identical"].get<bool>()) continue;
    md << "- " << g["world"].get<std::string>() << " / " << g["planner"].get<std::string>()
       << (g["params"] == "default" ? "" : " (" + g["params"].get<std::string>() + ")")
       << ": identical across " << g["runs"].get<int>() << " seeds (byte-identical steps.csv: "
       << "the seeds varied nothing; a sweep's variation: start or noise makes them differ)\n";
  }
  if (std::any_of(jgroups.begin(), jgroups.end(),
                  [](const json& g) { return g["identical"].get<bool>(); })) {
    md << "\n";
  }
  return md.str();
}

// The heuristic-quality table of the utility jobs (its cells in `rows`), their means and the
// table per object kind.
std::string UtilityTableMd(const json& jutil, const std::vector<RunData>& runs,
                           std::vector<std::vector<std::string>>& rows) {
  if (jutil.empty()) return "";
  std::ostringstream md;
  md << "## Heuristic quality (estimated Alg. 6 vs exhaustive Alg. 4 utility)\n\n"
     << "| world | object | cells | Spearman | Pearson | IG Spearman | top-10 overlap | regret "
        "(rel.) |\n|---|---|---:|---:|---:|---:|---:|---:|\n";
  for (const auto& u : jutil) {
    const json& c = u["comparison"];
    auto f = [&](const char* k, int d) {
      return c.contains(k) && c[k].is_number() ? Num(c[k].get<double>(), d) : std::string("n/a");
    };
    std::vector<std::string> cells = {u["world"].get<std::string>(),
                                      u["object"].is_string() ? u["object"].get<std::string>() : "",
                                      f("cells", 0),
                                      f("spearman", 3),
                                      f("pearson", 3),
                                      f("ig_spearman", 3),
                                      f("top10_overlap", 2),
                                      f("regret_relative", 3)};
    rows.push_back(cells);
    md << "|";
    for (const auto& x : cells) md << " " << x << " |";
    md << "\n";
  }
  std::vector<double> sp, pe;
  for (const auto& r : runs) {
    if (r.m.kind == "utility") {
      sp.push_back(r.m.values.at("spearman"));
      pe.push_back(r.m.values.at("pearson"));
    }
  }
  md << "\nMean over jobs: Spearman " << Fmt(Mean(sp), 3) << " ± " << Fmt(Sd(sp), 3) << ", Pearson "
     << Fmt(Mean(pe), 3) << " ± " << Fmt(Sd(pe), 3) << ".\n\n";
  md << KindTableMd(runs);
  return md.str();
}

// The definitions of the metrics, then the folders not counted and the notes.
std::string FootnotesMd(const ReportOptions& o, const ReportResult& res,
                        std::vector<std::string> notes) {
  std::ostringstream md;
  md << "Definitions (docs/experiments.md): coverage = observed / total ROI texels (coverage of "
        "coverable = observed / the coverable texels, where the runs know them); "
     << kCostLegend
     << "; the cost sums the chosen steps' travel, articulation and inflation terms, the spent "
        "cost is steps.csv's cum_spent_cost (no inflation term); AUC = area under coverage vs "
        "cumulative planned cost (resp. simulated time) up to the largest final cost (time) "
        "among the runs of the same world, divided by it; object search: "
     << o.placements << " target placements per world on random ROI texels (seed " << o.search_seed
     << "), found = fraction seen before the run ended, time/steps = mean over found ones.\n";
  if (!res.excluded.empty()) {
    md << "\nNot counted (unfinished):\n";
    for (const auto& e : res.excluded) md << "- " << e << "\n";
  }
  if (!res.duplicates.empty()) {
    md << "\nDuplicates (the same run found twice; the first is counted):\n";
    for (const auto& e : res.duplicates) md << "- " << e << "\n";
  }
  std::sort(notes.begin(), notes.end());
  notes.erase(std::unique(notes.begin(), notes.end()), notes.end());
  if (!notes.empty()) {
    md << "\nNotes:\n";
    for (const auto& n : notes) md << "- " << n << "\n";
  }
  return md.str();
}

// summary.md and the parts of it that report_data.json carries for the HTML.
struct Summary {
  std::string md;
  json common;
  TableCells table;                              // the groups' table
  TableCells reach;                              // cost and time to the coverable levels
  std::string reach_note;                        // what the reach table states
  std::vector<std::vector<std::string>> utable;  // the heuristic-quality table
};

Summary SummaryMd(const ReportOptions& o, const ReportResult& res, const std::vector<RunData>& runs,
                  const ParamKeys& keys, const json& jgroups, const JobsJson& jobs,
                  const std::vector<std::string>& notes) {
  Summary s;
  bool any_coverable = false, any_spent = false;
  for (const auto& g : jgroups) {
    any_coverable |= !g["final_coverage_of_coverable"]["mean"].is_null();
    any_spent |= !g["final_spent_cost"]["mean"].is_null();
  }
  std::ostringstream md;
  md << "# articover report\n\n"
     << res.runs << " finished runs in " << res.groups << " groups (mean ± sd across seeds)";
  if (res.utility_jobs) md << ", " << res.utility_jobs << " heuristic-quality jobs";
  md << ".\n\n";
  s.common = CommonParams(runs, keys);
  if (!s.common.empty()) {
    md << "Parameters common to all runs:";
    for (auto it = s.common.begin(); it != s.common.end(); ++it) {
      md << " `" << it.key() << "=" << it.value().get<std::string>() << "`";
    }
    md << ".\n\n";
  }
  md << GroupTableMd(jgroups, any_coverable, any_spent, s.table);
  if (any_coverable) {
    md << ReachTableMd(jgroups, any_spent, s.reach);
    s.reach_note = ReachNote(any_spent);
  }
  md << UtilityTableMd(jobs.utility, runs, s.utable);
  md << FootnotesMd(o, res, notes);
  s.md = md.str();
  return s;
}

// The first run with camera snapshots: up to 8 of them and its final top view, for the HTML.
json Snapshots(const std::vector<RunData>& runs) {
  std::error_code ec;
  for (const auto& r : runs) {
    if (r.m.kind != "run" || !fs::is_directory(r.dir / "snapshots")) continue;
    std::vector<std::string> files;
    for (const auto& e : fs::directory_iterator(r.dir / "snapshots", ec)) {
      const std::string n = e.path().filename().string();
      if (n.find("_camera.png") != std::string::npos) files.push_back(e.path().string());
    }
    std::sort(files.begin(), files.end());
    if (files.empty()) continue;
    if (files.size() > 8) files.resize(8);
    if (fs::exists(r.dir / "snapshots" / "final_top.png")) {
      files.push_back((r.dir / "snapshots" / "final_top.png").string());
    }
    return {{"folder", r.m.folder}, {"files", files}};
  }
  return json::array();
}

}  // namespace

ReportResult MakeReport(const ReportOptions& o) {
  ReportResult res;
  std::vector<RunData> runs = LoadJobs(o, res);
  const ParamKeys keys = FindParamKeys(runs);
  std::vector<std::string> notes;
  DeriveRunMetrics(runs, o, notes);
  SortJobs(runs);

  std::error_code ec;
  fs::create_directories(o.out_dir, ec);
  if (ec) throw InputError(o.out_dir.string(), "--out", "cannot create: " + ec.message());
  const fs::path out = o.out_dir;

  const std::vector<Group> groups = MakeGroups(runs, keys.varying);
  res.groups = int(groups.size());
  const json jgroups = WriteSummaryCsv(groups, out);
  res.files.push_back("summary.csv");
  const JobsJson jobs = WriteRunsCsv(runs, keys.varying, out);
  res.files.push_back("report_runs.csv");
  res.runs = int(jobs.runs.size());
  res.utility_jobs = int(jobs.utility.size());

  const Summary s = SummaryMd(o, res, runs, keys, jgroups, jobs, notes);
  WriteFileAtomic(out / "summary.md", s.md);
  res.files.push_back("summary.md");

  // ---- data for the plots and the HTML ----
  json data = {
      {"groups", jgroups},
      {"runs", jobs.runs},
      {"utility", jobs.utility},
      {"varying", keys.varying},
      {"common", s.common},
      {"table_header", s.table.header},
      {"table", s.table.rows},
      {"reach_table_header", s.reach.header},
      {"reach_table", s.reach.rows},
      {"reach_note", s.reach_note},
      {"utility_table", s.utable},
      {"summary_md", s.md},
      {"excluded", res.excluded},
      {"duplicates", res.duplicates},
      {"snapshots", Snapshots(runs)},
  };
  WriteFileAtomic(out / "report_data.json", data.dump(1) + "\n");
  res.files.push_back("report_data.json");
  if (o.plots) {
    RunPython(o, out / "report_data.json", out);
    res.files.push_back("report.html");
  }
  for (auto& r : runs) res.metrics.push_back(r.m);
  return res;
}

}  // namespace articover::experiments
