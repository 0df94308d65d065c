// `articover plan WORLD [--state STATE.json] [--planner NAME] [--seed S] --out DIR`: one
// next-best-view step from the initial (or given) state. Writes step.json (the StepPlan as the
// closed loop logs it, plus the effective parameters and the renderer) and plan.png: the scene
// from far above (nearly orthographic), the combined utility map on the floor, the chosen
// viewpoint as a frustum and the OMPL-validated base path (the paper's Fig. 5a).
// STATE.json format: docs/planner.md. An external planner (exec:, python:) plans one step and
// is ended; its stderr goes to DIR/planner.err.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "articover/core/error.h"
#include "articover/core/image.h"
#include "articover/experiments/auto_world.h"
#include "articover/experiments/bound.h"
#include "articover/experiments/build_info.h"
#include "articover/experiments/external_planner.h"
#include "articover/experiments/npy.h"
#include "articover/experiments/overrides.h"
#include "articover/gpu/camera.h"
#include "articover/gpu/context.h"
#include "articover/gpu/info_gain.h"
#include "articover/gpu/scene_renderer.h"
#include "articover/gpu/start_repair.h"
#include "articover/planner/plan_json.h"
#include "articover/planner/planner.h"
#include "articover/sim/loader.h"
#include "command.h"

namespace articover::cli {
namespace cmd_plan {

namespace fs = std::filesystem;

struct PlanOptions {
  std::string world, state, planner = "greedy-panorama", out;
  uint64_t seed = 1;
  int top_cells = 10;
  bool pairs = false;
  bool detour = false;
  bool no_png = false;
  int height_samples = 3, ig_width = 160, ig_height = 120, panorama_width = 256;
  double planner_timeout_s = 600.0;
  std::vector<std::string> set;  // --set KEY=VALUE, after the flags above (overrides.h)
};

double Number(const nlohmann::json& j, const std::string& file, const std::string& element) {
  if (!j.is_number()) throw InputError(file, element, "must be a number");
  const double v = j.get<double>();
  if (!std::isfinite(v)) throw InputError(file, element, "must be finite");
  return v;
}

/// Reads STATE.json (docs/planner.md) into state / coverage.
void LoadState(const World& world, const fs::path& path, WorldState* state,
               CoverageState* coverage) {
  std::ifstream f(path);
  if (!f) throw InputError(path.string(), "", "cannot open the state file");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(f);
  } catch (const std::exception& e) {
    throw InputError(path.string(), "", std::string("not valid JSON: ") + e.what());
  }
  const std::string file = path.string();
  if (!j.is_object()) throw InputError(file, "", "must be a JSON object");
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string& k = it.key();
    if (k != "articulation" && k != "base" && k != "camera_height_m" && k != "coverage_dir") {
      throw InputError(file, k,
                       "unknown key (known: articulation, base, camera_height_m, coverage_dir)");
    }
  }
  if (j.contains("articulation")) {
    const auto& a = j["articulation"];
    if (!a.is_object()) throw InputError(file, "articulation", "must map object names to p");
    for (auto it = a.begin(); it != a.end(); ++it) {
      const int idx = world.FindObject(it.key());
      if (idx < 0) throw InputError(file, "articulation." + it.key(), "no such articulated object");
      const double p = Number(it.value(), file, "articulation." + it.key());
      if (p < 0.0 || p > 1.0)
        throw InputError(file, "articulation." + it.key(), "p must be in [0, 1]");
      state->articulation[size_t(idx)] = p;
    }
  }
  if (j.contains("base")) {
    const auto& b = j["base"];
    if (!b.is_object() || !b.contains("x_m") || !b.contains("y_m")) {
      throw InputError(file, "base", "needs x_m and y_m (and yaw_rad or yaw_deg)");
    }
    state->base.x = Number(b["x_m"], file, "base.x_m");
    state->base.y = Number(b["y_m"], file, "base.y_m");
    if (b.contains("yaw_rad")) state->base.yaw = Number(b["yaw_rad"], file, "base.yaw_rad");
    if (b.contains("yaw_deg"))
      state->base.yaw = Number(b["yaw_deg"], file, "base.yaw_deg") * std::numbers::pi / 180.0;
  }
  if (j.contains("camera_height_m")) {
    state->camera_height_m = Number(j["camera_height_m"], file, "camera_height_m");
  }
  if (j.contains("coverage_dir")) {
    if (!j["coverage_dir"].is_string()) throw InputError(file, "coverage_dir", "must be a path");
    fs::path dir = j["coverage_dir"].get<std::string>();
    if (dir.is_relative()) dir = path.parent_path() / dir;
    for (size_t r = 0; r < world.rois.size(); ++r) {
      const RoiSurface& roi = world.rois[r];
      const fs::path npy = dir / (roi.name + ".npy");
      if (!fs::exists(npy)) continue;  // a missing ROI file: nothing of it observed
      const experiments::NpyArray a = experiments::ReadNpy(npy.string());
      if (a.rows != roi.texture_height || a.cols != roi.texture_width) {
        throw InputError(npy.string(), "shape",
                         "expected (" + std::to_string(roi.texture_height) + ", " +
                             std::to_string(roi.texture_width) + ") for ROI " + roi.name);
      }
      const std::vector<uint8_t> v = a.As<uint8_t>();
      for (size_t i = 0; i < v.size(); ++i) coverage->observed[r][i] = v[i] ? 1 : 0;
    }
  }
}

