#pragma once
// Bullet simulation in the loop: what physically happens when the robot drives to a viewpoint or
// opens a door/drawer. This header is Bullet-free and GL-free (pimpl); Bullet (float32 build,
// through pkg-config) is a private dependency of articover_sim.
//
// Model (all built once from a const World& and an initial WorldState):
//  - Static geometry: every Geometry with collision=true (role != kVisualOnly) on a link that no
//    articulated object moves (connected to the root by fixed joints, or by joints that no object
//    drives and that therefore stay at their default position). Axis-aligned 8-vertex boxes
//    become btBoxShape, every other mesh a btBvhTriangleMeshShape.
//  - Each articulated object with a revolute/continuous/prismatic joint is one link of a
//    btMultiBody on a fixed base (the object's parent link pose). Objects nested under another
//    object's child link become child links of the same btMultiBody. The subtree below the
//    joint's child link (down to the next object joint) is welded into one collider: a
//    btCompoundShape of convex pieces (btBoxShape for boxes, btConvexHullShape otherwise; a
//    concave mesh is filled by its hull). Joint limits are btMultiBodyJointLimitConstraint, the
//    actuator is a btMultiBodyJointMotor whose desired velocity is a P-controller on position,
//    clamped by the joint speed limit, with max impulse = effort * dt. Coulomb joint friction is a
//    second zero-velocity motor (Bullet's m_jointFriction/m_jointDamping are unused by Bullet
//    itself); viscous damping is a joint torque -b*qdot.
//  - Mass/inertia: Link::mass_kg / com_in_link_m / inertia_diag_kgm2 when given, else a solid
//    box of density_kg_m3 over each link's collision bounding box (clamped to min_link_mass_kg).
//  - Keyframed objects (Collada compat) are kinematic: p moves at keyframe_speed_per_s and a move
//    stops when the new pose penetrates something (discrete contact test per step).
//  - Pairs (moving collider, static piece or other moving collider) that touch or overlap at
//    the closed pose or at the initial pose are excluded from collision: a door flush with its
//    frame, a drawer inside its carcass. Consequence: a piece that is one big mesh with the
//    frame (a whole room as one Collada mesh) cannot block that door either.
//  - The robot base is a KINEMATIC cylinder (footprint_radius_m, from height_band_min_m above
//    the floor up to the camera height) moved by a velocity-limited turn-then-drive controller;
//    each control step's translation is checked with btCollisionWorld::convexSweepTest against
//    static geometry (floor excluded) and moving colliders, and the base stops at the first
//    contact (minus contact_skin_m). Why kinematic + sweep and not a dynamic body: "stopped at
//    the contact" is then exact and deterministic (no controller overshoot, tipping or pushing
//    through thin walls at 0.5 m/s), the base never pushes doors open by accident, and a door
//    swinging into the base is still stopped by it (kinematic bodies act as infinite mass).
//  - Camera pan/tilt are kinematic and clamped to the robot's limits.
//
// Determinism: fixed time step, fixed substeps, no sleeping, no threads, no wall clock; the
// same World, initial state, params and call sequence give bit-identical results. Noise (off by
// default) is drawn from a std::mt19937_64 seeded with SimulationParams::noise_seed and owned by
// the Simulation (successive calls draw successive numbers).
//
// Not thread-safe; one Simulation per thread. The World must outlive the Simulation.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "articover/core/world.h"

namespace articover {

/// Simulation parameters (defaults are what docs say; Validate() names a bad field).
struct SimulationParams {
  // ---- integration ----
  double time_step_s = 1.0 / 240.0;  // control step; every call advances in whole steps
  int substeps = 1;                  // fixed Bullet steps per control step
  double gravity_mps2 = 9.81;        // along -Z

