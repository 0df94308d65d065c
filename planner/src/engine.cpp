// Shared planner machinery (see engine.h and docs/planner.md).
#include "engine.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <numeric>

#include "articover/core/error.h"
#include "articover/gpu/shortest_path.h"
#include "articover/planner/base_path.h"
#include "articover/sim/physics.h"

namespace articover::planner::detail {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kInf = std::numeric_limits<double>::infinity();

std::unique_ptr<gpu::InfoGainEvaluator> MakeIg(const PlannerParams& pp, gpu::GlContext* gl,
                                               const World& world, int w, int h) {
  gpu::InfoGainParams p = ObservationModel(pp);
  p.width_px = w;
  p.height_px = h;
  std::string name = pp.ig_backend;
  if (name == "auto") name = gl ? "gles" : "cpu-raycast";
  return gpu::MakeInfoGain(name, gl, world, p);
}

double CellChainLength(const gpu::GridGeometry& g, const std::vector<int>& cells) {
  double l = 0.0;
  for (size_t i = 0; i + 1 < cells.size(); ++i) {
    const Vec2 a = g.CellCenter(cells[i] % g.width, cells[i] / g.width);
    const Vec2 b = g.CellCenter(cells[i + 1] % g.width, cells[i + 1] / g.width);
    l += (b - a).norm();
  }
  return l;
}

}  // namespace

}  // namespace articover::planner::detail

namespace articover::planner {

gpu::InfoGainParams ObservationModel(const PlannerParams& p) {
  gpu::InfoGainParams ig;
  ig.mode = gpu::ParseIgMode(p.ig_mode, "planner.ig_mode");
  ig.max_incidence_deg = p.max_incidence_deg;
  return ig;
}

}  // namespace articover::planner