void Blend(Image& img, int x, int y, const std::array<uint8_t, 3>& c, double a) {
  if (x < 0 || y < 0 || x >= img.width || y >= img.height) return;
  uint8_t* p = img.pixel(x, y);
  for (int k = 0; k < 3; ++k) p[k] = uint8_t(std::lround((1.0 - a) * p[k] + a * c[k]));
  p[3] = 255;
}

void Line(Image& img, Eigen::Vector2d a, Eigen::Vector2d b, const std::array<uint8_t, 3>& c) {
  const int n = int(std::ceil((b - a).norm())) + 1;
  for (int k = 0; k <= n; ++k) {
    const Eigen::Vector2d p = a + (b - a) * (double(k) / n);
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) Blend(img, int(p.x()) + dx, int(p.y()) + dy, c, 1.0);
    }
  }
}

std::array<uint8_t, 3> ColourMap(double t) {  // blue -> cyan -> yellow -> red
  t = std::clamp(t, 0.0, 1.0);
  const double r = std::clamp(2.0 * t - 0.5, 0.0, 1.0),
               g = std::clamp(2.0 - std::abs(4.0 * t - 2.0), 0.0, 1.0),
               b = std::clamp(1.5 - 2.0 * t, 0.0, 1.0);
  return {uint8_t(255 * r), uint8_t(255 * g), uint8_t(255 * b)};
}

