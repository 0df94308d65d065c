#include "articover/sim/collision.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>

#include "articover/core/error.h"
#include "physics_shapes.h"

namespace articover {

using physics_detail::ShapeStore;
using physics_detail::ToBt;

namespace {

// Hull pieces: a margin this small keeps reported depths within about 0.2 mm of the true ones
// while GJK/EPA stays robust (boxes keep their exact outer extents whatever the margin).
constexpr double kPieceMargin = 1e-4;
// Samples over p in [0,1] for the per-object speed bound and swept AABB.
constexpr int kSweepSamples = 64;

std::string Fmt(const char* fmt, double a) {
  char buf[128];
  std::snprintf(buf, sizeof(buf), fmt, a);
  return buf;
}

struct AabbF {
  btVector3 lo{0, 0, 0}, hi{0, 0, 0};
  bool Overlaps(const AabbF& o) const {
    return lo.x() <= o.hi.x() && o.lo.x() <= hi.x() && lo.y() <= o.hi.y() && o.lo.y() <= hi.y() &&
           lo.z() <= o.hi.z() && o.lo.z() <= hi.z();
  }
};

// Per-call Bullet scratch: the dispatcher's pools are not thread-safe, so every query owns one.
// Small pools: a query holds at most one collision algorithm at a time.
struct Scratch {
  btDefaultCollisionConstructionInfo info = [] {
    btDefaultCollisionConstructionInfo i;
    i.m_defaultMaxPersistentManifoldPoolSize = 16;
    i.m_defaultMaxCollisionAlgorithmPoolSize = 16;
    return i;
  }();
  btDefaultCollisionConfiguration config{info};
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btCollisionWorld world{&dispatcher, &broadphase, &config};
  btCollisionObject oa, ob;
};

// Deepest penetration reported by contactPairTest (distance < 0).
struct DepthCallback : btCollisionWorld::ContactResultCallback {
  btScalar min_distance = 0;
  btScalar addSingleResult(btManifoldPoint& cp, const btCollisionObjectWrapper*, int, int,
                           const btCollisionObjectWrapper*, int, int) override {
    min_distance = std::min(min_distance, cp.getDistance());
    return 0;
  }
};

}  // namespace

void CollisionCheckParams::Validate() const {
  if (!(max_sample_travel_m > 0.0) || !std::isfinite(max_sample_travel_m))
    throw InputError("", "collision.max_sample_travel_m",
                     Fmt("must be > 0, got %g", max_sample_travel_m));
  if (min_samples < 1 || min_samples > 100000)
    throw InputError("", "collision.min_samples",
                     Fmt("must be in [1, 100000], got %g", static_cast<double>(min_samples)));
}

struct ObjectCollisionChecker::Impl {
  struct Piece {
    int link = 0;
    int mesh = 0;  // World::meshes index (vertices in the link frame)
    btCollisionShape* shape = nullptr;
    btTransform X_LS;  // shape frame in the link frame
    std::string name;
  };

  const World* world = nullptr;
  CollisionCheckParams params;
  ShapeStore shapes;
  std::vector<Piece> pieces;
  // Per object: the pieces in the subtree below its joint, sorted.
  std::vector<std::vector<int>> subtree;
  // Per object: objects whose joint lies above it / it moves with (nested objects).
  std::vector<bool> nested;
  // Per object: bound on the distance any of its vertices moves per unit p.
  std::vector<double> travel_per_p;
  // Per object: swept AABB over p in [0,1] (valid when !nested).
  std::vector<AabbF> swept;
  // Deepest penetration at rest (all closed, or the initial state) per piece pair (i < j).
  std::map<std::pair<int, int>, double> rest_depth;
  std::vector<std::string> notes;

