// CPU reference of the occupancy rule (articover/gpu/occupancy.h) and the grid geometry.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "articover/core/error.h"
#include "articover/gpu/occupancy.h"
#include "occupancy.h"

namespace articover::gpu {

HeightBand RobotHeightBand(const World& world) {
  return {world.robot.height_band_min_m, world.robot.height_band_max_m};
}

GridGeometry MakeGridGeometry(const World& world, double resolution_m) {
  const std::string file = world.source.string();
  if (!(resolution_m > 0.0) || !std::isfinite(resolution_m)) {
    throw InputError(file, "grid.resolution_m",
                     "must be a positive number of metres, got " + std::to_string(resolution_m));
  }
  AlignedBox2 region;  // empty
  for (const ReachableSurface& s : world.reachable) {
    if (s.kind == ReachableSurface::Kind::kPlane && !s.region.isEmpty()) region.extend(s.region);
  }
  if (region.isEmpty()) {
    throw InputError(file, "reachable", "no plane reachable surface: the costmap has no extent");
  }
  const Eigen::Vector2d extent = region.sizes();
  if (!(extent.x() > 0.0) || !(extent.y() > 0.0)) {
    throw InputError(file, "reachable",
                     "the reachable region has zero area (" + std::to_string(extent.x()) + " x " +
                         std::to_string(extent.y()) + " m)");
  }
  GridGeometry g;
  g.origin_m = region.min();
  g.resolution_m = resolution_m;
  // A tiny tolerance so that an extent that is an exact multiple of the resolution in decimal
  // (3.0 / 0.05) does not get an extra column from floating-point noise.
  const double wx = std::ceil(extent.x() / resolution_m - 1e-9);
  const double wy = std::ceil(extent.y() / resolution_m - 1e-9);
  if (wx > 1e6 || wy > 1e6) {
    throw InputError(file, "grid.resolution_m",
                     "resolution " + std::to_string(resolution_m) + " m gives a grid of " +
                         std::to_string(wx) + " x " + std::to_string(wy) + " cells (too large)");
  }
  g.width = std::max(1, static_cast<int>(wx));
  g.height = std::max(1, static_cast<int>(wy));
  return g;
}

namespace detail {

std::vector<Eigen::Vector3d> ClipToBand(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                        const Eigen::Vector3d& c, double min_z, double max_z) {
  std::vector<Eigen::Vector3d> poly = {a, b, c};
  auto clip = [](const std::vector<Eigen::Vector3d>& in, double z0, double sign) {
    // Keeps sign * (z - z0) >= 0.
    std::vector<Eigen::Vector3d> out;
    const size_t n = in.size();
    for (size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d& p = in[i];
      const Eigen::Vector3d& q = in[(i + 1) % n];
      const double dp = sign * (p.z() - z0);
      const double dq = sign * (q.z() - z0);
      if (dp >= 0) out.push_back(p);
      if ((dp >= 0) != (dq >= 0)) {
        const double t = dp / (dp - dq);
        out.push_back(p + t * (q - p));
      }
    }
    return out;
  };
  poly = clip(poly, min_z, 1.0);
  if (poly.size() < 3) return {};
  poly = clip(poly, max_z, -1.0);
  if (poly.size() < 3) return {};
  return poly;
}

void FillConvexPolygon(const std::vector<Eigen::Vector2d>& poly, OccupancyGrid& grid) {
  const size_t n = poly.size();
  if (n < 3) return;
  double area2 = 0.0;
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& p = poly[i];
    const Eigen::Vector2d& q = poly[(i + 1) % n];
    area2 += p.x() * q.y() - p.y() * q.x();
  }
  // GL rasterises zero-area triangles to nothing; treat slivers below 1e-9 cell^2 the same.
  if (std::abs(area2) < 1e-9) return;
  const double orient = area2 > 0 ? 1.0 : -1.0;
  double min_x = poly[0].x(), max_x = min_x, min_y = poly[0].y(), max_y = min_y;
  for (const auto& p : poly) {
    min_x = std::min(min_x, p.x());
    max_x = std::max(max_x, p.x());
    min_y = std::min(min_y, p.y());
    max_y = std::max(max_y, p.y());
  }
  const int i0 = std::max(0, static_cast<int>(std::ceil(min_x - 0.5)));
  const int i1 = std::min(grid.width() - 1, static_cast<int>(std::floor(max_x - 0.5)));
  const int j0 = std::max(0, static_cast<int>(std::ceil(min_y - 0.5)));
  const int j1 = std::min(grid.height() - 1, static_cast<int>(std::floor(max_y - 0.5)));
  for (int j = j0; j <= j1; ++j) {
    for (int i = i0; i <= i1; ++i) {
      const Eigen::Vector2d c(i + 0.5, j + 0.5);
      bool inside = true;
      for (size_t k = 0; k < n && inside; ++k) {
        const Eigen::Vector2d e = poly[(k + 1) % n] - poly[k];
        const Eigen::Vector2d d = c - poly[k];
        inside = orient * (e.x() * d.y() - e.y() * d.x()) >= 0.0;
      }
      if (inside) grid.at(i, j) = 1;
    }
  }
}

namespace {

// Does the segment a->b leave the open diamond |x-cx| + |y-cy| < 1/2? (GL "diamond exit".)
// The diamond is the intersection of four half-planes s1*(x-cx) + s2*(y-cy) < 1/2; the part of
// the segment inside is the parameter interval (t0, t1); it exits when that interval is not
// empty and ends before the segment does (t1 < 1).
bool ExitsDiamond(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double cx, double cy) {
  double t0 = 0.0, t1 = 1.0;
  const Eigen::Vector2d d = b - a;
  for (int s1 = -1; s1 <= 1; s1 += 2) {
    for (int s2 = -1; s2 <= 1; s2 += 2) {
      // s1*(ax + t dx - cx) + s2*(ay + t dy - cy) < 0.5
      const double base = s1 * (a.x() - cx) + s2 * (a.y() - cy);
      const double slope = s1 * d.x() + s2 * d.y();
      if (slope == 0.0) {
        if (base >= 0.5) return false;
      } else {
        const double t = (0.5 - base) / slope;
        if (slope > 0) {
          t1 = std::min(t1, t);
        } else {
          t0 = std::max(t0, t);
        }
      }
    }
  }
  return t0 < t1 && t1 < 1.0;
}

}  // namespace

void DrawDiamondExitLine(const Eigen::Vector2d& a, const Eigen::Vector2d& b, OccupancyGrid& grid) {
  const Eigen::Vector2d d = b - a;
  if (d.squaredNorm() == 0.0) return;
  const bool x_major = std::abs(d.x()) >= std::abs(d.y());
  // Walk the major axis; in each column (row) test the three cells around the line.
  const double lo = x_major ? std::min(a.x(), b.x()) : std::min(a.y(), b.y());
  const double hi = x_major ? std::max(a.x(), b.x()) : std::max(a.y(), b.y());
  const int major_max = x_major ? grid.width() - 1 : grid.height() - 1;
  const int minor_max = x_major ? grid.height() - 1 : grid.width() - 1;
  const int k0 = std::max(0, static_cast<int>(std::floor(lo)) - 1);
  const int k1 = std::min(major_max, static_cast<int>(std::floor(hi)) + 1);
  for (int k = k0; k <= k1; ++k) {
    const double c_major = k + 0.5;
    // Minor coordinate of the line at the column centre (clamped to the segment).
    double t = x_major ? (c_major - a.x()) / d.x() : (c_major - a.y()) / d.y();
    t = std::clamp(t, 0.0, 1.0);
    const double minor = x_major ? a.y() + t * d.y() : a.x() + t * d.x();
    const int m = static_cast<int>(std::floor(minor));
    for (int mm = m - 1; mm <= m + 1; ++mm) {
      if (mm < 0 || mm > minor_max) continue;
      const int i = x_major ? k : mm;
      const int j = x_major ? mm : k;
      if (ExitsDiamond(a, b, i + 0.5, j + 0.5)) grid.at(i, j) = 1;
    }
  }
}

}  // namespace detail

