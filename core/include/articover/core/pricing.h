#pragma once
// Eq. 1 and Eq. 2 priced in utility units: ONE definition, used by the utility map (Alg. 6, gpu/)
// and by every planner, so that a cell's estimated utility and a confirmed view's utility can be
// compared. It lives beside the cost parameters of the world description because the GPU
// utility map needs it and gpu/ does not depend on the planner.
#include <cstdint>
#include <vector>

#include "articover/core/world.h"

namespace articover {

/// nav2 costmap values (gpu/costmap.h): 254 lethal, 253 inscribed, 0..252 free.
constexpr uint8_t kLethalCost = 254;
constexpr uint8_t kInscribedCost = 253;
constexpr uint8_t kMaxFreeCost = 252;

/// The cost terms of Eq. 1 in utility units. With price = costs.travel_cost_per_m and the
/// viewpoint cell's metres-equivalent inflation cost k = inflation_weight * nav2 / kMaxFreeCost
/// (the same cell_cost the shortest-path weights add when a path enters the cell):
///   inflation    = price * k
///   travel       = price * max(0, path_m - k)   (path_m: PathField metres-equivalent, which
///                                                already contains k for every cell but the
///                                                source; subtracting it avoids counting the
///                                                viewpoint cell twice)
///   articulation = sum of c(p_prev, p_new) over moved objects (ArticulationCost)
/// so inflation + travel = price * path_m for every cell except the source (where it is
/// price * k). nav2 >= 253 or path_m = +inf: the viewpoint is infeasible (total() = +inf).
struct ViewpointCostTerms {
  double inflation = 0.0;
  double travel = 0.0;
  double articulation = 0.0;
  double total() const { return inflation + travel + articulation; }
};

ViewpointCostTerms ViewpointCost(const CostParams& costs, uint8_t nav2, double path_m,
                                 double articulation_cost);

/// U = alpha * gain_per_texel * ig_texels - beta * cost.total() (Eq. 2 with Eq. 1).
double ViewpointUtility(const CostParams& costs, double ig_texels, const ViewpointCostTerms& cost);

/// c(p_prev, p_new) summed over the objects whose p changes (World::objects[i].cost).
double ArticulationCostBetween(const World& world, const std::vector<double>& p_prev,
                               const std::vector<double>& p_new);

}  // namespace articover
