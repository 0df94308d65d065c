// Backend factories: MakeDistanceTransform and MakeShortestPathSolver look names up in two small
// tables. Adding a backend is one line in the table (plus its creator function).
#include <memory>
#include <string>

#include "articover/core/error.h"
#include "articover/gpu/costmap.h"
#include "articover/gpu/shortest_path.h"
#include "cpu/cpu_backends.h"
#include "gles_bellman_ford.h"
#include "gles_jfa.h"

namespace articover::gpu {
namespace {

using DistanceTransformCreator = std::unique_ptr<DistanceTransform> (*)(GlContext* ctx,
                                                                        double max_distance_m);
using ShortestPathCreator = std::unique_ptr<ShortestPathSolver> (*)(GlContext* ctx);

struct DistanceTransformEntry {
  const char* name;
  DistanceTransformCreator create;
};
struct ShortestPathEntry {
  const char* name;
  ShortestPathCreator create;
};

// ---- Distance transforms (Alg. 1) ----
const DistanceTransformEntry kDistanceTransforms[] = {
    {"cpu-edt",
     [](GlContext*, double) -> std::unique_ptr<DistanceTransform> {
       return std::make_unique<cpu::EdtDistanceTransform>();
     }},
    // GLES backends go here, one line each: {"gles-jfa", &MakeGlesJfa},
    {"gles-jfa", [](GlContext* c, double r) { return MakeGlesJfa(c, r, 0); }},
    {"gles-jfa+1", [](GlContext* c, double r) { return MakeGlesJfa(c, r, 1); }},
    {"gles-jfa+2", [](GlContext* c, double r) { return MakeGlesJfa(c, r, 2); }},
    {"gles-jfa-bounded", [](GlContext* c, double r) { return MakeGlesJfaBounded(c, r, 0); }},
    {"gles-jfa-bounded+1", [](GlContext* c, double r) { return MakeGlesJfaBounded(c, r, 1); }},
    {"gles-jfa-bounded+2", [](GlContext* c, double r) { return MakeGlesJfaBounded(c, r, 2); }},
};

// ---- Shortest-path solvers (Alg. 2-3) ----
const ShortestPathEntry kShortestPathSolvers[] = {
    {"cpu-dijkstra",
     [](GlContext*) -> std::unique_ptr<ShortestPathSolver> {
       return std::make_unique<cpu::DijkstraSolver>();
     }},
    {"cpu-dial",
     [](GlContext*) -> std::unique_ptr<ShortestPathSolver> {
       return std::make_unique<cpu::DialSolver>();
     }},
    // GLES backends go here, one line each: {"gles-bf-flags", &MakeGlesBfFlags},
    {"gles-bf-flags", &MakeGlesBfFlags},
    {"gles-bf-xfb", &MakeGlesBfXfb},
    {"gles-bf-tiles", &MakeGlesBfTiles},
};

template <typename Table>
std::string KnownNames(const Table& table) {
  std::string s;
  for (const auto& e : table) {
    if (!s.empty()) s += ", ";
    s += e.name;
  }
  return s;
}

}  // namespace

std::unique_ptr<DistanceTransform> MakeDistanceTransform(const std::string& name, GlContext* ctx,
                                                         double max_distance_m) {
  for (const auto& e : kDistanceTransforms) {
    if (name == e.name) return e.create(ctx, max_distance_m);
  }
  throw InputError(
      "", "backend",
      "unknown backend '" + name + "' (known: " + KnownNames(kDistanceTransforms) + ")");
}

std::unique_ptr<ShortestPathSolver> MakeShortestPathSolver(const std::string& name,
                                                           GlContext* ctx) {
  for (const auto& e : kShortestPathSolvers) {
    if (name == e.name) return e.create(ctx);
  }
  throw InputError(
      "", "backend",
      "unknown backend '" + name + "' (known: " + KnownNames(kShortestPathSolvers) + ")");
}

}  // namespace articover::gpu
