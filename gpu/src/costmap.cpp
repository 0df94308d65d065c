// Alg. 1, last step: distances -> nav2 inflation costs (CPU, shared by every backend).
#include "articover/gpu/costmap.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "articover/core/error.h"

namespace articover::gpu {

uint8_t Nav2Cost(double distance_m, const InflationParams& p) {
  // nav2_costmap_2d::InflationLayer::computeCost, with its distance (cells) * resolution
  // already applied: distance_m == 0 is lethal, then inscribed, then a truncated (not rounded)
  // exponential decay.
  if (!(distance_m > 0.0)) return kLethalCost;  // 0 (and NaN / negative, defensively)
  if (distance_m <= p.inscribed_radius_m) return kInscribedCost;
  if (!(distance_m <= p.inflation_radius_m)) return 0;  // beyond the radius, +inf included
  const double factor =
      std::exp(-1.0 * p.cost_scaling_factor * (distance_m - p.inscribed_radius_m));
  return static_cast<uint8_t>((kInscribedCost - 1) * factor);
}

int CellsToGridEdge(const GridGeometry& g, int x, int y) {
  return std::min(std::min(x + 1, g.width - x), std::min(y + 1, g.height - y));
}

void BoundByGridEdge(DistanceField* field) {
  Grid<float>& d = field->distance_m;
  const GridGeometry& g = d.geometry;
  ARTICOVER_CHECK(static_cast<int64_t>(d.data.size()) == g.size());
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      const auto edge_m = static_cast<float>(CellsToGridEdge(g, x, y) * g.resolution_m);
      float& v = d.data[static_cast<size_t>(y) * g.width + x];
      v = std::min(v, edge_m);
    }
  }
}

Costmap MakeCostmap(DistanceField field, const InflationParams& p, const std::string& backend,
                    GridEdge edge) {
  const GridGeometry& g = field.distance_m.geometry;
  ARTICOVER_CHECK(static_cast<int64_t>(field.distance_m.data.size()) == g.size());
  const bool bounded = edge == GridEdge::kObstacle;
  if (bounded) BoundByGridEdge(&field);
  const bool have_nearest =
      field.nearest.geometry == g && static_cast<int64_t>(field.nearest.data.size()) == g.size();
  const double res = g.resolution_m;
  // Nav2Cost as a table over the squared cell distance d2 for d2 < lut.size(), covering the
  // inflation radius (beyond it the cost is 0 and needs no exp). Capped for tiny resolutions.
  std::vector<uint8_t> lut;
  if (res > 0.0 && std::isfinite(p.inflation_radius_m)) {
    const double r_cells = std::max(0.0, p.inflation_radius_m) / res + 2.0;
    const double entries = std::min(r_cells * r_cells, double{1 << 20});
    lut.resize(static_cast<size_t>(entries));
    for (size_t d2 = 0; d2 < lut.size(); ++d2) {
      lut[d2] = Nav2Cost(std::sqrt(static_cast<double>(d2)) * res, p);
    }
  }
  Costmap cm;
  cm.nav2 = Grid<uint8_t>(g, 0);
  cm.cost = Grid<float>(g, 0.0f);
  cm.backend = backend;
  float cost_of[256];
  for (int c = 0; c < 256; ++c) {
    cost_of[c] = c >= kInscribedCost ? std::numeric_limits<float>::infinity()
                                     : static_cast<float>(c) / kMaxFreeCost;
  }
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      const size_t i = static_cast<size_t>(y) * g.width + x;
      // The distance from the nearest obstacle's cell offset, exactly as nav2 computes it
      // (hypot of the offset in cells, times resolution, in double), so that the r_inscribed /
      // r_inflation comparisons do not depend on the float rounding of distance_m. Falls back
      // to distance_m where a backend gives no nearest cell.
      uint8_t c;
      const int32_t nearest = have_nearest ? field.nearest.data[i] : -1;
      int64_t d2 = std::numeric_limits<int64_t>::max();  // none
      if (nearest >= 0 && nearest < g.size()) {
        const int64_t dx = x - nearest % g.width;
        const int64_t dy = y - nearest / g.width;
        d2 = dx * dx + dy * dy;
      }
      if (bounded && have_nearest) {
        const int64_t e = CellsToGridEdge(g, x, y);
        d2 = std::min(d2, e * e);
      }
      if (d2 != std::numeric_limits<int64_t>::max()) {
        c = d2 < static_cast<int64_t>(lut.size())
                ? lut[static_cast<size_t>(d2)]
                : Nav2Cost(std::sqrt(static_cast<double>(d2)) * res, p);
      } else {
        c = Nav2Cost(field.distance_m.data[i], p);
      }
      cm.nav2.data[i] = c;
      cm.cost.data[i] = cost_of[c];
    }
  }
  cm.distance = std::move(field);
  return cm;
}

}  // namespace articover::gpu