OccupancyGrid ComputeOccupancyCpu(const World& world, const WorldState& state,
                                  const GridGeometry& g, const HeightBand& band) {
  OccupancyGrid grid(g, 0);
  const std::vector<Iso3> X_WL = LinkPoses(world, state);
  const double inv_res = 1.0 / g.resolution_m;
  std::vector<Eigen::Vector2d> poly2;
  for (const Geometry& geo : world.geometries) {
    if (geo.role != GeometryRole::kObstacle) continue;
    const TriangleMesh& mesh = world.meshes[geo.mesh];
    const Iso3& X = X_WL[geo.link];
    for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
      Eigen::Vector3d v[3];
      for (int k = 0; k < 3; ++k) {
        v[k] = X * mesh.positions[mesh.indices[t + k]].cast<double>();
      }
      const auto poly = detail::ClipToBand(v[0], v[1], v[2], band.min_m - detail::kBandToleranceM,
                                           band.max_m + detail::kBandToleranceM);
      if (poly.empty()) continue;
      poly2.clear();
      for (const auto& p : poly) {
        poly2.emplace_back((p.x() - g.origin_m.x()) * inv_res + detail::kRasterShiftCells,
                           (p.y() - g.origin_m.y()) * inv_res + detail::kRasterShiftCells);
      }
      detail::FillConvexPolygon(poly2, grid);
      for (size_t k = 0; k < poly2.size(); ++k) {
        detail::DrawDiamondExitLine(poly2[k], poly2[(k + 1) % poly2.size()], grid);
      }
    }
  }
  return grid;
}

}  // namespace articover::gpu
