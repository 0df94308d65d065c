// `articover orientations` (orientation_agreement.h): the id-cube orientation scorer against
// brute-force Alg. 4 at reachable cells drawn by seed.
#include "articover/experiments/orientation_agreement.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <fstream>
#include <limits>
#include <memory>
#include <numbers>
#include <random>

#include "articover/core/error.h"
#include "articover/core/timer.h"
#include "articover/gpu/context.h"
#include "articover/gpu/info_gain.h"
#include "articover/gpu/navigation.h"
#include "articover/gpu/orientation_scorer.h"

namespace articover::experiments {
namespace {

namespace fs = std::filesystem;
using Clock = SteadyClock;
using nlohmann::json;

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
  json Json() const { return {{"mean", Mean()}, {"sd", Sd()}, {"max", Max()}, {"n", v.size()}}; }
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

// Reachable cells as the planner defines them (engine.cpp Maps()): reached from the robot's
// start and inside a planar reachable surface.
std::vector<int> ReachableCells(const World& world, const gpu::NavigationMaps& maps) {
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
  return reachable;
}

// Moves n cells drawn by seed to the front. A partial Fisher-Yates shuffle with our own index
// draws (std::shuffle's use of the engine is implementation-defined): the same seed gives the
// same cells everywhere.
void DrawCells(std::vector<int>& cells, int n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  for (int k = 0; k < n; ++k) {
    const uint64_t span = uint64_t(cells.size() - size_t(k));
    const size_t j = size_t(k) + size_t(rng() % span);
    std::swap(cells[size_t(k)], cells[j]);
  }
}

std::string Printf(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
std::string Printf(const char* fmt, ...) {
  char buf[1024];
  va_list ap;
  va_start(ap, fmt);
  std::vsnprintf(buf, sizeof(buf), fmt, ap);
  va_end(ap);
  return buf;
}

// The statistics of one k of top k.
struct PerK {
  int agree = 0;
  Stat regret;  // relative, per (cell, height)
  int cell_agree = 0;
  Stat cell_regret;      // relative, best over heights
  Stat cell_ms;          // scorer batch + confirmation over the cell's heights
  Stat cell_confirm_ms;  // the Alg. 4 batch of k x heights poses
  int mismatched_confirmations = 0;
};

// The cells a comparison runs at, drawn from the navigation grid's reachable ones.
struct DrawnCells {
  gpu::GridGeometry g;
  std::vector<int> cells;
  size_t n_reachable = 0;  // reachable cells they were drawn from
};

DrawnCells DrawReachableCells(gpu::GlContext& gl, const World& world, const WorldState& state,
                              const OrientationAgreementOptions& o) {
  gpu::Navigator nav(&gl, world);
  const Vec2 start(world.robot.initial_pose.x, world.robot.initial_pose.y);
  const gpu::NavigationMaps maps = nav.Compute(state, start, gpu::SourceMode::kSnap);
  DrawnCells d;
  d.g = maps.geometry;
  d.cells = ReachableCells(world, maps);
  if (d.cells.empty()) throw InputError(o.world_file, "reachable", "no reachable cell");
  const int n_cells = std::min<int>(o.cells, int(d.cells.size()));
  DrawCells(d.cells, n_cells, o.seed);
  d.n_reachable = d.cells.size();
  d.cells.resize(size_t(n_cells));
  return d;
}

// One comparison: the evaluators, the drawn cells and the statistics gathered over them.
class AgreementRun {
 public:
  AgreementRun(const World& world, const WorldState& state, const OrientationAgreementOptions& o,
               gpu::GlContext& gl, DrawnCells drawn)
      : world_(world),
        state_(state),
        o_(o),
        gl_(gl),
        g_(drawn.g),
        cells_(std::move(drawn.cells)),
        n_cells_(int(cells_.size())),
        n_reachable_(drawn.n_reachable),
        heights_(Heights(world, o.height_samples, state.camera_height_m)),
        s_(Samples(world, o)),
        ig_(gl, world, IgParams(o)),
        scorer_(gl, world, IgParams(o), ScorerParams(o)),
        per_k_(o.top_k.size()) {
    ig_.SetState(state);
    scorer_.SetState(state);
    const CoverageState coverage = CoverageState::Empty(world);
    ig_.SetCoverage(coverage);
    scorer_.SetCoverage(coverage);
  }

  // The planner's orientation samples at the options' steps.
  static gpu::OrientationSamples Samples(const World& world, const OrientationAgreementOptions& o) {
    gpu::OrientationSamples s = gpu::OrientationSamples::ForRobot(world.robot);
    s.yaw_samples = std::max(1, int(std::lround(360.0 / o.yaw_step_deg)));
    const double range_deg = (s.pitch_max_rad - s.pitch_min_rad) * 180.0 / std::numbers::pi;
    s.pitch_samples = std::max(1, int(std::lround(range_deg / o.pitch_step_deg)));
    return s;
  }

  // Shader compilation and first allocations, outside the clocks.
  void WarmUp() {
    const Vec2 c = g_.CellCenter(cells_[0] % g_.width, cells_[0] / g_.width);
    const Vec3 p(c.x(), c.y(), heights_[0]);
    gpu::BestOrientation(ig_, p, s_);
    gpu::ConfirmTopOrientations(scorer_, ig_, {p}, s_, 1);
  }

  // Per (cell, height): brute force and the estimates; per cell: the engine-like batched call.
  void MeasureCells() {
    for (int cell : cells_) {
      const Vec2 c = g_.CellCenter(cell % g_.width, cell / g_.width);
      Cell cl;
      for (double z : heights_) cl.positions.emplace_back(c.x(), c.y(), z);
      cl.conf.assign(o_.top_k.size(), -1);
      double brute_time = 0.0;
      for (const Vec3& p : cl.positions) brute_time += MeasurePosition(cell, p, cl);
      cell_brute_ms_.v.push_back(brute_time);
      MeasureCellBatch(cl);
    }
  }

  json Report() const;
  std::string Summary(const json& report) const;

 private:
  // What MeasureCellBatch compares with, from the positions of one cell.
  struct Cell {
    std::vector<Vec3> positions;
    int64_t brute = -1;                       // best brute-force gain over the heights
    std::vector<int64_t> conf;                // per k: best brute-force gain among the top k
    std::vector<std::vector<int64_t>> gains;  // per height: brute-force gain per orientation
  };

  static gpu::InfoGainParams IgParams(const OrientationAgreementOptions& o) {
    gpu::InfoGainParams igp;
    igp.width_px = o.ig_width;
    igp.height_px = o.ig_height;
    return igp;
  }
  static gpu::OrientationScorerParams ScorerParams(const OrientationAgreementOptions& o) {
    gpu::OrientationScorerParams sp;
    sp.face_px = o.face_px;
    sp.tile_px = o.tile_px;
    sp.estimate = gpu::ParseOrientationEstimate(o.estimate);
    return sp;
  }

  double MeasurePosition(int cell, const Vec3& p, Cell& cl);
  void AddRanks(const std::vector<double>& a, const std::vector<double>& b, double r);
  void MeasureCellBatch(const Cell& cl);

  const World& world_;
  const WorldState& state_;
  const OrientationAgreementOptions& o_;
  gpu::GlContext& gl_;
  const gpu::GridGeometry g_;
  const std::vector<int> cells_;
  const int n_cells_;
  const size_t n_reachable_;
  const std::vector<double> heights_;
  const gpu::OrientationSamples s_;
  gpu::InfoGain ig_;
  gpu::PanoramaOrientationScorer scorer_;
  std::vector<PerK> per_k_;
  Stat brute_ms_, render_ms_, count_ms_, cell_brute_ms_, cell_score_ms_, rho_, rho_nonzero_;
  std::vector<double> pooled_est_, pooled_true_;
  int constant_positions_ = 0;
  json rows_ = json::array();
};

// Brute force and the scorer's estimates at one position; returns the brute force's time.
double AgreementRun::MeasurePosition(int cell, const Vec3& p, Cell& cl) {
  auto t0 = Clock::now();
  const gpu::OrientationResult brute = gpu::BestOrientation(ig_, p, s_);
  auto t1 = Clock::now();
  brute_ms_.v.push_back(MsBetween(t0, t1));
  const gpu::IdCube cube = scorer_.RenderIds(p);
  auto t2 = Clock::now();
  const std::vector<int64_t> est = scorer_.Count(cube, s_);
  auto t3 = Clock::now();
  render_ms_.v.push_back(MsBetween(t1, t2));
  count_ms_.v.push_back(MsBetween(t2, t3));
  std::vector<double> a(est.begin(), est.end()), b(brute.gains.begin(), brute.gains.end());
  const double r = Spearman(a, b);
  AddRanks(a, b, r);
  json row = {{"cell", cell},
              {"position_m", {p.x(), p.y(), p.z()}},
              {"brute_best", brute.gain},
              {"brute_best_yaw_deg", brute.yaw_rad * 180.0 / std::numbers::pi},
              {"brute_best_pitch_deg", brute.pitch_rad * 180.0 / std::numbers::pi},
              {"valid_pixels", cube.Valid()},
              {"spearman", std::isnan(r) ? json(nullptr) : json(r)},
              {"estimate_max", *std::max_element(est.begin(), est.end())}};
  for (size_t ki = 0; ki < o_.top_k.size(); ++ki) {
    int64_t best = 0;
    for (int idx : gpu::TopOrientations(est, o_.top_k[ki])) {
      best = std::max(best, brute.gains[size_t(idx)]);
    }
    per_k_[ki].agree += best == brute.gain;
    per_k_[ki].regret.v.push_back(brute.gain > 0 ? double(brute.gain - best) / brute.gain : 0.0);
    cl.conf[ki] = std::max(cl.conf[ki], best);
    row["top" + std::to_string(o_.top_k[ki])] = best;
  }
  cl.brute = std::max(cl.brute, brute.gain);
  cl.gains.push_back(brute.gains);
  rows_.push_back(row);
  return MsBetween(t0, t1);
}

// The rank correlations of one position: r over all orientations, and over those that see
// something by either measure (most orientations see nothing in both, and their shared zeros
// alone push rho towards 1).
void AgreementRun::AddRanks(const std::vector<double>& a, const std::vector<double>& b, double r) {
  if (std::isnan(r)) {
    ++constant_positions_;
  } else {
    rho_.v.push_back(r);
  }
  std::vector<double> an, bn;
  for (size_t k = 0; k < a.size(); ++k) {
    if (a[k] > 0 || b[k] > 0) an.push_back(a[k]), bn.push_back(b[k]);
  }
  const double rn = Spearman(an, bn);
  if (!std::isnan(rn)) rho_nonzero_.v.push_back(rn);
  pooled_est_.insert(pooled_est_.end(), a.begin(), a.end());
  pooled_true_.insert(pooled_true_.end(), b.begin(), b.end());
}

// The engine-like use (what ConfirmTopOrientations does, timed in its two parts): every
// height of the cell in one scorer batch, then one Alg. 4 batch of k x heights poses.
void AgreementRun::MeasureCellBatch(const Cell& cl) {
  const std::vector<double> yaws = s_.Yaws(), pitches = s_.Pitches();
  auto t0 = Clock::now();
  const std::vector<std::vector<int64_t>> est_cell = scorer_.ScoreBatch(cl.positions, s_);
  const double score_time = MsBetween(t0, Clock::now());
  cell_score_ms_.v.push_back(score_time);
  for (size_t ki = 0; ki < o_.top_k.size(); ++ki) {
    PerK& pk = per_k_[ki];
    std::vector<Iso3> poses;
    std::vector<std::pair<size_t, int>> which;
    for (size_t h = 0; h < cl.positions.size(); ++h) {
      for (int idx : gpu::TopOrientations(est_cell[h], o_.top_k[ki])) {
        poses.push_back(gpu::CameraPoseYawPitch(cl.positions[h], yaws[size_t(idx) / pitches.size()],
                                                pitches[size_t(idx) % pitches.size()]));
        which.emplace_back(h, idx);
      }
    }
    auto t1 = Clock::now();
    const std::vector<int64_t> gains = ig_.EvaluateBatch(poses);
    const double confirm_time = MsBetween(t1, Clock::now());
    pk.cell_confirm_ms.v.push_back(confirm_time);
    pk.cell_ms.v.push_back(score_time + confirm_time);
    for (size_t c2 = 0; c2 < gains.size(); ++c2) {
      pk.mismatched_confirmations +=
          gains[c2] != cl.gains[which[c2].first][size_t(which[c2].second)];
    }
    // The brute-force numbers of the same poses decide the comparison (a re-render of a pose
    // gives the same count; mismatched_confirmations says whether it did).
    pk.cell_agree += cl.conf[ki] == cl.brute;
    pk.cell_regret.v.push_back(cl.brute > 0 ? double(cl.brute - cl.conf[ki]) / cl.brute : 0.0);
  }
}

json AgreementRun::Report() const {
  const size_t n_pos = rows_.size();
  json j;
  j["world"] = world_.name;
  j["world_file"] = o_.world_file;
  json arts = json::object();
  for (size_t k = 0; k < world_.objects.size(); ++k)
    arts[world_.objects[k].name] = state_.articulation[k];
  j["articulation"] = arts;
  j["seed"] = o_.seed;
  j["cells"] = n_cells_;
  j["reachable_cells"] = n_reachable_;
  j["heights_m"] = heights_;
  j["positions"] = n_pos;
  j["orientations"] = {{"yaw_samples", s_.yaw_samples},
                       {"pitch_samples", s_.pitch_samples},
                       {"pitch_min_deg", s_.pitch_min_rad * 180.0 / std::numbers::pi},
                       {"pitch_max_deg", s_.pitch_max_rad * 180.0 / std::numbers::pi}};
  j["alg4"] = {{"backend", "gles"}, {"width_px", o_.ig_width}, {"height_px", o_.ig_height}};
  j["scorer"] = {{"face_px", scorer_.face_px()},
                 {"tile_px", o_.tile_px},
                 {"estimate", gpu::OrientationEstimateName(ScorerParams(o_).estimate)}};
  j["renderer"] = gl_.caps().Describe();
  j["spearman_per_position"] = rho_.Json();
  j["spearman_pooled"] = Spearman(pooled_est_, pooled_true_);
  j["spearman_nonzero_per_position"] = rho_nonzero_.Json();
  j["positions_with_constant_gains"] = constant_positions_;
  j["time_ms_per_position"] = {{"brute_force", brute_ms_.Json()},
                               {"scorer_render_readback", render_ms_.Json()},
                               {"scorer_count", count_ms_.Json()}};
  j["time_ms_per_cell_brute_force"] = cell_brute_ms_.Json();
  j["time_ms_per_cell_scorer_batch"] = cell_score_ms_.Json();
  json kj = json::array();
  for (size_t ki = 0; ki < o_.top_k.size(); ++ki) {
    const PerK& pk = per_k_[ki];
    kj.push_back({{"k", o_.top_k[ki]},
                  {"agreement", double(pk.agree) / double(n_pos)},
                  {"relative_regret", pk.regret.Json()},
                  {"cell_agreement", double(pk.cell_agree) / double(n_cells_)},
                  {"cell_relative_regret", pk.cell_regret.Json()},
                  {"time_ms_per_cell", pk.cell_ms.Json()},
                  {"time_ms_per_cell_confirm", pk.cell_confirm_ms.Json()},
                  {"mismatched_confirmations", pk.mismatched_confirmations}});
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
  j["rows"] = rows_;
  return j;
}

std::string AgreementRun::Summary(const json& report) const {
  const size_t n_pos = rows_.size();
  std::string out = Printf(
      "%s: %d cells x %zu heights = %zu positions, %zux%d orientations, face %d px, %s\n",
      world_.name.c_str(), n_cells_, heights_.size(), n_pos, size_t(s_.yaw_samples),
      s_.pitch_samples, scorer_.face_px(), gpu::OrientationEstimateName(ScorerParams(o_).estimate));
  out += Printf(
      "  Spearman per position %.3f (mean, %zu positions; %.3f over orientations that "
      "see something), pooled %.3f\n",
      rho_.Mean(), rho_.v.size(), rho_nonzero_.Mean(), double(report["spearman_pooled"]));
  out += Printf(
      "  time per position: brute force %.1f ms, scorer render+readback %.1f ms + count "
      "%.1f ms; per cell (%zu heights): brute force %.1f ms, scorer batch %.1f ms\n",
      brute_ms_.Mean(), render_ms_.Mean(), count_ms_.Mean(), heights_.size(), cell_brute_ms_.Mean(),
      cell_score_ms_.Mean());
  for (size_t ki = 0; ki < o_.top_k.size(); ++ki) {
    const PerK& pk = per_k_[ki];
    out += Printf(
        "  k=%d: agreement %.2f (positions) %.2f (cells), relative regret mean %.4f "
        "worst %.4f; per cell %.1f ms (Alg. 4 confirmation %.1f) vs brute force %.1f ms\n",
        o_.top_k[ki], double(pk.agree) / double(n_pos), double(pk.cell_agree) / n_cells_,
        pk.regret.Mean(), pk.regret.Max(), pk.cell_ms.Mean(), pk.cell_confirm_ms.Mean(),
        cell_brute_ms_.Mean());
  }
  return out;
}

}  // namespace

void OrientationAgreementOptions::Validate() const {
  if (cells < 1) throw InputError("", "--cells", "must be >= 1");
  for (int k : top_k) {
    if (k < 1) throw InputError("", "--top-k", "must be >= 1, got " + std::to_string(k));
  }
  if (!(yaw_step_deg > 0) || !(pitch_step_deg > 0)) {
    throw InputError("", "--yaw-step/--pitch-step", "must be positive");
  }
  gpu::ParseOrientationEstimate(estimate);
}

OrientationAgreement MeasureOrientationAgreement(const World& world, const WorldState& state,
                                                 const OrientationAgreementOptions& o) {
  o.Validate();
  auto gl = gpu::GlContext::Create();
  AgreementRun run(world, state, o, *gl, DrawReachableCells(*gl, world, state, o));
  run.WarmUp();
  run.MeasureCells();
  OrientationAgreement a;
  a.report = run.Report();
  a.summary = run.Summary(a.report);
  return a;
}

fs::path WriteOrientationAgreement(const json& report, const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw InputError(dir, "--out", "cannot create the directory: " + ec.message());
  const fs::path out = fs::path(dir) / "agreement.json";
  std::ofstream f(out);
  f << report.dump(2) << "\n";
  if (!f) throw InputError(out.string(), "", "cannot write");
  return out;
}

}  // namespace articover::experiments
