#pragma once
// Pairwise collision check between articulated objects: may objects a and b be opened together
// (one planner action moving both) without their moving parts interpenetrating? Used by the
// planner to consider pairs of articulations (docs/pairs.md). Bullet-free header (pimpl); Bullet is
// a private dependency of articover_sim.
//
// Model (built once per World):
//  - The moving geometry of object o is every Geometry with collision=true and role !=
//    kVisualOnly on a link below o's joint (the joint's child link and its whole subtree, nested
//    objects included: what moves when o moves). Each mesh is one convex Bullet piece, exactly as
//    the Simulation builds its moving colliders (physics.h): btBoxShape for an axis-aligned box,
//    else btConvexHullShape (a concave mesh is filled by its hull). So the check predicts what
//    the simulation will do with the same geometry; convex decomposition or GImpact would be
//    more faithful for concave moving parts but would disagree with the simulation. Static
//    geometry is not built: whether an object can open on its own against walls and carcasses is
//    the world's (and the simulation's) business, the question here is a against b only.
//  - Depth: Bullet's convex-convex narrowphase (GJK/EPA through
//    btCollisionWorld::contactPairTest) per pair of pieces whose AABBs overlap. Only penetration
//    deeper than margin_m counts, so geometry that touches at rest (neighbouring fronts sharing an
//    edge, 2 mm gaps) never counts. Hull pieces carry a 0.1 mm margin (a box keeps its exact
//    extents), so depths are exact to about 0.2 mm.
//  - Pairs of pieces (one from a, one from b) that already penetrate deeper than margin_m with
//    every object closed or at the World's initial state are excluded (modelling overlaps that
//    cannot be a motion conflict since the world starts there; the simulation excludes such pairs
//    too). Notes() lists them.
//  - Motion: both objects move together, linearly in p, from base_state to their targets. The
//    path is sampled at N+1 states s = k/N, k = 0..N, with N = max(min_samples, ceil(travel /
//    max_sample_travel_m)), travel = the largest distance any vertex of either object moves
//    (precomputed per object as metres per unit p). With the default 5 mm per step, two 18 mm
//    panels cannot pass through each other between samples, so doors that would cross mid-swing
//    count as colliding even when both end poses are clear.
//  - Culling: objects whose swept AABB over p in [0,1] (other objects at the initial state; only
//    for objects with no object above or below them) does not overlap the other's never collide.
//
// Deterministic (no randomness, no threads, no clock). Collide and CompatiblePairs are const and
// keep their Bullet scratch state per call, so one checker can be shared between threads. The
// World must outlive the checker.
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "articover/core/world.h"

namespace articover {

struct CollisionCheckParams {
  double max_sample_travel_m = 0.005;  // most any vertex moves between two path samples
  int min_samples = 8;                 // path samples after the start, at least

  /// Throws InputError("", "collision.<field>", "...") for the first bad field.
  void Validate() const;
};

class ObjectCollisionChecker {
 public:
  /// Throws InputError if params are invalid or an object's joint index is out of range.
  explicit ObjectCollisionChecker(const World& world, const CollisionCheckParams& params = {});
  ~ObjectCollisionChecker();
  ObjectCollisionChecker(ObjectCollisionChecker&&) noexcept;
  ObjectCollisionChecker& operator=(ObjectCollisionChecker&&) noexcept;
  ObjectCollisionChecker(const ObjectCollisionChecker&) = delete;
  ObjectCollisionChecker& operator=(const ObjectCollisionChecker&) = delete;

  /// True when the moving parts of objects a and b penetrate each other deeper than margin_m at
  /// any sample of the joint motion from base_state (a at base_state.articulation[a], b at
  /// base_state.articulation[b]) to a at pa and b at pb together (p clamped to [0,1]); every other
  /// object stays as in base_state. The start state itself is sampled too. Throws InputError for
  /// a == b, an index out of range, a negative margin or a state of the wrong size.
  bool Collide(const WorldState& base_state, int a, double pa, int b, double pb,
               double margin_m = 0.005) const;

  /// All pairs (a, b), a < b, of objects that are not already at `opening` (clamped to [0,1];
  /// |p - opening| > 1e-9) and do not Collide when both move from `state` to `opening`
  /// together. Sorted. Throws InputError for a non-finite opening or a state of the wrong size.
  std::vector<std::pair<int, int>> CompatiblePairs(const WorldState& state, double opening,
                                                   double margin_m = 0.005) const;

  /// Largest penetration depth (m, >= 0) between the moving parts of a and b over the sampled
  /// motion, ignoring the excluded piece pairs; 0 when they never overlap. For tests and tuning.
  double MaxPenetration(const WorldState& base_state, int a, double pa, int b, double pb,
                        double margin_m = 0.005) const;

  /// Number of convex pieces in the moving geometry of object o (its subtree).
  int PieceCount(int object) const;
  /// What the constructor decided, one line each (excluded piece pairs with their rest depth).
  const std::vector<std::string>& Notes() const;
  const CollisionCheckParams& params() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace articover
