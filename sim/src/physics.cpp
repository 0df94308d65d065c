#include "articover/sim/physics.h"

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointMotor.h>
#include <BulletDynamics/Featherstone/btMultiBodyLink.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>
#include <set>

#include "articover/core/error.h"
#include "physics_shapes.h"

namespace articover {

using physics_detail::FromBt;
using physics_detail::ShapeStore;
using physics_detail::ToBt;

namespace {

// Collision filter groups (custom bits above Bullet's defaults).
constexpr int kGroupStatic = 1 << 6;
constexpr int kGroupFloor = 1 << 7;
constexpr int kGroupMoving = 1 << 8;
constexpr int kGroupRobot = 1 << 9;

double WrapAngle(double a) {
  a = std::fmod(a + std::numbers::pi, 2.0 * std::numbers::pi);
  if (a < 0) a += 2.0 * std::numbers::pi;
  return a - std::numbers::pi;
}

std::string Fmt(const char* fmt, double a) {
  char buf[128];
  std::snprintf(buf, sizeof(buf), fmt, a);
  return buf;
}

// A link collider that also honours btCollisionObject's ignore list (the Bullet class overrides
// checkCollideWithOverride for self-collision only), so that two objects whose colliders touch
// at the start (a double door) can be excluded from each other.
class LinkCollider : public btMultiBodyLinkCollider {
 public:
  using btMultiBodyLinkCollider::btMultiBodyLinkCollider;
  bool checkCollideWithOverride(const btCollisionObject* co) const override {
    if (m_objectsWithoutCollisionCheck.findLinearSearch(co) < m_objectsWithoutCollisionCheck.size())
      return false;
    return btMultiBodyLinkCollider::checkCollideWithOverride(co);
  }
};

bool IgnoresEachOther(const btCollisionObject* a, const btCollisionObject* b) {
  auto in = [](const btCollisionObject* x, const btCollisionObject* y) {
    for (int i = 0; i < const_cast<btCollisionObject*>(x)->getNumObjectsWithoutCollision(); ++i) {
      if (const_cast<btCollisionObject*>(x)->getObjectWithoutCollision(i) == y) return true;
    }
    return false;
  };
  return in(a, b) || in(b, a);
}

// Deepest penetration of the query object, ignoring excluded pairs.
struct PenetrationCallback : btCollisionWorld::ContactResultCallback {
  const btCollisionObject* self = nullptr;
  double min_distance = std::numeric_limits<double>::infinity();
  const btCollisionObject* deepest = nullptr;
  bool needsCollision(btBroadphaseProxy* proxy) const override {
    if (!ContactResultCallback::needsCollision(proxy)) return false;
    const auto* other = static_cast<const btCollisionObject*>(proxy->m_clientObject);
    return other != self && !IgnoresEachOther(self, other);
  }
  btScalar addSingleResult(btManifoldPoint& cp, const btCollisionObjectWrapper* w0, int, int,
                           const btCollisionObjectWrapper* w1, int, int) override {
    const btCollisionObject* other =
        w0->getCollisionObject() == self ? w1->getCollisionObject() : w0->getCollisionObject();
    if (cp.getDistance() < min_distance) {
      min_distance = cp.getDistance();
      deepest = other;
    }
    return 0;
  }
};

// Nearest sweep hit whose normal opposes the motion (a contact the base drives into).
struct SweepCallback : btCollisionWorld::ClosestConvexResultCallback {
  btVector3 dir;
  SweepCallback(const btVector3& from, const btVector3& to)
      : ClosestConvexResultCallback(from, to), dir((to - from).normalized()) {}
  btScalar addSingleResult(btCollisionWorld::LocalConvexResult& r, bool normal_in_world) override {
    const btVector3 n = normal_in_world ? r.m_hitNormalLocal
                                        : r.m_hitCollisionObject->getWorldTransform().getBasis() *
                                              r.m_hitNormalLocal;
    // Hits with the normal along the motion (leaving a contact) do not block.
    if (n.dot(dir) > btScalar(1e-3)) return m_closestHitFraction;
    return ClosestConvexResultCallback::addSingleResult(r, normal_in_world);
  }
};

struct MassProps {
  double mass = 0.0;
  Vec3 com = Vec3::Zero();      // in the child link frame
  Vec3 inertia = Vec3::Zero();  // diagonal about com, child-frame axes
};

Vec3 BoxInertia(double m, const Vec3& size) {
  return m / 12.0 *
         Vec3(size.y() * size.y() + size.z() * size.z(), size.x() * size.x() + size.z() * size.z(),
              size.x() * size.x() + size.y() * size.y());
}

}  // namespace

// ------------------------------------------------------------------------------------------
// Params
// ------------------------------------------------------------------------------------------

void SimulationParams::Validate() const {
  auto positive = [](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v))
      throw InputError("", std::string("simulation.") + name, Fmt("must be > 0, got %g", v));
  };
  auto nonneg = [](double v, const char* name) {
    if (!(v >= 0.0) || !std::isfinite(v))
      throw InputError("", std::string("simulation.") + name, Fmt("must be >= 0, got %g", v));
  };
  positive(time_step_s, "time_step_s");
  if (time_step_s > 0.05)
    throw InputError("", "simulation.time_step_s", Fmt("must be <= 0.05 s, got %g", time_step_s));
  if (substeps < 1 || substeps > 100)
    throw InputError("", "simulation.substeps",
                     Fmt("must be in [1,100], got %g", static_cast<double>(substeps)));
  nonneg(gravity_mps2, "gravity_mps2");
  positive(base_linear_speed_mps, "base_linear_speed_mps");
  positive(base_angular_speed_radps, "base_angular_speed_radps");
  positive(base_linear_accel_mps2, "base_linear_accel_mps2");
  positive(base_angular_accel_radps2, "base_angular_accel_radps2");
  nonneg(base_heading_tolerance_rad, "base_heading_tolerance_rad");
  nonneg(contact_skin_m, "contact_skin_m");
  positive(base_max_time_s, "base_max_time_s");
  positive(camera_pan_speed_radps, "camera_pan_speed_radps");
  positive(camera_tilt_speed_radps, "camera_tilt_speed_radps");
  positive(joint_gain_per_s, "joint_gain_per_s");
  positive(default_revolute_speed_radps, "default_revolute_speed_radps");
  positive(default_prismatic_speed_mps, "default_prismatic_speed_mps");
  positive(default_revolute_effort_Nm, "default_revolute_effort_Nm");
  positive(default_prismatic_effort_N, "default_prismatic_effort_N");
  nonneg(joint_damping, "joint_damping");
  nonneg(joint_friction, "joint_friction");
  positive(revolute_tolerance_rad, "revolute_tolerance_rad");
  positive(prismatic_tolerance_m, "prismatic_tolerance_m");
  positive(stall_speed_fraction, "stall_speed_fraction");
  positive(stall_time_s, "stall_time_s");
  positive(articulation_max_time_s, "articulation_max_time_s");
  positive(keyframe_speed_per_s, "keyframe_speed_per_s");
  nonneg(penetration_tolerance_m, "penetration_tolerance_m");
  positive(density_kg_m3, "density_kg_m3");
  positive(min_link_mass_kg, "min_link_mass_kg");
  positive(collision_margin_m, "collision_margin_m");
  nonneg(touching_ignore_distance_m, "touching_ignore_distance_m");
  nonneg(friction_coefficient, "friction_coefficient");
  nonneg(base_noise_translation_fraction, "base_noise_translation_fraction");
  nonneg(base_noise_rotation_fraction, "base_noise_rotation_fraction");
  nonneg(base_noise_yaw_rad_per_sqrt_m, "base_noise_yaw_rad_per_sqrt_m");
  nonneg(articulation_noise_p, "articulation_noise_p");
}

// ------------------------------------------------------------------------------------------
// Impl
// ------------------------------------------------------------------------------------------

