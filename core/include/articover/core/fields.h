#pragma once
// Field tables: a parameter struct lists each field once with its key, meaning and valid values
// (VisitFields), and its manifest JSON, its validation, its file reader and its `--set` keys are
// visitors of that one list, so they cannot disagree. The valid-value descriptions and their
// one wording of "what is wrong" are here; the tables are next to their structs (CostParams and
// GridParams below, PlannerParams in planner/param_fields.h, AnchorOptions in gpu/utility.h).
// The visitors every table shares (validation, JSON) are in core/field_visitors.h.
#include <climits>
#include <concepts>
#include <initializer_list>
#include <limits>
#include <string>
#include <type_traits>

#include "articover/core/world.h"

namespace articover {

/// Integers lo..hi (inclusive), multiples of `multiple_of`.
struct IntRange {
  int lo = 0;
  int hi = INT_MAX;
  int multiple_of = 1;
};

/// Reals between lo and hi; an open end excludes its bound.
struct RealRange {
  double lo = 0.0;
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;
};

using Choices = std::initializer_list<const char*>;

/// "" when the value is allowed, otherwise what is wrong ("must be in 1..8, got 9").
std::string Problem(int v, const IntRange& r);
std::string Problem(double v, const RealRange& r);
std::string Problem(const std::string& v, Choices choices);

/// CostParams (Eq. 1-2 weights, world file `costs:`): v.Real(key, field, help, RealRange).
template <class C, class V>
requires std::same_as<std::remove_const_t<C>, CostParams>
void VisitFields(C& c, V&& v) {
  const RealRange non_negative{0.0, std::numeric_limits<double>::infinity()};
  v.Real("alpha", c.alpha, "weight of the information gain in Eq. 2 (world costs.alpha)",
         non_negative);
  v.Real("beta", c.beta, "weight of the cost in Eq. 2 (world costs.beta)", non_negative);
  v.Real("gain_per_texel", c.gain_per_texel,
         "utility per newly seen ROI texel (costs.gain_per_texel)", non_negative);
  v.Real("travel_cost_per_m", c.travel_cost_per_m,
         "travel cost per metre (costs.travel_cost_per_m)", non_negative);
  v.Real("inflation_weight", c.inflation_weight,
         "weight of the inflation cost (costs.inflation_weight)", non_negative);
}

/// GridParams (world file `grid:`, `--set grid_KEY`): v.Real(key, field, help, RealRange). The
/// one rule between fields is CheckGrid's.
template <class G, class V>
requires std::same_as<std::remove_const_t<G>, GridParams>
void VisitFields(G& g, V&& v) {
  const RealRange non_negative{0.0, std::numeric_limits<double>::infinity()};
  // Below 5 mm the grids of a room outgrow memory; above 1 m a doorway is no longer a cell.
  v.Real("resolution_m", g.resolution_m, "navigation grid cell size (world grid.resolution_m)",
         RealRange{0.005, 1.0});
  v.Real("inscribed_radius_m", g.inscribed_radius_m,
         "costmap inscribed radius (grid.inscribed_radius_m; default: the robot footprint)",
         non_negative);
  v.Real("inflation_radius_m", g.inflation_radius_m,
         "costmap inflation radius (grid.inflation_radius_m)", non_negative);
  v.Real("cost_scaling_factor", g.cost_scaling_factor, "costmap decay (grid.cost_scaling_factor)",
         non_negative);
}

/// The rule between GridParams fields: "" or what is wrong, naming the key it blames.
struct GridProblem {
  std::string key;
  std::string problem;
};
GridProblem CheckGrid(const GridParams& g);

}  // namespace articover
