#include "articover/experiments/closed_loop.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <exception>
#include <fstream>
#include <limits>
#include <numbers>
#include <optional>

#include "articover/core/error.h"
#include "articover/core/image.h"
#include "articover/core/timer.h"
#include "articover/experiments/build_info.h"
#include "articover/experiments/npy.h"
#include "articover/experiments/run_log.h"
#include "articover/gpu/camera.h"
#include "articover/gpu/context.h"
#include "articover/gpu/costmap.h"
#include "articover/gpu/navigation.h"
#include "articover/gpu/occupancy.h"
#include "articover/gpu/scene_renderer.h"
#include "articover/gpu/shortest_path.h"
#include "articover/gpu/start_repair.h"
#include "articover/planner/approach.h"
#include "articover/planner/plan_json.h"

namespace articover::experiments {
namespace {

namespace fs = std::filesystem;
using Clock = SteadyClock;
using nlohmann::json;

double WrapAngle(double a) { return std::atan2(std::sin(a), std::cos(a)); }

// ---- signals ----
volatile std::sig_atomic_t g_stop_signal = 0;

extern "C" void OnStopSignal(int sig) {
  g_stop_signal = sig;
  std::signal(sig, SIG_DFL);  // a second signal of the same kind acts at once
}

// ---- execution paths ----

// ---- snapshots ----

void DrawDisc(Image& img, double cx, double cy, double r, std::array<uint8_t, 3> c) {
  const int x0 = int(std::floor(cx - r)), x1 = int(std::ceil(cx + r));
  const int y0 = int(std::floor(cy - r)), y1 = int(std::ceil(cy + r));
  for (int y = std::max(0, y0); y <= std::min(img.height - 1, y1); ++y) {
    for (int x = std::max(0, x0); x <= std::min(img.width - 1, x1); ++x) {
      if ((x + 0.5 - cx) * (x + 0.5 - cx) + (y + 0.5 - cy) * (y + 0.5 - cy) <= r * r) {
        uint8_t* p = img.pixel(x, y);
        p[0] = c[0], p[1] = c[1], p[2] = c[2], p[3] = 255;
      }
    }
  }
}

void DrawLine(Image& img, Eigen::Vector2d a, Eigen::Vector2d b, double width,
              std::array<uint8_t, 3> c) {
  const double len = (b - a).norm();
  const int n = std::max(1, int(std::ceil(len)));
  for (int i = 0; i <= n; ++i) {
    const Eigen::Vector2d p = a + (b - a) * (double(i) / n);
    DrawDisc(img, p.x(), p.y(), 0.5 * width, c);
  }
}

struct TopView {
  Iso3 X_WC = Iso3::Identity();
  CameraIntrinsics intrinsics;
};

// A camera high above the world's bounds looking straight down, image x = world +X, image up =
// world +Y, framing the bounds at floor level with 8 % margin.
TopView MakeTopView(const World& world, int width, int height) {
  TopView v;
  v.intrinsics.width = width;
  v.intrinsics.height = height;
  v.intrinsics.fov_h_rad = 60.0 * std::numbers::pi / 180.0;
  AlignedBox3 b = world.Bounds();
  for (const auto& r : world.reachable) {
    if (r.kind != ReachableSurface::Kind::kPlane) continue;
    b.extend(Vec3(r.region.min().x(), r.region.min().y(), world.floor_z));
    b.extend(Vec3(r.region.max().x(), r.region.max().y(), world.floor_z));
  }
  if (b.isEmpty()) b = AlignedBox3(Vec3(-1, -1, 0), Vec3(1, 1, 1));
  const Vec3 c = b.center();
  const double hx = 0.5 * b.sizes().x(), hy = 0.5 * b.sizes().y();
  const double d = 1.08 * std::max(hx / std::tan(0.5 * v.intrinsics.fov_h_rad),
                                   hy / std::tan(0.5 * v.intrinsics.fov_v_rad()));
  const double z = std::max(world.floor_z + d, b.max().z() + 0.5);
  v.intrinsics.near_m = 0.1;
  v.intrinsics.far_m = z - world.floor_z + 1.0;
  v.X_WC = gpu::CameraPoseYawPitch(Vec3(c.x(), c.y(), z), 0.5 * std::numbers::pi,
                                   0.5 * std::numbers::pi);
  return v;
}

Image RenderTop(gpu::SceneRenderer& renderer, const World& world, const TopView& view,
                const WorldState& state, const CoverageState& coverage,
                const std::vector<Vec2>& trail) {
  Image img = renderer.Render(state, coverage, view.X_WC, view.intrinsics);
  auto px = [&](const Vec2& p) {
    return gpu::ProjectToPixel(view.X_WC, view.intrinsics, Vec3(p.x(), p.y(), world.floor_z));
  };
  for (size_t i = 1; i < trail.size(); ++i) {
    auto a = px(trail[i - 1]), b = px(trail[i]);
    if (a && b) DrawLine(img, *a, *b, 3.0, {255, 215, 0});
  }
  const Vec2 base(state.base.x, state.base.y);
  auto c = px(base);
  auto rim = px(base + Vec2(world.robot.footprint_radius_m, 0.0));
  const double cam_yaw = state.base.yaw + state.camera_pan_rad;
  auto head =
      px(base + 2.0 * world.robot.footprint_radius_m * Vec2(std::cos(cam_yaw), std::sin(cam_yaw)));
  if (c && rim) {
    DrawDisc(img, c->x(), c->y(), std::max(3.0, (*rim - *c).norm()), {40, 90, 230});
    if (head) DrawLine(img, *c, *head, 3.0, {255, 255, 255});
  }
  return img;
}

// ---- rows ----

std::string Joined(const std::vector<std::string>& v, const char* sep) {
  std::string s;
  for (size_t i = 0; i < v.size(); ++i) s += (i ? sep : "") + v[i];
  return s;
}

std::vector<std::string> CsvRowOf(const StepRecord& r) {
  std::vector<std::string> objects, targets, achieved;
  bool art_blocked = false;
  for (const auto& m : r.moves) {
    objects.push_back(m.name);
    targets.push_back(Num(m.p_target, 4));
    achieved.push_back(Num(m.p_achieved, 4));
    art_blocked = art_blocked || m.blocked;
  }
  const planner::Candidate& c = r.plan.chosen;
  const bool p = !r.initial;
  auto opt = [&](double v, int dec) { return p ? Num(v, dec) : std::string(); };
  return {std::to_string(r.step),
          r.initial ? "initial" : "step",
          Num(r.sim_time_s, 4),
          Num(r.sim_approach_s, 4),
          Num(r.sim_articulate_s, 4),
          Num(r.sim_drive_s, 4),
          Num(r.sim_camera_s, 4),
          Joined(objects, ";"),
          Joined(targets, ";"),
          Joined(achieved, ";"),
          art_blocked ? "1" : "0",
          opt(c.base.x, 4),
          opt(c.base.y, 4),
          opt(c.base.yaw, 4),
          Num(r.achieved.base.x, 4),
          Num(r.achieved.base.y, 4),
          Num(r.achieved.base.yaw, 4),
          Num(r.camera_yaw_rad, 4),
          Num(r.achieved.camera_tilt_rad, 4),
          Num(r.achieved.camera_height_m, 4),
          opt(r.path_planned_m, 4),
          Num(r.path_driven_m, 4),
          Num(r.approach_driven_m, 4),
          r.path_source,
          r.initial ? "" : (r.drive_reached ? "1" : "0"),
          opt(c.ig_estimated, 1),
          p ? std::to_string(c.ig_confirmed) : "",
          std::to_string(r.ig_achieved),
          Num(r.coverage, 6),
          std::to_string(r.observed_texels),
          r.coverable_texels > 0 ? std::to_string(r.coverable_texels) : "",
          r.coverable_texels > 0 ? Num(r.coverage_of_coverable, 6) : "",
          r.outside_bound_texels >= 0 ? std::to_string(r.outside_bound_texels) : "",
          opt(c.cost.travel, 6),
          opt(c.cost.articulation, 6),
          opt(c.cost.inflation, 6),
          Num(r.cum_travel_cost, 6),
          Num(r.cum_articulation_cost, 6),
          Num(r.cum_inflation_cost, 6),
          Num(r.cum_driven_m, 4),
          Num(r.cost_spent, 6),
          Num(r.cum_spent_cost, 6),
          opt(c.utility, 6),
          p ? c.mode : "",
          r.blocked ? "1" : "0",
          Joined(r.events, " | ")};
}

std::vector<std::string> TimingsRowOf(const StepRecord& r) {
  std::vector<std::string> stages;
  for (const auto& [name, ms] : r.plan.timings_ms) stages.push_back(name + "=" + Num(ms, 3));
  return {std::to_string(r.step),    Num(r.plan_wall_ms, 3),     Num(r.execute_wall_ms, 3),
          Num(r.observe_wall_ms, 3), Num(r.snapshot_wall_ms, 3), Num(r.step_wall_ms, 3),
          Joined(stages, ";")};
}

// The step's execution at Eq. 1's prices (StepRecord::cost_spent): the metres the simulation
// drove and the articulations it achieved, whatever route or opening the planner priced.
double SpentCost(const World& world, const StepRecord& r) {
  double articulation = 0.0;
  for (const ObjectMove& m : r.moves) {
    articulation += world.objects[size_t(m.object)].cost(m.p_before, m.p_achieved);
  }
  return world.costs.travel_cost_per_m * (r.approach_driven_m + r.path_driven_m) + articulation;
}

// ---- resume (docs/reliability.md, "Resume") ----

// The achieved state exactly as steps.jsonl records it (doubles round-trip through JSON).
json AchievedJson(const StepRecord& r) {
  return {{"articulation", r.achieved.articulation},
          {"base", ToJson(r.achieved.base)},
          {"camera_pan_rad", r.achieved.camera_pan_rad},
          {"camera_tilt_rad", r.achieved.camera_tilt_rad},
          {"camera_height_m", r.achieved.camera_height_m},
          {"camera_yaw_rad", r.camera_yaw_rad}};
}

// A number of a logged plan; JSON writes non-finite doubles as null.
double JNum(const json& j) {
  return j.is_number() ? j.get<double>() : std::numeric_limits<double>::quiet_NaN();
}

// The parts of a logged StepPlan (planner::ToJson) that executing and logging the step use.
// Every other field is the planner's report and stays in steps.jsonl as written.
planner::StepPlan PlanFromJson(const json& j, const World& world) {
  planner::StepPlan p;
  p.planner = j.at("planner").get<std::string>();
  p.step_index = j.at("step_index").get<int>();
  p.seed = j.at("seed").get<uint64_t>();
  p.stop = j.at("stop").get<bool>();
  p.stop_reason = j.at("stop_reason").get<std::string>();
  for (const auto& v : j.at("path_m")) p.path_m.emplace_back(JNum(v.at(0)), JNum(v.at(1)));
  p.path_length_m = JNum(j.at("path_length_m"));
  p.grid_path_length_m = JNum(j.at("grid_path_length_m"));
  p.ompl_status = j.at("ompl_status").get<std::string>();
  p.events = j.at("events").get<std::vector<std::string>>();
  p.counts_for_no_progress = j.value("counts_for_no_progress", true);
  const json& c = j.at("chosen");
  planner::Candidate& k = p.chosen;
  k.mode = c.at("mode").get<std::string>();
  for (const auto& o : c.at("objects")) k.objects.push_back(o.at("index").get<int>());
  const json& art = c.at("articulation");
  if (!art.empty()) {
    for (const ArticulatedObject& obj : world.objects)
      k.articulation.push_back(JNum(art.at(obj.name)));
  }
  k.opening = JNum(c.at("opening"));
  k.base = Pose2{JNum(c.at("base").at("x_m")), JNum(c.at("base").at("y_m")),
                 JNum(c.at("base").at("yaw_rad"))};
  k.camera_height_m = JNum(c.at("camera_height_m"));
  k.camera_yaw_rad = JNum(c.at("camera_yaw_rad"));
  k.camera_pitch_rad = JNum(c.at("camera_pitch_rad"));
  k.ig_estimated = JNum(c.at("ig_estimated"));
  k.ig_confirmed = c.at("ig_confirmed").get<int64_t>();
  k.gain_utility = JNum(c.at("gain_utility"));
  k.path_cost_m = JNum(c.at("path_cost_m"));
  k.cost.inflation = JNum(c.at("cost").at("inflation"));
  k.cost.travel = JNum(c.at("cost").at("travel"));
  k.cost.articulation = JNum(c.at("cost").at("articulation"));
  k.utility = JNum(c.at("utility"));
  return p;
}

// The fields of one CSV row (the inverse of CsvRow for our own rows).
std::vector<std::string> SplitCsvRow(const std::string& row) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (size_t i = 0; i < row.size(); ++i) {
    const char ch = row[i];
    if (quoted) {
      if (ch == '"' && i + 1 < row.size() && row[i + 1] == '"') {
        out.back().push_back('"');
        ++i;
      } else if (ch == '"') {
        quoted = false;
      } else {
        out.back().push_back(ch);
      }
    } else if (ch == '"') {
      quoted = true;
    } else if (ch == ',') {
      out.emplace_back();
    } else {
      out.back().push_back(ch);
    }
  }
  return out;
}

// What a killed run left in its folder: the finished steps (steps.csv is the commit record; the
// other logs are cut to it) and the manifest it was started with.
struct ResumeLog {
  json manifest;
  bool has_header = false;            // steps.csv has its header (else: start from scratch)
  std::vector<std::string> csv_rows;  // finished steps' rows, header excluded
  std::vector<json> jsonl;            // their steps.jsonl lines
  size_t timings_rows = 0;            // timings.csv data rows to keep
};

ResumeLog ReadResumeLog(const fs::path& out, bool observe_initial) {
  ResumeLog log;
  const fs::path mpath = out / "manifest.json";
  const std::string ms = mpath.string();
  if (!fs::exists(mpath)) {
    throw InputError(ms, "", "does not exist: --resume needs the folder of a started run");
  }
  {
    std::ifstream in(mpath, std::ios::binary);
    try {
      log.manifest = json::parse(in);
    } catch (const std::exception& e) {
      throw InputError(ms, "", std::string("not valid JSON: ") + e.what());
    }
  }
  if (!log.manifest.is_object() || log.manifest.value("format", "") != "articover-run/1") {
    throw InputError(ms, "format", "not an articover-run/1 manifest");
  }
  const std::string status = log.manifest.value("status", "");
  if (status == "finished" || fs::exists(out / "FINISHED")) {
    throw InputError(ms, "status", "the run has finished; there is nothing to resume");
  }
  const fs::path csv_path = out / "steps.csv";
  const std::vector<std::string> csv = ReadCompleteLines(csv_path);
  if (csv.empty()) return log;  // killed before the header: nothing finished
  if (csv[0] != CsvRow(StepsCsvColumns())) {
    throw InputError(csv_path.string(), "line 1",
                     "the header differs from this binary's steps.csv columns");
  }
  log.has_header = true;
  log.csv_rows.assign(csv.begin() + 1, csv.end());
  const std::vector<std::string> lines = ReadCompleteLines(out / "steps.jsonl");
  const std::string jpath = (out / "steps.jsonl").string();
  if (lines.size() < log.csv_rows.size()) {
    throw InputError(jpath, "",
                     "has " + std::to_string(lines.size()) + " complete lines but " +
                         "steps.csv has " + std::to_string(log.csv_rows.size()) +
                         " rows (the JSON line is written first)");
  }
  int expect = observe_initial ? 0 : 1;
  for (size_t k = 0; k < log.csv_rows.size(); ++k, ++expect) {
    const std::string where = "line " + std::to_string(k + 2);
    const std::vector<std::string> f = SplitCsvRow(log.csv_rows[k]);
    if (f.size() != StepsCsvColumns().size() || f[0] != std::to_string(expect)) {
      throw InputError(csv_path.string(), where,
                       "expected the row of step " + std::to_string(expect) + " with " +
                           std::to_string(StepsCsvColumns().size()) + " columns");
    }
    json j;
    try {
      j = json::parse(lines[k]);
    } catch (const std::exception& e) {
      throw InputError(jpath, "line " + std::to_string(k + 1),
                       std::string("not valid JSON: ") + e.what());
    }
    if (!j.is_object() || j.value("step", -1) != expect) {
      throw InputError(jpath, "line " + std::to_string(k + 1),
                       "expected the line of step " + std::to_string(expect));
    }
    log.jsonl.push_back(std::move(j));
  }
  const std::vector<std::string> timings = ReadCompleteLines(out / "timings.csv");
  log.timings_rows = timings.empty() ? 0 : std::min(timings.size() - 1, log.csv_rows.size());
  return log;
}

json JsonOf(const World& world, const StepRecord& r) {
  json moves = json::array();
  for (const auto& m : r.moves) {
    moves.push_back({{"object", m.object},
                     {"name", m.name},
                     {"p_before", m.p_before},
                     {"p_target", m.p_target},
                     {"p_achieved", m.p_achieved},
                     {"reached", m.reached},
                     {"blocked", m.blocked},
                     {"blocked_by", m.blocked_by},
                     {"manipulation_pose",
                      m.has_manipulation_pose ? ToJson(m.manipulation_pose) : json(nullptr)},
                     {"approach_path", m.approach_path},
                     {"approach_reached", m.approach_reached},
                     {"approach_driven_m", m.approach_driven_m},
                     {"approach_sim_s", m.approach_sim_s},
                     {"articulate_sim_s", m.articulate_sim_s}});
  }
  json path = json::array();
  for (const auto& v : r.path_executed_m) path.push_back({v.x(), v.y()});
  json j = {
      {"step", r.step},
      {"initial", r.initial},
      {"plan", r.initial ? json(nullptr) : planner::ToJson(r.plan, world)},
      {"execution",
       {{"moves", moves},
        {"path_source", r.path_source},
        {"path_executed_m", path},
        {"path_driven_m", r.path_driven_m},
        {"cost_spent", r.cost_spent},
        {"cum_spent_cost", r.cum_spent_cost},
        {"drive_reached", r.drive_reached},
        {"drive_blocked", r.drive_blocked},
        {"drive_blocked_by", r.drive_blocked_by},
        {"achieved", AchievedJson(r)},
        {"sim_time_s", r.sim_time_s},
        {"sim_phase_s",
         {{"approach", r.sim_approach_s},
          {"articulate", r.sim_articulate_s},
          {"drive", r.sim_drive_s},
          {"camera", r.sim_camera_s}}},
        {"blocked", r.blocked},
        {"events", r.events}}},
      {"observation",
       {{"ig_achieved", r.ig_achieved},
        {"observed_texels", r.observed_texels},
        {"coverage", r.coverage},
        {"coverable_texels", r.coverable_texels > 0 ? json(r.coverable_texels) : json(nullptr)},
        {"coverage_of_coverable",
         r.coverable_texels > 0 ? json(r.coverage_of_coverable) : json(nullptr)},
        {"outside_bound_texels",
         r.outside_bound_texels >= 0 ? json(r.outside_bound_texels) : json(nullptr)}}},
      {"wall_ms",
       {{"plan", r.plan_wall_ms},
        {"execute", r.execute_wall_ms},
        {"observe", r.observe_wall_ms},
        {"snapshot", r.snapshot_wall_ms},
        {"step", r.step_wall_ms}}}};
  return j;
}

// Observed ROI texels that the coverable mask holds.
int64_t CountInside(const CoverageState& observed, const CoverageState& mask, const World& world) {
  int64_t n = 0;
  for (size_t i = 0; i < world.rois.size(); ++i) {
    const std::vector<uint8_t>& o = observed.observed[i];
    const std::vector<uint8_t>& m = mask.observed[i];
    const std::vector<uint8_t>& roi = world.rois[i].texel_mask;
    for (size_t k = 0; k < roi.size(); ++k) n += (roi[k] && o[k] && m[k]) ? 1 : 0;
  }
  return n;
}

// Texels of mask that are ROI texels.
int64_t CountMask(const CoverageState& mask, const World& world) {
  int64_t n = 0;
  for (size_t i = 0; i < world.rois.size(); ++i) {
    for (size_t k = 0; k < world.rois[i].texel_mask.size(); ++k) {
      n += (world.rois[i].texel_mask[k] && mask.observed[i][k]) ? 1 : 0;
    }
  }
  return n;
}

// The texels that coverage:F and min_gain_fraction refer to: the coverable ones when known.
int64_t CoverageBase(const ClosedLoopOptions& opt, int64_t total) {
  return opt.coverable_texels > 0 ? opt.coverable_texels : total;
}

// The run options that decide the outcome, checked before anything runs.
void ValidateLoopOptions(const ClosedLoopOptions& opt, const World& world) {
  if (opt.max_steps < 0) throw InputError("", "--max-steps", "must be >= 0");
  if (!(opt.max_wall_s >= 0.0)) throw InputError("", "--max-wall-s", "must be >= 0");
  CheckMinGainFraction(opt.min_gain_fraction);
  CheckVariation(opt.variation);
  const int64_t total = world.TotalRoiTexels();
  if (opt.coverable_texels < -1 || opt.coverable_texels > total) {
    throw InputError("", "coverable_texels",
                     "must be -1 (unknown) or in [0, " + std::to_string(total) +
                         "] (the world's ROI texels), got " + std::to_string(opt.coverable_texels));
  }
  if (!opt.coverable_mask.observed.empty()) {
    const std::vector<std::vector<uint8_t>>& m = opt.coverable_mask.observed;
    bool shaped = m.size() == world.rois.size();
    for (size_t i = 0; shaped && i < m.size(); ++i) {
      shaped = m[i].size() == world.rois[i].texel_mask.size();
    }
    if (!shaped) {
      throw InputError("", "coverable_mask", "does not have the layout of the world's ROI masks");
    }
    if (CountMask(opt.coverable_mask, world) != opt.coverable_texels) {
      throw InputError("", "coverable_texels",
                       "must equal the texel count of coverable_mask (" +
                           std::to_string(CountMask(opt.coverable_mask, world)) + "), got " +
                           std::to_string(opt.coverable_texels));
    }
  }
  if (opt.stop.StopsOnNegativeUtility() != opt.planner_params.stop_on_negative_utility) {
    throw InputError("", "--stop",
                     "the rule '" + opt.stop.ToString() + "' needs the planner's " +
                         "stop_on_negative_utility " +
                         (opt.stop.StopsOnNegativeUtility() ? "on" : "off") +
                         " (only the rule 'utility' stops on U < 0)");
  }
}

// What the loop's rules and the variation make of the options: recorded under "loop" in the
// manifest (and compared on --resume).
json LoopJson(const ClosedLoopOptions& opt, const World& world, const WorldState& start) {
  const int64_t total = world.TotalRoiTexels();
  const bool known = opt.coverable_texels > 0;
  return {{"max_steps", opt.max_steps},
          {"max_no_gain_steps", opt.max_no_gain_steps},
          {"min_gain_fraction", opt.min_gain_fraction},
          {"min_gain_texels", opt.min_gain_fraction * double(CoverageBase(opt, total))},
          {"stop", opt.stop.ToString()},
          {"coverable_texels", known ? json(opt.coverable_texels) : json(nullptr)},
          {"coverage_basis",
           known ? "coverable texels" : "total ROI texels (the coverable count is unknown)"},
          {"bound", opt.bound},
          {"variation", opt.variation},
          {"start_pose", ToJson(start.base)},
          {"max_wall_s", opt.max_wall_s},
          {"observe_initial", opt.observe_initial},
          {"snapshots", opt.snapshots},
          {"snapshot_width_px", opt.snapshot_width_px},
          {"snapshot_height_px", opt.snapshot_height_px},
          {"execution_paths",
           "planner path when nothing is articulated; otherwise the CPU grid shortest path "
           "(cpu-edt costmap + cpu-dial) in the current state, straight segment when the grid "
           "has none"}};
}

// The stop of the rules coverage:F and budget:C after the last logged step ("" = go on).
std::string RuleStopReason(const ClosedLoopOptions& opt, int64_t total, int64_t observed,
                           double cum_cost) {
  const StopRule& r = opt.stop;
  if (r.kind == StopRule::Kind::kCoverage) {
    const int64_t base = CoverageBase(opt, total);
    if (base > 0 && double(observed) >= r.value * double(base)) {
      return "coverage " + Num(double(observed) / double(base), 4) + " of the " +
             (opt.coverable_texels > 0 ? "coverable" : "total") + " texels reached (" +
             r.ToString() + ")";
    }
  } else if (r.kind == StopRule::Kind::kBudget && cum_cost >= r.value) {
    return "budget reached: cumulative cost " + Num(cum_cost, 4) + " (" + r.ToString() + ")";
  }
  return "";
}

// The planner's step counter and memory after the replayed steps of a resumed run.
void RestorePlanner(planner::Planner& planner, const std::vector<StepRecord>& replayed) {
  int next_step_index = -1;
  for (const StepRecord& rec : replayed) {
    if (rec.initial) continue;
    planner.Replay(rec.plan);
    next_step_index = rec.plan.step_index + 1;
  }
  if (next_step_index >= 0) planner.SetStepIndex(next_step_index);
}

}  // namespace

