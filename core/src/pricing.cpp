#include "articover/core/pricing.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace articover {

ViewpointCostTerms ViewpointCost(const CostParams& costs, uint8_t nav2, double path_m,
                                 double articulation_cost) {
  ViewpointCostTerms t;
  t.articulation = articulation_cost;
  if (nav2 > kMaxFreeCost || !std::isfinite(path_m)) {
    t.travel = std::numeric_limits<double>::infinity();
    return t;
  }
  const double k = costs.inflation_weight * double(nav2) / double(kMaxFreeCost);
  t.inflation = costs.travel_cost_per_m * k;
  t.travel = costs.travel_cost_per_m * std::max(0.0, path_m - k);
  return t;
}

double ViewpointUtility(const CostParams& costs, double ig_texels, const ViewpointCostTerms& c) {
  return costs.alpha * costs.gain_per_texel * ig_texels - costs.beta * c.total();
}

double ArticulationCostBetween(const World& world, const std::vector<double>& p_prev,
                               const std::vector<double>& p_new) {
  double sum = 0.0;
  for (size_t i = 0; i < world.objects.size() && i < p_prev.size() && i < p_new.size(); ++i) {
    sum += world.objects[i].cost(p_prev[i], p_new[i]);
  }
  return sum;
}

}  // namespace articover
