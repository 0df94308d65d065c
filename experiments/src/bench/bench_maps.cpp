// Synthetic maps and machine facts of `articover bench` (bench.h); the Google Benchmark target
// articover_bench uses the same maps, so both report the same cases.
#include <sys/resource.h>

#include <algorithm>
#include <cstdint>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "articover/experiments/bench.h"

namespace articover::experiments {
namespace {

constexpr double kResolutionM = 0.05;

gpu::GridGeometry Square(int n) {
  gpu::GridGeometry g;
  g.width = n;
  g.height = n;
  g.resolution_m = kResolutionM;
  return g;
}

void Fill(gpu::OccupancyGrid& o, int x0, int y0, int x1, int y1) {
  for (int y = std::max(0, y0); y <= std::min(o.height() - 1, y1); ++y)
    for (int x = std::max(0, x0); x <= std::min(o.width() - 1, x1); ++x) o.at(x, y) = 1;
}

}  // namespace

gpu::OccupancyGrid BenchClutterMap(int n, uint32_t seed) {
  gpu::OccupancyGrid o(Square(n), 0);
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> pos(0, n - 1), size(2, 12);
  const int boxes = n * n / 625;
  for (int i = 0; i < boxes; ++i) {
    const int x = pos(rng), y = pos(rng);
    Fill(o, x, y, x + size(rng) - 1, y + size(rng) - 1);
  }
  Fill(o, 0, 0, n - 1, 0);
  Fill(o, 0, n - 1, n - 1, n - 1);
  Fill(o, 0, 0, 0, n - 1);
  Fill(o, n - 1, 0, n - 1, n - 1);
  return o;
}

gpu::OccupancyGrid BenchRoomsMap(int n, uint32_t seed) {
  gpu::OccupancyGrid o(Square(n), 0);
  std::mt19937 rng(seed);
  const int pitch = 48, wall = 2, door = 22;
  std::uniform_int_distribution<int> at(4, pitch - wall - door - 4);
  for (int x = 0; x < n; x += pitch) Fill(o, x, 0, x + wall - 1, n - 1);
  for (int y = 0; y < n; y += pitch) Fill(o, 0, y, n - 1, y + wall - 1);
  Fill(o, n - wall, 0, n - 1, n - 1);
  Fill(o, 0, n - wall, n - 1, n - 1);
  for (int x = pitch; x < n - wall; x += pitch)
    for (int y0 = 0; y0 + pitch <= n; y0 += pitch) {
      const int y = y0 + wall + at(rng);
      for (int yy = y; yy < std::min(n, y + door); ++yy)
        for (int xx = x; xx < x + wall; ++xx) o.at(xx, yy) = 0;
    }
  for (int y = pitch; y < n - wall; y += pitch)
    for (int x0 = 0; x0 + pitch <= n; x0 += pitch) {
      const int x = x0 + wall + at(rng);
      for (int xx = x; xx < std::min(n, x + door); ++xx)
        for (int yy = y; yy < y + wall; ++yy) o.at(xx, yy) = 0;
    }
  return o;
}

int NearestPassableCell(const std::vector<int32_t>& cell_cost, const gpu::GridGeometry& g, int cx,
                        int cy) {
  int best_cell = -1;
  int64_t best = -1;
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x) {
      const int i = g.Index(x, y);
      if (cell_cost[size_t(i)] < 0) continue;
      const int64_t d2 = int64_t(x - cx) * (x - cx) + int64_t(y - cy) * (y - cy);
      if (best < 0 || d2 < best) {
        best = d2;
        best_cell = i;
      }
    }
  return best_cell;
}

std::string CpuModel() {
  std::ifstream f("/proc/cpuinfo");
  std::string line;
  while (std::getline(f, line)) {
    if (line.rfind("model name", 0) == 0) {
      const size_t colon = line.find(':');
      if (colon != std::string::npos) {
        std::string m = line.substr(colon + 1);
        m.erase(0, m.find_first_not_of(" \t"));
        return m;
      }
    }
  }
  return "unknown";
}

int CpuCount() {
  std::ifstream f("/proc/cpuinfo");
  std::string line;
  int n = 0;
  while (std::getline(f, line)) n += line.rfind("processor", 0) == 0;
  return n;
}

double PeakRssMiB() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

}  // namespace articover::experiments