struct Simulation::Impl {
  enum class Kind { kMultiBody, kKeyframed };
  struct Object {
    Kind kind = Kind::kMultiBody;
    const Joint* joint = nullptr;
    bool revolute = true;
    bool limited = false;
    double lower = 0.0, upper = 0.0;  // joint limits (when limited)
    double speed_limit = 1.0;         // rad/s or m/s (keyframed: p/s)
    double tolerance = 0.01;
    double q_target = 0.0;  // the controller's current target (holds when idle)
    // multibody
    btMultiBody* mb = nullptr;
    int link = -1;
    btMultiBodyJointMotor* motor = nullptr;
    btMultiBodyJointMotor* friction = nullptr;
    // keyframed
    double q = 0.0;
    Iso3 X_WJ = Iso3::Identity();  // joint frame (parent is static)
    btCollisionObject* collider = nullptr;
  };

  const World* world = nullptr;
  SimulationParams params;
  std::mt19937_64 rng;

  std::unique_ptr<btDefaultCollisionConfiguration> config;
  std::unique_ptr<btCollisionDispatcher> dispatcher;
  std::unique_ptr<btDbvtBroadphase> broadphase;
  std::unique_ptr<btMultiBodyConstraintSolver> solver;
  std::unique_ptr<btMultiBodyDynamicsWorld> dworld;
  ShapeStore shapes;
  std::vector<std::unique_ptr<btCollisionObject>> static_objects;
  std::vector<std::unique_ptr<btMultiBody>> multibodies;
  std::vector<std::unique_ptr<LinkCollider>> link_colliders;
  std::vector<std::unique_ptr<btMultiBodyConstraint>> constraints;
  std::vector<std::unique_ptr<btRigidBody>> kinematic_bodies;  // keyframed objects
  std::unique_ptr<btCylinderShapeZ> robot_shape;
  std::unique_ptr<btRigidBody> robot;
  double robot_center_z = 0.0;
  std::vector<std::string> names;  // by btCollisionObject user index

  std::vector<Object> objects;
  std::vector<std::string> notes;
  Pose2 base_true, base_believed;
  double pan = 0.0, tilt = 0.0, camera_height = 1.4;
  int64_t total_steps = 0;

  ~Impl() {
    if (!dworld) return;
    for (auto& c : constraints) dworld->removeMultiBodyConstraint(c.get());
    for (auto& c : link_colliders) dworld->removeCollisionObject(c.get());
    for (auto& m : multibodies) dworld->removeMultiBody(m.get());
    for (auto& b : kinematic_bodies) dworld->removeRigidBody(b.get());
    if (robot) dworld->removeRigidBody(robot.get());
    for (auto& o : static_objects) dworld->removeCollisionObject(o.get());
  }

  int AddName(std::string name) {
    names.push_back(std::move(name));
    return static_cast<int>(names.size()) - 1;
  }
  std::string NameOf(const btCollisionObject* co) const {
    const int i = co->getUserIndex();
    return i >= 0 && i < static_cast<int>(names.size()) ? names[i] : std::string("unknown");
  }
  double Dt() const { return params.time_step_s; }
  double Gauss(double sigma) {
    if (sigma <= 0.0) return 0.0;  // no draw: noise-off runs do not depend on the seed
    return std::normal_distribution<double>(0.0, sigma)(rng);
  }

  // What Build derives from the world before it creates the Bullet objects.
  struct Layout {
    std::vector<int> owner;          // per link: the object whose joint moves it, -1 = static
    std::vector<Iso3> X_WL;          // link poses at the initial state
    std::vector<double> q0;          // joint positions at the initial state
    std::vector<MassProps> mass;     // per object: its welded subtree, in the child link frame
    std::vector<int> parent_object;  // per object: the multibody object it is mounted on, or -1
    // Frame of an object's multibody link in Bullet: child link orientation, origin at the COM.
    Iso3 X_WK(const World& w, int o) const {
      Iso3 X = X_WL[w.joints[w.objects[o].joint].child_link];
      X.translation() += X.linear() * mass[o].com;
      return X;
    }
  };

  void Build(const World& w, const WorldState& initial);
  void CreateDynamicsWorld();
  std::vector<int> LinkOwners(const World& w) const;
  void AddStaticGeometry(const World& w, const Layout& L);
  void SetUpObject(const World& w, size_t o, const std::vector<double>& q0);
  MassProps SubtreeMass(const World& w, const Layout& L, size_t o) const;
  std::vector<int> ParentObjects(const World& w, const std::vector<int>& owner);
  void AddMultiBody(const World& w, const Layout& L, size_t root);
  void SetUpMultiBodyLink(const World& w, const Layout& L, btMultiBody& mb,
                          const std::vector<int>& link_index, int o);
  void AddLinkCollider(const World& w, const Layout& L, btMultiBody& mb, int o);
  void AddJointConstraints(btMultiBody& mb, Object& ob);
  void AddKeyframedBody(const World& w, const Layout& L, size_t o);
  void AddRobot(const World& w, const WorldState& initial);
  void NoteInitialOverlap();
  void ExcludeTouchingPairs(const World& w, const WorldState& initial);
  void SetObjectPositions(const std::vector<double>& q);
  void PlaceRobot();
  void Step();
  double GravityLoad(const Object& ob) const;
  double Q(int o) const {
    const Object& ob = objects[o];
    return ob.kind == Kind::kMultiBody ? static_cast<double>(ob.mb->getJointPos(ob.link)) : ob.q;
  }
  double Qd(int o) const {
    const Object& ob = objects[o];
    return ob.kind == Kind::kMultiBody ? static_cast<double>(ob.mb->getJointVel(ob.link)) : 0.0;
  }
  WorldState State() const;
  std::string Stamp(double t) const { return Fmt("t=%.3fs: ", t); }
  ExecutionResult MoveJoint(int object, double q_target);
  ExecutionResult MoveKeyframed(int object, double q_target);
  std::string ContactNameOf(const btCollisionObject* co) const;
};

void Simulation::Impl::Build(const World& w, const WorldState& initial) {
  ARTICOVER_CHECK(initial.articulation.size() == w.objects.size());
  world = &w;
  CreateDynamicsWorld();
  Layout L;
  L.owner = LinkOwners(w);
  // Poses at the initial state give every welded relative pose and the static poses.
  L.X_WL = LinkPoses(w, initial);
  L.q0 = JointPositions(w, initial);
  AddStaticGeometry(w, L);

  objects.resize(w.objects.size());
  L.mass.resize(w.objects.size());
  for (size_t o = 0; o < w.objects.size(); ++o) {
    SetUpObject(w, o, L.q0);
    L.mass[o] = SubtreeMass(w, L, o);
  }
  L.parent_object = ParentObjects(w, L.owner);
  // One multibody per tree of nested objects.
  for (size_t root = 0; root < w.objects.size(); ++root) {
    if (objects[root].kind != Kind::kMultiBody || L.parent_object[root] >= 0) continue;
    AddMultiBody(w, L, root);
  }
  for (size_t o = 0; o < w.objects.size(); ++o) {
    if (objects[o].kind == Kind::kKeyframed) AddKeyframedBody(w, L, o);
  }
  AddRobot(w, initial);
  ExcludeTouchingPairs(w, initial);
  NoteInitialOverlap();
}

void Simulation::Impl::CreateDynamicsWorld() {
  config = std::make_unique<btDefaultCollisionConfiguration>();
  dispatcher = std::make_unique<btCollisionDispatcher>(config.get());
  broadphase = std::make_unique<btDbvtBroadphase>();
  solver = std::make_unique<btMultiBodyConstraintSolver>();
  dworld = std::make_unique<btMultiBodyDynamicsWorld>(dispatcher.get(), broadphase.get(),
                                                      solver.get(), config.get());
  dworld->setGravity(btVector3(0, 0, static_cast<btScalar>(-params.gravity_mps2)));
  dworld->getSolverInfo().m_numIterations = 50;
}

// owner[l]: the object whose joint moves link l (nearest object joint above it), -1 = static.
std::vector<int> Simulation::Impl::LinkOwners(const World& w) const {
  std::vector<int> object_of_joint(w.joints.size(), -1);
  for (size_t o = 0; o < w.objects.size(); ++o) {
    const ArticulatedObject& obj = w.objects[o];
    if (obj.joint < 0 || obj.joint >= static_cast<int>(w.joints.size()))
      throw InputError(w.source.string(), "object " + obj.name, "joint index out of range");
    if (w.joints[obj.joint].type == JointType::kFixed)
      throw InputError(w.source.string(), "object " + obj.name,
                       "joint '" + w.joints[obj.joint].name + "' is fixed and cannot be actuated");
    object_of_joint[obj.joint] = static_cast<int>(o);
  }
  std::vector<int> owner(w.links.size(), -1);
  for (size_t l = 0; l < w.links.size(); ++l) {
    int link = static_cast<int>(l);
    int j = w.links[link].parent_joint;
    while (j >= 0) {
      if (object_of_joint[j] >= 0) {
        owner[l] = object_of_joint[j];
        break;
      }
      link = w.joints[j].parent_link;
      j = w.links[link].parent_joint;
    }
  }
  return owner;
}

