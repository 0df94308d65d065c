// `articover orientations WORLD [--articulation NAME=P ...] [--cells N] [--top-k K ...] [--seed S]
// --out DIR`: how well one id cube per position ranks the camera orientations
// (gpu/include/articover/gpu/orientation_scorer.h) against brute force Alg. 4.
// Over N reachable cells (drawn by seed from the navigation grid's reachable cells, as the
// planner defines them) and every camera height the planner samples, it compares
//  (a) brute force: BestOrientation with the exact Alg. 4 (gles, 160 x 120 by default) over all
//      yaw x pitch samples, against
//  (b) the scorer's top k confirmed with the same Alg. 4 (ConfirmTopOrientations),
// and writes agreement.json: the fraction of positions where (b) finds the brute-force best gain,
// mean and worst relative regret, Spearman correlation of the estimates with Alg. 4 over all
// orientations, and the time of each method per position. See docs/orientation-scoring.md.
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
#include <random>
#include <string>
#include <vector>

#include "articover/gpu/context.h"
#include "articover/gpu/info_gain.h"
#include "articover/gpu/navigation.h"
#include "articover/gpu/orientation_scorer.h"
#include "articover/sim/error.h"
#include "articover/sim/loader.h"
#include "cli_args.h"
#include "command.h"

namespace articover::cli {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

struct Options {
  std::string world;
  std::vector<std::string> articulations;
  int cells = 10;
  std::vector<int> top_k = {1, 3, 5};
  uint64_t seed = 1;
  int ig_width = 160, ig_height = 120;
  int face_px = 0;
  int tile_px = 16;
  std::string estimate = "sampled";
  double yaw_step_deg = 20.0, pitch_step_deg = 20.0;
  int height_samples = 3;
  std::string out;
};

double Ms(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

// Average ranks (ties share the mean rank).
std::vector<double> Ranks(const std::vector<double>& v) {
  std::vector<size_t> idx(v.size());
  for (size_t i = 0; i < idx.size(); ++i) idx[i] = i;
  std::sort(idx.begin(), idx.end(), [&](size_t a, size_t b) { return v[a] < v[b]; });
  std::vector<double> r(v.size());
  for (size_t i = 0; i < idx.size();) {
    size_t j = i;
    while (j + 1 < idx.size() && v[idx[j + 1]] == v[idx[i]]) ++j;
    for (size_t k = i; k <= j; ++k) r[idx[k]] = 0.5 * double(i + j);
    i = j + 1;
  }
  return r;
}

// Spearman's rho (Pearson of average ranks); NaN when either side is constant.
double Spearman(const std::vector<double>& a, const std::vector<double>& b) {
  const std::vector<double> ra = Ranks(a), rb = Ranks(b);
  const double n = double(a.size());
  if (n < 2) return std::numeric_limits<double>::quiet_NaN();
  double ma = 0, mb = 0;
  for (size_t i = 0; i < ra.size(); ++i) ma += ra[i], mb += rb[i];
  ma /= n, mb /= n;
  double sab = 0, saa = 0, sbb = 0;
  for (size_t i = 0; i < ra.size(); ++i) {
    sab += (ra[i] - ma) * (rb[i] - mb);
    saa += (ra[i] - ma) * (ra[i] - ma);
    sbb += (rb[i] - mb) * (rb[i] - mb);
  }
  if (saa == 0 || sbb == 0) return std::numeric_limits<double>::quiet_NaN();
  return sab / std::sqrt(saa * sbb);
}

struct Stat {
  std::vector<double> v;
  double Mean() const {
    double s = 0;
    for (double x : v) s += x;
    return v.empty() ? 0.0 : s / double(v.size());
  }
  double Sd() const {
    if (v.size() < 2) return 0.0;
    const double m = Mean();
    double s = 0;
    for (double x : v) s += (x - m) * (x - m);
    return std::sqrt(s / double(v.size() - 1));
  }
  double Max() const { return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end()); }
  nlohmann::json Json() const {
    return {{"mean", Mean()}, {"sd", Sd()}, {"max", Max()}, {"n", v.size()}};
  }
};

// The planner's camera heights (planner/src/engine.cpp Engine::Heights): height_samples evenly
// over [min z_min, max z_max] of the planar reachable surfaces.
std::vector<double> Heights(const World& world, int samples, double fallback) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const ReachableSurface& r : world.reachable) {
    if (r.kind != ReachableSurface::Kind::kPlane) continue;
    lo = std::min(lo, r.z_min);
    hi = std::max(hi, r.z_max);
  }
  if (!std::isfinite(lo)) return {fallback};
  if (hi - lo < 1e-9 || samples <= 1) return {0.5 * (lo + hi)};
  std::vector<double> h;
  for (int k = 0; k < samples; ++k) h.push_back(lo + (hi - lo) * k / (samples - 1));
  return h;
}