  void Build(const World& w);
  std::vector<int> MovingPieces(int a, int b) const;
  double RestDepth(int i, int j) const {
    const auto it = rest_depth.find(std::minmax(i, j));
    return it == rest_depth.end() ? 0.0 : it->second;
  }
  double PieceDepth(Scratch& s, int i, const btTransform& Ti, int j, const btTransform& Tj) const;
  // Deepest non-excluded penetration between the piece sets at one state. Stops early once a
  // depth above stop_above is found (pass +inf to get the maximum).
  double StateDepth(Scratch& s, const std::vector<Iso3>& X_WL, const std::vector<int>& A,
                    const std::vector<int>& B, double margin, double stop_above) const;
  double PathDepth(Scratch& s, const WorldState& base, int a, double pa, int b, double pb,
                   double margin, bool early) const;
  void CheckQuery(const WorldState& base, int a, int b, double margin) const;
};

void ObjectCollisionChecker::Impl::Build(const World& w) {
  world = &w;
  const size_t n_obj = w.objects.size();
  const size_t n_links = w.links.size();
  std::vector<int> object_of_joint(w.joints.size(), -1);
  for (size_t o = 0; o < n_obj; ++o) {
    const int j = w.objects[o].joint;
    if (j < 0 || j >= static_cast<int>(w.joints.size()))
      throw InputError(w.source.string(), "object " + w.objects[o].name,
                       "joint index out of range");
    object_of_joint[j] = static_cast<int>(o);
  }
  // above[l]: the objects whose joints lie on the path from link l to the root.
  std::vector<std::vector<int>> above(n_links);
  for (size_t l = 0; l < n_links; ++l) {
    int link = static_cast<int>(l);
    for (int j = w.links[link].parent_joint; j >= 0; j = w.links[link].parent_joint) {
      if (object_of_joint[j] >= 0) above[l].push_back(object_of_joint[j]);
      link = w.joints[j].parent_link;
      ARTICOVER_CHECK(above[l].size() <= n_links);
    }
  }
  nested.assign(n_obj, false);
  for (size_t o = 0; o < n_obj; ++o) {
    for (int up : above[w.joints[w.objects[o].joint].parent_link]) {
      nested[o] = true;
      nested[up] = true;
    }
  }

  // Pieces of every link below some object's joint, and each object's subtree.
  subtree.assign(n_obj, {});
  for (const Geometry& g : w.geometries) {
    if (!g.collision || g.role == GeometryRole::kVisualOnly) continue;
    if (above[g.link].empty()) continue;  // static
    btTransform X_MS;
    btCollisionShape* shape = shapes.ConvexShape(w.meshes[g.mesh], kPieceMargin, &X_MS);
    if (!shape) continue;
    Piece p;
    p.link = g.link;
    p.mesh = g.mesh;
    p.shape = shape;
    p.X_LS = X_MS;
    p.name = w.meshes[g.mesh].name + " (link " + w.links[g.link].name + ")";
    const int index = static_cast<int>(pieces.size());
    pieces.push_back(std::move(p));
    for (int o : above[g.link]) subtree[o].push_back(index);
  }

  // Speed bound and swept AABB: every vertex of the subtree over p in [0,1], other objects at
  // the initial state. For a revolute joint the bound is radius * |q_open - q_closed| (up to the
  // chord/arc ratio, covered by the 1 % allowance), for a prismatic one |q_open - q_closed|.
  travel_per_p.assign(n_obj, 0.0);
  swept.assign(n_obj, AabbF{});
  const WorldState initial = WorldState::Initial(w);
  for (size_t o = 0; o < n_obj; ++o) {
    if (subtree[o].empty()) continue;
    WorldState s = initial;
    std::vector<Vec3> prev;
    double max_step = 0.0;
    btVector3 lo(1e30f, 1e30f, 1e30f), hi(-1e30f, -1e30f, -1e30f);
    for (int k = 0; k <= kSweepSamples; ++k) {
      s.articulation[o] = static_cast<double>(k) / kSweepSamples;
      const std::vector<Iso3> X_WL = LinkPoses(w, s);
      std::vector<Vec3> cur;
      for (int pi : subtree[o]) {
        const Piece& p = pieces[pi];
        btVector3 mn, mx;
        p.shape->getAabb(ToBt(X_WL[p.link]) * p.X_LS, mn, mx);
        lo.setMin(mn);
        hi.setMax(mx);
        for (const Vec3f& v : w.meshes[p.mesh].positions)
          cur.push_back(X_WL[p.link] * v.cast<double>());
      }
      if (!prev.empty()) {
        for (size_t i = 0; i < cur.size(); ++i)
          max_step = std::max(max_step, (cur[i] - prev[i]).norm());
      }
      prev = std::move(cur);
    }
    travel_per_p[o] = 1.01 * max_step * kSweepSamples;
    // Between two samples a vertex stays within half a step of one of them: growing the box by
    // a whole step is conservative.
    const btScalar grow = static_cast<btScalar>(max_step);
    swept[o].lo = lo - btVector3(grow, grow, grow);
    swept[o].hi = hi + btVector3(grow, grow, grow);
  }

  // Piece pairs that penetrate at rest: all closed, and the initial state.
  WorldState closed = initial;  // every object at p = 0
  std::fill(closed.articulation.begin(), closed.articulation.end(), 0.0);
  Scratch scratch;
  for (const WorldState* s : {static_cast<const WorldState*>(&closed), &initial}) {
    const std::vector<Iso3> X_WL = LinkPoses(w, *s);
    std::vector<btTransform> T(pieces.size());
    std::vector<AabbF> box(pieces.size());
    for (size_t i = 0; i < pieces.size(); ++i) {
      T[i] = ToBt(X_WL[pieces[i].link]) * pieces[i].X_LS;
      pieces[i].shape->getAabb(T[i], box[i].lo, box[i].hi);
    }
    for (size_t a = 0; a < n_obj; ++a) {
      for (size_t b = a + 1; b < n_obj; ++b) {
        const std::vector<int> A = MovingPieces(static_cast<int>(a), static_cast<int>(b));
        const std::vector<int> B = MovingPieces(static_cast<int>(b), static_cast<int>(a));
        for (int i : A) {
          for (int j : B) {
            if (!box[i].Overlaps(box[j])) continue;
            const double d = PieceDepth(scratch, i, T[i], j, T[j]);
            if (d <= 0.0) continue;
            double& r = rest_depth[std::minmax(i, j)];
            r = std::max(r, d);
          }
        }
      }
    }
  }
  for (const auto& [ij, d] : rest_depth) {
    if (d < 1e-4) continue;  // touching: never excluded at any sensible margin
    notes.push_back("penetrate at rest by " + Fmt("%.4f m", d) + ": " + pieces[ij.first].name +
                    " / " + pieces[ij.second].name + " (excluded when deeper than the margin)");
  }
}

std::vector<int> ObjectCollisionChecker::Impl::MovingPieces(int a, int b) const {
  // a's subtree minus b's: pieces that move with both (a nested object) belong to neither side.
  std::vector<int> out;
  std::set_difference(subtree[a].begin(), subtree[a].end(), subtree[b].begin(), subtree[b].end(),
                      std::back_inserter(out));
  return out;
}

double ObjectCollisionChecker::Impl::PieceDepth(Scratch& s, int i, const btTransform& Ti, int j,
                                                const btTransform& Tj) const {
  s.oa.setCollisionShape(pieces[i].shape);
  s.oa.setWorldTransform(Ti);
  s.ob.setCollisionShape(pieces[j].shape);
  s.ob.setWorldTransform(Tj);
  DepthCallback cb;
  cb.m_closestDistanceThreshold = 0;
  s.world.contactPairTest(&s.oa, &s.ob, cb);
  return -static_cast<double>(cb.min_distance);
}

double ObjectCollisionChecker::Impl::StateDepth(Scratch& s, const std::vector<Iso3>& X_WL,
                                                const std::vector<int>& A,
                                                const std::vector<int>& B, double margin,
                                                double stop_above) const {
  std::vector<btTransform> TB(B.size());
  std::vector<AabbF> boxB(B.size());
  AabbF allB{btVector3(1e30f, 1e30f, 1e30f), btVector3(-1e30f, -1e30f, -1e30f)};
  for (size_t k = 0; k < B.size(); ++k) {
    TB[k] = ToBt(X_WL[pieces[B[k]].link]) * pieces[B[k]].X_LS;
    pieces[B[k]].shape->getAabb(TB[k], boxB[k].lo, boxB[k].hi);
    allB.lo.setMin(boxB[k].lo);
    allB.hi.setMax(boxB[k].hi);
  }
  double deepest = 0.0;
  for (int i : A) {
    const btTransform Ti = ToBt(X_WL[pieces[i].link]) * pieces[i].X_LS;
    AabbF boxA;
    pieces[i].shape->getAabb(Ti, boxA.lo, boxA.hi);
    if (!boxA.Overlaps(allB)) continue;
    for (size_t k = 0; k < B.size(); ++k) {
      if (!boxA.Overlaps(boxB[k])) continue;
      if (RestDepth(i, B[k]) > margin) continue;  // modelling overlap, see the header
      const double d = PieceDepth(s, i, Ti, B[k], TB[k]);
      deepest = std::max(deepest, d);
      if (deepest > stop_above) return deepest;
    }
  }
  return deepest;
}

double ObjectCollisionChecker::Impl::PathDepth(Scratch& s, const WorldState& base, int a, double pa,
                                               int b, double pb, double margin, bool early) const {
  const std::vector<int> A = MovingPieces(a, b);
  const std::vector<int> B = MovingPieces(b, a);
  if (A.empty() || B.empty()) return 0.0;
  if (!nested[a] && !nested[b] && !swept[a].Overlaps(swept[b])) return 0.0;
  pa = std::clamp(pa, 0.0, 1.0);
  pb = std::clamp(pb, 0.0, 1.0);
  const double pa0 = std::clamp(base.articulation[a], 0.0, 1.0);
  const double pb0 = std::clamp(base.articulation[b], 0.0, 1.0);
  const double travel =
      std::max(travel_per_p[a] * std::abs(pa - pa0), travel_per_p[b] * std::abs(pb - pb0));
  const double steps = std::ceil(travel / params.max_sample_travel_m);
  const int n = std::max(params.min_samples, static_cast<int>(std::min(steps, 1e6)));
  const double stop_above = early ? margin : std::numeric_limits<double>::infinity();
  WorldState s_k = base;
  double deepest = 0.0;
  for (int k = 0; k <= n; ++k) {
    // Exact endpoints: s = k / n with k == n gives p exactly.
    const double f = static_cast<double>(k) / n;
    s_k.articulation[a] = k == n ? pa : pa0 + f * (pa - pa0);
    s_k.articulation[b] = k == n ? pb : pb0 + f * (pb - pb0);
    const std::vector<Iso3> X_WL = LinkPoses(*world, s_k);
    deepest = std::max(deepest, StateDepth(s, X_WL, A, B, margin, stop_above));
    if (deepest > stop_above) return deepest;
  }
  return deepest;
}

void ObjectCollisionChecker::Impl::CheckQuery(const WorldState& base, int a, int b,
                                              double margin) const {
  const int n = static_cast<int>(world->objects.size());
  if (base.articulation.size() != world->objects.size())
    throw InputError(
        "", "collision.state",
        Fmt("has %g articulation entries", static_cast<double>(base.articulation.size())) +
            Fmt(", the world has %g objects", static_cast<double>(n)));
  if (a < 0 || a >= n || b < 0 || b >= n)
    throw InputError("", "collision.object", "object index out of range");
  if (a == b) throw InputError("", "collision.object", "a pair needs two different objects");
  if (!(margin >= 0.0) || !std::isfinite(margin))
    throw InputError("", "collision.margin_m", Fmt("must be >= 0, got %g", margin));
}

ObjectCollisionChecker::ObjectCollisionChecker(const World& world,
                                               const CollisionCheckParams& params)
    : impl_(std::make_unique<Impl>()) {
  params.Validate();
  impl_->params = params;
  impl_->Build(world);
}

ObjectCollisionChecker::~ObjectCollisionChecker() = default;
ObjectCollisionChecker::ObjectCollisionChecker(ObjectCollisionChecker&&) noexcept = default;
ObjectCollisionChecker& ObjectCollisionChecker::operator=(ObjectCollisionChecker&&) noexcept =
    default;

bool ObjectCollisionChecker::Collide(const WorldState& base_state, int a, double pa, int b,
                                     double pb, double margin_m) const {
  impl_->CheckQuery(base_state, a, b, margin_m);
  Scratch scratch;
  return impl_->PathDepth(scratch, base_state, a, pa, b, pb, margin_m, /*early=*/true) > margin_m;
}

double ObjectCollisionChecker::MaxPenetration(const WorldState& base_state, int a, double pa, int b,
                                              double pb, double margin_m) const {
  impl_->CheckQuery(base_state, a, b, margin_m);
  Scratch scratch;
  return impl_->PathDepth(scratch, base_state, a, pa, b, pb, margin_m, /*early=*/false);
}

std::vector<std::pair<int, int>> ObjectCollisionChecker::CompatiblePairs(const WorldState& state,
                                                                         double opening,
                                                                         double margin_m) const {
  const int n = static_cast<int>(impl_->world->objects.size());
  std::vector<std::pair<int, int>> out;
  if (n < 2) return out;
  impl_->CheckQuery(state, 0, 1, margin_m);
  if (!std::isfinite(opening))
    throw InputError("", "collision.opening", Fmt("must be finite, got %g", opening));
  // Collide clamps targets to [0,1]; an object at p = 1 is already at an opening of 1.5.
  opening = std::clamp(opening, 0.0, 1.0);
  Scratch scratch;
  for (int a = 0; a < n; ++a) {
    if (std::abs(state.articulation[a] - opening) <= 1e-9) continue;
    for (int b = a + 1; b < n; ++b) {
      if (std::abs(state.articulation[b] - opening) <= 1e-9) continue;
      if (impl_->PathDepth(scratch, state, a, opening, b, opening, margin_m, true) <= margin_m)
        out.emplace_back(a, b);
    }
  }
  return out;
}

int ObjectCollisionChecker::PieceCount(int object) const {
  ARTICOVER_CHECK(object >= 0 && object < static_cast<int>(impl_->subtree.size()));
  return static_cast<int>(impl_->subtree[object].size());
}

const std::vector<std::string>& ObjectCollisionChecker::Notes() const { return impl_->notes; }
const CollisionCheckParams& ObjectCollisionChecker::params() const { return impl_->params; }

}  // namespace articover