void Simulation::Impl::AddStaticGeometry(const World& w, const Layout& L) {
  for (const Geometry& g : w.geometries) {
    if (!g.collision || g.role == GeometryRole::kVisualOnly) continue;
    if (L.owner[g.link] >= 0) continue;
    const TriangleMesh& mesh = w.meshes[g.mesh];
    btTransform X_MS;
    btCollisionShape* shape = shapes.StaticShape(mesh, &X_MS);
    if (!shape) continue;
    auto co = std::make_unique<btCollisionObject>();
    co->setCollisionShape(shape);
    co->setWorldTransform(ToBt(L.X_WL[g.link]) * X_MS);
    co->setFriction(static_cast<btScalar>(params.friction_coefficient));
    co->setUserIndex(AddName(mesh.name + " (link " + w.links[g.link].name + ")"));
    const bool floor = g.role == GeometryRole::kFloor;
    dworld->addCollisionObject(co.get(), floor ? kGroupFloor : kGroupStatic,
                               floor ? kGroupMoving : (kGroupMoving | kGroupRobot));
    static_objects.push_back(std::move(co));
  }
}

// The controller's view of object o: kind, limits, speed limit, tolerance, initial target.
void Simulation::Impl::SetUpObject(const World& w, size_t o, const std::vector<double>& q0) {
  const ArticulatedObject& obj = w.objects[o];
  const Joint& joint = w.joints[obj.joint];
  Object& ob = objects[o];
  ob.joint = &joint;
  ob.kind = joint.type == JointType::kKeyframed ? Kind::kKeyframed : Kind::kMultiBody;
  ob.revolute = joint.type == JointType::kRevolute || joint.type == JointType::kContinuous;
  ob.limited = (joint.type == JointType::kRevolute || joint.type == JointType::kPrismatic) &&
               std::isfinite(joint.lower) && std::isfinite(joint.upper) &&
               joint.lower < joint.upper;
  ob.lower = joint.lower;
  ob.upper = joint.upper;
  if (ob.kind == Kind::kKeyframed) {
    ob.speed_limit = params.keyframe_speed_per_s;
    ob.tolerance = 1e-6;
    ob.limited = true;
    ob.lower = 0.0;
    ob.upper = 1.0;
  } else if (ob.revolute) {
    ob.speed_limit = joint.velocity > 0 ? joint.velocity : params.default_revolute_speed_radps;
    ob.tolerance = params.revolute_tolerance_rad;
  } else {
    ob.speed_limit = joint.velocity > 0 ? joint.velocity : params.default_prismatic_speed_mps;
    ob.tolerance = params.prismatic_tolerance_m;
  }
  ob.q_target = q0[obj.joint];
  ob.q = q0[obj.joint];
}

// Mass properties of object o's welded subtree, in the child link frame: each link's own
// (URDF) values or its collision box at params.density_kg_m3, combined about the common COM.
MassProps Simulation::Impl::SubtreeMass(const World& w, const Layout& L, size_t o) const {
  const Joint& joint = w.joints[w.objects[o].joint];
  const Iso3 X_CW = L.X_WL[joint.child_link].inverse();
  MassProps mp;
  std::vector<double> m_l;
  std::vector<Vec3> c_l, i_l;
  for (size_t l = 0; l < w.links.size(); ++l) {
    if (L.owner[l] != static_cast<int>(o)) continue;
    const Iso3 X_CL = X_CW * L.X_WL[l];
    AlignedBox3 box;
    for (const Geometry& g : w.geometries) {
      if (g.link != static_cast<int>(l) || !g.collision || g.role == GeometryRole::kVisualOnly)
        continue;
      for (const Vec3f& p : w.meshes[g.mesh].positions) box.extend(X_CL * p.cast<double>());
    }
    const Link& link = w.links[l];
    const Vec3 size = box.isEmpty() ? Vec3::Zero() : Vec3(box.sizes().cwiseMax(0.01));
    double m = 0.0;
    if (link.mass_kg) {
      m = *link.mass_kg;
    } else if (!box.isEmpty()) {
      m = params.density_kg_m3 * size.prod();
    }
    if (m <= 0.0) continue;
    const Vec3 com = link.com_in_link_m
                         ? Vec3(X_CL * *link.com_in_link_m)
                         : (box.isEmpty() ? Vec3(X_CL.translation()) : Vec3(box.center()));
    Vec3 inertia = BoxInertia(m, size);
    if (link.inertia_diag_kgm2) {
      const Eigen::Matrix3d R = X_CL.linear();
      inertia = (R * link.inertia_diag_kgm2->asDiagonal() * R.transpose()).diagonal();
    }
    m_l.push_back(m);
    c_l.push_back(com);
    i_l.push_back(inertia);
    mp.mass += m;
  }
  if (mp.mass > 0.0) {
    for (size_t k = 0; k < m_l.size(); ++k) mp.com += m_l[k] / mp.mass * c_l[k];
    for (size_t k = 0; k < m_l.size(); ++k) {
      const Vec3 r = c_l[k] - mp.com;
      mp.inertia +=
          i_l[k] + m_l[k] * Vec3(r.y() * r.y() + r.z() * r.z(), r.x() * r.x() + r.z() * r.z(),
                                 r.x() * r.x() + r.y() * r.y());
    }
  }
  if (mp.mass < params.min_link_mass_kg) {
    const double scale = mp.mass > 0 ? params.min_link_mass_kg / mp.mass : 0.0;
    mp.inertia =
        mp.mass > 0 ? Vec3(mp.inertia * scale) : Vec3::Constant(0.01 * params.min_link_mass_kg);
    mp.mass = params.min_link_mass_kg;
  }
  mp.inertia = mp.inertia.cwiseMax(1e-4 * mp.mass);
  return mp;
}

// Parent object of each object (the owner of its joint's parent link), if simulated together.
std::vector<int> Simulation::Impl::ParentObjects(const World& w, const std::vector<int>& owner) {
  std::vector<int> parent_object(w.objects.size(), -1);
  for (size_t o = 0; o < w.objects.size(); ++o) {
    const int po = owner[w.joints[w.objects[o].joint].parent_link];
    if (po < 0) continue;
    if (objects[o].kind == Kind::kMultiBody && objects[po].kind == Kind::kMultiBody) {
      parent_object[o] = po;
    } else {
      notes.push_back("object " + w.objects[o].name + " is mounted on keyframed/kinematic object " +
                      w.objects[po].name + ": its base is frozen at the initial pose");
    }
  }
  return parent_object;
}

// The fixed-base multibody of the tree of nested objects under `root`, its colliders and its
// joint motors and limits.
void Simulation::Impl::AddMultiBody(const World& w, const Layout& L, size_t root) {
  std::vector<int> order{static_cast<int>(root)};  // BFS: parents before children
  for (size_t k = 0; k < order.size(); ++k) {
    for (size_t o = 0; o < w.objects.size(); ++o) {
      if (L.parent_object[o] == order[k]) order.push_back(static_cast<int>(o));
    }
  }
  std::vector<int> link_index(w.objects.size(), -1);
  for (size_t k = 0; k < order.size(); ++k) link_index[order[k]] = static_cast<int>(k);

  const int root_parent_link = w.joints[w.objects[root].joint].parent_link;
  auto mb = std::make_unique<btMultiBody>(static_cast<int>(order.size()), 1.0f, btVector3(1, 1, 1),
                                          /*fixedBase=*/true,
                                          /*canSleep=*/false);
  mb->setBaseWorldTransform(ToBt(L.X_WL[root_parent_link]));
  mb->setHasSelfCollision(false);
  mb->setLinearDamping(0.0f);
  mb->setAngularDamping(0.0f);
  mb->setUseGyroTerm(true);
  for (int o : order) SetUpMultiBodyLink(w, L, *mb, link_index, o);
  mb->finalizeMultiDof();
  for (int o : order)
    mb->setJointPos(link_index[o], static_cast<btScalar>(L.q0[w.objects[o].joint]));
  dworld->addMultiBody(mb.get(), kGroupMoving,
                       kGroupStatic | kGroupFloor | kGroupMoving | kGroupRobot);
  for (int o : order) {
    Object& ob = objects[o];
    ob.mb = mb.get();
    ob.link = link_index[o];
    AddLinkCollider(w, L, *mb, o);
    AddJointConstraints(*mb, ob);
  }
  multibodies.push_back(std::move(mb));
}

