#pragma once
// Every field of PlannerParams written once, with its key, meaning and valid values. The
// manifest (ToJson), PlannerParams::Validate and the `--set` / sweep keys are all driven by
// VisitFields, so a new parameter cannot be left out of one of them or validated two ways.
#include <climits>
#include <concepts>
#include <limits>
#include <type_traits>

#include "articover/core/fields.h"
#include "articover/gpu/utility.h"
#include "articover/planner/planner.h"

namespace articover::planner {

/// Calls the visitor once per field, in manifest order:
///   v.Int(key, field, help, IntRange)       v.Real(key, field, help, RealRange)
///   v.Flag(key, field, help)                v.Choice(key, field, help, Choices)
///   v.Name(key, field, help)  (a non-empty string checked where it is used: ig_backend)
///   v.Reals(key, field, help, RealRange)   (a non-empty list)
///   v.Seed(key, field, help)  (set by the run's --seed, not by `--set`)
/// P is PlannerParams or const PlannerParams; the visitor's members take the field as F&.
template <class P, class V>
requires std::same_as<std::remove_const_t<P>, PlannerParams>
void VisitFields(P& p, V&& v) {
  v.Reals("openings", p.openings, "candidate openings p per object, e.g. 0.5,1", RealRange{0, 1});
  v.Flag("consider_pairs", p.consider_pairs, "also articulate pairs of objects");
  v.Int("pair_candidates", p.pair_candidates, "with consider_pairs: pairs among the best N singles",
        IntRange{2});
  v.Flag("include_handle_detour", p.include_handle_detour,
         "add the detour to the handle to the travel cost");
  v.Int("top_cells", p.top_cells, "utility-map cells confirmed with Alg. 4", IntRange{1});
  v.Int("cells_per_config", p.cells_per_config,
        "best cells of EACH configuration confirmed with Alg. 4", IntRange{0});
  v.Int("lookahead_horizon", p.lookahead_horizon, "lookahead: steps per planned sequence",
        IntRange{1, 8});
  v.Int("lookahead_beam", p.lookahead_beam, "lookahead: sequences kept per depth",
        IntRange{1, 256});
  v.Real("lookahead_discount", p.lookahead_discount,
         "lookahead: weight of each later step's U when sequences are ranked",
         RealRange{0.0, 1.0, true, false});
  v.Choice("lookahead_stop", p.lookahead_stop,
           "lookahead: horizon (sequence gain below cost) or utility",
           Choices{"horizon", "utility"});
  v.Choice("lookahead_route", p.lookahead_route,
           "lookahead: approach (views reached through the handle, as the loop drives) or base "
           "(from the base in the new configuration, as greedy-panorama)",
           Choices{"approach", "base"});
  v.Real("opening_tolerance", p.opening_tolerance,
         "an object this close to an opening counts as at it", RealRange{0.0, 0.5, false, true});
  v.Choice("orientation_search", p.orientation_search,
           "panorama (id cubes + top-k Alg. 4) or exhaustive", Choices{"panorama", "exhaustive"});
  v.Int("orientation_confirm", p.orientation_confirm,
        "orientations confirmed by Alg. 4 per camera height", IntRange{1});
  v.Int("orientation_face_px", p.orientation_face_px, "id cube face side (0: default)",
        IntRange{0, 4096});
  v.Real("yaw_step_deg", p.yaw_step_deg, "orientation sampling: yaw step",
         RealRange{0.0, 360.0, true, false});
  v.Real("pitch_step_deg", p.pitch_step_deg, "orientation sampling: pitch step",
         RealRange{0.0, 180.0, true, false});
  v.Int("random_samples", p.random_samples, "planner random: best of N", IntRange{1});
  v.Real("ompl_time_s", p.ompl_time_s, "OMPL budget per candidate",
         RealRange{0.0, std::numeric_limits<double>::infinity(), true, false});
  v.Seed("seed", p.seed, "the planner's seed (the run's --seed)");
  v.Int("height_samples", p.height_samples, "camera heights sampled", IntRange{1});
  v.Int("exhaustive_stride_cells", p.exhaustive_stride_cells, "greedy-exhaustive: every n-th cell",
        IntRange{1});
  v.Int("ig_width_px", p.ig_width_px, "planner's Alg. 4 render width", IntRange{2});
  v.Int("ig_height_px", p.ig_height_px, "planner's Alg. 4 render height", IntRange{2});
  v.Int("top_alternatives", p.top_alternatives, "alternatives kept per step", IntRange{0});
  v.Int("max_ompl_attempts", p.max_ompl_attempts, "candidates tried with OMPL", IntRange{1});
  v.Name("ig_backend", p.ig_backend, "information-gain backend: auto, gles, cpu-raycast, ...");
  v.Choice("ig_mode", p.ig_mode, "observation model: texels (default) or pixels (the paper's)",
           Choices{"texels", "pixels"});
  v.Real("max_incidence_deg", p.max_incidence_deg,
         "texels mode: steepest incidence that still observes", RealRange{0.0, 90.0, true, false});
  v.Int("panorama_width_px", p.panorama_width_px, "Alg. 5 panorama width", IntRange{4, INT_MAX, 4});
  v.Int("anchor_points_per_edge", p.anchor_points_per_edge,
        "panorama anchors per opening edge (Alg. 6)", gpu::kAnchorPointsPerEdge);
  v.Real("min_view_gain_fraction", p.min_view_gain_fraction,
         "without the utility rule: gains up to this fraction of the ROI texels are passed over",
         RealRange{0.0, 1.0, false, true});
  v.Flag("stop_on_negative_utility", p.stop_on_negative_utility,
         "the planner stops on U < 0 (set by the stop rule; must agree with it)");
}

}  // namespace articover::planner
