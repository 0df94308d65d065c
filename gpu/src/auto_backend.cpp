// The "auto" backend policy (see auto_backend.h).
#include "auto_backend.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <random>
#include <tuple>

#include "articover/core/error.h"
#include "articover/gpu/context.h"
#include "articover/gpu/costmap.h"
#include "articover/gpu/shortest_path.h"

namespace articover::gpu {
namespace {

std::string Ms(double ms) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.3f ms", ms);
  return buf;
}

// One warm-up, then the minimum of `runs` timed calls; fn must synchronise (read back).
template <typename Fn>
double MinTimeMs(Fn&& fn, int runs = 3) {
  fn();
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < runs; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    fn();
    const auto t1 = std::chrono::steady_clock::now();
    best = std::min(best, std::chrono::duration<double, std::milli>(t1 - t0).count());
  }
  return best;
}

std::mutex g_mutex;
std::map<std::tuple<std::string, int, int, std::string>, BackendChoice> g_cache;

std::string Key(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += n + ",";
  return s;
}

OccupancyGrid RepresentativeObstacles(int w, int h) {
  GridGeometry g;
  g.width = w;
  g.height = h;
  g.resolution_m = 0.05;
  OccupancyGrid occ(g, 0);
  std::mt19937 rng(12345);
  std::bernoulli_distribution obstacle(0.02);
  for (auto& v : occ.data) v = obstacle(rng) ? 1 : 0;
  return occ;
}

// Rooms separated by walls every ~64 cells with one door gap each: the deep shortest-path trees
// that make Bellman-Ford slow (hop depth ~ n..2n), as real floor plans do.
Grid<uint8_t> RepresentativeRooms(int w, int h) {
  GridGeometry g;
  g.width = w;
  g.height = h;
  g.resolution_m = 0.05;
  Grid<uint8_t> nav2(g, 0);
  const int period = std::max(8, std::min(w, h) / 4);
  for (int x = period; x < w; x += period) {
    const int gap = (x / period) % 2 ? h / 8 : h - h / 8;
    for (int y = 0; y < h; ++y) {
      if (std::abs(y - gap) > 3) nav2.at(x, y) = kLethalCost;
    }
  }
  return nav2;
}

}  // namespace

BackendChoice StaticDistanceChoice(const Capabilities* caps) {
  if (caps == nullptr) return {"cpu-edt", "no GL context: CPU exact EDT"};
  if (caps->software) {
    return {"cpu-edt", "software renderer (" + caps->renderer +
                           "): exact CPU EDT without measuring (a JFA pass alone costs about as "
                           "much as the whole EDT there)"};
  }
  return {};
}

BackendChoice StaticPathChoice(const Capabilities* caps,
                               const std::vector<std::string>& available) {
  std::string cpu;
  for (const char* pref : {"cpu-dial", "cpu-dijkstra"}) {
    if (std::find(available.begin(), available.end(), pref) != available.end()) {
      cpu = pref;
      break;
    }
  }
  if (cpu.empty()) {
    for (const auto& n : available) {
      if (n.rfind("cpu-", 0) == 0) {
        cpu = n;
        break;
      }
    }
  }
  if (cpu.empty()) cpu = "cpu-dial";
  if (caps == nullptr) return {cpu, "no GL context: " + cpu};
  if (caps->software) {
    return {cpu, "software renderer (" + caps->renderer + "): " + cpu +
                     " without measuring (Bellman-Ford needs hundreds of passes of ~2-3 ms "
                     "each there)"};
  }
  bool any_gles = false;
  for (const auto& n : available) any_gles |= n.rfind("gles-", 0) == 0;
  if (!any_gles) return {cpu, "no GLES solver available: " + cpu};
  return {};
}