  // ---- mobile base (indoor mobile manipulator) ----
  double base_linear_speed_mps = 0.5;
  double base_angular_speed_radps = 1.0;
  double base_linear_accel_mps2 = 1.0;
  double base_angular_accel_radps2 = 2.0;
  double base_heading_tolerance_rad = 1e-3;  // turn-in-place is skipped below this
  double contact_skin_m = 1e-3;              // the base stops this far before a contact
  double base_max_time_s = 600.0;            // per DriveAlong call
  double camera_pan_speed_radps = 1.5;
  double camera_tilt_speed_radps = 1.5;

  // ---- articulation actuation ----
  double joint_gain_per_s = 4.0;              // v_des = gain * (q_target - q), then clamped
  double default_revolute_speed_radps = 1.0;  // when Joint::velocity is 0 (not given)
  double default_prismatic_speed_mps = 0.3;
  double default_revolute_effort_Nm = 20.0;  // when Joint::effort is 0 (not given)
  double default_prismatic_effort_N = 60.0;
  double joint_damping = 0.5;   // N*m*s/rad (revolute) or N*s/m (prismatic)
  double joint_friction = 0.2;  // N*m or N (Coulomb, via a zero-velocity motor)
  // The robot holds the weight of what it moves, as a hand on the handle does: each joint's
  // controller cancels gravity on the moving part (and what it carries), so the effort limit
  // is what it pushes against obstacles with. Without it a lowered dishwasher door whose weight
  // outweighs the hinge's effort limit cannot be closed, and a half-open flap sags.
  bool hold_part_weight = true;
  double revolute_tolerance_rad = 0.01;  // target reached within this
  double prismatic_tolerance_m = 0.003;
  double stall_speed_fraction = 0.02;     // |qdot| < this * speed limit counts as not moving
  double stall_time_s = 0.3;              // ...for this long, away from the target = blocked
  double articulation_max_time_s = 30.0;  // per MoveArticulation call
  double keyframe_speed_per_s = 0.5;      // keyframed objects: dp/dt
  double penetration_tolerance_m = 1e-3;  // keyframed objects: deeper overlap = blocked

  // ---- mass estimate and contact ----
  double density_kg_m3 = 300.0;  // solid box over a link's collision bounding box
  double min_link_mass_kg = 0.5;
  double collision_margin_m = 0.002;          // convex hull margin
  double touching_ignore_distance_m = 0.005;  // pairs closer than this at start are excluded
  double friction_coefficient = 0.5;

  // ---- noise (all off by default) ----
  uint64_t noise_seed = 0;
  double base_noise_translation_fraction = 0.0;  // sigma of relative error per step's translation
  double base_noise_rotation_fraction = 0.0;     // sigma of relative error per step's rotation
  double base_noise_yaw_rad_per_sqrt_m = 0.0;    // heading random walk: sigma = this*sqrt(metres)
  double articulation_noise_p = 0.0;             // sigma added to every commanded p target

  /// Throws InputError("", "simulation.<field>", "...") for the first bad field.
  void Validate() const;
};

/// What one command did.
struct ExecutionResult {
  WorldState achieved;           // state at the end of the command
  double sim_time_s = 0.0;       // simulated seconds this command took
  int steps = 0;                 // control steps
  bool reached = false;          // the goal (path end + final yaw, or the joint target) was reached
  bool blocked = false;          // stopped by a contact (or a joint limit) before the goal
  bool timed_out = false;        // ran out of simulated time before reaching or stalling
  std::string blocked_by;        // name of what blocked it ("joint limit", a mesh, "object NAME")
  double driven_length_m = 0.0;  // DriveAlong: path length actually driven
  std::vector<Pose2> waypoint_poses;  // DriveAlong: true base pose at each reached waypoint
  double achieved_q = 0.0;            // MoveArticulation: joint position at the end (rad or m)
  std::vector<std::string> events;    // human-readable log lines, "t=1.234s: ..."
};

/// Parameters of ManipulationPose.
struct ManipulationParams {
  double reach_m = 0.6;       // base centre to handle, along the handle's opening direction
  double clearance_m = 0.05;  // revolute objects: extra gap between base and the swept disc
};

/// A Bullet world built from a World: see the header comment for the model.
class Simulation {
 public:
  /// Throws InputError if params are invalid or an object's joint cannot be actuated (fixed).
  Simulation(const World& world, const WorldState& initial, const SimulationParams& params = {});
  ~Simulation();
  Simulation(Simulation&&) noexcept;
  Simulation& operator=(Simulation&&) noexcept;
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  /// Drives the base through the waypoints (world x,y; a first point at the current position is
  /// skipped), turning in place toward each and driving straight, then turns to final_yaw_rad.
  /// Stops at the first contact: blocked=true, blocked_by names the obstacle.
  ExecutionResult DriveAlong(const std::vector<Vec2>& path_m, double final_yaw_rad);