void Run(const Options& o) {
  if (o.cells < 1) throw InputError("", "--cells", "must be >= 1");
  for (int k : o.top_k) {
    if (k < 1) throw InputError("", "--top-k", "must be >= 1, got " + std::to_string(k));
  }
  if (!(o.yaw_step_deg > 0) || !(o.pitch_step_deg > 0)) {
    throw InputError("", "--yaw-step/--pitch-step", "must be positive");
  }
  const gpu::OrientationEstimate estimate = gpu::ParseOrientationEstimate(o.estimate);
  const World world = LoadWorld(o.world);
  WorldState state = WorldState::Initial(world);
  ApplyArticulations(world, o.world, o.articulations, state);
  auto gl = gpu::GlContext::Create();

  // Reachable cells as the planner defines them (engine.cpp Maps()): reached from the robot's
  // start and inside a planar reachable surface.
  gpu::Navigator nav(gl.get(), world);
  const Vec2 start(world.robot.initial_pose.x, world.robot.initial_pose.y);
  const gpu::NavigationMaps maps = nav.Compute(state, start, gpu::SourceMode::kSnap);
  const gpu::GridGeometry& g = maps.geometry;
  std::vector<int> reachable;
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      const int i = g.Index(x, y);
      if (!std::isfinite(maps.PathMetres(i))) continue;
      const Vec2 c = g.CellCenter(x, y);
      for (const ReachableSurface& r : world.reachable) {
        if (r.kind == ReachableSurface::Kind::kPlane && r.region.contains(c)) {
          reachable.push_back(i);
          break;
        }
      }
    }
  }
  if (reachable.empty()) throw InputError(o.world, "reachable", "no reachable cell");
  // A partial Fisher-Yates shuffle with our own index draws (std::shuffle's use of the engine
  // is implementation-defined): the same seed gives the same cells everywhere.
  std::mt19937_64 rng(o.seed);
  const int n_cells = std::min<int>(o.cells, int(reachable.size()));
  for (int k = 0; k < n_cells; ++k) {
    const uint64_t span = uint64_t(reachable.size() - size_t(k));
    const size_t j = size_t(k) + size_t(rng() % span);
    std::swap(reachable[size_t(k)], reachable[j]);
  }
  const size_t n_reachable = reachable.size();
  reachable.resize(size_t(n_cells));

  const std::vector<double> heights = Heights(world, o.height_samples, state.camera_height_m);
  gpu::OrientationSamples s = gpu::OrientationSamples::ForRobot(world.robot);
  s.yaw_samples = std::max(1, int(std::lround(360.0 / o.yaw_step_deg)));
  const double range_deg = (s.pitch_max_rad - s.pitch_min_rad) * 180.0 / std::numbers::pi;
  s.pitch_samples = std::max(1, int(std::lround(range_deg / o.pitch_step_deg)));

  gpu::InfoGainParams igp;
  igp.width_px = o.ig_width;
  igp.height_px = o.ig_height;
  gpu::InfoGain ig(*gl, world, igp);
  gpu::OrientationScorerParams sp;
  sp.face_px = o.face_px;
  sp.tile_px = o.tile_px;
  sp.estimate = estimate;
  gpu::PanoramaOrientationScorer scorer(*gl, world, igp, sp);
  ig.SetState(state);
  scorer.SetState(state);
  const CoverageState coverage = CoverageState::Empty(world);
  ig.SetCoverage(coverage);
  scorer.SetCoverage(coverage);

  // Warm-up (shader compilation, first allocations) outside the clocks.
  {
    const Vec2 c = g.CellCenter(reachable[0] % g.width, reachable[0] / g.width);
    const Vec3 p(c.x(), c.y(), heights[0]);
    gpu::BestOrientation(ig, p, s);
    gpu::ConfirmTopOrientations(scorer, ig, {p}, s, 1);
  }

  // Per (cell, height): brute force, estimates; per cell: the engine-like batched call.
  struct PerK {
    int agree = 0;
    Stat regret;  // relative, per (cell, height)
    int cell_agree = 0;
    Stat cell_regret;      // relative, best over heights
    Stat cell_ms;          // scorer batch + confirmation over the cell's heights
    Stat cell_confirm_ms;  // the Alg. 4 batch of k x heights poses
    int mismatched_confirmations = 0;
  };
  std::vector<PerK> per_k(o.top_k.size());
  Stat brute_ms, render_ms, count_ms, cell_brute_ms, cell_score_ms, rho, rho_nonzero;
  std::vector<double> pooled_est, pooled_true;
  int constant_positions = 0;
  nlohmann::json rows = nlohmann::json::array();
  for (int cell : reachable) {
    const Vec2 c = g.CellCenter(cell % g.width, cell / g.width);
    std::vector<Vec3> positions;
    for (double z : heights) positions.emplace_back(c.x(), c.y(), z);
    int64_t cell_brute = -1;
    std::vector<int64_t> cell_conf(o.top_k.size(), -1);
    double cell_brute_time = 0.0;
    std::vector<std::vector<int64_t>> brute_gains;
    for (const Vec3& p : positions) {
      auto t0 = Clock::now();
      const gpu::OrientationResult brute = gpu::BestOrientation(ig, p, s);
      auto t1 = Clock::now();
      brute_ms.v.push_back(Ms(t0, t1));
      cell_brute_time += Ms(t0, t1);
      const gpu::IdCube cube = scorer.RenderIds(p);
      auto t2 = Clock::now();
      const std::vector<int64_t> est = scorer.Count(cube, s);
      auto t3 = Clock::now();
      render_ms.v.push_back(Ms(t1, t2));
      count_ms.v.push_back(Ms(t2, t3));
      std::vector<double> a(est.begin(), est.end()), b(brute.gains.begin(), brute.gains.end());
      const double r = Spearman(a, b);
      if (std::isnan(r)) {
        ++constant_positions;
      } else {
        rho.v.push_back(r);
      }
      // Over the orientations that see something by either measure: most orientations see
      // nothing in both, and their shared zeros alone push rho towards 1.
      std::vector<double> an, bn;
      for (size_t k = 0; k < a.size(); ++k) {
        if (a[k] > 0 || b[k] > 0) an.push_back(a[k]), bn.push_back(b[k]);
      }
      const double rn = Spearman(an, bn);
      if (!std::isnan(rn)) rho_nonzero.v.push_back(rn);
      pooled_est.insert(pooled_est.end(), a.begin(), a.end());
      pooled_true.insert(pooled_true.end(), b.begin(), b.end());
      nlohmann::json row = {
          {"cell", cell},
          {"position_m", {p.x(), p.y(), p.z()}},
          {"brute_best", brute.gain},
          {"brute_best_yaw_deg", brute.yaw_rad * 180.0 / std::numbers::pi},
          {"brute_best_pitch_deg", brute.pitch_rad * 180.0 / std::numbers::pi},
          {"valid_pixels", cube.Valid()},
          {"spearman", std::isnan(r) ? nlohmann::json(nullptr) : nlohmann::json(r)},
          {"estimate_max", *std::max_element(est.begin(), est.end())}};
      for (size_t ki = 0; ki < o.top_k.size(); ++ki) {
        int64_t best = 0;
        for (int idx : gpu::TopOrientations(est, o.top_k[ki])) {
          best = std::max(best, brute.gains[size_t(idx)]);
        }
        per_k[ki].agree += best == brute.gain;
        per_k[ki].regret.v.push_back(brute.gain > 0 ? double(brute.gain - best) / brute.gain : 0.0);
        cell_conf[ki] = std::max(cell_conf[ki], best);
        row["top" + std::to_string(o.top_k[ki])] = best;
      }
      cell_brute = std::max(cell_brute, brute.gain);
      brute_gains.push_back(brute.gains);
      rows.push_back(row);
    }
    cell_brute_ms.v.push_back(cell_brute_time);
    // The engine-like use (what ConfirmTopOrientations does, timed in its two parts): every
    // height of the cell in one scorer batch, then one Alg. 4 batch of k x heights poses.
    const std::vector<double> yaws = s.Yaws(), pitches = s.Pitches();
    auto t0 = Clock::now();
    const std::vector<std::vector<int64_t>> est_cell = scorer.ScoreBatch(positions, s);
    const double score_time = Ms(t0, Clock::now());
    cell_score_ms.v.push_back(score_time);
    for (size_t ki = 0; ki < o.top_k.size(); ++ki) {
      PerK& pk = per_k[ki];
      std::vector<Iso3> poses;
      std::vector<std::pair<size_t, int>> which;
      for (size_t h = 0; h < positions.size(); ++h) {
        for (int idx : gpu::TopOrientations(est_cell[h], o.top_k[ki])) {
          poses.push_back(gpu::CameraPoseYawPitch(positions[h], yaws[size_t(idx) / pitches.size()],
                                                  pitches[size_t(idx) % pitches.size()]));
          which.emplace_back(h, idx);
        }
      }
      auto t1 = Clock::now();
      const std::vector<int64_t> gains = ig.EvaluateBatch(poses);
      const double confirm_time = Ms(t1, Clock::now());
      pk.cell_confirm_ms.v.push_back(confirm_time);
      pk.cell_ms.v.push_back(score_time + confirm_time);
      for (size_t c2 = 0; c2 < gains.size(); ++c2) {
        pk.mismatched_confirmations +=
            gains[c2] != brute_gains[which[c2].first][size_t(which[c2].second)];
      }
      // The brute-force numbers of the same poses decide the comparison (a re-render of a pose
      // gives the same count; mismatched_confirmations says whether it did).
      pk.cell_agree += cell_conf[ki] == cell_brute;
      pk.cell_regret.v.push_back(cell_brute > 0 ? double(cell_brute - cell_conf[ki]) / cell_brute
                                                : 0.0);
    }
  }

  const size_t n_pos = rows.size();
  nlohmann::json j;
  j["world"] = world.name;
  j["world_file"] = o.world;
  nlohmann::json arts = nlohmann::json::object();
  for (size_t k = 0; k < world.objects.size(); ++k)
    arts[world.objects[k].name] = state.articulation[k];
  j["articulation"] = arts;
  j["seed"] = o.seed;
  j["cells"] = n_cells;
  j["reachable_cells"] = n_reachable;
  j["heights_m"] = heights;
  j["positions"] = n_pos;
  j["orientations"] = {{"yaw_samples", s.yaw_samples},
                       {"pitch_samples", s.pitch_samples},
                       {"pitch_min_deg", s.pitch_min_rad * 180.0 / std::numbers::pi},
                       {"pitch_max_deg", s.pitch_max_rad * 180.0 / std::numbers::pi}};
  j["alg4"] = {{"backend", "gles"}, {"width_px", o.ig_width}, {"height_px", o.ig_height}};
  j["scorer"] = {{"face_px", scorer.face_px()},
                 {"tile_px", o.tile_px},
                 {"estimate", gpu::OrientationEstimateName(sp.estimate)}};
  j["renderer"] = gl->caps().Describe();
  j["spearman_per_position"] = rho.Json();
  j["spearman_pooled"] = Spearman(pooled_est, pooled_true);
  j["spearman_nonzero_per_position"] = rho_nonzero.Json();
  j["positions_with_constant_gains"] = constant_positions;
  j["time_ms_per_position"] = {{"brute_force", brute_ms.Json()},
                               {"scorer_render_readback", render_ms.Json()},
                               {"scorer_count", count_ms.Json()}};
  j["time_ms_per_cell_brute_force"] = cell_brute_ms.Json();
  j["time_ms_per_cell_scorer_batch"] = cell_score_ms.Json();
  nlohmann::json kj = nlohmann::json::array();
  std::printf("%s: %d cells x %zu heights = %zu positions, %zux%d orientations, face %d px, %s\n",
              world.name.c_str(), n_cells, heights.size(), n_pos, size_t(s.yaw_samples),
              s.pitch_samples, scorer.face_px(), gpu::OrientationEstimateName(sp.estimate));
  std::printf(
      "  Spearman per position %.3f (mean, %zu positions; %.3f over orientations that "
      "see something), pooled %.3f\n",
      rho.Mean(), rho.v.size(), rho_nonzero.Mean(), double(j["spearman_pooled"]));
  std::printf(
      "  time per position: brute force %.1f ms, scorer render+readback %.1f ms + count "
      "%.1f ms; per cell (%zu heights): brute force %.1f ms, scorer batch %.1f ms\n",
      brute_ms.Mean(), render_ms.Mean(), count_ms.Mean(), heights.size(), cell_brute_ms.Mean(),
      cell_score_ms.Mean());
  for (size_t ki = 0; ki < o.top_k.size(); ++ki) {
    const PerK& pk = per_k[ki];
    kj.push_back({{"k", o.top_k[ki]},
                  {"agreement", double(pk.agree) / double(n_pos)},
                  {"relative_regret", pk.regret.Json()},
                  {"cell_agreement", double(pk.cell_agree) / double(n_cells)},
                  {"cell_relative_regret", pk.cell_regret.Json()},
                  {"time_ms_per_cell", pk.cell_ms.Json()},
                  {"time_ms_per_cell_confirm", pk.cell_confirm_ms.Json()},
                  {"mismatched_confirmations", pk.mismatched_confirmations}});
    std::printf(
        "  k=%d: agreement %.2f (positions) %.2f (cells), relative regret mean %.4f "
        "worst %.4f; per cell %.1f ms (Alg. 4 confirmation %.1f) vs brute force %.1f ms\n",
        o.top_k[ki], double(pk.agree) / double(n_pos), double(pk.cell_agree) / n_cells,
        pk.regret.Mean(), pk.regret.Max(), pk.cell_ms.Mean(), pk.cell_confirm_ms.Mean(),
        cell_brute_ms.Mean());
  }
  j["top_k"] = kj;
  j["definitions"] = {
      {"position", "one (cell, camera height) pair"},
      {"agreement",
       "fraction of positions where the best Alg. 4 gain among the scorer's top k "
       "equals the brute-force best gain"},
      {"relative_regret", "(brute best - confirmed best) / brute best; 0 where brute best = 0"},
      {"cell_*", "the same with the best over the cell's heights"},
      {"time_ms_per_cell",
       "the scorer batch over the cell's heights (ScoreBatch) + one Alg. 4 batch of its top k x "
       "heights poses, as ConfirmTopOrientations does"},
      {"spearman",
       "per position over all orientations (positions where either side is constant "
       "are left out), and pooled over all (position, orientation) pairs"},
      {"spearman_nonzero",
       "per position over the orientations where the estimate or Alg. 4 is > 0 (the shared "
       "zeros of the others push rho towards 1)"}};
  j["rows"] = rows;

  std::error_code ec;
  fs::create_directories(o.out, ec);
  if (ec) throw InputError(o.out, "--out", "cannot create the directory: " + ec.message());
  const fs::path out = fs::path(o.out) / "agreement.json";
  std::ofstream f(out);
  f << j.dump(2) << "\n";
  if (!f) throw InputError(out.string(), "", "cannot write");
  std::printf("-> %s\n", out.string().c_str());
}