void Simulation::Impl::SetUpMultiBodyLink(const World& w, const Layout& L, btMultiBody& mb,
                                          const std::vector<int>& link_index, int o) {
  const Joint& joint = w.joints[w.objects[o].joint];
  const int po = L.parent_object[o];
  // Bullet parent frame F: the base (the root's parent link) or the parent object's COM frame.
  const Iso3 X_WF = po < 0 ? L.X_WL[joint.parent_link] : L.X_WK(w, po);
  const Iso3 X_WJ = L.X_WL[joint.parent_link] * joint.X_PJ;
  const Iso3 X_FJ = X_WF.inverse() * X_WJ;
  const Eigen::Quaterniond q_FJ(X_FJ.linear());
  const btQuaternion rot_parent_to_this =
      btQuaternion(static_cast<btScalar>(q_FJ.x()), static_cast<btScalar>(q_FJ.y()),
                   static_cast<btScalar>(q_FJ.z()), static_cast<btScalar>(q_FJ.w()))
          .inverse();
  const btVector3 axis = ToBt(Vec3(joint.axis.normalized()));
  const int parent_index = po < 0 ? -1 : link_index[po];
  const MassProps& mp = L.mass[o];
  if (objects[o].revolute) {
    mb.setupRevolute(link_index[o], static_cast<btScalar>(mp.mass), ToBt(mp.inertia), parent_index,
                     rot_parent_to_this, axis, ToBt(Vec3(X_FJ.translation())), ToBt(mp.com),
                     /*disableParentCollision=*/true);
  } else {
    mb.setupPrismatic(link_index[o], static_cast<btScalar>(mp.mass), ToBt(mp.inertia), parent_index,
                      rot_parent_to_this, axis, ToBt(Vec3(X_FJ.translation())), ToBt(mp.com),
                      /*disableParentCollision=*/true);
  }
}

// Collider of object o's multibody link: a compound of convex pieces in the link's COM frame.
void Simulation::Impl::AddLinkCollider(const World& w, const Layout& L, btMultiBody& mb, int o) {
  Object& ob = objects[o];
  const Iso3 X_KW = L.X_WK(w, o).inverse();
  btCompoundShape* compound = nullptr;
  for (const Geometry& g : w.geometries) {
    if (L.owner[g.link] != o || !g.collision || g.role == GeometryRole::kVisualOnly) continue;
    btTransform X_MS;
    btCollisionShape* piece =
        shapes.ConvexShape(w.meshes[g.mesh], params.collision_margin_m, &X_MS);
    if (!piece) continue;
    if (!compound) compound = shapes.NewCompound();
    compound->addChildShape(ToBt(X_KW * L.X_WL[g.link]) * X_MS, piece);
  }
  if (!compound) return;
  auto col = std::make_unique<LinkCollider>(&mb, ob.link);
  col->setCollisionShape(compound);
  col->setFriction(static_cast<btScalar>(params.friction_coefficient));
  col->setWorldTransform(ToBt(L.X_WK(w, o)));
  col->setUserIndex(AddName("object " + w.objects[o].name));
  dworld->addCollisionObject(col.get(), kGroupMoving,
                             kGroupStatic | kGroupFloor | kGroupMoving | kGroupRobot);
  mb.getLink(ob.link).m_collider = col.get();
  ob.collider = col.get();
  link_colliders.push_back(std::move(col));
}

// The joint motor (the controller), the joint friction motor and the joint limit of ob.
void Simulation::Impl::AddJointConstraints(btMultiBody& mb, Object& ob) {
  const double dt_sub = params.time_step_s / params.substeps;
  const double effort = ob.joint->effort > 0 ? ob.joint->effort
                                             : (ob.revolute ? params.default_revolute_effort_Nm
                                                            : params.default_prismatic_effort_N);
  auto motor = std::make_unique<btMultiBodyJointMotor>(&mb, ob.link, 0.0f,
                                                       static_cast<btScalar>(effort * dt_sub));
  ob.motor = motor.get();
  dworld->addMultiBodyConstraint(motor.get());
  constraints.push_back(std::move(motor));
  if (params.joint_friction > 0) {
    auto fr = std::make_unique<btMultiBodyJointMotor>(
        &mb, ob.link, 0.0f, static_cast<btScalar>(params.joint_friction * dt_sub));
    ob.friction = fr.get();
    dworld->addMultiBodyConstraint(fr.get());
    constraints.push_back(std::move(fr));
  }
  if (ob.limited) {
    auto lim = std::make_unique<btMultiBodyJointLimitConstraint>(
        &mb, ob.link, static_cast<btScalar>(ob.lower), static_cast<btScalar>(ob.upper));
    dworld->addMultiBodyConstraint(lim.get());
    constraints.push_back(std::move(lim));
  }
}

