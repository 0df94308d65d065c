#pragma once
// Alg. 1: occupancy -> distance to the nearest obstacle -> nav2-style inflation costmap.
// Backends: "cpu-edt" (exact Felzenszwalb-Huttenlocher EDT), "gles-jfa" (jump flood, ceil(log2 n)
// passes), "gles-jfa-bounded" (radius-bounded JFA: only jumps up to the inflation radius matter).
#include <memory>
#include <string>
#include <vector>

#include "articover/core/pricing.h"
#include "articover/gpu/grid.h"

namespace articover::gpu {

class GlContext;

/// nav2 inflation semantics and parameter names. Costs (uint8, as nav2's costmap_2d):
///   254 lethal (an obstacle cell, distance 0),
///   253 inscribed (0 < d <= inscribed_radius),
///   (uint8)(252 * exp(-cost_scaling_factor * (d - inscribed_radius))) for d <= inflation_radius
///   (TRUNCATED toward zero, exactly as nav2's InflationLayer::computeCost casts
///   `(unsigned char)((INSCRIBED_INFLATED_OBSTACLE - 1) * factor)`; just above the inscribed
///   radius this gives 251, not 252),
///   0 beyond inflation_radius.
/// d is the distance between cell centres: nav2 takes hypot(dx, dy) in cells times resolution
/// (in double), and MakeCostmap does the same from DistanceField::nearest, so e.g. a cell 6
/// cells from an obstacle at 0.05 m has d = 6 * 0.05 = 0.30000000000000004 > 0.3 (not
/// inscribed), as in nav2. One difference: nav2 stops inflating at distance_cells >
/// ceil(inflation_radius / resolution), we at d > inflation_radius exactly; the two agree when
/// the radius is a multiple of the resolution (the defaults 0.55 m / 0.05 m).
struct InflationParams {
  double inscribed_radius_m = 0.3;
  double inflation_radius_m = 0.55;
  double cost_scaling_factor = 10.0;
};

/// Result of a distance transform: per cell the Euclidean distance (metres, cell centres) to
/// the nearest obstacle cell and that cell's index (-1 where there is no obstacle at all;
/// distance is then +inf).
struct DistanceField {
  Grid<float> distance_m;
  Grid<int32_t> nearest;
  int passes = 0;  // shader passes (GLES) or 2 (separable EDT)
};

struct Costmap {
  DistanceField distance;
  Grid<uint8_t> nav2;  // 0..254 as above
  Grid<float> cost;    // nav2 / 252 clamped to [0, 1] for free cells, +inf for 253/254
  std::string backend;
};

/// One nav2 cost value for a distance (the formula above); the CPU oracle for every backend.
/// distance_m <= 0 is lethal; +inf (no obstacle anywhere) is 0.
uint8_t Nav2Cost(double distance_m, const InflationParams& p);

/// Distance-transform backend behind a small interface (chosen by name).
class DistanceTransform {
 public:
  virtual ~DistanceTransform() = default;
  virtual std::string name() const = 0;
  virtual DistanceField Compute(const OccupancyGrid& occupancy) = 0;
  /// The same result into `field`, reusing its buffers where the backend can (cpu-edt does:
  /// a fresh field costs page faults on every call); by default field = Compute(occupancy).
  virtual void ComputeInto(const OccupancyGrid& occupancy, DistanceField& field) {
    field = Compute(occupancy);
  }
};

/// Names: "cpu-edt", "gles-jfa", "gles-jfa-bounded" (the latter needs max_distance_m > 0,
/// usually the inflation radius). GLES backends need ctx. Throws InputError for an unknown name.
std::unique_ptr<DistanceTransform> MakeDistanceTransform(const std::string& name, GlContext* ctx,
                                                         double max_distance_m = 0.0);

/// What lies beyond the grid's edge. A world's grid covers its reachable region and nothing
/// more, so geometry beyond it (a wall just outside the floor) is never rasterised. kObstacle
/// counts the edge as a ring of occupied cells just outside the grid: a cell k cells in from
/// the edge (k = 1 for the outermost) is k * resolution from an obstacle, so the base's
/// footprint stays within the reachable region. kOpen is Alg. 1 alone (nothing beyond the
/// edge), for synthetic maps and the backends' own tests.
enum class GridEdge { kOpen, kObstacle };

/// The number of cells from (x, y) to the ring just outside the grid (1 on its outermost cells).
int CellsToGridEdge(const GridGeometry& g, int x, int y);

/// Lowers field.distance_m to the distance to the grid's edge (GridEdge::kObstacle) where that
/// is nearer; nearest keeps naming the nearest occupied cell.
void BoundByGridEdge(DistanceField* field);

/// Costs from a distance field (CPU; cheap, exact). Where field.nearest holds a cell, the
/// distance is recomputed in double from that cell's offset (see above), so every backend that
/// finds the same nearest cells gets the same costs; elsewhere distance_m is used. With
/// GridEdge::kObstacle the distance is also bounded by the grid's edge (BoundByGridEdge; the
/// edge's offset is an integer number of cells, so costs stay exact).
/// cost = nav2 / 252 for nav2 <= 252, +inf for 253 / 254.
Costmap MakeCostmap(DistanceField field, const InflationParams& p, const std::string& backend,
                    GridEdge edge = GridEdge::kOpen);

}  // namespace articover::gpu