  /// Runs the object's motor toward p_target (clamped to [0,1], plus actuation noise) until the
  /// joint is within tolerance (reached), stalls away from it (blocked: by a contact, or by the
  /// joint limit), or articulation_max_time_s passes (timed_out). The joint then holds the
  /// achieved position. achieved.articulation[object] is the achieved p clamped to [0,1].
  ExecutionResult MoveArticulation(int object, double p_target);

  /// Test hook: like MoveArticulation but with a raw joint target q (rad or m) that is NOT
  /// clamped to [q_closed, q_open] or to the joint limits, so the limit constraint is exercised.
  ExecutionResult MoveJointUnclamped(int object, double q_target);

  /// Sets camera pan/tilt (clamped to Robot limits) at the pan/tilt speeds; no collision.
  ExecutionResult PointCamera(double pan_rad, double tilt_rad);

  /// The current state (articulation p clamped to [0,1]).
  WorldState State() const;
  /// Raw joint position q of an object's joint (rad or m), unclamped.
  double JointPosition(int object) const;
  /// Total simulated time since construction.
  double SimTime() const;
  /// What the constructor decided, one line each: collision pairs excluded because they touch
  /// at the closed or initial pose, a base that overlaps geometry at the initial pose, nested
  /// objects whose base had to be frozen.
  const std::vector<std::string>& Notes() const;
  const SimulationParams& params() const;

  /// sizeof(btScalar) as compiled into articover_sim: must be 4 (Debian's float32 Bullet through
  /// pkg-config; BT_USE_DOUBLE_PRECISION must not be defined). A mismatch with the linked
  /// library corrupts memory silently.
  static int ScalarBytes();
  /// Round-trips vectors through non-inline library code (btConvexHullShape) to check that the
  /// linked Bullet library agrees with the compiled btScalar layout. True when it does.
  static bool BulletLayoutSelfTest();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// A base pose from which the robot can operate object `object`: at reach_m from the handle
/// (handle_in_child, else the centre of the child link's collision geometry) along the
/// direction the handle moves when opening (away from the object's front), facing the handle;
/// where the handle moves mostly vertically (a door about a horizontal hinge near its limit),
/// along where it has moved since closed instead.
/// For revolute objects the base is shifted sideways, away from the hinge, so its footprint
/// clears the disc swept by the handle. nullopt if the handle does not move horizontally
/// (e.g. a vertical lift), the object has no geometry and no handle, or the index is invalid.
std::optional<Pose2> ManipulationPose(const World& world, const WorldState& state, int object,
                                      const ManipulationParams& params = {});

/// The base poses from which the robot can operate `object`, the one to try first first:
/// ManipulationPose, then, for a door about a vertical hinge that is at least half open, the
/// edge pose: beyond the door's free edge, on the line from the hinge through the handle,
/// outside the disc the door sweeps (by clearance_m) and within reach_m of the handle, facing
/// it. From there the robot moves the door by its edge from either side: it closes a door whose
/// handle side faces away from it (an open door in a corner, or one that walls off a pocket).
/// Empty where ManipulationPose is nullopt.
std::vector<Pose2> ManipulationPoses(const World& world, const WorldState& state, int object,
                                     const ManipulationParams& params = {});

}  // namespace articover
