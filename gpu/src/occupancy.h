#pragma once
// Internal helpers of the occupancy rule (see articover/gpu/occupancy.h), shared by the CPU
// reference and tests. Coordinates "in cell units": u = (x - origin_x) / resolution, the centre
// of cell (i, j) is (i + 0.5, j + 0.5) (GL window coordinates of a viewport of width x height).
#include <Eigen/Core>
#include <vector>

#include "articover/gpu/grid.h"
#include "articover/gpu/occupancy.h"

namespace articover::gpu::detail {

/// Both implementations shift the geometry by this many cells in +x and +y before rasterising
/// (1/64 cell: 0.8 mm at 5 cm cells; a multiple of GL's 1/256 sub-pixel grid). Hand-made worlds
/// put box edges exactly on cell boundaries (x = 0.60 m at 5 cm cells), where a GL line lies
/// exactly on the corners of two diamonds and a triangle edge at a half-integer on cell centres:
/// ties that GL and the CPU would break differently. Shifted, such edges are 1/64 cell off every
/// tie, and the comparison is exact for them.
constexpr double kRasterShiftCells = 1.0 / 64.0;

/// The band is closed, [min, max]; both implementations widen it by 10 um on each side so that
/// faces lying exactly on a band limit (a cabinet bottom at z = height_band_min_m) are inside
/// for both, whatever the float rounding of the vertex (1e-7 relative on the GPU).
constexpr double kBandToleranceM = 1e-5;

/// Sutherland-Hodgman clip of a triangle to min_z <= z <= max_z. Returns 0 or 3..5 vertices.
std::vector<Eigen::Vector3d> ClipToBand(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                        const Eigen::Vector3d& c, double min_z, double max_z);

/// Marks cells whose centre lies inside the convex polygon (cell units; inclusive edges).
/// Polygons of (near) zero area mark nothing.
void FillConvexPolygon(const std::vector<Eigen::Vector2d>& poly_cells, OccupancyGrid& grid);

/// Marks the cells a GL line from a to b (cell units) produces under the diamond-exit rule.
void DrawDiamondExitLine(const Eigen::Vector2d& a, const Eigen::Vector2d& b, OccupancyGrid& grid);

}  // namespace articover::gpu::detail
