// `articover utility` (utility_comparison.h): Alg. 6's estimated utility map, optionally
// against the exhaustive Alg. 4 ground truth, with heat maps and the comparison's numbers.
#include "articover/experiments/utility_comparison.h"

#include "articover/experiments/auto_world.h"
#include "articover/experiments/bound.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "articover/core/error.h"
#include "articover/core/image.h"
#include "articover/core/timer.h"
#include "articover/experiments/npy.h"
#include "articover/gpu/context.h"
#include "articover/gpu/info_gain.h"
#include "articover/gpu/navigation.h"
#include "articover/gpu/start_repair.h"
#include "articover/gpu/utility.h"
#include "articover/planner/plan_json.h"
#include "articover/sim/loader.h"

namespace articover::experiments {
namespace {

namespace fs = std::filesystem;
using Clock = SteadyClock;
using nlohmann::json;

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
Image HeatMap(const gpu::Grid<float>& u, const gpu::Grid<float>& reach_mask, int stride, double lo,
              double hi) {
  const int W = u.width(), H = u.height();
  const int k = std::max(1, 320 / std::max(W, H));  // upscale small grids (k x k per cell)
  Image img(W * k, H * k);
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

// The shared colour scale of the heat maps: the range of the finite values of every map.
struct ColourScale {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  void Extend(const gpu::Grid<float>& g) {
    for (float v : g.data) {
      if (std::isfinite(v)) {
        lo = std::min(lo, double(v));
        hi = std::max(hi, double(v));
      }
    }
  }
};

// The index of the object under test (-1: none), its tested p set in state.
int ObjectUnderTest(const World& world, const UtilityComparisonOptions& o, WorldState& state) {
  if (o.object.empty()) return -1;
  const int object = world.FindObject(o.object);
  if (object < 0) {
    std::string known;
    for (const auto& obj : world.objects) known += (known.empty() ? "" : ", ") + obj.name;
    throw InputError(o.world_file, "--object",
                     "no articulated object '" + o.object + "' (known: " + known + ")");
  }
  if (!(o.open >= 0.0 && o.open <= 1.0)) {
    throw InputError("", "--open", "p must be in [0, 1], got " + std::to_string(o.open));
  }
  state.articulation[size_t(object)] = o.open;
  return object;
}

gpu::IntegralMethod ParseMethod(const std::string& method) {
  if (method == "scan") return gpu::IntegralMethod::kScan;
  if (method == "propagation") return gpu::IntegralMethod::kPropagation;
  throw InputError("", "--method", "'" + method + "' is not scan or propagation");
}

// --roi-scope R: only ROIs whose centroid lies within R of an anchor count (the others are
// marked observed for BOTH maps), so that a scene with many ROIs compares the object's
// contents rather than everything else in view.
CoverageState ScopedCoverage(const World& world, const WorldState& state,
                             const gpu::AnchorSet& anchors, double scope_m, int* scoped_out) {
  CoverageState coverage = CoverageState::Empty(world);
  if (!(scope_m > 0.0)) return coverage;
  const std::vector<Iso3> X_WL = LinkPoses(world, state);
  for (size_t r = 0; r < world.rois.size(); ++r) {
    const RoiSurface& roi = world.rois[r];
    if (roi.mesh.positions.empty()) continue;
    Vec3 c = Vec3::Zero();
    for (const Vec3f& p : roi.mesh.positions) c += p.cast<double>();
    c = X_WL[size_t(roi.link)] * (c / double(roi.mesh.positions.size()));
    bool near = false;
    for (const auto& a : anchors.anchors) near |= (a.position_W - c).norm() <= scope_m;
    if (!near) {
      coverage.observed[r] = roi.texel_mask;
      ++*scoped_out;
    }
  }
  return coverage;
}

// Everything the estimate gave, for utility.json and the exhaustive comparison.
struct Estimate {
  Estimate(const UtilityComparisonOptions& options, const World& w, const WorldState& s)
      : o(options), world(w), state(s) {}
  const UtilityComparisonOptions& o;
  const World& world;
  const WorldState& state;
  int object = -1;
  Vec2 start;
  std::optional<gpu::StartRepair> repair;  // how the world's start was moved, if it was
  gpu::NavigationMaps maps;
  CoverageState coverage;
  int scoped_out = 0;
  gpu::UtilityMap map;
};

json AnchorsJson(const std::vector<gpu::UtilityAnchor>& anchors) {
  json out = json::array();
  for (const auto& a : anchors) {
    out.push_back({{"name", a.name},
                   {"source", a.source},
                   {"position_m", {a.position_W.x(), a.position_W.y(), a.position_W.z()}},
                   {"start_azimuth_deg", a.start_azimuth_rad * 180.0 / 3.14159265358979},
                   {"direction", a.direction},
                   {"weight", a.weight}});
  }
  return out;
}

// utility.json without the comparison, colour scale and timings.
json UtilityJson(const Estimate& e, const std::string& renderer) {
  const UtilityComparisonOptions& o = e.o;
  const World& world = e.world;
  const gpu::NavigationMaps& maps = e.maps;
  json j;
  j["world"] = world.name;
  j["world_file"] = o.world_file;
  j["object"] = e.object >= 0 ? json(o.object) : json(nullptr);
  j["open"] = e.object >= 0 ? o.open : 0.0;
  j["grid"] = {{"origin_m", {maps.geometry.origin_m.x(), maps.geometry.origin_m.y()}},
               {"resolution_m", maps.geometry.resolution_m},
               {"width", maps.geometry.width},
               {"height", maps.geometry.height}};
  j["start"] = {{"from_m", {e.start.x(), e.start.y()}},
                {"cell", {maps.source_cell.x(), maps.source_cell.y()}},
                {"snap_note", maps.snap_note},
                {"repair", e.repair ? json(e.repair->Line()) : json(nullptr)}};
  j["costs"] = planner::ToJson(world.costs);
  j["costs"]["articulation_cost"] = e.map.articulation_cost;
  j["roi_scope_m"] = o.roi_scope_m;
  j["rois_scoped_out"] = e.scoped_out;
  j["panorama_width_px"] = o.panorama_width;
  j["integrator"] = e.map.integrator;
  j["method"] = o.method;
  j["passes"] = e.map.passes;
  j["camera_height_m"] = e.map.camera_height_m;
  j["anchors"] = AnchorsJson(e.map.anchors);
  j["notes"] = e.map.notes;
  j["navigation_backends"] = {{"occupancy", maps.occupancy_backend},
                              {"distance", maps.distance_backend},
                              {"path", maps.path_backend}};
  j["renderer"] = renderer;
  j["utility_npy"] = "float32 (height, width), row y = world y; -inf where unreachable";
  return j;
}

// The ROIs the object can hide: on the link its joint moves or on the link it is mounted on
// (a drawer's bottom, a cupboard's shelves). With none, opening it reveals nothing and the
// exhaustive truth only measures what the configuration lets other cells see.
json ObjectRois(const World& world, int object) {
  json object_rois = json::array();
  if (object < 0) return object_rois;
  const Joint& joint = world.joints[size_t(world.objects[size_t(object)].joint)];
  for (const RoiSurface& roi : world.rois) {
    if (roi.link == joint.parent_link || roi.link == joint.child_link) {
      object_rois.push_back(roi.name);
    }
  }
  return object_rois;
}

// comparison.json: the estimate against the exhaustive truth, utility and IG alone.
json ComparisonJson(const Estimate& e, const gpu::Grid<float>& truth,
                    const gpu::Grid<float>& ig_true) {
  const UtilityComparisonOptions& o = e.o;
  const gpu::UtilityMap& map = e.map;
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
  const gpu::GridGeometry& g = e.maps.geometry;
  auto cell_xy = [&](int cell) {
    if (cell < 0) return json(nullptr);
    const Eigen::Vector2d p = g.CellCenter(cell % g.width, cell / g.width);
    return json({p.x(), p.y()});
  };
  return {{"object_kind", e.object >= 0 ? e.world.objects[size_t(e.object)].kind : std::string()},
          {"object_rois", ObjectRois(e.world, e.object)},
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
}

// The exhaustive ground truth: its maps, comparison.json and heat map; returns the comparison.
json Exhaustive(gpu::GlContext& gl, const Estimate& e, const fs::path& out, ColourScale& scale,
                json& timings) {
  const UtilityComparisonOptions& o = e.o;
  gpu::InfoGainParams igp;
  igp.width_px = o.ig_width;
  igp.height_px = o.ig_height;
  auto ig = gpu::MakeInfoGain("gles", &gl, e.world, igp);
  ig->SetState(e.state);
  ig->SetCoverage(e.coverage);
  gpu::OrientationSamples samples = gpu::OrientationSamples::ForRobot(e.world.robot);
  samples.yaw_samples = o.yaw_samples;
  samples.pitch_samples = o.pitch_samples;
  const auto t0 = Clock::now();
  gpu::Grid<float> ig_true;
  const gpu::Grid<float> truth =
      gpu::ExhaustiveUtility(*ig, e.world, e.maps, e.map.camera_height_m, samples, o.stride,
                             e.map.articulation_cost, &ig_true);
  timings["exhaustive"] = MsBetween(t0, Clock::now());
  WriteNpy((out / "utility_exhaustive.npy").string(), truth);
  WriteNpy((out / "ig_exhaustive.npy").string(), ig_true);
  scale.Extend(truth);
  const json cj = ComparisonJson(e, truth, ig_true);
  std::ofstream cf(out / "comparison.json");
  cf << cj.dump(2) << "\n";
  WritePng(out / "utility_exhaustive.png",
           HeatMap(truth, e.map.utility, o.stride, scale.lo, scale.hi));
  return cj;
}

fs::path CreateOutDir(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw InputError(dir, "--out", "cannot create the directory: " + ec.message());
  return fs::path(dir);
}

}  // namespace

std::string WriteUtilityComparison(const UtilityComparisonOptions& o, const std::string& out_dir) {
  json timings;
  World world = LoadWorld(o.world_file);
  // Panoramas need GL (EnvironmentError otherwise); automatic ROIs are found with it.
  std::unique_ptr<gpu::GlContext> gl;
  if (ResolutionRenders(world)) gl = gpu::GlContext::Create();
  world = ResolveWorld(world, gl.get());
  RequireRoiTexels(world);
  WorldState state = WorldState::Initial(world);
  const std::optional<gpu::StartRepair> repair = gpu::RepairStart(world, state);
  if (repair) std::fprintf(stderr, "%s\n", repair->Line().c_str());
  const std::vector<double> p_prev = state.articulation;
  Estimate e(o, world, state);
  e.repair = repair;
  e.object = ObjectUnderTest(world, o, state);
  if (o.stride < 1) throw InputError("", "--stride", "must be >= 1");
  const gpu::IntegralMethod method = ParseMethod(o.method);

  if (!gl) gl = gpu::GlContext::Create();
  auto t0 = Clock::now();
  gpu::NavigationParams np;
  np.resolution_m = o.resolution_m;
  gpu::Navigator nav(gl.get(), world, np);
  e.start = Vec2(state.base.x, state.base.y);
  e.maps = nav.Compute(state, e.start, gpu::SourceMode::kSnap);
  timings["navigation"] = MsBetween(t0, Clock::now());

  gpu::UtilityParams up;
  up.panorama.width_px = o.panorama_width;
  up.integrator = o.integrator;
  up.method = method;
  up.anchors.inside_opening = o.inside;
  gpu::UtilityEstimator est(*gl, world, nav.geometry(), up);
  const gpu::AnchorSet anchor_set = gpu::MakeUtilityAnchors(world, state, e.object, up.anchors);
  e.coverage = ScopedCoverage(world, state, anchor_set, o.roi_scope_m, &e.scoped_out);
  t0 = Clock::now();
  e.map = est.EstimateWithAnchors(state, p_prev, e.coverage, e.maps, anchor_set);
  timings["estimate"] = MsBetween(t0, Clock::now());
  for (const auto& [k, v] : e.map.timings_ms) timings["estimate/" + k] = v;

  const fs::path out = CreateOutDir(out_dir);
  WriteNpy((out / "utility_estimated.npy").string(), e.map.utility);
  WriteNpy((out / "ig_estimated.npy").string(), e.map.ig_texels);
  json j = UtilityJson(e, gl->caps().Describe());
  ColourScale scale;
  scale.Extend(e.map.utility);
  const gpu::GridGeometry& g = e.maps.geometry;
  if (const int best = e.map.BestCell(); best >= 0) {
    const Eigen::Vector2d c = g.CellCenter(best % g.width, best / g.width);
    j["best_estimated"] = {{"cell", best},
                           {"x_m", c.x()},
                           {"y_m", c.y()},
                           {"utility", e.map.utility.data[size_t(best)]}};
  }
  if (o.exhaustive) j["comparison"] = Exhaustive(*gl, e, out, scale, timings);
  WritePng(out / "utility_estimated.png",
           HeatMap(e.map.utility, e.map.utility, 1, scale.lo, scale.hi));
  j["colour_scale"] = {scale.lo, scale.hi};
  j["timings_ms"] = timings;
  std::ofstream f(out / "utility.json");
  f << j.dump(2) << "\n";
  if (!f) throw InputError((out / "utility.json").string(), "", "cannot write");
  return "utility " + std::to_string(g.width) + "x" + std::to_string(g.height) + ", " +
         std::to_string(e.map.anchors.size()) + " anchors, integrator " + e.map.integrator +
         " -> " + out_dir + "\n";
}

}  // namespace articover::experiments