Image PlanImage(gpu::GlContext& ctx, const World& world, const WorldState& state,
                const CoverageState& coverage, const planner::StepPlan& plan) {
  const double ex = plan.grid_width * plan.grid_resolution_m;
  const double ey = plan.grid_height * plan.grid_resolution_m;
  const Vec2 centre = plan.grid_origin_m + 0.5 * Vec2(ex, ey);
  const double H = 30.0;
  CameraIntrinsics top;
  top.width = 900;
  top.height = std::max(2, int(std::lround(900.0 * ey / ex)));
  const double half_w = 0.55 * std::max(ex, ey * top.width / top.height);
  top.fov_h_rad = 2.0 * std::atan(half_w / H);
  top.near_m = 1.0;
  top.far_m = H + 10.0;
  // Looking straight down, image up = world +Y (yaw 90 deg, pitch 90 deg).
  const Iso3 X_WC = gpu::CameraPoseYawPitch(Vec3(centre.x(), centre.y(), world.floor_z + H),
                                            0.5 * std::numbers::pi, 0.5 * std::numbers::pi);
  gpu::SceneRenderer renderer(ctx, world);
  WorldState shown = state;
  shown.articulation =
      plan.chosen.articulation.empty() ? state.articulation : plan.chosen.articulation;
  Image img = renderer.Render(shown, coverage, X_WC, top);
  auto px = [&](const Vec3& p) { return gpu::ProjectToPixel(X_WC, top, p); };
  // Utility map on the floor.
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (float u : plan.utility_map) {
    if (std::isfinite(u)) {
      lo = std::min(lo, double(u));
      hi = std::max(hi, double(u));
    }
  }
  const double z = world.floor_z + 0.01;
  for (int y = 0; y < plan.grid_height; ++y) {
    for (int x = 0; x < plan.grid_width; ++x) {
      const float u = plan.utility_map[size_t(y) * plan.grid_width + x];
      if (!std::isfinite(u)) continue;
      const Vec2 o = plan.grid_origin_m + plan.grid_resolution_m * Vec2(x, y);
      const auto a = px(Vec3(o.x(), o.y(), z));
      const auto b = px(Vec3(o.x() + plan.grid_resolution_m, o.y() + plan.grid_resolution_m, z));
      if (!a || !b) continue;
      const auto c = ColourMap(hi > lo ? (u - lo) / (hi - lo) : 1.0);
      for (int py = int(std::min(a->y(), b->y())); py < int(std::max(a->y(), b->y())); ++py) {
        for (int qx = int(std::min(a->x(), b->x())); qx < int(std::max(a->x(), b->x())); ++qx) {
          Blend(img, qx, py, c, 0.55);
        }
      }
    }
  }
  // Path.
  for (size_t i = 0; i + 1 < plan.path_m.size(); ++i) {
    const auto a = px(Vec3(plan.path_m[i].x(), plan.path_m[i].y(), z + 0.02));
    const auto b = px(Vec3(plan.path_m[i + 1].x(), plan.path_m[i + 1].y(), z + 0.02));
    if (a && b) Line(img, *a, *b, {255, 255, 0});
  }
  // Frustum of the chosen viewpoint (white pyramid, 0.6 m deep).
  if (!plan.chosen.articulation.empty()) {
    const planner::Candidate& c = plan.chosen;
    const Iso3 X_WV = gpu::CameraPoseYawPitch(Vec3(c.base.x, c.base.y, c.camera_height_m),
                                              c.camera_yaw_rad, c.camera_pitch_rad);
    const double d = 0.6, th = std::tan(0.5 * world.robot.camera.fov_h_rad) * d,
                 tv = std::tan(0.5 * world.robot.camera.fov_v_rad()) * d;
    const Vec3 apex = X_WV.translation();
    std::vector<Vec3> corners;
    for (auto [sy, sz] : std::vector<std::pair<int, int>>{{1, 1}, {-1, 1}, {-1, -1}, {1, -1}}) {
      corners.push_back(X_WV * Vec3(d, sy * th, sz * tv));
    }
    const std::array<uint8_t, 3> white = {255, 255, 255};
    for (size_t k = 0; k < 4; ++k) {
      const auto a = px(apex), b = px(corners[k]), e = px(corners[(k + 1) % 4]);
      if (a && b) Line(img, *a, *b, white);
      if (b && e) Line(img, *b, *e, white);
    }
  }
  return img;
}

