// `articover utility WORLD [--object NAME --open P] [--exhaustive] [--stride K] --out DIR`:
// Alg. 6, the utility map estimated from panoramas at the opening edges of the object under
// test, optionally against the exhaustive ground truth (Alg. 4 best orientation at every
// stride-th reachable cell), as in the paper's Fig. 4. Writes utility_estimated.npy (float32,
// -inf where unreachable), ig_estimated.npy, with --exhaustive utility_exhaustive.npy (NaN where
// not evaluated, -inf unreachable) and comparison.json, heat-map PNGs on a shared colour scale
// (unreachable grey) and utility.json (anchors, parameters, renderer, timings).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "articover/experiments/npy.h"
#include "articover/gpu/context.h"
#include "articover/gpu/image.h"
#include "articover/gpu/info_gain.h"
#include "articover/gpu/navigation.h"
#include "articover/gpu/utility.h"
#include "articover/sim/error.h"
#include "articover/sim/loader.h"
#include "command.h"

namespace articover::cli {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

struct Options {
  std::string world;
  std::string object;
  double open = 1.0;
  bool exhaustive = false;
  int stride = 1;
  double resolution_m = 0.0;
  int panorama_width = 512;
  std::string integrator = "auto";
  std::string method = "scan";
  bool inside = false;
  int ig_width = 160, ig_height = 120;
  int yaw_samples = 18, pitch_samples = 8;
  double roi_scope_m = 0.0;
  std::string out;
};

double Ms(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

// A viridis-like ramp.
void Colour(double t, uint8_t* px) {
  static const double k[5][3] = {
      {68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {253, 231, 37}};
  t = std::clamp(t, 0.0, 1.0) * 4.0;
  const int i = std::min(3, int(t));
  const double f = t - i;
  for (int c = 0; c < 3; ++c) px[c] = uint8_t(std::lround(k[i][c] * (1 - f) + k[i + 1][c] * f));
  px[3] = 255;
}

// Heat map: finite cells coloured on [lo, hi], -inf grey, NaN (not evaluated) takes the value
// of the evaluated cell of its stride block when that one is finite and the cell reachable.
gpu::Image HeatMap(const gpu::Grid<float>& u, const gpu::Grid<float>& reach_mask, int stride,
                   double lo, double hi) {
  const int W = u.width(), H = u.height();
  const int k = std::max(1, 320 / std::max(W, H));  // upscale small grids (k x k per cell)
  gpu::Image img(W * k, H * k);
  for (int y = 0; y < H; ++y) {
    for (int x = 0; x < W; ++x) {
      uint8_t cell_px[4];
      uint8_t* px = cell_px;
      float v = u.at(x, y);
      if (std::isnan(v)) {
        const float s = u.at(x - x % stride, y - y % stride);
        v = std::isfinite(reach_mask.at(x, y)) ? s : -std::numeric_limits<float>::infinity();
      }
      if (!std::isfinite(v)) {
        px[0] = px[1] = px[2] = 128;
        px[3] = 255;
      } else {
        Colour(hi > lo ? (v - lo) / (hi - lo) : 0.5, px);
      }
      for (int dy = 0; dy < k; ++dy) {
        for (int dx = 0; dx < k; ++dx) {
          std::copy(cell_px, cell_px + 4, img.pixel(x * k + dx, (H - 1 - y) * k + dy));
        }
      }
    }
  }
  return img;
}

void Run(const Options& o) {
  nlohmann::json timings;
  const World world = LoadWorld(o.world);
  WorldState state = WorldState::Initial(world);
  const std::vector<double> p_prev = state.articulation;
  int object = -1;
  if (!o.object.empty()) {
    object = world.FindObject(o.object);
    if (object < 0) {
      std::string known;
      for (const auto& obj : world.objects) known += (known.empty() ? "" : ", ") + obj.name;
      throw InputError(o.world, "--object",
                       "no articulated object '" + o.object + "' (known: " + known + ")");
    }
    if (!(o.open >= 0.0 && o.open <= 1.0)) {
      throw InputError("", "--open", "p must be in [0, 1], got " + std::to_string(o.open));
    }
    state.articulation[size_t(object)] = o.open;
  }
  if (o.stride < 1) throw InputError("", "--stride", "must be >= 1");
  gpu::IntegralMethod method;
  if (o.method == "scan") {
    method = gpu::IntegralMethod::kScan;
  } else if (o.method == "propagation") {
    method = gpu::IntegralMethod::kPropagation;
  } else {
    throw InputError("", "--method", "'" + o.method + "' is not scan or propagation");
  }

  auto gl = gpu::GlContext::Create();  // panoramas need GL (EnvironmentError otherwise)
  auto t0 = Clock::now();
  gpu::NavigationParams np;
  np.resolution_m = o.resolution_m;
  gpu::Navigator nav(gl.get(), world, np);
  const Vec2 start(world.robot.initial_pose.x, world.robot.initial_pose.y);
  const gpu::NavigationMaps maps = nav.Compute(state, start, gpu::SourceMode::kSnap);
  auto t1 = Clock::now();
  timings["navigation"] = Ms(t0, t1);

  gpu::UtilityParams up;
  up.panorama.width_px = o.panorama_width;
  up.integrator = o.integrator;
  up.method = method;
  up.anchors.inside_opening = o.inside;
  gpu::UtilityEstimator est(*gl, world, nav.geometry(), up);
  const gpu::AnchorSet anchor_set = gpu::MakeUtilityAnchors(world, state, object, up.anchors);
  // --roi-scope R: only ROIs whose centroid lies within R of an anchor count (the others are
  // marked observed for BOTH maps), so that a scene with many ROIs compares the object's
  // contents rather than everything else in view.
  CoverageState coverage = CoverageState::Empty(world);
  int scoped_out = 0;
  if (o.roi_scope_m > 0.0) {
    const std::vector<Iso3> X_WL = LinkPoses(world, state);
    for (size_t r = 0; r < world.rois.size(); ++r) {
      const RoiSurface& roi = world.rois[r];
      if (roi.mesh.positions.empty()) continue;
      Vec3 c = Vec3::Zero();
      for (const Vec3f& p : roi.mesh.positions) c += p.cast<double>();
      c = X_WL[size_t(roi.link)] * (c / double(roi.mesh.positions.size()));
      bool near = false;
      for (const auto& a : anchor_set.anchors) near |= (a.position_W - c).norm() <= o.roi_scope_m;
      if (!near) {
        coverage.observed[r] = roi.texel_mask;
        ++scoped_out;
      }
    }
  }
  t0 = Clock::now();
  const gpu::UtilityMap map = est.EstimateWithAnchors(state, p_prev, coverage, maps, anchor_set);
  t1 = Clock::now();
  timings["estimate"] = Ms(t0, t1);
  for (const auto& [k, v] : map.timings_ms) timings["estimate/" + k] = v;

  std::error_code ec;
  fs::create_directories(o.out, ec);
  if (ec) throw InputError(o.out, "--out", "cannot create the directory: " + ec.message());
  const fs::path out(o.out);
  experiments::WriteNpy((out / "utility_estimated.npy").string(), map.utility);
  experiments::WriteNpy((out / "ig_estimated.npy").string(), map.ig_texels);

  nlohmann::json j;
  j["world"] = world.name;
  j["world_file"] = o.world;
  j["object"] = object >= 0 ? nlohmann::json(o.object) : nlohmann::json(nullptr);
  j["open"] = object >= 0 ? o.open : 0.0;
  j["grid"] = {{"origin_m", {maps.geometry.origin_m.x(), maps.geometry.origin_m.y()}},
               {"resolution_m", maps.geometry.resolution_m},
               {"width", maps.geometry.width},
               {"height", maps.geometry.height}};
  j["start"] = {{"from_m", {start.x(), start.y()}},
                {"cell", {maps.source_cell.x(), maps.source_cell.y()}},
                {"snap_note", maps.snap_note}};
  j["costs"] = {{"alpha", world.costs.alpha},
                {"beta", world.costs.beta},
                {"gain_per_texel", world.costs.gain_per_texel},
                {"travel_cost_per_m", world.costs.travel_cost_per_m},
                {"inflation_weight", world.costs.inflation_weight},
                {"articulation_cost", map.articulation_cost}};
  j["roi_scope_m"] = o.roi_scope_m;
  j["rois_scoped_out"] = scoped_out;
  j["panorama_width_px"] = o.panorama_width;
  j["integrator"] = map.integrator;
  j["method"] = o.method;
  j["passes"] = map.passes;
  j["camera_height_m"] = map.camera_height_m;
  nlohmann::json anchors = nlohmann::json::array();
  for (const auto& a : map.anchors) {
    anchors.push_back({{"name", a.name},
                       {"source", a.source},
                       {"position_m", {a.position_W.x(), a.position_W.y(), a.position_W.z()}},
                       {"start_azimuth_deg", a.start_azimuth_rad * 180.0 / 3.14159265358979},
                       {"direction", a.direction},
                       {"weight", a.weight}});
  }
  j["anchors"] = anchors;
  j["notes"] = map.notes;
  j["navigation_backends"] = {{"occupancy", maps.occupancy_backend},
                              {"distance", maps.distance_backend},
                              {"path", maps.path_backend}};
  j["renderer"] = gl->caps().Describe();
  j["utility_npy"] = "float32 (height, width), row y = world y; -inf where unreachable";

  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  auto extend = [&](const gpu::Grid<float>& g) {
    for (float v : g.data) {
      if (std::isfinite(v)) {
        lo = std::min(lo, double(v));
        hi = std::max(hi, double(v));
      }
    }
  };
  extend(map.utility);
  int best = map.BestCell();
  if (best >= 0) {
    const Eigen::Vector2d c =
        maps.geometry.CellCenter(best % maps.geometry.width, best / maps.geometry.width);
    j["best_estimated"] = {{"cell", best},
                           {"x_m", c.x()},
                           {"y_m", c.y()},
                           {"utility", map.utility.data[size_t(best)]}};
  }
  if (o.exhaustive) {
    gpu::InfoGainParams igp;
    igp.width_px = o.ig_width;
    igp.height_px = o.ig_height;
    auto ig = gpu::MakeInfoGain("gles", gl.get(), world, igp);
    ig->SetState(state);
    ig->SetCoverage(coverage);
    gpu::OrientationSamples samples = gpu::OrientationSamples::ForRobot(world.robot);
    samples.yaw_samples = o.yaw_samples;
    samples.pitch_samples = o.pitch_samples;
    t0 = Clock::now();
    gpu::Grid<float> ig_true;
    const gpu::Grid<float> truth = gpu::ExhaustiveUtility(
        *ig, world, maps, map.camera_height_m, samples, o.stride, map.articulation_cost, &ig_true);
    t1 = Clock::now();
    timings["exhaustive"] = Ms(t0, t1);
    experiments::WriteNpy((out / "utility_exhaustive.npy").string(), truth);
    experiments::WriteNpy((out / "ig_exhaustive.npy").string(), ig_true);
    extend(truth);
    const gpu::UtilityComparison c = gpu::CompareUtility(map.utility, truth);
    // The information gain alone (the cost term is shared by both maps and inflates the
    // utility correlations): over the same cells.
    gpu::Grid<float> ig_est_masked = map.ig_texels;
    for (size_t i = 0; i < ig_est_masked.data.size(); ++i) {
      if (!std::isfinite(map.utility.data[i])) {
        ig_est_masked.data[i] = -std::numeric_limits<float>::infinity();
      }
    }
    const gpu::UtilityComparison ci = gpu::CompareUtility(ig_est_masked, ig_true);
    auto cell_xy = [&](int cell) {
      if (cell < 0) return nlohmann::json(nullptr);
      const Eigen::Vector2d p =
          maps.geometry.CellCenter(cell % maps.geometry.width, cell / maps.geometry.width);
      return nlohmann::json({p.x(), p.y()});
    };
    // The ROIs the object can hide: on the link its joint moves or on the link it is mounted
    // on (a drawer's bottom, a cupboard's shelves). With none, opening it reveals nothing and
    // the exhaustive truth only measures what the configuration lets other cells see.
    nlohmann::json object_rois = nlohmann::json::array();
    if (object >= 0) {
      const Joint& joint = world.joints[size_t(world.objects[size_t(object)].joint)];
      for (const RoiSurface& roi : world.rois) {
        if (roi.link == joint.parent_link || roi.link == joint.child_link) {
          object_rois.push_back(roi.name);
        }
      }
    }
    nlohmann::json cj = {
        {"object_kind", object >= 0 ? world.objects[size_t(object)].kind : std::string()},
        {"object_rois", object_rois},
        {"cells", c.cells},
        {"spearman", c.spearman},
        {"pearson", c.pearson},
        {"top10_k", c.k10},
        {"top10_overlap", c.top10_overlap},
        {"top1pct_k", c.k1pct},
        {"top1pct_overlap", c.top1pct_overlap},
        {"regret", c.regret},
        {"regret_relative", c.regret_relative},
        {"best_true_cell_m", cell_xy(c.best_true_cell)},
        {"best_estimated_cell_m", cell_xy(c.best_estimated_cell)},
        {"true_best_utility", c.best_true_cell >= 0 ? truth.data[size_t(c.best_true_cell)] : 0.f},
        {"true_utility_at_estimated_best",
         c.best_estimated_cell >= 0 ? truth.data[size_t(c.best_estimated_cell)] : 0.f},
        {"ig_spearman", ci.spearman},
        {"ig_pearson", ci.pearson},
        {"ig_top10_overlap", ci.top10_overlap},
        {"stride", o.stride},
        {"ig_camera_px", {o.ig_width, o.ig_height}},
        {"orientations", {o.yaw_samples, o.pitch_samples}},
        {"definition",
         "over cells where both maps are finite (reachable and evaluated); regret = true "
         "utility at the true best minus true utility at the estimate's best"}};
    std::ofstream cf(out / "comparison.json");
    cf << cj.dump(2) << "\n";
    j["comparison"] = cj;
    gpu::WritePng(out / "utility_exhaustive.png", HeatMap(truth, map.utility, o.stride, lo, hi));
  }
  gpu::WritePng(out / "utility_estimated.png", HeatMap(map.utility, map.utility, 1, lo, hi));
  j["colour_scale"] = {lo, hi};
  j["timings_ms"] = timings;
  std::ofstream f(out / "utility.json");
  f << j.dump(2) << "\n";
  if (!f) throw InputError((out / "utility.json").string(), "", "cannot write");
  std::printf("utility %dx%d, %zu anchors, integrator %s -> %s\n", maps.geometry.width,
              maps.geometry.height, map.anchors.size(), map.integrator.c_str(), o.out.c_str());
}

const Registrar kReg{
    "utility",
    "Alg. 6: utility map from panoramas at opening edges (+ exhaustive ground truth, Fig. 4)",
    [](CLI::App& sub) {
      auto o = std::make_shared<Options>();
      sub.add_option("world", o->world, "world file (.yaml, .urdf, .dae)")->required();
      sub.add_option("--object", o->object, "articulated object under test");
      sub.add_option("--open", o->open, "tested p of --object in [0,1]")->capture_default_str();
      sub.add_flag("--exhaustive", o->exhaustive, "also the ground truth by Alg. 4 (slow)");
      sub.add_option("--stride", o->stride, "exhaustive: every K-th cell in x and y")
          ->capture_default_str();
      sub.add_option("--resolution", o->resolution_m, "cell size in m (0: the world's)");
      sub.add_option("--panorama-width", o->panorama_width, "equirectangular width (px)")
          ->capture_default_str();
      sub.add_option("--integrator", o->integrator, "auto, cpu or gles")->capture_default_str();
      sub.add_option("--method", o->method, "scan or propagation")->capture_default_str();
      sub.add_flag("--inside-opening", o->inside, "also a windowed anchor inside the opening");
      sub.add_option("--ig-width", o->ig_width, "exhaustive: IG camera width (px)")
          ->capture_default_str();
      sub.add_option("--ig-height", o->ig_height, "exhaustive: IG camera height (px)")
          ->capture_default_str();
      sub.add_option("--yaw-samples", o->yaw_samples)->capture_default_str();
      sub.add_option("--pitch-samples", o->pitch_samples)->capture_default_str();
      sub.add_option("--roi-scope", o->roi_scope_m,
                     "m: only ROIs with a centroid within this distance of an anchor count, for "
                     "both maps (0: all ROIs)")
          ->capture_default_str();
      sub.add_option("--out", o->out, "output directory")->required();
      sub.callback([o] { Run(*o); });
    }};

}  // namespace
}  // namespace articover::cli