const Registrar kReg{
    "orientations", "orientation scoring from one id cube per position against brute-force Alg. 4",
    [](CLI::App& sub) {
      auto o = std::make_shared<Options>();
      sub.add_option("world", o->world, "world file (.yaml, .urdf, .dae)")->required();
      sub.add_option("--articulation", o->articulations, "NAME=P (p in [0,1]), repeatable");
      sub.add_option("--cells", o->cells, "reachable cells drawn by seed")->capture_default_str();
      sub.add_option("--top-k", o->top_k, "k values to confirm (repeatable)")
          ->capture_default_str();
      sub.add_option("--seed", o->seed, "cell draw seed")->capture_default_str();
      sub.add_option("--ig-width", o->ig_width, "Alg. 4 width (px)")->capture_default_str();
      sub.add_option("--ig-height", o->ig_height, "Alg. 4 height (px)")->capture_default_str();
      sub.add_option("--face-px", o->face_px, "cube face side (0: DefaultFacePx)")
          ->capture_default_str();
      sub.add_option("--tile-px", o->tile_px, "counting tile side (px)")->capture_default_str();
      sub.add_option("--estimate", o->estimate, "distinct or sampled (see orientation_scorer.h)")
          ->capture_default_str();
      sub.add_option("--yaw-step", o->yaw_step_deg, "deg (the planner's yaw_step_deg)")
          ->capture_default_str();
      sub.add_option("--pitch-step", o->pitch_step_deg, "deg (the planner's pitch_step_deg)")
          ->capture_default_str();
      sub.add_option("--height-samples", o->height_samples, "camera heights (the planner's)")
          ->capture_default_str();
      sub.add_option("--out", o->out, "output directory")->required();
      sub.callback([o] { Run(*o); });
    }};

}  // namespace
}  // namespace articover::cli