const std::vector<std::string>& StepsCsvColumns() {
  static const std::vector<std::string> kColumns = {"step",
                                                    "kind",
                                                    "sim_time_s",
                                                    "sim_approach_s",
                                                    "sim_articulate_s",
                                                    "sim_drive_s",
                                                    "sim_camera_s",
                                                    "objects",
                                                    "opening_target",
                                                    "opening_achieved",
                                                    "articulation_blocked",
                                                    "viewpoint_x_m",
                                                    "viewpoint_y_m",
                                                    "viewpoint_yaw_rad",
                                                    "base_x_m",
                                                    "base_y_m",
                                                    "base_yaw_rad",
                                                    "camera_yaw_rad",
                                                    "camera_pitch_rad",
                                                    "camera_height_m",
                                                    "path_planned_m",
                                                    "path_driven_m",
                                                    "approach_driven_m",
                                                    "path_source",
                                                    "drive_reached",
                                                    "ig_estimated",
                                                    "ig_confirmed",
                                                    "ig_achieved",
                                                    "coverage",
                                                    "observed_texels",
                                                    "coverable_texels",
                                                    "coverage_of_coverable",
                                                    "outside_bound_texels",
                                                    "cost_travel",
                                                    "cost_articulation",
                                                    "cost_inflation",
                                                    "cum_travel_cost",
                                                    "cum_articulation_cost",
                                                    "cum_inflation_cost",
                                                    "cum_driven_m",
                                                    "cost_spent",
                                                    "cum_spent_cost",
                                                    "utility",
                                                    "mode",
                                                    "blocked",
                                                    "events"};
  return kColumns;
}

