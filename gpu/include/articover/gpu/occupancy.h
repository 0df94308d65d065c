#pragma once
// Alg. 1 line 2: the occupancy grid of a world state, by rendering (GPU) or by the CPU reference.
//
// Rule (both implementations, so that they can be compared cell by cell):
//  1. Every geometry with role kObstacle (kFloor and kVisualOnly are left out) is posed with
//     LinkPoses(world, state), so open doors and drawers appear where they are in that state.
//  2. Each triangle is clipped to the robot's height band z in [band.min_m, band.max_m] (the
//     near/far planes of an orthographic camera looking down; a triangle crossing the band keeps
//     only the part inside it) and projected onto the x-y plane. The band is closed (widened by
//     10 um on both sides so that faces exactly on a limit count for both implementations).
//  3. A cell is occupied if (a) its centre lies inside a projected, clipped triangle (standard
//     rasterisation; triangles of zero projected area, e.g. vertical walls, cover no centre), OR
//     (b) a boundary edge of a projected, clipped triangle passes through the cell in the sense
//     of OpenGL's line rasterisation ("diamond exit": the edge leaves the diamond
//     |u - cu| + |v - cv| < 1/2 around the cell centre, in cell units; width 1, no smoothing).
//  Rule (b) makes the result conservative for thin geometry: a wall thinner than a cell, even
//  one of zero thickness, marks an 8-connected chain of cells along it (one cell per column for
//  x-major edges, one per row for y-major ones). It does not mark every cell the edge touches
//  (that would be a supercover), so a thin diagonal wall is 8- but not 4-connected; the
//  inscribed radius (several cells) closes such gaps in the costmap.
//  The rule slices surfaces, not solids: a closed box that crosses the whole band (top above it,
//  bottom below it) leaves only its outline occupied; its inside stays free (enclosed by lethal
//  cells, so nothing outside changes). Model solids with their top inside the band, or accept
//  the hollow outline (the original implementation, rendering top-down, had the same property).
//  Both implementations shift the geometry by 1/64 cell in +x and +y first (0.8 mm at 5 cm), so
//  that edges on cell boundaries or centres, common in hand-made worlds, are never ties.
//  Remaining ties (an edge within GL's 1/256-cell sub-pixel snapping of a cell centre or a
//  diamond corner) follow the GL rules on the GPU and an inclusive rule on the CPU; they are
//  the only expected differences.
#include <memory>

#include "articover/core/world.h"
#include "articover/gpu/grid.h"

namespace articover::gpu {

class GlContext;

/// The z range that counts as an obstacle for the base.
struct HeightBand {
  double min_m = 0.02;
  double max_m = 1.8;
};
/// The robot's band (world.robot.height_band_min_m / _max_m).
HeightBand RobotHeightBand(const World& world);

/// The grid over the world's reachable region: the bounding box of every kPlane reachable
/// surface's region, origin at its min corner, width = ceil(extent_x / resolution_m) (same for
/// y). Throws InputError for resolution_m <= 0 (or not finite), a world without a plane
/// reachable surface, or an empty (zero-area) region.
GridGeometry MakeGridGeometry(const World& world, double resolution_m);

/// The CPU reference of the rule above (exact geometry in double precision).
OccupancyGrid ComputeOccupancyCpu(const World& world, const WorldState& state,
                                  const GridGeometry& grid, const HeightBand& band);

/// Occupancy by rendering. Uploads the world's obstacle meshes once; Render() draws them with the
/// link poses of a state into an R8 target of grid.width x grid.height (one triangle pass plus
/// one line pass whose geometry shader clips each triangle to the band and draws its outline).
/// The grid is the OR of per-group grids (the static links together, each movable link alone),
/// each kept for its links' poses (up to 32 MiB of cell indices; cleared on another grid or
/// band): a state that differs from earlier ones in a few objects draws only their links,
/// bit-identical to drawing everything (tests/gles_costmap: CachedLinkGroupsEqualFreshRenders).
/// Needs a current GLES 3.2 context with geometry shaders; not thread-safe (one per context).
class OccupancyRenderer {
 public:
  /// Throws EnvironmentError when the context lacks what is needed.
  OccupancyRenderer(GlContext* ctx, const World& world);
  ~OccupancyRenderer();
  OccupancyRenderer(const OccupancyRenderer&) = delete;
  OccupancyRenderer& operator=(const OccupancyRenderer&) = delete;

  /// Throws InputError when the grid is larger than GL_MAX_TEXTURE_SIZE or empty.
  OccupancyGrid Render(const WorldState& state, const GridGeometry& grid, const HeightBand& band);
  /// Render with the robot's band.
  OccupancyGrid Render(const WorldState& state, const GridGeometry& grid) {
    return Render(state, grid, RobotHeightBand(*world_));
  }

 private:
  struct Impl;
  const World* world_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace articover::gpu
