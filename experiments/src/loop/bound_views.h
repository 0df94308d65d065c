#pragma once
// The views of the coverable bound (bound.cpp): its configurations, lattice of camera positions
// and orientations. The automatic ROIs (auto_world.cpp) render exactly these views, so that the
// bound of a world on its automatic ROIs covers them by construction. Private to
// articover_experiments.
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "articover/core/world.h"
#include "articover/experiments/bound.h"
#include "articover/gpu/info_gain.h"
#include "articover/gpu/navigation.h"

namespace articover::experiments::detail {

// One configuration to render, and the world box its moved parts occupy (in it and closed):
// only views that look into that box can see anything the closed configuration hides.
struct BoundConfig {
  BoundConfiguration out;
  bool everything = false;   // the closed configuration: every view
  AlignedBox3 moved;         // empty for the closed configuration
  std::vector<int> objects;  // the objects it opens (World::objects indices)
};

// A lattice position: (x, y) and the camera range of its reachable region; `coarse` marks every
// other lattice point in x and y.
struct LatticePosition {
  Vec2 xy;
  double z_min = 0.0, z_max = 0.0;
  bool coarse = false;
};

// Orientations (yaw, pitch) and the camera they need.
struct Orientations {
  gpu::InfoGainParams camera;
  std::vector<std::pair<double, double>> yaw_pitch;
};

struct BoundViews {
  std::vector<BoundConfig> configs;                   // configs[0]: every object closed
  std::vector<std::vector<LatticePosition>> lattice;  // per configuration
  Orientations orientations;
};

/// The configurations, lattices and orientations of the bound of `world` (params validated).
BoundViews MakeBoundViews(const World& world, gpu::Navigator& nav, const BoundParams& params);

/// Commits every view of the positions of one pass (coarse or the rest) of configuration c;
/// returns the texels it newly observed and adds the positions that rendered a view.
int64_t RenderPass(gpu::InfoGainEvaluator& ig, const BoundConfig& c,
                   const std::vector<LatticePosition>& pos, bool coarse, const Orientations& o,
                   int height_samples, int* positions);

/// Links moved by object k's joint: its child link and every link below it.
std::vector<bool> MovedLinks(const World& w, int object);

/// Every articulation at p = 0 (WorldState::Initial with p0 ignored).
WorldState ClosedState(const World& w);

/// The cache root: $ARTICOVER_CACHE_DIR, else $XDG_CACHE_HOME/articover, else
/// ~/.cache/articover, else a folder under the temporary directory.
std::filesystem::path CacheRoot();

/// FNV-1a over what decides a cached result (the bound's and the automatic ROIs' keys).
struct Fnv {
  uint64_t h = 1469598103934665603ULL;
  void Bytes(const void* p, size_t n) {
    const auto* c = static_cast<const unsigned char*>(p);
    for (size_t i = 0; i < n; ++i) h = (h ^ c[i]) * 1099511628211ULL;
  }
  template <class T>
  void Pod(const T& v) {
    Bytes(&v, sizeof v);
  }
  void Str(const std::string& s) {
    Pod(s.size());
    Bytes(s.data(), s.size());
  }
  void Mesh(const TriangleMesh& m) {
    Bytes(m.positions.data(), m.positions.size() * sizeof(Vec3f));
    Bytes(m.uvs.data(), m.uvs.size() * sizeof(Vec2f));
    Bytes(m.indices.data(), m.indices.size() * sizeof(uint32_t));
  }
  std::string Hex() const;  // 16 hex digits
};

}  // namespace articover::experiments::detail