const std::vector<std::string>& TimingsCsvColumns() {
  static const std::vector<std::string> kColumns = {
      "step",         "plan_wall_ms",     "execute_wall_ms", "observe_wall_ms", "snapshot_wall_ms",
      "step_wall_ms", "planner_stages_ms"};
  return kColumns;
}

void InstallStopSignalHandlers() {
  g_stop_signal = 0;
  struct sigaction sa {};
  sa.sa_handler = OnStopSignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART needed: the loop polls the flag between steps
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

bool StopSignalReceived() { return g_stop_signal != 0; }
int StopSignalNumber() { return int(g_stop_signal); }

namespace {

// The observation camera: the options' optics completed from the robot camera, in the planner's
// sensing model (one model for estimates and observation, docs/observation.md).
gpu::InfoGainParams ObservationParams(const World& world, const ClosedLoopOptions& opt) {
  gpu::InfoGainParams obs = opt.observation;
  const gpu::InfoGainParams model = planner::ObservationModel(opt.planner_params);
  obs.mode = model.mode;
  obs.max_incidence_deg = model.max_incidence_deg;
  if (obs.width_px == 0) obs.width_px = world.robot.camera.width;
  if (obs.height_px == 0) obs.height_px = world.robot.camera.height;
  return obs.Resolve(world);
}

json ObservationJson(const gpu::InfoGainParams& obs) {
  return {{"backend", "gles"},
          {"width_px", obs.width_px},
          {"height_px", obs.height_px},
          {"fov_h_rad", obs.fov_h_rad},
          {"fov_v_rad", obs.fov_v_rad},
          {"near_m", obs.near_m},
          {"far_m", obs.far_m},
          {"ig_mode", gpu::IgModeName(obs.mode)},
          {"max_incidence_deg", obs.max_incidence_deg},
          {"occlusion_abs_m", obs.occlusion_abs_m},
          {"occlusion_rel", obs.occlusion_rel}};
}

// A resumed run must be the run that was started: every parameter that decides what happens is
// compared with the manifest the run was started with; the resume is recorded in `manifest`.
void CheckAndRecordResume(json& manifest, const json& old, const fs::path& out,
                          const ClosedLoopOptions& opt, const std::string& start_time,
                          size_t steps_replayed) {
  const std::string mpath = (out / "manifest.json").string();
  auto same = [&](const json::json_pointer& ptr, const std::string& label) {
    json want = old.contains(ptr) ? old.at(ptr) : json();
    // Compared as written (non-finite numbers become null in the file). The world's "source"
    // is the path as typed (relative to the first run's directory); the CLI resumes with the
    // absolute path recorded next to it.
    json have = json::parse(manifest.at(ptr).dump());
    if (want.is_object() && have.is_object()) want.erase("source"), have.erase("source");
    if (want != have) {
      std::string detail =
          "the run was started with " + want.dump() + ", this resume has " + have.dump();
      if (detail.size() > 600) detail = "differs from the value the run was started with";
      throw InputError(mpath, label, detail);
    }
  };
  same("/world/effective"_json_pointer, "world");
  same("/planner/name"_json_pointer, "planner.name");
  same("/planner/params"_json_pointer, "planner.params");
  same("/seed"_json_pointer, "seed");
  same("/simulation"_json_pointer, "simulation");
  same("/manipulation"_json_pointer, "manipulation");
  same("/observation"_json_pointer, "observation");
  same("/loop"_json_pointer, "loop");
  manifest["start_time_utc"] = old.value("start_time_utc", json());
  manifest["command_line"] = old.value("command_line", json::array());
  json resumes = old.value("resumes", json::array());
  json entry = {{"time_utc", start_time},
                {"command_line", opt.command_line},
                {"previous_status", old.value("status", "")},
                {"steps_replayed", steps_replayed},
                {"git_revision", GetBuildInfo().git_revision}};
  if (old.contains("build") && old["build"] != manifest["build"]) {
    entry["warning"] = "the run was started by another build (" + old["build"].dump() +
                       "); the replayed steps are verified, the new ones may differ";
  }
  resumes.push_back(entry);
  manifest["resumes"] = resumes;
}

// Which fallbacks this context leads to: the features ARTICOVER_GL_DISABLE forced off and the
// backends the navigation pipeline's "auto" policy (the planner's) picks here, with its
// reasons, so that a run on a driver without compute or transform feedback says so.
void RecordContext(json& manifest, gpu::GlContext& gl, const World& world, const WorldState& s0) {
  const gpu::Capabilities& caps = gl.caps();
  json nav_json;
  try {
    gpu::Navigator nav(&gl, world);
    const gpu::NavigationMaps nm =
        nav.Compute(s0, Eigen::Vector2d(s0.base.x, s0.base.y), gpu::SourceMode::kSnap);
    nav_json = {{"occupancy_backend", nm.occupancy_backend},
                {"distance_backend", nm.distance_backend},
                {"distance_reason", nm.distance_reason},
                {"path_backend", nm.path_backend},
                {"path_reason", nm.backend_reason}};
  } catch (const std::exception& e) {
    nav_json = {{"error", e.what()}};
  }
  manifest["gl"]["forced_off"] = caps.forced_off;
  manifest["gl"]["features"] = {{"compute", caps.compute},
                                {"image_load_store", caps.image_load_store},
                                {"atomic_counters", caps.atomic_counters},
                                {"geometry_shader", caps.geometry_shader},
                                {"transform_feedback", caps.transform_feedback},
                                {"geometry_image_access", caps.geometry_image_access},
                                {"max_texture_size", caps.max_texture_size}};
  manifest["gl"]["navigation"] = nav_json;
}

// One run of the loop: the run's files and state, and the units a step is made of. The manifest
// is rewritten atomically at the start, after every step and at the end.
class LoopRun {
 public:
  /// `planner` may be null for a stepwise run (ClosedLoopSession): Run() needs it.
  LoopRun(const World& world, gpu::GlContext& gl, planner::Planner* planner,
          const ClosedLoopOptions& opt);
  ClosedLoopResult Run();

  // The stepwise run: Begin, then (StopBeforePlan, RunPlan)*, then End. Run() is exactly that
  // with the planner's plans.
  void Begin();
  bool StopBeforePlan(int step);  // sets result_'s status and reason when the run ends here
  /// Executes, observes and logs a plan that does not stop (StepPlan::stop false).
  const StepRecord& RunPlan(StepRecord rec, Clock::time_point t_step);
  /// Writes the masks and the final manifest with this status and reason.
  void End(const std::string& status, const std::string& reason);
  /// The manifest says "failed" with this error (the logs keep every finished step).
  void Fail(const std::string& error);
  const ClosedLoopResult& result() const { return result_; }
  int next_step() const { return next_step_; }
  WorldState SimState() const;

 private:
  void StartManifest();
  void OpenLogs();
  void StartSimulation();
  void Replay();
  void Replan(int step, const json& logged, const std::string& jpath);
  void ObserveInitial();
  bool PlanAndRun(int step);  // false when the planner stopped
  planner::LoopContext Context(int step) const;
  void Finish(const std::string& error = "");  // error: the manifest's (planner_failed)
  void FinishManifest(const std::string& status, const std::string& error);
  void WriteMasks();

  void Execute(StepRecord& rec);
  void Articulate(StepRecord& rec, int obj);
  void DriveToViewpoint(StepRecord& rec);
  void PointCamera(StepRecord& rec);
  void AddExecution(StepRecord& rec, const ExecutionResult& r, bool trail);
  void Observe(StepRecord& rec);
  void LogStep(StepRecord& rec, Clock::time_point t_step);
  void PrintProgress(const StepRecord& rec);

  bool NoGain(const StepRecord& rec) const {
    return rec.ig_achieved <= 0 || double(rec.ig_achieved) < min_gain_texels_;
  }
  // A step that gained resets the no-progress count; one without gain adds to it unless the
  // planner marked it as part of a schedule that ends by itself.
  void CountProgress(const StepRecord& rec) {
    if (!NoGain(rec)) {
      no_gain_steps_ = 0;
    } else if (rec.plan.counts_for_no_progress) {
      ++no_gain_steps_;
    }
  }
  bool StopRequested() const {
    return StopSignalReceived() || (opt_.stop_requested && opt_.stop_requested());
  }

  const World& world_;
  gpu::GlContext& gl_;
  planner::Planner* planner_;
  const ClosedLoopOptions& opt_;
  const Clock::time_point t_start_ = Clock::now();
  const std::string start_time_ = UtcNowIso8601();
  SimulationParams sim_params_;
  WorldState start_state_;
  gpu::InfoGainParams obs_;
  const bool files_;
  const fs::path out_;
  ResumeLog resume_;
  json manifest_;
  std::optional<gpu::StartRepair> start_repair_;  // set when the start was moved
  DurableAppender csv_, jsonl_, timings_;
  ClosedLoopResult result_;
  // The step at which each ROI texel was first observed (0 = the initial view), -1 = never (or
  // not an ROI texel): first_seen_<i>.npy, for object-search metrics (time to find).
  std::vector<std::vector<int32_t>> first_seen_;

  std::unique_ptr<Simulation> sim_;
  std::unique_ptr<gpu::InfoGain> ig_;
  std::unique_ptr<gpu::SceneRenderer> renderer_;
  TopView top_;
  double mast_height_m_ = 0.0;
  std::vector<Vec2> trail_;
  double cum_travel_ = 0, cum_art_ = 0, cum_infl_ = 0, cum_driven_ = 0, cum_spent_ = 0;
  int64_t total_ = 0;
  // A step that observed fewer texels than this made no progress (max_no_gain_steps).
  double min_gain_texels_ = 0.0;
  bool tty_ = false;
  int no_gain_steps_ = 0;
  int first_step_ = 1;
  int next_step_ = 1;
};

LoopRun::LoopRun(const World& world, gpu::GlContext& gl, planner::Planner* planner,
                 const ClosedLoopOptions& opt)
    : world_(world),
      gl_(gl),
      planner_(planner),
      opt_(opt),
      files_(!opt.out_dir.empty()),
      out_(opt.out_dir) {
  ValidateLoopOptions(opt, world);
  sim_params_ = opt.variation == "noise" ? WithNoise(opt.sim, opt.seed) : opt.sim;
  sim_params_.Validate();
  start_state_ = WorldState::Initial(world);
  if (opt.variation == "start") start_state_.base = DrawStartPose(world, opt.seed);
  // Once, before the run: a start inside an obstacle would leave no reachable viewpoint.
  start_repair_ = gpu::RepairStart(world, start_state_);
  obs_ = ObservationParams(world, opt);
  result_.coverage = CoverageState::Empty(world);
  if (opt.resume && !files_) throw InputError("", "--resume", "needs the run's folder (--out)");
  if (opt.resume) resume_ = ReadResumeLog(out_, opt.observe_initial);
  first_seen_.resize(world.rois.size());
  for (size_t i = 0; i < world.rois.size(); ++i) {
    first_seen_[i].assign(world.rois[i].texel_mask.size(), -1);
  }
  total_ = world.TotalRoiTexels();
  min_gain_texels_ = opt.min_gain_fraction * double(CoverageBase(opt, total_));
  tty_ = opt.progress && opt.progress_stream && isatty(fileno(opt.progress_stream));
}

void LoopRun::StartManifest() {
  fs::create_directories(out_);
  if (opt_.snapshots) fs::create_directories(out_ / "snapshots");
  fs::remove(out_ / "FINISHED");
  const BuildInfo bi = GetBuildInfo();
  const gpu::Capabilities& caps = gl_.caps();
  json& m = manifest_;
  m["format"] = "articover-run/1";
  m["status"] = "running";
  m["start_time_utc"] = start_time_;
  m["end_time_utc"] = nullptr;
  m["command_line"] = opt_.command_line;
  m["world"] = {{"path", opt_.world_path},
                {"path_absolute",
                 opt_.world_path.empty() ? std::string() : fs::absolute(opt_.world_path).string()},
                {"name", world_.name},
                {"effective", WorldSummaryJson(world_)}};
  const std::string reported = planner_ ? planner_->name() : opt_.planner_name;
  m["planner"] = {{"name", opt_.planner_name.empty() ? reported : opt_.planner_name},
                  {"reported_name", reported},
                  {"params", planner::ToJson(opt_.planner_params)}};
  if (!opt_.planner_external.is_null()) m["planner"]["external"] = opt_.planner_external;
  m["seed"] = opt_.seed;
  m["simulation"] = ToJson(sim_params_);
  m["manipulation"] = ToJson(opt_.manipulation);
  m["observation"] = ObservationJson(obs_);
  m["loop"] = LoopJson(opt_, world_, start_state_);
  if (start_repair_) {
    const gpu::StartRepair& r = *start_repair_;
    m["start_repair"] = {{"from", {r.from_m.x(), r.from_m.y()}},
                         {"to", {r.to_m.x(), r.to_m.y()}},
                         {"reason", r.reason}};
  }
  m["build"] = {
      {"version", bi.version}, {"git_revision", bi.git_revision}, {"build_type", bi.build_type}};
  m["host"] = bi.host;
  m["gl"] = {{"describe", caps.Describe()},  {"renderer", caps.renderer},
             {"vendor", caps.vendor},        {"version", caps.version},
             {"platform", caps.platform},    {"software", caps.software},
             {"gpu_device", opt_.gpu_device}};
  m["files"] = {{"steps_csv", "steps.csv"},
                {"steps_jsonl", "steps.jsonl"},
                {"timings_csv", "timings.csv"},
                {"snapshots", opt_.snapshots ? "snapshots/" : ""}};
  m["steps_completed"] = 0;
  if (opt_.resume) {
    CheckAndRecordResume(m, resume_.manifest, out_, opt_, start_time_, resume_.csv_rows.size());
  }
  WriteFileAtomic(out_ / "manifest.json", m.dump(2) + "\n");
}

void LoopRun::OpenLogs() {
  if (opt_.resume && resume_.has_header) {
    // Drop what a killed run left after its last finished step: a half-written line, and the
    // JSON / timing lines of a step whose steps.csv row (the commit record) is missing.
    TruncateToLines(out_ / "steps.csv", 1 + resume_.csv_rows.size());
    TruncateToLines(out_ / "steps.jsonl", resume_.csv_rows.size());
    csv_ = DurableAppender::OpenExisting(out_ / "steps.csv");
    jsonl_ = DurableAppender::OpenExisting(out_ / "steps.jsonl");
    if (ReadCompleteLines(out_ / "timings.csv").empty()) {
      timings_ = DurableAppender(out_ / "timings.csv");
      timings_.AppendLine(CsvRow(TimingsCsvColumns()));
    } else {
      TruncateToLines(out_ / "timings.csv", 1 + resume_.timings_rows);
      timings_ = DurableAppender::OpenExisting(out_ / "timings.csv");
    }
    return;
  }
  csv_ = DurableAppender(out_ / "steps.csv");
  csv_.AppendLine(CsvRow(StepsCsvColumns()));
  jsonl_ = DurableAppender(out_ / "steps.jsonl");
  timings_ = DurableAppender(out_ / "timings.csv");
  timings_.AppendLine(CsvRow(TimingsCsvColumns()));
}

void LoopRun::StartSimulation() {
  sim_ = std::make_unique<Simulation>(world_, start_state_, sim_params_);
  ig_ = std::make_unique<gpu::InfoGain>(gl_, world_, obs_);
  if (opt_.snapshots) {
    renderer_ = std::make_unique<gpu::SceneRenderer>(gl_, world_);
    top_ = MakeTopView(world_, opt_.snapshot_width_px, opt_.snapshot_height_px);
  }
  if (files_) {
    manifest_["simulation_notes"] = sim_->Notes();
    RecordContext(manifest_, gl_, world_, sim_->State());
  }
  mast_height_m_ = sim_->State().camera_height_m;
  trail_ = {Vec2(sim_->State().base.x, sim_->State().base.y)};
}

WorldState LoopRun::SimState() const {
  WorldState s = sim_->State();
  s.camera_height_m = mast_height_m_;
  return s;
}

// The observation (the only coverage update) of a step whose execution is done.
void LoopRun::Observe(StepRecord& rec) {
  auto t_obs = Clock::now();
  rec.achieved = SimState();
  rec.camera_yaw_rad = WrapAngle(rec.achieved.base.yaw + rec.achieved.camera_pan_rad);
  ig_->SetState(rec.achieved);
  rec.ig_achieved = ig_->Commit(CameraPose(rec.achieved));
  result_.coverage = ig_->Coverage();
  for (size_t i = 0; i < first_seen_.size() && i < result_.coverage.observed.size(); ++i) {
    const std::vector<uint8_t>& o = result_.coverage.observed[i];
    const std::vector<uint8_t>& mask = world_.rois[i].texel_mask;
    for (size_t k = 0; k < first_seen_[i].size() && k < o.size(); ++k) {
      if (o[k] && mask[k] && first_seen_[i][k] < 0) first_seen_[i][k] = rec.step;
    }
  }
  rec.observed_texels = result_.coverage.ObservedTexels();
  rec.coverage = total_ > 0 ? double(rec.observed_texels) / double(total_) : 0.0;
  rec.coverable_texels = opt_.coverable_texels;
  if (opt_.coverable_texels > 0) {
    int64_t inside = rec.observed_texels;
    if (!opt_.coverable_mask.observed.empty()) {
      inside = CountInside(result_.coverage, opt_.coverable_mask, world_);
      rec.outside_bound_texels = rec.observed_texels - inside;
    }
    rec.coverage_of_coverable = double(inside) / double(opt_.coverable_texels);
  }
  rec.observe_wall_ms = MsSince(t_obs);
  rec.sim_time_s = sim_->SimTime();
  rec.cum_driven_m = cum_driven_;
  rec.cum_travel_cost = cum_travel_;
  rec.cum_articulation_cost = cum_art_;
  rec.cum_inflation_cost = cum_infl_;
  rec.cum_spent_cost = cum_spent_;
  result_.coverage_fraction = rec.coverage;
  result_.sim_time_s = rec.sim_time_s;
}

void LoopRun::LogStep(StepRecord& rec, Clock::time_point t_step) {
  if (renderer_) {
    auto t_snap = Clock::now();
    char name[64];
    std::snprintf(name, sizeof(name), "step_%03d_camera.png", rec.step);
    const CameraIntrinsics& cam = world_.robot.camera;
    WritePng(out_ / "snapshots" / name,
             renderer_->Render(rec.achieved, result_.coverage, CameraPose(rec.achieved),
                               CameraIntrinsics{cam.fov_h_rad, opt_.snapshot_width_px,
                                                opt_.snapshot_height_px, cam.near_m, cam.far_m}));
    std::snprintf(name, sizeof(name), "step_%03d_top.png", rec.step);
    WritePng(out_ / "snapshots" / name,
             RenderTop(*renderer_, world_, top_, rec.achieved, result_.coverage, trail_));
    rec.snapshot_wall_ms = MsSince(t_snap);
  }
  rec.step_wall_ms = MsSince(t_step);
  if (files_) {
    // Order matters for a crash between the writes: steps.jsonl, then timings.csv, then
    // steps.csv (the commit record), then the manifest. So jsonl lines >= timings rows >=
    // steps.csv rows >= manifest steps_completed, each at most one ahead of the next.
    jsonl_.AppendLine(JsonOf(world_, rec).dump());
    timings_.AppendLine(CsvRow(TimingsRowOf(rec)));
    csv_.AppendLine(CsvRow(CsvRowOf(rec)));
  }
  // The per-step utility map (a float per grid cell) is for plots of one plan; kept for every
  // step it would grow the process by a grid's worth per step (soak_test).
  rec.plan.utility_map = {};
  rec.plan.utility_map.shrink_to_fit();
  result_.steps.push_back(rec);
  if (files_) {
    manifest_["steps_completed"] = result_.steps.size();
    manifest_["final"] = {{"coverage", rec.coverage},
                          {"observed_texels", rec.observed_texels},
                          {"sim_time_s", rec.sim_time_s}};
    WriteFileAtomic(out_ / "manifest.json", manifest_.dump(2) + "\n");
  }
  PrintProgress(rec);
}

void LoopRun::PrintProgress(const StepRecord& rec) {
  if (!opt_.progress || !opt_.progress_stream) return;
  std::string what = rec.initial ? "initial view" : "view";
  for (const auto& m : rec.moves) {
    what = "opened " + m.name + " to " + Num(m.p_achieved, 2) + " (target " + Num(m.p_target, 2) +
           "), view";
  }
  std::fprintf(opt_.progress_stream,
               "%sstep %d/%d: %s, +%lld texels, coverage %.3f, %.1f s simulated, plan %.2f s%s",
               tty_ ? "\r\033[K" : "", rec.step, opt_.max_steps, what.c_str(),
               (long long)rec.ig_achieved, rec.coverage, rec.sim_time_s, rec.plan_wall_ms / 1000.0,
               tty_ ? "" : "\n");
  std::fflush(opt_.progress_stream);
}

// The events of a simulated motion into the step, and its poses into the driven trail.
void LoopRun::AddExecution(StepRecord& rec, const ExecutionResult& r, bool trail) {
  for (const auto& e : r.events) rec.events.push_back(e);
  if (!trail) return;
  for (const auto& p : r.waypoint_poses) trail_.push_back(Vec2(p.x, p.y));
  trail_.push_back(Vec2(r.achieved.base.x, r.achieved.base.y));
}

// Executes rec.plan (not a stop plan) in the simulation: articulate, drive, point the camera.
void LoopRun::Execute(StepRecord& rec) {
  const auto t_exec = Clock::now();
  const planner::Candidate& c = rec.plan.chosen;
  rec.path_planned_m = rec.plan.path_length_m;
  for (int obj : c.objects) {
    if (obj < 0 || size_t(obj) >= world_.objects.size() ||
        c.articulation.size() != world_.objects.size()) {
      rec.events.push_back("planner named invalid object " + std::to_string(obj));
      continue;
    }
    Articulate(rec, obj);
  }
  DriveToViewpoint(rec);
  PointCamera(rec);
  cum_travel_ += c.cost.travel;
  cum_art_ += c.cost.articulation;
  cum_infl_ += c.cost.inflation;
  rec.cost_spent = SpentCost(world_, rec);
  cum_spent_ += rec.cost_spent;
  rec.execute_wall_ms = MsSince(t_exec);
  for (const auto& e : rec.plan.events) rec.events.push_back("planner: " + e);
}

// Approaches the object's manipulation pose (clear of its motion) and moves it to the target.
void LoopRun::Articulate(StepRecord& rec, int obj) {
  const planner::Candidate& c = rec.plan.chosen;
  ObjectMove m;
  m.object = obj;
  m.name = world_.objects[size_t(obj)].name;
  m.p_before = sim_->State().articulation[size_t(obj)];
  m.p_target = c.articulation[size_t(obj)];
  const std::vector<Pose2> poses = ManipulationPoses(world_, sim_->State(), obj, opt_.manipulation);
  if (!poses.empty()) {
    m.has_manipulation_pose = true;
    m.manipulation_pose = poses.front();
    const WorldState now = sim_->State();
    const Vec2 from(now.base.x, now.base.y);
    std::vector<Vec2> path;
    // The object's motion from p_before to p_target, sampled: the base must stay clear.
    const std::vector<WorldState> sweep = planner::MotionSweep(now, obj, m.p_target);
    const planner::GridRoutes routes(world_, now, from);
    const std::vector<uint8_t> clear = routes.ClearIn(sweep);
    if (auto pr = planner::FirstReachable(routes, poses, sweep.empty() ? nullptr : &clear)) {
      const planner::GridRoute& gp = pr->route;
      m.manipulation_pose = poses[pr->pose];
      path = gp.path;
      m.approach_path = "grid";
      if (pr->pose > 0) {
        rec.events.push_back("manipulation pose of " + m.name +
                             " out of reach: approached the pose beyond its free edge");
      }
      if (gp.goal_snap_m > 0.0) {
        rec.events.push_back("manipulation pose of " + m.name +
                             " is not clear of the object's motion: approached the nearest "
                             "clear cell, " +
                             Num(gp.goal_snap_m, 3) + " m away");
        m.manipulation_pose.x = gp.goal.x();
        m.manipulation_pose.y = gp.goal.y();
      }
    } else {
      path = {from, Vec2(poses.front().x, poses.front().y)};
      m.approach_path = "straight";
      rec.events.push_back("no grid path to the manipulation pose of " + m.name +
                           ": straight segment");
    }
    const ExecutionResult r = sim_->DriveAlong(path, m.manipulation_pose.yaw);
    AddExecution(rec, r, true);
    m.approach_reached = r.reached;
    m.approach_driven_m = r.driven_length_m;
    m.approach_sim_s = r.sim_time_s;
    rec.sim_approach_s += r.sim_time_s;
    rec.approach_driven_m += r.driven_length_m;
    cum_driven_ += r.driven_length_m;
    if (r.blocked) {
      rec.blocked = true;
      rec.events.push_back("approach to " + m.name + " blocked by " + r.blocked_by);
    }
  } else {
    rec.events.push_back("no manipulation pose for " + m.name +
                         ": articulated from where the base stands");
  }
  const ExecutionResult r = sim_->MoveArticulation(obj, m.p_target);
  AddExecution(rec, r, false);
  m.p_achieved = r.achieved.articulation[size_t(obj)];
  m.reached = r.reached;
  m.blocked = r.blocked || r.timed_out;
  m.blocked_by = r.timed_out ? "timeout" : r.blocked_by;
  m.articulate_sim_s = r.sim_time_s;
  rec.sim_articulate_s += r.sim_time_s;
  if (m.blocked) {
    rec.blocked = true;
    rec.events.push_back(m.name + " stopped at p=" + Num(m.p_achieved, 3) + " (" + m.blocked_by +
                         ")");
  }
  rec.moves.push_back(m);
}

// The planner's path when nothing moved (it starts at the state it was planned from, which is
// where the base is); otherwise re-planned on the grid from where the base actually is, in the
// new articulation state.
void LoopRun::DriveToViewpoint(StepRecord& rec) {
  const planner::Candidate& c = rec.plan.chosen;
  const WorldState now = sim_->State();
  const Vec2 from(now.base.x, now.base.y), to(c.base.x, c.base.y);
  std::vector<Vec2> path;
  if (rec.moves.empty() && rec.plan.path_m.size() >= 1) {
    path = rec.plan.path_m;
    path.front() = from;
    if (path.size() == 1) path.push_back(to);
    rec.path_source = "planner";
  } else if (auto gp = planner::GridPath(world_, now, from, to)) {
    path = gp->path;
    rec.path_source = "grid";
    if (gp->goal_snap_m > 0.0) {
      rec.events.push_back(
          "viewpoint is not collision-free now: drove to the nearest free "
          "cell, " +
          Num(gp->goal_snap_m, 3) + " m away");
    }
  } else {
    path = {from, to};
    rec.path_source = "straight";
    rec.events.push_back("no grid path to the viewpoint: straight segment");
  }
  rec.path_executed_m = path;
  const ExecutionResult r = sim_->DriveAlong(path, c.base.yaw);
  AddExecution(rec, r, true);
  rec.path_driven_m = r.driven_length_m;
  rec.drive_reached = r.reached;
  rec.drive_blocked = r.blocked || r.timed_out;
  rec.drive_blocked_by = r.timed_out ? "timeout" : r.blocked_by;
  rec.sim_drive_s = r.sim_time_s;
  cum_driven_ += r.driven_length_m;
  if (rec.drive_blocked) {
    rec.blocked = true;
    rec.events.push_back("drive to the viewpoint stopped after " + Num(r.driven_length_m, 3) +
                         " m (" + rec.drive_blocked_by + ")");
  }
}

// The planned world yaw relative to the base yaw actually reached; the mast moves kinematically.
void LoopRun::PointCamera(StepRecord& rec) {
  const planner::Candidate& c = rec.plan.chosen;
  const double yaw = sim_->State().base.yaw;
  const ExecutionResult r =
      sim_->PointCamera(WrapAngle(c.camera_yaw_rad - yaw), c.camera_pitch_rad);
  AddExecution(rec, r, false);
  rec.sim_camera_s = r.sim_time_s;
  if (c.camera_height_m > 0.0 && std::abs(c.camera_height_m - mast_height_m_) > 1e-9) {
    rec.events.push_back("mast to " + Num(c.camera_height_m, 3) + " m (kinematic)");
    mast_height_m_ = c.camera_height_m;
  }
}

// Re-executes the finished steps of a resumed run (deterministic Bullet, same observation) and
// verifies that they reproduce the log.
// A replayed step planned again (Planner::ReplansOnResume), in the state and coverage the
// run had before it: the plan must be the logged one, timings aside.
void LoopRun::Replan(int step, const json& logged, const std::string& jpath) {
  planner_->BeforePlan(Context(step));
  json again = planner::ToJson(planner_->Plan(SimState(), result_.coverage), world_);
  json want = logged;
  again.erase("timings_ms");
  want.erase("timings_ms");
  if (again != want) {
    throw InputError(jpath, "step " + std::to_string(step) + ": plan",
                     "planning the step again gave " + again.dump() + ", the run logged " +
                         want.dump() + " (the binary, world files or renderer differ)");
  }
}

void LoopRun::Replay() {
  const std::string jpath = (out_ / "steps.jsonl").string();
  for (size_t k = 0; k < resume_.jsonl.size(); ++k) {
    const json& j = resume_.jsonl[k];
    StepRecord rec;
    rec.step = j.at("step").get<int>();
    rec.initial = j.value("initial", false);
    const std::string where = "step " + std::to_string(rec.step);
    if (!rec.initial) {
      try {
        rec.plan = PlanFromJson(j.at("plan"), world_);
      } catch (const json::exception& e) {
        throw InputError(jpath, where + ": plan", std::string("unreadable: ") + e.what());
      }
      if (planner_ && planner_->ReplansOnResume()) Replan(rec.step, j.at("plan"), jpath);
      Execute(rec);
    }
    Observe(rec);
    // The replay must reproduce the log exactly, or the continuation would not be the run
    // that was started (another binary, world file or renderer).
    const json logged = j.contains("execution") ? j["execution"].value("achieved", json()) : json();
    if (AchievedJson(rec) != logged) {
      throw InputError(jpath, where,
                       "re-executing the logged plan reached " + AchievedJson(rec).dump() +
                           " but the run logged " + logged.dump() +
                           " (the binary, world files or renderer differ from the run's)");
    }
    const std::vector<std::string> got = CsvRowOf(rec);
    const std::vector<std::string> want = SplitCsvRow(resume_.csv_rows[k]);
    for (size_t f = 0; f < got.size() && f < want.size(); ++f) {
      if (got[f] != want[f]) {
        throw InputError((out_ / "steps.csv").string(), where + ": " + StepsCsvColumns()[f],
                         "re-executing the step gave '" + got[f] + "', the run logged '" + want[f] +
                             "' (the binary, world files or renderer differ)");
      }
    }
    result_.steps.push_back(rec);
    if (!rec.initial) CountProgress(rec);
    first_step_ = rec.step + 1;
  }
  if (!planner_) throw InputError("", "--resume", "a stepwise run cannot be resumed");
  if (!planner_->ReplansOnResume()) RestorePlanner(*planner_, result_.steps);
  if (files_) {
    manifest_["steps_completed"] = result_.steps.size();
    WriteFileAtomic(out_ / "manifest.json", manifest_.dump(2) + "\n");
  }
  if (opt_.progress && opt_.progress_stream) {
    std::fprintf(opt_.progress_stream,
                 "resumed: re-executed and verified %zu finished step%s, coverage %.3f\n",
                 resume_.jsonl.size(), resume_.jsonl.size() == 1 ? "" : "s",
                 result_.coverage_fraction);
    std::fflush(opt_.progress_stream);
  }
}

void LoopRun::ObserveInitial() {
  StepRecord rec;
  rec.step = 0;
  rec.initial = true;
  const auto t0 = Clock::now();
  Observe(rec);
  LogStep(rec, t0);
}

bool LoopRun::StopBeforePlan(int step) {
  auto end = [&](const std::string& status, const std::string& reason) {
    result_.status = status;
    result_.stop_reason = reason;
    return true;
  };
  if (StopRequested()) return end("interrupted", "stop requested");
  // coverage:F counts what coverage_of_coverable counts (inside the mask when there is one).
  int64_t observed = 0;
  if (!result_.steps.empty()) {
    const StepRecord& last = result_.steps.back();
    observed = last.observed_texels - std::max<int64_t>(0, last.outside_bound_texels);
  }
  const std::string rule_stop =
      RuleStopReason(opt_, total_, observed, cum_travel_ + cum_art_ + cum_infl_);
  if (!rule_stop.empty()) return end("finished", rule_stop);
  if (step > opt_.max_steps) return end("finished", "max steps");
  if (opt_.max_no_gain_steps > 0 && no_gain_steps_ >= opt_.max_no_gain_steps) {
    return end("finished",
               "no progress (" + std::to_string(no_gain_steps_) + " steps " +
                   (min_gain_texels_ > 1.0
                        ? "observing fewer than " + Num(min_gain_texels_, 1) + " new texels"
                        : std::string("without a new texel")) +
                   ")");
  }
  if (opt_.max_wall_s > 0.0 &&
      std::chrono::duration<double>(Clock::now() - t_start_).count() >= opt_.max_wall_s) {
    return end("finished", "wall-time limit");
  }
  return false;
}

bool LoopRun::PlanAndRun(int step) {
  const auto t_step = Clock::now();
  StepRecord rec;
  rec.step = step;
  const WorldState before = SimState();
  planner_->BeforePlan(Context(step));
  auto t_plan = Clock::now();
  rec.plan = planner_->Plan(before, result_.coverage);
  rec.plan_wall_ms = MsSince(t_plan);
  if (rec.plan.stop) {
    result_.status = "finished";
    result_.stop_reason = rec.plan.stop_reason.empty() ? "planner stopped" : rec.plan.stop_reason;
    // A stop request that arrived while planning still makes the run "interrupted": the status
    // says whether anybody asked the run to end before it ended by itself.
    if (StopRequested()) {
      result_.status = "interrupted";
      result_.stop_reason =
          "stop requested (the planner had also stopped: " + result_.stop_reason + ")";
    }
    if (files_) manifest_["final_plan"] = planner::ToJson(rec.plan, world_);
    return false;
  }
  RunPlan(std::move(rec), t_step);
  if (StopRequested()) {
    result_.status = "interrupted";
    result_.stop_reason = "stop requested";
    return false;
  }
  return true;
}

const StepRecord& LoopRun::RunPlan(StepRecord rec, Clock::time_point t_step) {
  rec.step = next_step_;
  Execute(rec);
  Observe(rec);  // the only coverage update
  LogStep(rec, t_step);
  CountProgress(rec);
  next_step_ = rec.step + 1;
  return result_.steps.back();
}

// The final masks; written at every end that is not a failure (finished, interrupted,
// planner_failed).
void LoopRun::WriteMasks() {
  json masks = json::array(), seen = json::array();
  for (size_t i = 0; i < world_.rois.size(); ++i) {
    const RoiSurface& roi = world_.rois[i];
    std::vector<uint8_t> m(roi.texel_mask.size(), 0);
    if (i < result_.coverage.observed.size()) {
      for (size_t k = 0; k < m.size(); ++k) {
        m[k] = (result_.coverage.observed[i][k] && roi.texel_mask[k]) ? 1 : 0;
      }
    }
    const std::string name = "observed_" + std::to_string(i) + ".npy";
    WriteNpy((out_ / name).string(), m.data(), roi.texture_height, roi.texture_width);
    masks.push_back({{"roi", roi.name}, {"file", name}});
    const std::string sname = "first_seen_" + std::to_string(i) + ".npy";
    WriteNpy((out_ / sname).string(), first_seen_[i].data(), roi.texture_height, roi.texture_width);
    seen.push_back({{"roi", roi.name}, {"file", sname}});
  }
  manifest_["files"]["observed_masks"] = masks;
  manifest_["files"]["first_seen_masks"] = seen;
}

void LoopRun::FinishManifest(const std::string& status, const std::string& error) {
  if (!files_) return;
  manifest_["status"] = status;
  manifest_["end_time_utc"] = UtcNowIso8601();
  manifest_["wall_s"] = std::chrono::duration<double>(Clock::now() - t_start_).count();
  manifest_["stop_reason"] = result_.stop_reason;
  manifest_["steps_completed"] = result_.steps.size();
  manifest_["final"] = {
      {"coverage", result_.coverage_fraction},
      {"observed_texels", result_.steps.empty() ? 0 : result_.steps.back().observed_texels},
      {"sim_time_s", result_.sim_time_s}};
  if (!error.empty()) manifest_["error"] = error;
  WriteFileAtomic(out_ / "manifest.json", manifest_.dump(2) + "\n");
}

planner::LoopContext LoopRun::Context(int step) const {
  planner::LoopContext c;
  c.step = step;
  c.sim_time_s = result_.sim_time_s;
  if (opt_.coverable_texels > 0) {
    c.coverage_of_coverable =
        result_.steps.empty() ? 0.0 : result_.steps.back().coverage_of_coverable;
  }
  return c;
}

void LoopRun::Finish(const std::string& error) {
  if (opt_.progress && opt_.progress_stream && tty_) std::fputc('\n', opt_.progress_stream);
  if (files_) {
    WriteMasks();
    if (renderer_) {
      WritePng(out_ / "snapshots" / "final_top.png",
               RenderTop(*renderer_, world_, top_, SimState(), result_.coverage, trail_));
    }
  }
  result_.wall_s = std::chrono::duration<double>(Clock::now() - t_start_).count();
  FinishManifest(result_.status, error);
  if (files_ && result_.status == "finished") {
    WriteFileAtomic(out_ / "FINISHED", "finished " + UtcNowIso8601() + "\n");
  }
}

void LoopRun::Begin() {
  if (files_) {
    StartManifest();
    OpenLogs();
  }
  if (start_repair_ && opt_.progress && opt_.progress_stream) {
    std::fprintf(opt_.progress_stream, "%s\n", start_repair_->Line().c_str());
    std::fflush(opt_.progress_stream);
  }
  try {
    StartSimulation();
    if (opt_.progress && opt_.progress_stream && opt_.stop.kind == StopRule::Kind::kCoverage &&
        opt_.coverable_texels <= 0) {
      std::fprintf(opt_.progress_stream,
                   "stop rule %s: coverage of the total ROI texels (the coverable count is "
                   "unknown)\n",
                   opt_.stop.ToString().c_str());
    }
    if (opt_.resume && !resume_.jsonl.empty()) {
      Replay();
    } else if (opt_.observe_initial) {
      ObserveInitial();
    }
    next_step_ = first_step_;
  } catch (const std::exception& e) {
    Fail(e.what());
    throw;
  }
}

void LoopRun::End(const std::string& status, const std::string& reason) {
  result_.status = status;
  result_.stop_reason = reason;
  Finish();
}

void LoopRun::Fail(const std::string& error) {
  try {
    FinishManifest("failed", error);
  } catch (...) {
  }
}

ClosedLoopResult LoopRun::Run() {
  try {
    Begin();
  } catch (const std::exception& e) {
    planner_->OnRunEnd("failed", e.what());
    throw;
  }
  try {
    try {
      for (int step = next_step_; !StopBeforePlan(step) && PlanAndRun(step); step = next_step_) {
      }
      Finish();
    } catch (const planner::PlannerFailed& e) {
      // The planner, not the run, broke: every finished step is kept as at a normal end.
      result_.status = "planner_failed";
      result_.stop_reason = e.what();
      Finish(e.what());
    }
  } catch (const std::exception& e) {
    Fail(e.what());
    planner_->OnRunEnd("failed", e.what());
    throw;
  }
  planner_->OnRunEnd(result_.status, result_.stop_reason);
  return result_;
}

}  // namespace

ClosedLoopResult RunClosedLoop(const World& world, gpu::GlContext& gl, planner::Planner& planner,
                               const ClosedLoopOptions& opt) {
  return LoopRun(world, gl, &planner, opt).Run();
}

struct ClosedLoopSession::Impl {
  Impl(const World& w, gpu::GlContext& gl, const ClosedLoopOptions& o)
      : opt(o), run(w, gl, nullptr, opt) {}
  ClosedLoopOptions opt;  // LoopRun keeps a reference
  LoopRun run;
  bool closed = false;
  bool failed = false;
  std::string rule_reason;

  void Usable(const char* what) const {
    if (closed) throw InputError("", what, "the run is closed");
    if (failed) throw InputError("", what, "the run failed; its manifest says why");
  }
};

ClosedLoopSession::ClosedLoopSession(const World& world, gpu::GlContext& gl,
                                     const ClosedLoopOptions& options) {
  if (options.resume) throw InputError("", "resume", "a stepwise run cannot be resumed");
  impl_ = std::make_unique<Impl>(world, gl, options);
  impl_->run.Begin();
}

ClosedLoopSession::~ClosedLoopSession() {
  if (!impl_ || impl_->closed || impl_->failed) return;
  try {
    impl_->run.End("interrupted", "the session was not closed");
  } catch (...) {  // a destructor must not throw; the manifest keeps "running"
  }
}

WorldState ClosedLoopSession::State() const { return impl_->run.SimState(); }
const ClosedLoopResult& ClosedLoopSession::Result() const { return impl_->run.result(); }
int ClosedLoopSession::NextStep() const { return impl_->run.next_step(); }
bool ClosedLoopSession::closed() const { return impl_->closed; }

std::string ClosedLoopSession::StopReason() {
  impl_->Usable("stop_reason");
  impl_->rule_reason.clear();
  if (impl_->run.StopBeforePlan(impl_->run.next_step())) {
    impl_->rule_reason = impl_->run.result().stop_reason;
  }
  return impl_->rule_reason;
}

const StepRecord& ClosedLoopSession::Step(planner::StepPlan plan) {
  impl_->Usable("step");
  if (plan.stop) throw InputError("", "step", "a stop plan is not a step (close the run instead)");
  const auto t_step = Clock::now();
  StepRecord rec;
  rec.plan = std::move(plan);
  try {
    return impl_->run.RunPlan(std::move(rec), t_step);
  } catch (const std::exception& e) {
    impl_->failed = true;
    impl_->run.Fail(e.what());
    throw;
  }
}

const ClosedLoopResult& ClosedLoopSession::Close(const std::string& reason) {
  if (impl_->closed) return impl_->run.result();
  impl_->Usable("close");
  std::string why = reason;
  if (why.empty()) why = StopReason();
  if (why.empty()) why = "closed by the caller";
  const bool interrupted =
      impl_->run.result().status == "interrupted" && !impl_->rule_reason.empty();
  impl_->closed = true;
  impl_->run.End(interrupted ? "interrupted" : "finished", why);
  return impl_->run.result();
}

}  // namespace articover::experiments