namespace articover::planner::detail {

CostTerms PriceStep(const World& world, uint8_t nav2, double path_m, double articulation_raw) {
  const ViewpointCostTerms v = ViewpointCost(world.costs, nav2, path_m, articulation_raw);
  CostTerms c;
  c.inflation = v.inflation;
  c.travel = v.travel;
  c.articulation = v.articulation;
  return c;
}

double GainUtility(const World& world, double ig_texels) {
  return world.costs.alpha * world.costs.gain_per_texel * ig_texels;
}

double Utility(const World& world, double gain_utility, const CostTerms& c) {
  return gain_utility - world.costs.beta * c.total();
}

Engine::Engine(const World& world, gpu::GlContext* gl, const PlannerParams& params)
    : world_(world), gl_(gl), params_(params) {
  params_.Validate();
  nav_ = std::make_unique<gpu::Navigator>(gl, world);
  ig_ = MakeIg(params_, gl, world, params_.ig_width_px, params_.ig_height_px);
  ig_coarse_ = MakeIg(params_, gl, world, std::max(8, params_.ig_width_px / 2),
                      std::max(6, params_.ig_height_px / 2));
  if (params_.orientation_search == "panorama" && gl && ig_->name() == "gles") {
    // The id cubes score the frustum of the same Alg. 4 camera that confirms them.
    gpu::OrientationScorerParams sp;
    sp.face_px = params_.orientation_face_px;
    scorer_ = gpu::MakeOrientationScorer("gles", gl, world, ig_->params(), sp);
  }
}

gpu::UtilityEstimator* Engine::Estimator() {
  if (!gl_) return nullptr;
  if (!utility_) {
    gpu::UtilityParams up;
    up.panorama.width_px = params_.panorama_width_px;
    up.panorama.face_px = params_.panorama_width_px / 2;
    up.anchors = AnchorOptions();
    utility_ = std::make_unique<gpu::UtilityEstimator>(*gl_, world_, nav_->geometry(), up);
  }
  return utility_.get();
}

gpu::UtilityMap Engine::UtilityMapOf(const ConfigMaps& m) {
  gpu::UtilityEstimator* est = Estimator();
  if (!est) throw std::runtime_error("utility maps need a GL context (Alg. 5 renders panoramas)");
  const Configuration& c = m.config;
  gpu::AnchorSet anchors;
  bool any_opener = false;
  for (int object : c.moved) {
    // A closing object leaves no opening to place anchors at.
    if (c.articulation[size_t(object)] <= params_.opening_tolerance) continue;
    any_opener = true;
    gpu::AnchorSet a = gpu::MakeUtilityAnchors(world_, m.state, object, AnchorOptions());
    anchors.anchors.insert(anchors.anchors.end(), a.anchors.begin(), a.anchors.end());
    anchors.notes.insert(anchors.notes.end(), a.notes.begin(), a.notes.end());
  }
  if (!any_opener) anchors = gpu::MakeUtilityAnchors(world_, m.state, -1, AnchorOptions());
  return est->EstimateWithAnchors(m.state, state_->articulation, *coverage_, m.nav, anchors);
}

gpu::AnchorOptions Engine::AnchorOptions() const {
  gpu::AnchorOptions a;
  a.points_per_edge = params_.anchor_points_per_edge;
  return a;
}

void Engine::AddTiming(const std::string& name, double ms) {
  if (!timings_.count(name)) timing_order_.push_back(name);
  timings_[name] += ms;
}

double Engine::Ms(Clock::time_point since) const {
  return std::chrono::duration<double, std::milli>(Clock::now() - since).count();
}

void Engine::BeginStep(const WorldState& state, const CoverageState& coverage, StepPlan* plan) {
  ++step_index_;
  state_ = &state;
  coverage_ = &coverage;
  plan_ = plan;
  cache_.clear();
  approach_.reset();
  timings_.clear();
  timing_order_.clear();
  ig_->SetCoverage(coverage);
  ig_coarse_->SetCoverage(coverage);
  if (scorer_) scorer_->SetCoverage(coverage);
  ig_state_.clear();
  ig_coarse_state_.clear();
  scorer_state_.clear();
  if (params_.orientation_search == "panorama" && !scorer_) {
    plan->events.push_back(
        "orientation search: every sample by Alg. 4 (the id-cube scorer needs the GLES IG "
        "backend)");
  }
  plan->step_index = step_index_;
  plan->seed = params_.seed;
  const gpu::GridGeometry& g = nav_->geometry();
  plan->grid_origin_m = g.origin_m;
  plan->grid_resolution_m = g.resolution_m;
  plan->grid_width = g.width;
  plan->grid_height = g.height;
  plan->utility_map.assign(size_t(g.size()), -std::numeric_limits<float>::infinity());
}

Configuration Engine::Current() const {
  Configuration c;
  c.articulation = state_->articulation;
  c.mode = "static";
  c.label = "none";
  return c;
}

Configuration Engine::Single(int object, double opening) const {
  return Multi({object}, opening, "single");
}

Configuration Engine::Multi(const std::vector<int>& objects, double opening,
                            const std::string& mode) const {
  Configuration c = Current();
  c.mode = mode;
  c.opening = opening;
  c.label.clear();
  for (int j : objects) {
    if (std::abs(c.articulation[j] - opening) <= params_.opening_tolerance) continue;
    c.articulation[j] = opening;
    c.moved.push_back(j);
    c.label += (c.label.empty() ? "" : "+") + world_.objects[j].name;
  }
  if (c.moved.empty()) {
    c.mode = "static";
    c.label = "none";
    c.opening = -1.0;
  }
  return c;
}

std::vector<Configuration> Engine::GreedyConfigurations() const {
  std::vector<Configuration> out = {Current()};
  for (int j = 0; j < int(world_.objects.size()); ++j) {
    for (double o : params_.openings) {
      if (std::abs(state_->articulation[j] - o) <= params_.opening_tolerance) continue;
      out.push_back(Single(j, o));
    }
  }
  return out;
}

const World& Engine::MovingPartOf(int object) {
  std::unique_ptr<World>& part = moving_parts_[object];
  if (!part) part = std::make_unique<World>(MovingPart(world_, object));
  return *part;
}

std::optional<Vec2> Engine::ApproachGoal(int object, double target) {
  if (!approach_) {
    approach_ = std::make_unique<GridRoutes>(world_, *state_, Vec2(state_->base.x, state_->base.y));
  }
  const std::vector<uint8_t> clear =
      approach_->ClearIn(MotionSweep(*state_, object, target), &MovingPartOf(object));
  const std::optional<PoseRoute> r =
      FirstReachable(*approach_, ManipulationPoses(world_, *state_, object), &clear);
  if (!r) return std::nullopt;
  return r->route.goal;
}

std::optional<GridRoute> Engine::ApproachAfterClosings(const Configuration& c, const Vec2& from) {
  WorldState s = *state_;
  for (size_t i = 0; i + 1 < c.moved.size(); ++i) {
    s.articulation[size_t(c.moved[i])] = c.articulation[size_t(c.moved[i])];
  }
  const int j = c.moved.back();
  const GridRoutes routes(world_, s, from);
  const std::vector<uint8_t> clear =
      routes.ClearIn(MotionSweep(s, j, c.articulation[size_t(j)]), &MovingPartOf(j));
  if (auto r = FirstReachable(routes, ManipulationPoses(world_, s, j), &clear)) return r->route;
  // As the loop: no pose clear of the motion, then the raw manipulation pose.
  if (auto h = ManipulationPose(world_, s, j)) return routes.To(Vec2(h->x, h->y), nullptr);
  return std::nullopt;
}

void Engine::DetourLegs(ConfigMaps* m, const Vec2& start) {
  // Leg 1 in the current configuration to the handle pose of the (first) moved object,
  // leg 2 in the new configuration from there. Pairs: the first object's pose only.
  const Configuration& config = m->config;
  const gpu::GridGeometry& g = nav_->geometry();
  const int j = config.moved.front();
  m->handle_pose = ManipulationPose(world_, *state_, j);
  if (!m->handle_pose) {
    m->note = "no manipulation pose for " + world_.objects[size_t(j)].name;
    return;
  }
  gpu::NavigationMaps before = nav_->Compute(*state_, start, gpu::SourceMode::kSnap);
  // Leg 1 ends where the loop's approach ends: clear of the object's motion.
  const Vec2 h = ApproachGoal(j, config.articulation[size_t(j)])
                     .value_or(Vec2(m->handle_pose->x, m->handle_pose->y));
  m->handle_pose->x = h.x();  // where both legs meet (and OMPL validates them)
  m->handle_pose->y = h.y();
  const Eigen::Vector2i hc = g.CellOf(h);
  double d1 = g.Contains(hc.x(), hc.y()) ? before.PathMetres(g.Index(hc.x(), hc.y())) : kInf;
  if (!std::isfinite(d1)) {
    m->note = "handle pose of " + world_.objects[size_t(j)].name + " unreachable";
    return;
  }
  Vec2 leg2 = h;
  const int last = config.moved.back();
  const bool closes_then_opens =
      config.mode.find("close") != std::string::npos && config.moved.size() >= 2 &&
      config.articulation[size_t(last)] > state_->articulation[size_t(last)];
  if (closes_then_opens) {
    // The loop closes first, then approaches what it opens: where that approach ends, the
    // opened object no longer stands (a closing's pose can lie in a lowered dishwasher door).
    const std::optional<GridRoute> r = ApproachAfterClosings(config, h);
    if (!r) {
      m->note = "no route to " + world_.objects[size_t(last)].name + " after the closing";
      return;
    }
    m->between_legs = r->path;
    d1 += r->start_snap_m + PolylineLength(r->path);
    leg2 = r->goal;
  }
  m->nav = nav_->Compute(m->state, leg2, gpu::SourceMode::kSnap);
  for (int64_t i = 0; i < g.size(); ++i) m->travel_m[i] = d1 + m->nav.PathMetres(int(i));
  m->ok = true;
}

ConfigMaps& Engine::Maps(const Configuration& config) {
  auto it = cache_.find(config.articulation);
  if (it != cache_.end()) return *it->second;
  const auto t0 = Clock::now();
  auto m = std::make_unique<ConfigMaps>();
  m->config = config;
  m->state = *state_;
  m->state.articulation = config.articulation;
  const Vec2 start(state_->base.x, state_->base.y);
  const gpu::GridGeometry& g = nav_->geometry();
  m->travel_m.assign(size_t(g.size()), kInf);
  try {
    if (params_.include_handle_detour && !config.moved.empty()) {
      DetourLegs(m.get(), start);
    } else {
      m->nav = nav_->Compute(m->state, start, gpu::SourceMode::kSnap);
      for (int64_t i = 0; i < g.size(); ++i) m->travel_m[i] = m->nav.PathMetres(int(i));
      m->ok = true;
    }
  } catch (const InputError& e) {
    m->note = e.what();  // start (or handle pose) blocked in this configuration
  }
  if (m->ok) {
    if (m->nav.snapped) plan_->start_snapped = true;
    for (int y = 0; y < g.height; ++y) {
      for (int x = 0; x < g.width; ++x) {
        const int i = g.Index(x, y);
        if (!std::isfinite(m->travel_m[i])) continue;
        const Vec2 c = g.CellCenter(x, y);
        for (const ReachableSurface& r : world_.reachable) {
          if (r.kind == ReachableSurface::Kind::kPlane && r.region.contains(c)) {
            m->reachable.push_back(i);
            break;
          }
        }
      }
    }
  } else {
    plan_->events.push_back("configuration " + config.label + " skipped: " + m->note);
  }
  AddTiming("plan/navigation", Ms(t0));
  auto& ref = *m;
  cache_[config.articulation] = std::move(m);
  return ref;
}

std::vector<double> Engine::Heights() const {
  double lo = kInf, hi = -kInf;
  for (const ReachableSurface& r : world_.reachable) {
    if (r.kind != ReachableSurface::Kind::kPlane) continue;
    lo = std::min(lo, r.z_min);
    hi = std::max(hi, r.z_max);
  }
  if (!std::isfinite(lo)) return {state_->camera_height_m};
  if (hi - lo < 1e-9 || params_.height_samples <= 1) return {0.5 * (lo + hi)};
  std::vector<double> h;
  for (int k = 0; k < params_.height_samples; ++k) {
    h.push_back(lo + (hi - lo) * k / (params_.height_samples - 1));
  }
  return h;
}

gpu::OrientationSamples Engine::Orientations() const {
  gpu::OrientationSamples s = gpu::OrientationSamples::ForRobot(world_.robot);
  s.yaw_samples = std::max(1, int(std::lround(360.0 / params_.yaw_step_deg)));
  const double range_deg = (s.pitch_max_rad - s.pitch_min_rad) * 180.0 / std::numbers::pi;
  s.pitch_samples = std::max(1, int(std::lround(range_deg / params_.pitch_step_deg)));
  return s;
}

std::vector<int> Engine::StridedCells(const ConfigMaps& m, int stride) const {
  const gpu::GridGeometry& g = nav_->geometry();
  std::vector<int> out;
  for (int i : m.reachable) {
    const int x = i % g.width, y = i / g.width;
    if (x % stride == stride / 2 && y % stride == stride / 2) out.push_back(i);
  }
  return out;
}

void Engine::SetIgState(gpu::InfoGainEvaluator& ig, const ConfigMaps& m, bool* unused) {
  std::vector<double>& cur = (&ig == ig_.get()) ? ig_state_ : ig_coarse_state_;
  if (cur != m.state.articulation) {
    ig.SetState(m.state);
    cur = m.state.articulation;
  }
}

Candidate Engine::MakeCandidate(const ConfigMaps& m, int cell) const {
  const gpu::GridGeometry& g = nav_->geometry();
  Candidate c;
  c.objects = m.config.moved;
  c.articulation = m.config.articulation;
  c.opening = m.config.opening;
  c.mode = m.config.mode;
  const Vec2 p = g.CellCenter(cell % g.width, cell / g.width);
  c.base.x = p.x();
  c.base.y = p.y();
  double art = 0.0;
  for (int j : m.config.moved) {
    art += world_.objects[j].cost(state_->articulation[j], m.config.articulation[j]);
  }
  c.path_cost_m = m.travel_m[cell];
  c.cost = PriceStep(world_, m.nav.costmap.nav2.data[cell], c.path_cost_m, art);
  return c;
}

double Engine::Estimate(ConfigMaps& m, int cell, bool top) {
  SetIgState(*ig_coarse_, m, nullptr);
  const gpu::GridGeometry& g = nav_->geometry();
  const Vec2 p = g.CellCenter(cell % g.width, cell / g.width);
  const std::vector<double> hs = Heights();
  gpu::OrientationSamples s = Orientations();
  s.yaw_samples = std::max(1, s.yaw_samples / 2);
  s.pitch_samples = std::max(1, (s.pitch_samples + 1) / 2);
  const double z = top ? hs.back() : hs[hs.size() / 2];
  const gpu::OrientationResult r = gpu::BestOrientation(*ig_coarse_, Vec3(p.x(), p.y(), z), s);
  plan_->ig_renders += s.yaw_samples * s.pitch_samples;
  // The coarse camera sees every texel at a quarter of the pixels: counts stay in texels.
  return double(r.gain);
}

std::vector<double> Engine::EstimateMany(ConfigMaps& m, const std::vector<int>& cells, bool top) {
  if (!scorer_) return {};
  const auto t0 = Clock::now();
  if (scorer_state_ != m.state.articulation) {
    scorer_->SetState(m.state);
    scorer_state_ = m.state.articulation;
  }
  const gpu::GridGeometry& g = nav_->geometry();
  const std::vector<double> hs = Heights();
  const double z = top ? hs.back() : hs[hs.size() / 2];
  std::vector<Vec3> at;
  at.reserve(cells.size());
  for (int cell : cells) {
    const Vec2 p = g.CellCenter(cell % g.width, cell / g.width);
    at.emplace_back(p.x(), p.y(), z);
  }
  gpu::ConfirmTimings parts;
  const std::vector<std::vector<int64_t>> est = scorer_->ScoreBatch(at, Orientations(), &parts);
  std::vector<double> out;
  out.reserve(est.size());
  for (const std::vector<int64_t>& e : est)
    out.push_back(e.empty() ? 0.0 : double(*std::max_element(e.begin(), e.end())));
  plan_->id_cubes += int(cells.size());
  AddTiming("plan/estimate_many", Ms(t0));
  return out;
}

Candidate Engine::Confirm(ConfigMaps& m, int cell) {
  if (scorer_) return ConfirmMany({{&m, cell}}).front();
  const auto t0 = Clock::now();
  SetIgState(*ig_, m, nullptr);
  const gpu::GridGeometry& g = nav_->geometry();
  const Vec2 p = g.CellCenter(cell % g.width, cell / g.width);
  const gpu::OrientationSamples s = Orientations();
  Candidate best = MakeCandidate(m, cell);
  int64_t best_gain = -1;
  for (double z : Heights()) {
    const gpu::OrientationResult r = gpu::BestOrientation(*ig_, Vec3(p.x(), p.y(), z), s);
    plan_->ig_renders += s.yaw_samples * s.pitch_samples;
    if (r.gain > best_gain) {
      best_gain = r.gain;
      best.camera_height_m = z;
      best.camera_yaw_rad = r.yaw_rad;
      best.camera_pitch_rad = r.pitch_rad;
    }
  }
  FinishConfirmed(&best, best_gain);
  AddTiming("plan/orientation", Ms(t0));
  return best;
}

std::vector<Candidate> Engine::ConfirmMany(const std::vector<std::pair<ConfigMaps*, int>>& items) {
  std::vector<Candidate> out(items.size());
  if (!scorer_) {
    for (size_t i = 0; i < items.size(); ++i) out[i] = Confirm(*items[i].first, items[i].second);
    return out;
  }
  const auto t0 = Clock::now();
  const gpu::GridGeometry& g = nav_->geometry();
  const gpu::OrientationSamples s = Orientations();
  const std::vector<double> heights = Heights();
  // Items per configuration, configurations in the order they first appear.
  std::vector<ConfigMaps*> order;
  std::map<ConfigMaps*, std::vector<size_t>> groups_of;
  for (size_t i = 0; i < items.size(); ++i) {
    if (!groups_of.count(items[i].first)) order.push_back(items[i].first);
    groups_of[items[i].first].push_back(i);
  }
  // Every configuration's cells scored in its state, then all their confirmations in one
  // Alg. 4 batch across the configurations' states.
  std::vector<gpu::StatePositions> groups;
  for (ConfigMaps* m : order) {
    gpu::StatePositions group;
    group.state = &m->state;
    for (size_t i : groups_of[m]) {
      const int cell = items[i].second;
      const Vec2 p = g.CellCenter(cell % g.width, cell / g.width);
      for (double z : heights) group.positions_W.emplace_back(p.x(), p.y(), z);
    }
    groups.push_back(std::move(group));
  }
  gpu::ConfirmTimings parts;
  const std::vector<gpu::ConfirmedOrientation> r = gpu::ConfirmTopOrientationsInStates(
      *scorer_, *ig_, groups, s, params_.orientation_confirm, &parts);
  if (!order.empty()) {
    // Both are left in the last configuration's state.
    scorer_state_ = order.back()->state.articulation;
    ig_state_ = order.back()->state.articulation;
  }
  size_t q = 0;
  for (ConfigMaps* m : order) {
    for (size_t i : groups_of[m]) {
      Candidate best = MakeCandidate(*m, items[i].second);
      int64_t best_gain = -1;
      for (size_t h = 0; h < heights.size(); ++h, ++q) {
        plan_->ig_renders += int(r[q].confirmed.size());
        if (r[q].best.gain > best_gain) {
          best_gain = r[q].best.gain;
          best.camera_height_m = heights[h];
          best.camera_yaw_rad = r[q].best.yaw_rad;
          best.camera_pitch_rad = r[q].best.pitch_rad;
        }
      }
      plan_->id_cubes += int(heights.size());
      FinishConfirmed(&best, best_gain);
      out[i] = std::move(best);
    }
  }
  AddTiming("plan/orientation", Ms(t0));
  AddTiming("plan/orientation/id_cubes", parts.id_cubes_ms);
  AddTiming("plan/orientation/count", parts.count_ms);
  AddTiming("plan/orientation/confirm", parts.confirm_ms);
  return out;
}

void Engine::FinishConfirmed(Candidate* c, int64_t best_gain) {
  Candidate& best = *c;
  best.base.yaw = best.camera_yaw_rad;  // pan 0: the base faces the view
  best.ig_confirmed = best_gain;
  best.gain_utility = GainUtility(world_, double(best_gain));
  best.utility = Utility(world_, best.gain_utility, best.cost);
  ++plan_->candidates_evaluated;
}

std::vector<int64_t> Engine::EvaluatePoses(ConfigMaps& m, const std::vector<Iso3>& poses) {
  SetIgState(*ig_, m, nullptr);
  plan_->ig_renders += int(poses.size());
  return ig_->EvaluateBatch(poses);
}

Candidate Engine::AtPose(ConfigMaps& m, int cell, double height_m, double yaw_rad, double pitch_rad,
                         int64_t gain) {
  Candidate c = MakeCandidate(m, cell);
  c.camera_height_m = height_m;
  c.camera_yaw_rad = yaw_rad;
  c.camera_pitch_rad = pitch_rad;
  c.base.yaw = yaw_rad;
  c.ig_confirmed = gain;
  c.gain_utility = GainUtility(world_, double(gain));
  c.utility = Utility(world_, c.gain_utility, c.cost);
  return c;
}

void Engine::Finish(std::vector<Candidate> candidates, StepPlan* plan, bool must_step) {
  // Deterministic order: utility, then lower cost, then cell position.
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const Candidate& a, const Candidate& b) {
                     if (a.utility != b.utility) return a.utility > b.utility;
                     if (a.cost.total() != b.cost.total()) return a.cost.total() < b.cost.total();
                     if (a.base.y != b.base.y) return a.base.y < b.base.y;
                     return a.base.x < b.base.x;
                   });
  for (size_t i = 0; i < candidates.size() && int(i) < params_.top_alternatives; ++i) {
    plan->alternatives.push_back(candidates[i]);
  }
  const Vec2 start(state_->base.x, state_->base.y);
  plan->path_m = {start};
  // Under the utility rule a candidate gaining anything counts; without it, only one gaining
  // more than min_view_gain_fraction of the ROI texels (PlannerParams says why).
  int64_t roi_texels = 0;
  for (const RoiSurface& r : world_.rois) roi_texels += r.texel_count;
  const int64_t least_gain =
      params_.stop_on_negative_utility
          ? 0
          : static_cast<int64_t>(std::floor(params_.min_view_gain_fraction * double(roi_texels)));
  bool any_gain = false;
  for (const Candidate& c : candidates) any_gain |= c.ig_confirmed > least_gain;
  bool any_cell = false;  // some reachable cell was looked at (its utility map entry is set)
  for (float u : plan->utility_map) any_cell |= std::isfinite(u);
  const bool stop_on_negative = params_.stop_on_negative_utility && !must_step;
  if (candidates.empty()) {
    plan->stop = true;
    plan->stop_reason = any_cell ? "nothing unobserved reachable" : "no reachable viewpoint";
  } else if (!any_gain && !must_step) {
    plan->stop = true;
    plan->stop_reason = least_gain > 0
                            ? "nothing reachable gains more than " + std::to_string(least_gain) +
                                  " texels (min_view_gain_fraction)"
                            : "nothing unobserved reachable";
  } else if (stop_on_negative && candidates.front().utility < 0.0) {
    plan->stop = true;
    plan->stop_reason = "utility below zero";
    plan->chosen = candidates.front();
  }
  if (plan->stop) {
    AddTiming("plan/ompl", 0.0);
  } else {
    const auto t0 = Clock::now();
    bool found = false;
    int attempt = 0;
    for (const Candidate& c : candidates) {
      if (attempt >= params_.max_ompl_attempts) break;
      if (stop_on_negative && (c.utility < 0.0 || c.ig_confirmed <= 0)) break;
      // Without the utility rule the order is still by U, but a candidate that gains nothing
      // is passed over (unless the step must be taken).
      if (!must_step && c.ig_confirmed <= least_gain) continue;
      ++attempt;
      ++plan->ompl_attempts;
      ConfigMaps& m = *cache_.at(c.articulation);
      BasePathParams bp;
      bp.time_s = params_.ompl_time_s;
      bp.seed = params_.seed * 1000003ULL + uint64_t(step_index_) * 101ULL + uint64_t(attempt);
      bp.escape_radius_m = world_.robot.footprint_radius_m;
      const Vec2 goal(c.base.x, c.base.y);
      BasePath path;
      std::vector<Vec2> grid_leg_starts;
      if (m.handle_pose) {
        // Leg 1 in the current configuration, leg 2 in the new one.
        const Vec2 h(m.handle_pose->x, m.handle_pose->y);
        ConfigMaps& cur = Maps(Current());
        BasePath l1 = PlanBasePath(cur.nav.costmap, start, h, bp);
        bp.seed += 7;
        const Vec2 h2 = m.between_legs.empty() ? h : m.between_legs.back();
        BasePath l2 = l1.solved ? PlanBasePath(m.nav.costmap, h2, goal, bp) : BasePath{};
        path.solved = l1.solved && l2.solved;
        path.status = l1.solved ? l2.status : l1.status;
        path.path_m = l1.path_m;
        if (path.solved) {
          if (!m.between_legs.empty()) {
            path.path_m.insert(path.path_m.end(), m.between_legs.begin() + 1, m.between_legs.end());
          }
          path.path_m.insert(path.path_m.end(), l2.path_m.begin() + 1, l2.path_m.end());
        }
        path.escaped = l1.escaped;
        for (auto* l : {&l1, &l2})
          path.events.insert(path.events.end(), l->events.begin(), l->events.end());
        path.length_m = PolylineLength(path.path_m);
      } else {
        path = PlanBasePath(m.nav.costmap, start, goal, bp);
      }
      for (const std::string& e : path.events) plan->events.push_back("ompl: " + e);
      plan->ompl_status = path.status;
      if (!path.solved) {
        plan->events.push_back("candidate at (" + std::to_string(c.base.x) + ", " +
                               std::to_string(c.base.y) + ") dropped: OMPL " + path.status);
        continue;
      }
      plan->chosen = c;
      if (c.utility < 0.0) {
        plan->events.push_back(
            "chosen with utility " + std::to_string(c.utility) + " < 0: " +
            (must_step ? "objects remain to be opened" : "the run's stop rule is not 'utility'"));
      }
      plan->path_m = path.path_m;
      plan->path_length_m = path.length_m;
      // Grid geodesic of the same route (cell chain of ExtractPath).
      const gpu::GridGeometry& g = nav_->geometry();
      const Eigen::Vector2i gc = g.CellOf(goal);
      const std::vector<int> cells =
          gpu::ExtractPath(m.nav.paths, m.nav.weights, g.Index(gc.x(), gc.y()));
      double grid_len = CellChainLength(g, cells);
      if (m.handle_pose) {
        ConfigMaps& cur = Maps(Current());
        const Eigen::Vector2i hc = g.CellOf(Vec2(m.handle_pose->x, m.handle_pose->y));
        grid_len += CellChainLength(
            g, gpu::ExtractPath(cur.nav.paths, cur.nav.weights, g.Index(hc.x(), hc.y())));
        grid_len += PolylineLength(m.between_legs);
      }
      plan->grid_path_length_m = grid_len;
      found = true;
      break;
    }
    AddTiming("plan/ompl", Ms(t0));
    if (!found) {
      plan->stop = true;
      plan->stop_reason = "no valid base path";
      if (!candidates.empty()) plan->chosen = candidates.front();
    }
  }
  for (const std::string& n : timing_order_) plan->timings_ms.emplace_back(n, timings_[n]);
}

}  // namespace articover::planner::detail
