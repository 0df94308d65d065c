#pragma once
// 2D grids over the reachable region: the costmap, shortest-path and utility maps share one
// GridGeometry. Cell (x, y) covers [origin + (x, y) * res, origin + (x + 1, y + 1) * res) in the
// world's x-y plane; storage is row-major, index = y * width + x, y growing with world +Y.
#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <vector>

namespace articover::gpu {

struct GridGeometry {
  Eigen::Vector2d origin_m = Eigen::Vector2d::Zero();  // world x-y of cell (0,0)'s corner
  double resolution_m = 0.05;
  int width = 0;
  int height = 0;

  int64_t size() const { return static_cast<int64_t>(width) * height; }
  bool Contains(int x, int y) const { return x >= 0 && y >= 0 && x < width && y < height; }
  int Index(int x, int y) const { return y * width + x; }
  Eigen::Vector2d CellCenter(int x, int y) const {
    return origin_m + resolution_m * Eigen::Vector2d(x + 0.5, y + 0.5);
  }
  /// Cell containing a world point; may be outside the grid (check with Contains).
  Eigen::Vector2i CellOf(const Eigen::Vector2d& p_m) const {
    const Eigen::Vector2d c = (p_m - origin_m) / resolution_m;
    return {static_cast<int>(std::floor(c.x())), static_cast<int>(std::floor(c.y()))};
  }
  bool operator==(const GridGeometry&) const = default;
};

template <typename T>
struct Grid {
  GridGeometry geometry;
  std::vector<T> data;

  Grid() = default;
  explicit Grid(const GridGeometry& g, T fill = T{})
      : geometry(g), data(static_cast<size_t>(g.size()), fill) {}
  int width() const { return geometry.width; }
  int height() const { return geometry.height; }
  T& at(int x, int y) { return data[static_cast<size_t>(y) * geometry.width + x]; }
  const T& at(int x, int y) const { return data[static_cast<size_t>(y) * geometry.width + x]; }
};

/// 1 = occupied (obstacle in the robot's height band), 0 = free.
using OccupancyGrid = Grid<uint8_t>;

}  // namespace articover::gpu