void Run(const PlanOptions& o) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  World world = LoadWorld(o.world);
  // The planner's context (it plans on the CPU without one). Automatic ROIs are found by
  // rendering, so a world that needs them gets it first; any other gets it only after its ROIs
  // are known to exist, so a refused world never starts the driver.
  std::unique_ptr<gpu::GlContext> ctx;
  std::string renderer;
  const auto open_context = [&] {
    try {
      ctx = gpu::GlContext::Create();
      renderer = ctx->caps().Describe();
    } catch (const EnvironmentError& e) {
      renderer = std::string("none (") + e.what() + ")";
    }
  };
  if (experiments::ResolutionRenders(world)) open_context();
  world = experiments::ResolveWorld(world, ctx.get());
  experiments::RequireRoiTexels(world);
  if (renderer.empty()) open_context();
  WorldState state = WorldState::Initial(world);
  CoverageState coverage = CoverageState::Empty(world);
  if (!o.state.empty()) LoadState(world, o.state, &state, &coverage);
  planner::PlannerParams params;
  params.seed = o.seed;
  params.top_cells = o.top_cells;
  params.consider_pairs = o.pairs;
  params.include_handle_detour = o.detour;
  params.height_samples = o.height_samples;
  params.ig_width_px = o.ig_width;
  params.ig_height_px = o.ig_height;
  params.panorama_width_px = o.panorama_width;
  std::vector<experiments::Override> overrides;
  for (const std::string& s : o.set) overrides.push_back(experiments::ParseOverride(s));
  experiments::ApplyOverrides(overrides, world, params);
  params.Validate();
  // The start of a run is repaired as `articover run` repairs it; a saved mid-run state is
  // planned from as it is (the planner snaps a robot that physics left on an inscribed cell).
  std::optional<gpu::StartRepair> repair;
  if (o.state.empty()) repair = gpu::RepairStart(world, state);
  if (repair) std::fprintf(stderr, "%s\n", repair->Line().c_str());

  experiments::CheckPlannerTimeout(o.planner_timeout_s);
  experiments::ExternalPlannerOptions eo;
  eo.out_dir = o.out;
  eo.timeout_s = o.planner_timeout_s;
  eo.world_path = o.world;
  auto planner = experiments::MakeRunPlanner(o.planner, world, ctx.get(), params, eo);
  const auto t1 = Clock::now();
  const planner::StepPlan plan = planner->Plan(state, coverage);
  const auto t2 = Clock::now();
  planner->OnRunEnd("finished", "one plan");

  std::error_code ec;
  fs::create_directories(o.out, ec);
  if (ec) throw InputError(o.out, "--out", "cannot create the directory: " + ec.message());
  nlohmann::json j = planner::ToJson(plan, world);
  const BuildInfo build = GetBuildInfo();
  j["world"] = world.name;
  j["world_file"] = o.world;
  j["state_file"] = o.state;
  if (repair) {
    j["start_repair"] = {{"from", {repair->from_m.x(), repair->from_m.y()}},
                         {"to", {repair->to_m.x(), repair->to_m.y()}},
                         {"reason", repair->reason}};
  }
  j["params"] = planner::ToJson(params);
  j["renderer"] = renderer;
  j["setup_ms"] = std::chrono::duration<double, std::milli>(t1 - t0).count();
  j["plan_ms"] = std::chrono::duration<double, std::milli>(t2 - t1).count();
  j["build"] = {{"version", build.version},
                {"git_revision", build.git_revision},
                {"build_type", build.build_type},
                {"host", build.host}};
  {
    std::ofstream f(fs::path(o.out) / "step.json");
    f << j.dump(2) << "\n";
    if (!f) throw InputError((fs::path(o.out) / "step.json").string(), "", "cannot write");
  }
  if (ctx && !o.no_png) {
    WritePng(fs::path(o.out) / "plan.png", PlanImage(*ctx, world, state, coverage, plan));
  }
  std::string what;
  for (int k : plan.chosen.objects)
    what += (what.empty() ? "" : "+") + world.objects[size_t(k)].name;
  std::printf("%s: %s%s  U=%.4f IG=%lld at (%.2f, %.2f) path %.2f m (grid %.2f m), %.0f ms -> %s\n",
              planner->name().c_str(), plan.stop ? "STOP " : "",
              plan.stop ? plan.stop_reason.c_str()
                        : (what.empty() ? "move nothing" : ("open " + what).c_str()),
              plan.chosen.utility, (long long)plan.chosen.ig_confirmed, plan.chosen.base.x,
              plan.chosen.base.y, plan.path_length_m, plan.grid_path_length_m,
              std::chrono::duration<double, std::milli>(t2 - t1).count(), o.out.c_str());
}

const Registrar kReg{
    "plan", "one next-best-view step (step.json + plan.png with the utility map, Fig. 5a)",
    [](CLI::App& sub) {
      auto o = std::make_shared<PlanOptions>();
      sub.add_option("world", o->world, "world file (.yaml, .urdf, .dae)")->required();
      sub.add_option("--state", o->state, "STATE.json (docs/planner.md); default: initial state");
      std::string names;
      for (const std::string& n : planner::PlannerNames()) names += (names.empty() ? "" : ", ") + n;
      sub.add_option("--planner", o->planner,
                     "one of: " + names + "; or \"exec:COMMAND\", python:MODULE:CLASS")
          ->capture_default_str();
      sub.add_option("--planner-timeout-s", o->planner_timeout_s,
                     "an external planner's time for each answer")
          ->capture_default_str();
      sub.add_option("--seed", o->seed, "seed (random planner, OMPL)")->capture_default_str();
      sub.add_option("--top-cells", o->top_cells, "cells confirmed with Alg. 4")
          ->capture_default_str();
      sub.add_option("--height-samples", o->height_samples, "camera heights over [z_min, z_max]")
          ->capture_default_str();
      sub.add_option("--ig-width", o->ig_width, "Alg. 4 render width")->capture_default_str();
      sub.add_option("--ig-height", o->ig_height, "Alg. 4 render height")->capture_default_str();
      sub.add_option("--panorama-width", o->panorama_width, "Alg. 5 panorama width")
          ->capture_default_str();
      sub.add_option("--set", o->set,
                     "KEY=VALUE: a planner parameter or world cost, as `articover run --set` "
                     "(applied after the flags above; repeatable)");
      sub.add_flag("--pairs", o->pairs, "also consider pairs of objects");
      sub.add_flag("--handle-detour", o->detour, "travel via the handle pose of the moved object");
      sub.add_flag("--no-png", o->no_png, "skip plan.png");
      sub.add_option("--out", o->out, "output directory")->required();
      sub.callback([o] { Run(*o); });
    }};

}  // namespace cmd_plan
}  // namespace articover::cli