BackendChoice ChooseDistanceBackend(GlContext* ctx, int width, int height, double max_distance_m) {
  BackendChoice c = StaticDistanceChoice(ctx ? &ctx->caps() : nullptr);
  if (!c.name.empty()) return c;
  const bool bounded = max_distance_m > 0.0;
  const std::string gles = bounded ? "gles-jfa-bounded" : "gles-jfa";
  const auto key = std::make_tuple(ctx->caps().renderer, width, height, "dt:" + gles);
  std::lock_guard<std::mutex> lock(g_mutex);
  if (auto it = g_cache.find(key); it != g_cache.end()) return it->second;
  const OccupancyGrid occ = RepresentativeObstacles(width, height);
  auto cpu = MakeDistanceTransform("cpu-edt", nullptr);
  const double cpu_ms = MinTimeMs([&] { cpu->Compute(occ); });
  double gpu_ms = std::numeric_limits<double>::infinity();
  std::string note;
  try {
    auto gpu = MakeDistanceTransform(gles, ctx, max_distance_m);
    gpu_ms = MinTimeMs([&] { gpu->Compute(occ); });
  } catch (const std::exception& e) {
    note = " (" + gles + " failed: " + e.what() + ")";
  }
  c.name = gpu_ms < cpu_ms ? gles : "cpu-edt";
  c.reason = "hardware renderer (" + ctx->caps().renderer + "): measured at " +
             std::to_string(width) + "x" + std::to_string(height) + " cpu-edt " + Ms(cpu_ms) +
             " vs " + gles + " " + Ms(gpu_ms) + " (min of 3, readback included)" + note + " -> " +
             c.name;
  g_cache[key] = c;
  return c;
}

BackendChoice ChoosePathBackend(GlContext* ctx, int width, int height,
                                const std::vector<std::string>& available,
                                double inflation_weight) {
  BackendChoice c = StaticPathChoice(ctx ? &ctx->caps() : nullptr, available);
  if (!c.name.empty()) return c;
  const auto key = std::make_tuple(ctx->caps().renderer, width, height, "sp:" + Key(available));
  std::lock_guard<std::mutex> lock(g_mutex);
  if (auto it = g_cache.find(key); it != g_cache.end()) return it->second;
  const EdgeWeights weights = MakeEdgeWeights(RepresentativeRooms(width, height), inflation_weight);
  const int source = weights.geometry.Index(1, 1);
  std::string best;
  double best_ms = std::numeric_limits<double>::infinity();
  std::string measured, skipped;
  for (const auto& name : available) {
    try {
      auto solver = MakeShortestPathSolver(name, ctx);
      const double ms = MinTimeMs([&] { solver->Solve(weights, source); }, 2);
      measured += (measured.empty() ? "" : ", ") + name + " " + Ms(ms);
      if (ms < best_ms) {
        best_ms = ms;
        best = name;
      }
    } catch (const std::exception& e) {
      skipped += (skipped.empty() ? "" : ", ") + name + " (" + e.what() + ")";
    }
  }
  if (best.empty()) {
    c = StaticPathChoice(nullptr, available);
    c.reason = "no solver could run (" + skipped + "): " + c.name;
  } else {
    c.name = best;
    c.reason = "hardware renderer (" + ctx->caps().renderer + "): measured on a " +
               std::to_string(width) + "x" + std::to_string(height) +
               " room-and-door map: " + measured + (skipped.empty() ? "" : "; skipped " + skipped) +
               " -> " + best;
  }
  g_cache[key] = c;
  return c;
}

BackendChoice ResolveDistanceBackend(const std::string& requested, GlContext* ctx, int width,
                                     int height, double max_distance_m) {
  if (requested == "auto") return ChooseDistanceBackend(ctx, width, height, max_distance_m);
  if (requested == "cpu") return {"cpu-edt", "requested cpu"};
  if (requested == "gles") {
    return {max_distance_m > 0.0 ? "gles-jfa-bounded" : "gles-jfa", "requested gles"};
  }
  return {requested, "requested"};
}

BackendChoice ResolvePathBackend(const std::string& requested, GlContext* ctx, int width,
                                 int height, const std::vector<std::string>& available,
                                 double inflation_weight) {
  if (requested == "auto") {
    return ChoosePathBackend(ctx, width, height, available, inflation_weight);
  }
  if (requested == "cpu") return {"cpu-dial", "requested cpu"};
  if (requested == "gles") return {"gles-bf-flags", "requested gles"};
  return {requested, "requested"};
}

}  // namespace articover::gpu