// A keyframed object: a kinematic body of convex pieces in its child link frame.
void Simulation::Impl::AddKeyframedBody(const World& w, const Layout& L, size_t o) {
  Object& ob = objects[o];
  const Joint& joint = *ob.joint;
  ob.X_WJ = L.X_WL[joint.parent_link] * joint.X_PJ;
  const Iso3 X_CW = L.X_WL[joint.child_link].inverse();
  btCompoundShape* compound = nullptr;
  for (const Geometry& g : w.geometries) {
    if (L.owner[g.link] != static_cast<int>(o) || !g.collision ||
        g.role == GeometryRole::kVisualOnly)
      continue;
    btTransform X_MS;
    btCollisionShape* piece =
        shapes.ConvexShape(w.meshes[g.mesh], params.collision_margin_m, &X_MS);
    if (!piece) continue;
    if (!compound) compound = shapes.NewCompound();
    compound->addChildShape(ToBt(X_CW * L.X_WL[g.link]) * X_MS, piece);
  }
  if (!compound) return;
  btRigidBody::btRigidBodyConstructionInfo info(0.0f, nullptr, compound);
  auto body = std::make_unique<btRigidBody>(info);
  body->setCollisionFlags(body->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
  body->setActivationState(DISABLE_DEACTIVATION);
  body->setWorldTransform(ToBt(L.X_WL[joint.child_link]));
  body->setUserIndex(AddName("object " + w.objects[o].name));
  dworld->addRigidBody(body.get(), kGroupMoving,
                       kGroupStatic | kGroupFloor | kGroupMoving | kGroupRobot);
  ob.collider = body.get();
  kinematic_bodies.push_back(std::move(body));
}

// The robot base: a kinematic cylinder over the robot's height band, at the initial pose.
void Simulation::Impl::AddRobot(const World& w, const WorldState& initial) {
  const double bottom = w.floor_z + w.robot.height_band_min_m;
  const double top = std::max(initial.camera_height_m + w.floor_z, bottom + 0.1);
  const double half_h = 0.5 * (top - bottom);
  robot_center_z = bottom + half_h;
  const double r = w.robot.footprint_radius_m;
  robot_shape = std::make_unique<btCylinderShapeZ>(
      btVector3(static_cast<btScalar>(r), static_cast<btScalar>(r), static_cast<btScalar>(half_h)));
  robot_shape->setMargin(static_cast<btScalar>(std::min(0.01, 0.2 * r)));
  btRigidBody::btRigidBodyConstructionInfo rinfo(0.0f, nullptr, robot_shape.get());
  robot = std::make_unique<btRigidBody>(rinfo);
  robot->setCollisionFlags(robot->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
  robot->setActivationState(DISABLE_DEACTIVATION);
  robot->setUserIndex(AddName("robot base"));
  dworld->addRigidBody(robot.get(), kGroupRobot, kGroupStatic | kGroupMoving);
  base_true = base_believed = initial.base;
  pan = initial.camera_pan_rad;
  tilt = initial.camera_tilt_rad;
  camera_height = initial.camera_height_m;
  PlaceRobot();
}

void Simulation::Impl::NoteInitialOverlap() {
  PenetrationCallback overlap;
  overlap.self = robot.get();
  overlap.m_collisionFilterGroup = kGroupRobot;
  overlap.m_collisionFilterMask = kGroupStatic | kGroupMoving;
  dworld->contactTest(robot.get(), overlap);
  if (overlap.deepest && overlap.min_distance < -params.penetration_tolerance_m) {
    notes.push_back("robot base overlaps " + NameOf(overlap.deepest) + " at the initial pose by " +
                    Fmt("%.3f m", -overlap.min_distance));
  }
}

void Simulation::Impl::PlaceRobot() {
  btTransform T;
  T.setIdentity();
  T.setOrigin(btVector3(static_cast<btScalar>(base_true.x), static_cast<btScalar>(base_true.y),
                        static_cast<btScalar>(robot_center_z)));
  T.setRotation(btQuaternion(btVector3(0, 0, 1), static_cast<btScalar>(base_true.yaw)));
  robot->setWorldTransform(T);
  // Teleport with zero velocity: Bullet would otherwise derive the base's velocity from the
  // transform change, and its speculative contacts would push doors out of the way before the
  // sweep reports them. A door swinging into the standing base is still stopped by it.
  robot->setInterpolationWorldTransform(T);
  robot->setLinearVelocity(btVector3(0, 0, 0));
  robot->setAngularVelocity(btVector3(0, 0, 0));
}

void Simulation::Impl::SetObjectPositions(const std::vector<double>& q) {
  for (size_t o = 0; o < objects.size(); ++o) {
    Object& ob = objects[o];
    if (ob.kind == Kind::kMultiBody) {
      ob.mb->setJointPos(ob.link, static_cast<btScalar>(q[o]));
      ob.mb->setJointVel(ob.link, 0.0f);
    } else {
      ob.q = q[o];
      if (ob.collider) ob.collider->setWorldTransform(ToBt(Iso3(ob.X_WJ * ob.joint->Motion(q[o]))));
    }
  }
  btAlignedObjectArray<btQuaternion> scratch_q;
  btAlignedObjectArray<btVector3> scratch_m;
  for (auto& mb : multibodies) {
    mb->forwardKinematics(scratch_q, scratch_m);
    mb->updateCollisionObjectWorldTransforms(scratch_q, scratch_m);
  }
  dworld->updateAabbs();
}

void Simulation::Impl::ExcludeTouchingPairs(const World& w, const WorldState& initial) {
  // Bullet 3.24's compound and convex-vs-triangle-mesh paths ignore the contact-test distance
  // threshold (only penetrations are reported), so "closer than d" is tested as "overlapping
  // after inflating the moving piece by d": each convex piece of a moving collider becomes a
  // hull with margin d, probed against the static shapes and the other colliders' pieces in a
  // separate collision world.
  std::vector<double> q_initial(objects.size()), q_closed(objects.size());
  for (size_t o = 0; o < objects.size(); ++o) {
    q_initial[o] = Q(static_cast<int>(o));
    q_closed[o] = w.objects[o].q_closed;
  }
  const btScalar d = static_cast<btScalar>(params.touching_ignore_distance_m);
  auto points_of = [](const btCollisionShape* shape, std::vector<btVector3>* pts) {
    pts->clear();
    if (shape->getShapeType() == BOX_SHAPE_PROXYTYPE) {
      const auto* box = static_cast<const btBoxShape*>(shape);
      for (int i = 0; i < 8; ++i) {
        btVector3 v;
        box->getVertex(i, v);
        pts->push_back(v);
      }
    } else if (shape->getShapeType() == CONVEX_HULL_SHAPE_PROXYTYPE) {
      const auto* hull = static_cast<const btConvexHullShape*>(shape);
      for (int i = 0; i < hull->getNumPoints(); ++i) pts->push_back(hull->getScaledPoint(i));
    }
  };
  for (const std::vector<double>* q : {&q_closed, &q_initial}) {
    SetObjectPositions(*q);
    btDefaultCollisionConfiguration probe_config;
    btCollisionDispatcher probe_dispatcher(&probe_config);
    btDbvtBroadphase probe_broadphase;
    btCollisionWorld probe(&probe_dispatcher, &probe_broadphase, &probe_config);
    std::vector<std::unique_ptr<btCollisionObject>> probe_objects;
    auto add_probe = [&](btCollisionShape* shape, const btTransform& T, btCollisionObject* origin) {
      auto co = std::make_unique<btCollisionObject>();
      co->setCollisionShape(shape);
      co->setWorldTransform(T);
      co->setUserPointer(origin);
      probe.addCollisionObject(co.get());
      probe_objects.push_back(std::move(co));
    };
    for (auto& so : static_objects)
      add_probe(so->getCollisionShape(), so->getWorldTransform(), so.get());
    for (Object& ob : objects) {
      if (!ob.collider) continue;
      auto* compound = static_cast<btCompoundShape*>(ob.collider->getCollisionShape());
      for (int c = 0; c < compound->getNumChildShapes(); ++c) {
        add_probe(compound->getChildShape(c),
                  ob.collider->getWorldTransform() * compound->getChildTransform(c), ob.collider);
      }
    }
    probe.updateAabbs();
    std::vector<btVector3> pts;
    for (Object& ob : objects) {
      if (!ob.collider) continue;
      auto* compound = static_cast<btCompoundShape*>(ob.collider->getCollisionShape());
      std::set<btCollisionObject*> near;
      for (int c = 0; c < compound->getNumChildShapes(); ++c) {
        points_of(compound->getChildShape(c), &pts);
        if (pts.empty()) continue;
        btConvexHullShape inflated(&pts[0].getX(), static_cast<int>(pts.size()), sizeof(btVector3));
        inflated.setMargin(d);
        btCollisionObject query;
        query.setCollisionShape(&inflated);
        query.setWorldTransform(ob.collider->getWorldTransform() * compound->getChildTransform(c));
        struct Collect : btCollisionWorld::ContactResultCallback {
          const btCollisionObject* self = nullptr;
          btCollisionObject* exclude = nullptr;
          std::set<btCollisionObject*>* out = nullptr;
          btScalar addSingleResult(btManifoldPoint& cp, const btCollisionObjectWrapper* w0, int,
                                   int, const btCollisionObjectWrapper* w1, int, int) override {
            if (cp.getDistance() >= 0) return 0;
            const btCollisionObject* other = w0->getCollisionObject() == self
                                                 ? w1->getCollisionObject()
                                                 : w0->getCollisionObject();
            auto* origin = static_cast<btCollisionObject*>(other->getUserPointer());
            if (origin && origin != exclude) out->insert(origin);
            return 0;
          }
        } collect;
        collect.self = &query;
        collect.exclude = ob.collider;
        collect.out = &near;
        probe.contactTest(&query, collect);
      }
      // By name, not by address: the manifest's notes are the same in every run.
      std::vector<btCollisionObject*> by_name(near.begin(), near.end());
      std::sort(by_name.begin(), by_name.end(),
                [this](const btCollisionObject* a, const btCollisionObject* b) {
                  return std::pair(NameOf(a), a->getUserIndex()) <
                         std::pair(NameOf(b), b->getUserIndex());
                });
      for (btCollisionObject* other : by_name) {
        if (IgnoresEachOther(ob.collider, other)) continue;
        // Static objects and link colliders honour their own ignore lists; set both sides.
        other->setIgnoreCollisionCheck(ob.collider, true);
        ob.collider->setIgnoreCollisionCheck(other, true);
        notes.push_back("collision excluded: " + NameOf(ob.collider) + " / " + NameOf(other) +
                        (q == &q_closed ? " (touching when closed)" : " (touching initially)"));
      }
    }
    for (auto& co : probe_objects) probe.removeCollisionObject(co.get());
  }
  SetObjectPositions(q_initial);
}

void Simulation::Impl::Step() {
  const double dt_sub = params.time_step_s / params.substeps;
  for (int s = 0; s < params.substeps; ++s) {
    for (size_t o = 0; o < objects.size(); ++o) {
      Object& ob = objects[o];
      if (ob.kind != Kind::kMultiBody) continue;
      const double q = Q(static_cast<int>(o));
      const double qd = Qd(static_cast<int>(o));
      const double v =
          std::clamp(params.joint_gain_per_s * (ob.q_target - q), -ob.speed_limit, ob.speed_limit);
      ob.motor->setVelocityTarget(static_cast<btScalar>(v));
      const double hold = params.hold_part_weight ? -GravityLoad(ob) : 0.0;
      ob.mb->addJointTorque(ob.link, static_cast<btScalar>(hold - params.joint_damping * qd));
    }
    dworld->stepSimulation(static_cast<btScalar>(dt_sub), 0, static_cast<btScalar>(dt_sub));
  }
  ++total_steps;
}

// Gravity's generalized force on ob's joint: the torque about a revolute axis, or the force
// along a prismatic one, of the weights of its link and of the links it carries.
double Simulation::Impl::GravityLoad(const Object& ob) const {
  const btMultiBody& mb = *ob.mb;
  const btMultibodyLink& joint_link = mb.getLink(ob.link);
  const btVector3 g(0, 0, static_cast<btScalar>(-params.gravity_mps2));
  const btVector3 pivot = mb.localPosToWorld(ob.link, -joint_link.m_dVector);
  const btVector3 axis = ob.revolute ? mb.localDirToWorld(ob.link, joint_link.getAxisTop(0))
                                     : mb.localDirToWorld(ob.link, joint_link.getAxisBottom(0));
  double load = 0.0;
  for (int k = 0; k < mb.getNumLinks(); ++k) {
    int a = k;
    while (a != -1 && a != ob.link) a = mb.getParent(a);
    if (a != ob.link) continue;  // not carried by ob's joint
    const btVector3 weight = mb.getLinkMass(k) * g;
    load += ob.revolute
                ? axis.dot((mb.localPosToWorld(k, btVector3(0, 0, 0)) - pivot).cross(weight))
                : axis.dot(weight);
  }
  return load;
}

WorldState Simulation::Impl::State() const {
  WorldState s;
  s.articulation.resize(objects.size());
  for (size_t o = 0; o < objects.size(); ++o) {
    const ArticulatedObject& obj = world->objects[o];
    const double range = obj.q_open - obj.q_closed;
    const double p = range != 0.0 ? (Q(static_cast<int>(o)) - obj.q_closed) / range : 0.0;
    s.articulation[o] = std::clamp(p, 0.0, 1.0);
  }
  s.base = base_true;
  s.camera_pan_rad = pan;
  s.camera_tilt_rad = tilt;
  s.camera_height_m = camera_height;
  return s;
}

std::string Simulation::Impl::ContactNameOf(const btCollisionObject* co) const {
  std::string best;
  double best_d = 1e-3;  // the deepest contact point of the collider, if within 1 mm
  const int n = dispatcher->getNumManifolds();
  for (int i = 0; i < n; ++i) {
    const btPersistentManifold* m = dispatcher->getManifoldByIndexInternal(i);
    const btCollisionObject* a = m->getBody0();
    const btCollisionObject* b = m->getBody1();
    if (a != co && b != co) continue;
    const btCollisionObject* other = a == co ? b : a;
    for (int c = 0; c < m->getNumContacts(); ++c) {
      const double d = m->getContactPoint(c).getDistance();
      if (d < best_d) {
        best_d = d;
        best = NameOf(other);
      }
    }
  }
  return best;
}

ExecutionResult Simulation::Impl::MoveJoint(int object, double q_target) {
  Object& ob = objects[object];
  if (ob.kind == Kind::kKeyframed) return MoveKeyframed(object, q_target);
  ExecutionResult r;
  const std::string& name = world->objects[object].name;
  ob.q_target = q_target;
  r.events.push_back(Stamp(0) + "object " + name + ": target q=" + Fmt("%.4f", q_target));
  const double stall_speed = params.stall_speed_fraction * ob.speed_limit;
  double stall_t = 0.0;
  const int max_steps = static_cast<int>(std::ceil(params.articulation_max_time_s / Dt()));
  for (int k = 0; k < max_steps; ++k) {
    Step();
    ++r.steps;
    const double t = r.steps * Dt();
    const double q = Q(object);
    const double qd = Qd(object);
    // Reached: within tolerance and settled (not passing through at speed, as a heavy door
    // whose motor cannot brake in time would).
    if (std::abs(q_target - q) <= ob.tolerance &&
        std::abs(qd) <= 2.0 * params.joint_gain_per_s * ob.tolerance) {
      r.reached = true;
      r.events.push_back(Stamp(t) + "object " + name + ": reached q=" + Fmt("%.4f", q));
      break;
    }
    stall_t = std::abs(qd) < stall_speed ? stall_t + Dt() : 0.0;
    if (stall_t >= params.stall_time_s) {
      r.blocked = true;
      const bool at_limit = ob.limited && ((q_target > q && q >= ob.upper - 2 * ob.tolerance) ||
                                           (q_target < q && q <= ob.lower + 2 * ob.tolerance));
      if (at_limit) {
        r.blocked_by = "joint limit";
      } else {
        r.blocked_by = ob.collider ? ContactNameOf(ob.collider) : std::string();
        if (r.blocked_by.empty()) r.blocked_by = "stalled (effort limit)";
      }
      r.events.push_back(Stamp(t) + "object " + name + ": blocked by " + r.blocked_by +
                         " at q=" + Fmt("%.4f", q));
      break;
    }
  }
  if (!r.reached && !r.blocked) {
    r.timed_out = true;
    r.events.push_back(Stamp(r.steps * Dt()) + "object " + name +
                       ": timed out at q=" + Fmt("%.4f", Q(object)));
  }
  if (!r.reached) ob.q_target = Q(object);  // let go: hold where it stopped
  r.achieved_q = Q(object);
  r.sim_time_s = r.steps * Dt();
  r.achieved = State();
  return r;
}

ExecutionResult Simulation::Impl::MoveKeyframed(int object, double q_target) {
  Object& ob = objects[object];
  ExecutionResult r;
  const std::string& name = world->objects[object].name;
  q_target = std::clamp(q_target, 0.0, 1.0);
  r.events.push_back(Stamp(0) + "object " + name + ": target t=" + Fmt("%.4f", q_target));
  const int max_steps = static_cast<int>(std::ceil(params.articulation_max_time_s / Dt()));
  for (int k = 0; k < max_steps; ++k) {
    const double err = q_target - ob.q;
    if (std::abs(err) <= ob.tolerance) {
      r.reached = true;
      break;
    }
    const double dq = std::clamp(err, -ob.speed_limit * Dt(), ob.speed_limit * Dt());
    const double q_prev = ob.q;
    ob.q = q_prev + dq;
    if (ob.collider) {
      ob.collider->setWorldTransform(ToBt(Iso3(ob.X_WJ * ob.joint->Motion(ob.q))));
      dworld->updateSingleAabb(ob.collider);
      PenetrationCallback cb;
      cb.self = ob.collider;
      cb.m_collisionFilterGroup = kGroupMoving;
      cb.m_collisionFilterMask = kGroupStatic | kGroupFloor | kGroupMoving | kGroupRobot;
      dworld->contactTest(ob.collider, cb);
      if (cb.deepest && cb.min_distance < -params.penetration_tolerance_m) {
        ob.q = q_prev;
        ob.collider->setWorldTransform(ToBt(Iso3(ob.X_WJ * ob.joint->Motion(ob.q))));
        dworld->updateSingleAabb(ob.collider);
        r.blocked = true;
        r.blocked_by = NameOf(cb.deepest);
      }
    }
    Step();
    ++r.steps;
    if (r.blocked) {
      r.events.push_back(Stamp(r.steps * Dt()) + "object " + name + ": blocked by " + r.blocked_by +
                         " at t=" + Fmt("%.4f", ob.q));
      break;
    }
  }
  if (r.reached) r.events.push_back(Stamp(r.steps * Dt()) + "object " + name + ": reached");
  if (!r.reached && !r.blocked) r.timed_out = true;
  r.achieved_q = ob.q;
  r.sim_time_s = r.steps * Dt();
  r.achieved = State();
  return r;
}

// ------------------------------------------------------------------------------------------
// Simulation
// ------------------------------------------------------------------------------------------

Simulation::Simulation(const World& world, const WorldState& initial,
                       const SimulationParams& params)
    : impl_(std::make_unique<Impl>()) {
  params.Validate();
  impl_->params = params;
  impl_->rng.seed(params.noise_seed);
  impl_->Build(world, initial);
}

Simulation::~Simulation() = default;
Simulation::Simulation(Simulation&&) noexcept = default;
Simulation& Simulation::operator=(Simulation&&) noexcept = default;

WorldState Simulation::State() const { return impl_->State(); }
double Simulation::SimTime() const { return impl_->total_steps * impl_->Dt(); }
const std::vector<std::string>& Simulation::Notes() const { return impl_->notes; }
const SimulationParams& Simulation::params() const { return impl_->params; }

double Simulation::JointPosition(int object) const {
  ARTICOVER_CHECK(object >= 0 && object < static_cast<int>(impl_->objects.size()));
  return impl_->Q(object);
}

ExecutionResult Simulation::MoveArticulation(int object, double p_target) {
  ARTICOVER_CHECK(object >= 0 && object < static_cast<int>(impl_->objects.size()));
  const ArticulatedObject& obj = impl_->world->objects[object];
  double p = std::clamp(p_target, 0.0, 1.0) + impl_->Gauss(impl_->params.articulation_noise_p);
  p = std::clamp(p, 0.0, 1.0);
  double q = obj.JointPosition(p);
  const Impl::Object& ob = impl_->objects[object];
  if (ob.limited && ob.kind == Impl::Kind::kMultiBody) q = std::clamp(q, ob.lower, ob.upper);
  return impl_->MoveJoint(object, q);
}

ExecutionResult Simulation::MoveJointUnclamped(int object, double q_target) {
  ARTICOVER_CHECK(object >= 0 && object < static_cast<int>(impl_->objects.size()));
  return impl_->MoveJoint(object, q_target);
}

ExecutionResult Simulation::PointCamera(double pan_rad, double tilt_rad) {
  Impl& m = *impl_;
  const Robot& robot = m.world->robot;
  const double pan_goal = std::clamp(pan_rad, robot.pan_min_rad, robot.pan_max_rad);
  const double tilt_goal = std::clamp(tilt_rad, robot.tilt_min_rad, robot.tilt_max_rad);
  ExecutionResult r;
  const double pan0 = m.pan, tilt0 = m.tilt;
  const double duration = std::max(std::abs(pan_goal - pan0) / m.params.camera_pan_speed_radps,
                                   std::abs(tilt_goal - tilt0) / m.params.camera_tilt_speed_radps);
  const int n = static_cast<int>(std::ceil(duration / m.Dt() - 1e-9));
  for (int k = 1; k <= n; ++k) {
    const double s = static_cast<double>(k) / n;
    m.pan = pan0 + s * (pan_goal - pan0);
    m.tilt = tilt0 + s * (tilt_goal - tilt0);
    m.Step();
    ++r.steps;
  }
  m.pan = pan_goal;
  m.tilt = tilt_goal;
  r.reached = true;
  r.sim_time_s = r.steps * m.Dt();
  r.achieved = m.State();
  return r;
}

ExecutionResult Simulation::DriveAlong(const std::vector<Vec2>& path_m, double final_yaw_rad) {
  Impl& m = *impl_;
  const SimulationParams& P = m.params;
  ExecutionResult r;
  const double dt = m.Dt();
  const int max_steps = static_cast<int>(std::ceil(P.base_max_time_s / dt));
  auto stamp = [&] { return m.Stamp(r.steps * dt); };
  auto out_of_time = [&] { return r.steps >= max_steps; };

  // Turn in place (believed heading) to `goal`, accel- and speed-limited, landing exactly.
  auto turn = [&](double goal) {
    double w = 0.0;
    while (true) {
      const double e = WrapAngle(goal - m.base_believed.yaw);
      if (std::abs(e) <= 1e-12 || (std::abs(e) <= P.base_heading_tolerance_rad && w == 0.0)) break;
      if (out_of_time()) return false;
      w = std::min({w + P.base_angular_accel_radps2 * dt, P.base_angular_speed_radps,
                    std::sqrt(2.0 * P.base_angular_accel_radps2 * std::abs(e))});
      const double step = std::min(w * dt, std::abs(e));
      const double d = e > 0 ? step : -step;
      m.base_believed.yaw = WrapAngle(m.base_believed.yaw + d);
      m.base_true.yaw =
          WrapAngle(m.base_true.yaw + d * (1.0 + m.Gauss(P.base_noise_rotation_fraction)));
      if (step == std::abs(e)) m.base_believed.yaw = WrapAngle(goal);
      m.PlaceRobot();
      m.Step();
      ++r.steps;
      if (step == std::abs(e)) break;
    }
    return true;
  };

  // Drive straight (believed) to `goal`; the true base moves by the noisy increments and stops
  // at the first contact found by a convex sweep.
  auto drive = [&](const Vec2& goal) {
    double v = 0.0;
    while (true) {
      const Vec2 to_goal = goal - Vec2(m.base_believed.x, m.base_believed.y);
      const double remaining = to_goal.norm();
      if (remaining <= 1e-12) break;
      if (out_of_time()) return false;
      v = std::min({v + P.base_linear_accel_mps2 * dt, P.base_linear_speed_mps,
                    std::sqrt(2.0 * P.base_linear_accel_mps2 * remaining)});
      const double ds = std::min(v * dt, remaining);
      const bool last = ds == remaining;
      // True increment: forward along the true heading, with noise.
      const double ds_true = std::max(0.0, ds * (1.0 + m.Gauss(P.base_noise_translation_fraction)));
      const double yaw_drift = m.Gauss(P.base_noise_yaw_rad_per_sqrt_m * std::sqrt(ds));
      const Vec2 dir_true(std::cos(m.base_true.yaw), std::sin(m.base_true.yaw));
      const Vec2 from(m.base_true.x, m.base_true.y);
      const Vec2 to = from + ds_true * dir_true;
      // Sweep the footprint.
      btTransform T0 = m.robot->getWorldTransform(), T1 = T0;
      T0.setOrigin(btVector3(static_cast<btScalar>(from.x()), static_cast<btScalar>(from.y()),
                             static_cast<btScalar>(m.robot_center_z)));
      T1.setOrigin(btVector3(static_cast<btScalar>(to.x()), static_cast<btScalar>(to.y()),
                             static_cast<btScalar>(m.robot_center_z)));
      SweepCallback cb(T0.getOrigin(), T1.getOrigin());
      cb.m_collisionFilterGroup = kGroupRobot;
      cb.m_collisionFilterMask = kGroupStatic | kGroupMoving;
      if (ds_true > 0) m.dworld->convexSweepTest(m.robot_shape.get(), T0, T1, cb);
      double moved = ds_true;
      if (cb.hasHit()) {
        moved = std::max(0.0, cb.m_closestHitFraction * ds_true - P.contact_skin_m);
        r.blocked = true;
        r.blocked_by = m.NameOf(cb.m_hitCollisionObject);
      }
      m.base_true.x = from.x() + moved * dir_true.x();
      m.base_true.y = from.y() + moved * dir_true.y();
      m.base_true.yaw =
          WrapAngle(m.base_true.yaw + (ds_true > 0 ? yaw_drift * moved / ds_true : 0.0));
      r.driven_length_m += moved;
      if (r.blocked) {
        const double f = ds > 0 ? moved / ds_true : 0.0;
        m.base_believed.x += f * ds * to_goal.x() / remaining;
        m.base_believed.y += f * ds * to_goal.y() / remaining;
      } else if (last) {
        m.base_believed.x = goal.x();
        m.base_believed.y = goal.y();
      } else {
        m.base_believed.x += ds * to_goal.x() / remaining;
        m.base_believed.y += ds * to_goal.y() / remaining;
      }
      m.PlaceRobot();
      m.Step();
      ++r.steps;
      if (r.blocked) {
        r.events.push_back(stamp() + "base blocked by " + r.blocked_by + " at (" +
                           Fmt("%.3f", m.base_true.x) + ", " + Fmt("%.3f", m.base_true.y) + ")");
        return false;
      }
      if (last) break;
    }
    return true;
  };

  bool ok = true;
  for (size_t i = 0; i < path_m.size() && ok; ++i) {
    const Vec2& wp = path_m[i];
    const Vec2 d = wp - Vec2(m.base_believed.x, m.base_believed.y);
    if (d.norm() <= 1e-4) {
      if (i > 0) r.waypoint_poses.push_back(m.base_true);
      continue;
    }
    ok = turn(std::atan2(d.y(), d.x())) && drive(wp);
    if (ok) {
      r.waypoint_poses.push_back(m.base_true);
      r.events.push_back(stamp() + "base at waypoint " + std::to_string(i) + " (" +
                         Fmt("%.3f", m.base_true.x) + ", " + Fmt("%.3f", m.base_true.y) + ")");
    }
  }
  if (ok) ok = turn(final_yaw_rad);
  if (ok) {
    r.reached = true;
  } else if (!r.blocked) {
    r.timed_out = true;
    r.events.push_back(stamp() + "base timed out");
  }
  r.sim_time_s = r.steps * dt;
  r.achieved = m.State();
  return r;
}

int Simulation::ScalarBytes() { return static_cast<int>(sizeof(btScalar)); }

bool Simulation::BulletLayoutSelfTest() {
  // btConvexHullShape's constructor, addPoint and support mapping are compiled into the library:
  // if its btScalar differs from ours, object layouts disagree and the values do not survive.
  btConvexHullShape hull;
  hull.addPoint(btVector3(1.0f, 2.0f, 3.0f), false);
  hull.addPoint(btVector3(-4.0f, -5.0f, -6.0f), true);
  if (hull.getNumPoints() != 2) return false;
  const btVector3 a = hull.localGetSupportingVertexWithoutMargin(btVector3(1, 1, 1));
  const btVector3 b = hull.localGetSupportingVertexWithoutMargin(btVector3(-1, -1, -1));
  const btVector3 p0 = hull.getScaledPoint(0);
  return a == btVector3(1, 2, 3) && b == btVector3(-4, -5, -6) && p0 == btVector3(1, 2, 3);
}

// ------------------------------------------------------------------------------------------
// ManipulationPose
// ------------------------------------------------------------------------------------------

namespace {

// Where an object's handle is and how it moves, at a state.
struct HandleFrame {
  Vec3 h_W;             // the handle
  Vec2 n;               // unit: the direction the handle moves when opening
  bool swings = false;  // revolute about a vertical axis: hinge, w and swept are set
  Vec2 hinge = Vec2::Zero();
  double w = 0.0;      // hinge to handle
  double swept = 0.0;  // radius of the disc the door sweeps around the hinge
};

std::optional<HandleFrame> HandleFrameOf(const World& world, const WorldState& state, int object) {
  if (object < 0 || object >= static_cast<int>(world.objects.size())) return std::nullopt;
  if (state.articulation.size() != world.objects.size()) return std::nullopt;
  const ArticulatedObject& obj = world.objects[object];
  const Joint& joint = world.joints[obj.joint];
  const int child = joint.child_link;
  const std::vector<Iso3> X_WL = LinkPoses(world, state);
  Vec3 h_C;  // handle in the child frame
  std::vector<Vec3> child_points_C;
  for (const Geometry& g : world.geometries) {
    if (g.link != child || g.role == GeometryRole::kVisualOnly) continue;
    for (const Vec3f& p : world.meshes[g.mesh].positions)
      child_points_C.push_back(p.cast<double>());
  }
  if (obj.handle_in_child) {
    h_C = *obj.handle_in_child;
  } else {
    if (child_points_C.empty()) return std::nullopt;
    AlignedBox3 box;
    for (const Vec3& p : child_points_C) box.extend(p);
    h_C = box.center();
  }
  // Direction the handle moves when opening, at the current state.
  const double p = std::clamp(state.articulation[object], 0.0, 1.0);
  const double dp = p < 0.5 ? 1e-6 : -1e-6;
  WorldState s2 = state;
  s2.articulation[object] = p + dp;
  const std::vector<Iso3> X_WL2 = LinkPoses(world, s2);
  HandleFrame f;
  f.h_W = X_WL[child] * h_C;
  const Vec3 v = (X_WL2[child] * h_C - f.h_W) / dp;  // d(handle)/dp
  f.n = Vec2(v.x(), v.y());
  if (joint.type != JointType::kPrismatic && f.n.norm() < std::abs(v.z())) {
    // A door about a horizontal hinge near its limit (a dishwasher's lowered door) moves its
    // handle mostly vertically, and the handle's offset from the door's plane can turn that
    // small horizontal part toward the carcass. The side to stand on is where the handle has
    // moved to since closed.
    WorldState closed = state;
    closed.articulation[object] = 0.0;
    const Vec3 d = f.h_W - LinkPoses(world, closed)[child] * h_C;
    if (Vec2(d.x(), d.y()).norm() > 1e-3) f.n = Vec2(d.x(), d.y());
  }
  if (f.n.norm() < 1e-6) return std::nullopt;
  f.n.normalize();
  if (joint.type == JointType::kRevolute || joint.type == JointType::kContinuous) {
    const Iso3 X_WJ = X_WL[joint.parent_link] * joint.X_PJ;
    const Vec3 axis_W = X_WJ.linear() * joint.axis.normalized();
    f.hinge = Vec2(X_WJ.translation().x(), X_WJ.translation().y());
    f.w = (Vec2(f.h_W.x(), f.h_W.y()) - f.hinge).norm();
    f.swings = std::abs(axis_W.z()) > 0.7 && f.w > 1e-6;
    f.swept = f.w;
    for (const Vec3& pc : child_points_C) {
      const Vec3 pw = X_WL[child] * pc;
      f.swept = std::max(f.swept, (Vec2(pw.x(), pw.y()) - f.hinge).norm());
    }
  }
  return f;
}

Pose2 Facing(const Vec2& base, const Vec3& h_W) {
  Pose2 pose;
  pose.x = base.x();
  pose.y = base.y();
  pose.yaw = std::atan2(h_W.y() - base.y(), h_W.x() - base.x());
  return pose;
}

// In front of the handle along its opening direction, shifted away from a vertical hinge until
// the footprint clears the swept disc.
Pose2 InFront(const World& world, const HandleFrame& f, const ManipulationParams& params) {
  const double reach = params.reach_m;
  Vec2 base = Vec2(f.h_W.x(), f.h_W.y()) + reach * f.n;
  if (f.swings) {
    const Vec2 t = (Vec2(f.h_W.x(), f.h_W.y()) - f.hinge) / f.w;
    const double need = f.swept + world.robot.footprint_radius_m + params.clearance_m;
    const double off =
        need > reach ? std::max(0.0, std::sqrt(need * need - reach * reach) - f.w) : 0.0;
    base += off * t;
  }
  return Facing(base, f.h_W);
}

}  // namespace

std::optional<Pose2> ManipulationPose(const World& world, const WorldState& state, int object,
                                      const ManipulationParams& params) {
  const std::optional<HandleFrame> f = HandleFrameOf(world, state, object);
  if (!f) return std::nullopt;
  return InFront(world, *f, params);
}

std::vector<Pose2> ManipulationPoses(const World& world, const WorldState& state, int object,
                                     const ManipulationParams& params) {
  std::vector<Pose2> out;
  const std::optional<HandleFrame> f = HandleFrameOf(world, state, object);
  if (!f) return out;
  out.push_back(InFront(world, *f, params));
  if (!f->swings || state.articulation[size_t(object)] < 0.5) return out;
  // Beyond the free edge, on the line from the hinge through the handle: outside the swept
  // disc, and on either side of the door at once.
  const double at = f->swept + world.robot.footprint_radius_m + params.clearance_m;
  if (at - f->w > params.reach_m) return out;
  const Vec2 t = (Vec2(f->h_W.x(), f->h_W.y()) - f->hinge) / f->w;
  out.push_back(Facing(f->hinge + at * t, f->h_W));
  return out;
}

}  // namespace articover
