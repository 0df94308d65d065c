// `articover costmap WORLD --out DIR`: Alg. 1 (occupancy by rendering -> distance transform ->
// nav2 inflation costmap) for one world state, plus optionally the shortest-path field from a
// start cell (Alg. 2-3), written as .npy maps, a PNG and costmap.json (everything a run needs
// to be reproduced and compared: grid, parameters, backends and why, renderer, stage times).
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "articover/core/error.h"
#include "articover/core/image.h"
#include "articover/experiments/build_info.h"
#include "articover/experiments/npy.h"
#include "articover/gpu/context.h"
#include "articover/gpu/costmap.h"
#include "articover/gpu/navigation.h"
#include "articover/gpu/occupancy.h"
#include "articover/gpu/shortest_path.h"
#include "articover/sim/loader.h"
#include "cli_args.h"
#include "command.h"

namespace articover::cli {
namespace cmd_costmap {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr const char* kEdgeWeightDefinition =
    "w(q->p) = step(q,p) + cell_cost(p) in units of 1e-4 m; step = round(1e4 * resolution_m) "
    "straight, round(1e4 * resolution_m * sqrt(2)) diagonal; cell_cost(p) = round(1e4 * "
    "inflation_weight * nav2(p) / 252) for nav2(p) <= 252; nav2(p) in {253, 254} is impassable; "
    "8-connected, diagonal moves allowed whenever the target is passable; path_cost.npy = dist "
    "/ 1e4 (metres-equivalent), +inf where unreachable";

struct Options {
  std::string world;
  std::vector<std::string> articulations;
  std::string from;
  std::string resolution_text;         // --resolution as given
  std::optional<double> resolution_m;  // unset: the world's grid.resolution_m
  std::string backend = "auto";
  std::string path_backend = "auto";
  std::string out;
  bool snap = false;  // --snap-start
};

double Ms(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

bool NeedsGl(const std::string& name) { return name.rfind("gles", 0) == 0; }

void Run(const Options& o) {
  nlohmann::json timings;
  auto t0 = Clock::now();
  const World world = LoadWorld(o.world);
  auto t1 = Clock::now();
  timings["load"] = Ms(t0, t1);

  // ---- State ----
  WorldState state = WorldState::Initial(world);
  nlohmann::json articulation = nlohmann::json::object();
  cli::ApplyArticulations(world, o.world, o.articulations, state);
  for (size_t i = 0; i < world.objects.size(); ++i) {
    articulation[world.objects[i].name] = state.articulation[i];
  }

  // ---- Context (optional unless a GLES backend was asked for by name) ----
  std::unique_ptr<gpu::GlContext> ctx;
  std::string no_gl_reason;
  try {
    ctx = gpu::GlContext::Create();
  } catch (const EnvironmentError& e) {
    if (NeedsGl(o.backend) || NeedsGl(o.path_backend)) throw;
    no_gl_reason = e.what();
  }

  // ---- Navigator: grid, occupancy, distance, costmap, shortest paths ----
  gpu::NavigationParams np;
  np.distance_backend = o.backend;
  np.path_backend = o.path_backend;
  np.resolution_m = o.resolution_m ? *o.resolution_m : world.grid.resolution_m;
  t0 = Clock::now();
  gpu::Navigator nav(ctx.get(), world, np);  // shader builds, mesh upload, backend choice
  t1 = Clock::now();
  timings["setup"] = Ms(t0, t1);
  const gpu::GridGeometry& grid = nav.geometry();
  const gpu::InflationParams& inflation = nav.inflation();

  nlohmann::json path_json = nullptr;
  std::optional<gpu::Grid<float>> path_cost;
  gpu::NavigationMaps maps;
  if (!o.from.empty()) {
    const size_t comma = o.from.find(',');
    if (comma == std::string::npos) throw InputError("", "--from", "'" + o.from + "' is not x,y");
    const Vec2 p(ParseFinite(o.from.substr(0, comma), "--from"),
                 ParseFinite(o.from.substr(comma + 1), "--from"));
    try {
      maps = nav.Compute(state, p, o.snap ? gpu::SourceMode::kSnap : gpu::SourceMode::kStrict);
    } catch (const InputError& e) {
      throw InputError("", "--from", e.problem());
    }
    path_cost = maps.paths.ToMetres();
    path_json = {{"from_m", {p.x(), p.y()}},
                 {"from_cell", {maps.source_cell.x(), maps.source_cell.y()}},
                 {"snapped", maps.snapped},
                 {"snap_note", maps.snap_note},
                 {"backend", maps.path_backend},
                 {"backend_reason", maps.backend_reason},
                 {"iterations", maps.paths.iterations},
                 {"global_passes", maps.paths.global_passes},
                 {"straight", maps.weights.straight},
                 {"diagonal", maps.weights.diagonal},
                 {"inflation_weight", world.costs.inflation_weight},
                 {"edge_weight_definition", kEdgeWeightDefinition}};
  } else {
    maps = nav.ComputeCostmap(state);
  }
  for (const auto& [stage, ms] : maps.timings_ms) timings[stage] = ms;
  const gpu::OccupancyGrid& occupancy = maps.occupancy;
  const gpu::Costmap& cm = maps.costmap;
  const std::string& occupancy_backend = maps.occupancy_backend;
  const int passes = cm.distance.passes;

  // ---- Write ----
  t0 = Clock::now();
  std::error_code ec;
  fs::create_directories(o.out, ec);
  if (ec) throw InputError(o.out, "--out", "cannot create the directory: " + ec.message());
  const fs::path out(o.out);
  experiments::WriteNpy((out / "occupancy.npy").string(), occupancy);
  experiments::WriteNpy((out / "distance_m.npy").string(), cm.distance.distance_m);
  experiments::WriteNpy((out / "cost.npy").string(), cm.cost);
  if (path_cost) experiments::WriteNpy((out / "path_cost.npy").string(), *path_cost);
  Image png(grid.width, grid.height);
  for (int y = 0; y < grid.height; ++y) {
    for (int x = 0; x < grid.width; ++x) {
      uint8_t* px = png.pixel(x, grid.height - 1 - y);  // PNG row 0 = the top = max world y
      const uint8_t v = cm.nav2.at(x, y);
      px[0] = px[1] = px[2] = v;
      px[3] = 255;
    }
  }
  WritePng(out / "costmap_nav2.png", png);

  const BuildInfo build = GetBuildInfo();
  nlohmann::json j;
  j["world"] = world.name;
  j["world_file"] = o.world;
  j["articulation"] = articulation;
  j["grid"] = {{"origin_m", {grid.origin_m.x(), grid.origin_m.y()}},
               {"resolution_m", grid.resolution_m},
               {"width", grid.width},
               {"height", grid.height},
               {"layout",
                "npy arrays are (height, width), row y = world y origin + (y + 0.5) * resolution "
                "(row 0 at the origin); the PNG has row 0 at the top (max y)"}};
  j["height_band_m"] = {world.robot.height_band_min_m, world.robot.height_band_max_m};
  j["inflation"] = {{"inscribed_radius_m", inflation.inscribed_radius_m},
                    {"inflation_radius_m", inflation.inflation_radius_m},
                    {"cost_scaling_factor", inflation.cost_scaling_factor},
                    {"inflation_weight", world.costs.inflation_weight},
                    {"cost_npy",
                     "nav2 / 252 for nav2 <= 252, +inf for 253 (inscribed) and 254 "
                     "(lethal)"}};
  j["edge_weight_definition"] = kEdgeWeightDefinition;
  j["backends"] = {{"occupancy", occupancy_backend},
                   {"distance", maps.distance_backend},
                   {"distance_reason", maps.distance_reason},
                   {"distance_passes", passes},
                   {"costmap", "cpu (MakeCostmap after readback)"}};
  j["path"] = path_json;
  j["renderer"] = ctx ? ctx->caps().Describe() : "none (" + no_gl_reason + ")";
  j["build"] = {{"version", build.version},
                {"git_revision", build.git_revision},
                {"build_type", build.build_type},
                {"host", build.host}};
  t1 = Clock::now();
  timings["write"] = Ms(t0, t1);
  j["timings_ms"] = timings;
  std::ofstream f(out / "costmap.json");
  f << j.dump(2) << "\n";
  if (!f) throw InputError((out / "costmap.json").string(), "", "cannot write");
  std::printf("costmap %dx%d (%.3f m) distance %s, occupancy %s -> %s\n", grid.width, grid.height,
              grid.resolution_m, maps.distance_backend.c_str(), occupancy_backend.c_str(),
              o.out.c_str());
}

const Registrar kReg{
    "costmap",
    "Alg. 1: occupancy, distance and nav2 inflation costmap of a world state (+ path costs)",
    [](CLI::App& sub) {
      auto o = std::make_shared<Options>();
      sub.add_option("world", o->world, "world file (.yaml, .urdf, .dae)")->required();
      sub.add_option("--articulation", o->articulations,
                     "NAME=P, p in [0,1] (0 closed, 1 open); repeatable");
      sub.add_option("--from", o->from, "x,y (m): also write path_cost.npy from this point");
      auto* res = sub.add_option("--resolution", o->resolution_text,
                                 "cell size in m (default: the world's grid.resolution_m)");
      sub.add_option("--backend", o->backend,
                     "distance transform: auto, cpu, gles, or a name (cpu-edt, gles-jfa, "
                     "gles-jfa-bounded, gles-jfa+1, ...)")
          ->capture_default_str();
      sub.add_option("--path-backend", o->path_backend,
                     "shortest paths: auto, cpu, gles, or a name (cpu-dial, cpu-dijkstra, "
                     "gles-bf-flags, gles-bf-xfb, gles-bf-tiles)")
          ->capture_default_str();
      sub.add_flag("--snap-start", o->snap,
                   "if --from is on an impassable cell, start from the nearest passable cell "
                   "within the footprint radius (reported in costmap.json) instead of failing");
      sub.add_option("--out", o->out, "output directory")->required();
      sub.callback([o, res] {
        Options copy = *o;
        if (res->count() > 0) {
          const std::string& text = copy.resolution_text;
          copy.resolution_m = ParseFinite(text, "--resolution");
          if (!(*copy.resolution_m > 0.0)) {
            throw InputError("", "--resolution",
                             "must be a positive number of metres, got " + text);
          }
        }
        Run(copy);
      });
    }};

}  // namespace cmd_costmap
}  // namespace articover::cli
