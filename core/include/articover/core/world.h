#pragma once
// The immutable world description (MuJoCo's mjModel, Drake's System) and the mutable state of a
// run (mjData / Context). Conventions everywhere: Z-up, metres, radians, right-handed.
// Frame notation: X_AB is the pose of frame B expressed in frame A (X_WL: link L in world).
//
// A World is produced once by a loader (YAML world file, URDF, or a Collada scene in compat mode)
// and never changes during a run. Everything that changes (articulation positions, robot pose,
// observed ROI texels) lives in WorldState / CoverageState.
#include <Eigen/Geometry>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace articover {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Vec2f = Eigen::Vector2f;
using Vec3f = Eigen::Vector3f;
using Iso3 = Eigen::Isometry3d;
using AlignedBox3 = Eigen::AlignedBox3d;
using AlignedBox2 = Eigen::AlignedBox2d;

// ------------------------------------------------------------------------------------------
// Geometry
// ------------------------------------------------------------------------------------------

/// RGB in [0,1] plus an optional diffuse texture (absolute path, may be empty).
struct Material {
  std::string name;
  Vec3f diffuse{0.7f, 0.7f, 0.7f};
  std::filesystem::path texture;
};

/// A triangle mesh in the frame of the link it belongs to (the visual/collision origin is
/// already applied). indices.size() is a multiple of 3; normals and uvs are per vertex and
/// either empty or positions.size() long.
struct TriangleMesh {
  std::string name;
  std::vector<Vec3f> positions;
  std::vector<Vec3f> normals;
  std::vector<Vec2f> uvs;
  std::vector<uint32_t> indices;
  Material material;

  size_t triangle_count() const { return indices.size() / 3; }
  AlignedBox3 bounds() const;  // empty box when there are no vertices
  double area_m2() const;      // sum of triangle areas
};

/// What a piece of geometry is for.
enum class GeometryRole : uint8_t {
  kObstacle,   // ordinary scene geometry: blocks motion (if in the robot's height band) and sight
  kFloor,      // the floor: blocks sight, excluded from the occupancy pass
  kVisualOnly  // drawn, blocks sight, never an obstacle (e.g. the original's FloorProjection)
};

/// One piece of geometry attached to a link.
struct Geometry {
  int link = 0;  // index into World::links
  int mesh = 0;  // index into World::meshes (positions in the link frame)
  GeometryRole role = GeometryRole::kObstacle;
  bool collision = true;  // also used as collision geometry by the simulation
  bool visual = true;     // drawn by the renderers
};

// ------------------------------------------------------------------------------------------
// Kinematics
// ------------------------------------------------------------------------------------------

struct Link {
  std::string name;
  int parent_joint = -1;  // index into World::joints, -1 for the root link
  // Inertial properties when the source gives them (URDF <inertial>); the simulation estimates
  // missing ones from the collision geometry's bounding box (SimulationParams::density_kg_m3).
  // ({} initializers keep aggregate init like Link{"door", 0} free of missing-field warnings.)
  std::optional<double> mass_kg{};
  std::optional<Vec3> com_in_link_m{};      // centre of mass in the link frame
  std::optional<Vec3> inertia_diag_kgm2{};  // principal moments about the COM (link-frame axes)
};

enum class JointType : uint8_t { kFixed, kRevolute, kContinuous, kPrismatic, kKeyframed };

/// One keyframe of a kKeyframed joint (the original's Collada node animations): the child's
/// pose relative to the joint frame at normalised time t in [0,1].
struct Keyframe {
  double t = 0.0;
  Iso3 X_JC = Iso3::Identity();
};

/// A joint between a parent and a child link. The child's pose in the parent frame at joint
/// position q is X_PC(q) = X_PJ * Motion(q), where Motion is a rotation about `axis` by q
/// (revolute, continuous), a translation along `axis` by q (prismatic), identity (fixed), or the
/// keyframe interpolation at t = q (keyframed; q in [0,1]; linear in translation, slerp in
/// rotation).
struct Joint {
  std::string name;
  JointType type = JointType::kFixed;
  int parent_link = 0;
  int child_link = 0;
  Iso3 X_PJ = Iso3::Identity();
  Vec3 axis = Vec3::UnitX();        // unit vector in the joint frame
  double lower = 0.0;               // rad or m; continuous joints: -inf
  double upper = 0.0;               // rad or m; continuous joints: +inf
  double effort = 0.0;              // 0 = not given (URDF models often omit it)
  double velocity = 0.0;            // 0 = not given
  double default_position = 0.0;    // used when no articulated object drives the joint
  std::vector<Keyframe> keyframes;  // kKeyframed only, sorted by t

  Iso3 Motion(double q) const;
};

// ------------------------------------------------------------------------------------------
// Task description
// ------------------------------------------------------------------------------------------

/// Manipulation cost c(p_prev, p_new) = fixed + per_unit * |p_new - p_prev| when p changes,
/// 0 when it does not (the original's 0.5 + 1.0*|dp|).
struct ArticulationCost {
  double fixed = 0.5;
  double per_unit = 1.0;
  double operator()(double p_prev, double p_new) const;
};

/// An articulated object: one joint normalised to p in [0,1] (p = 0 closed, p = 1 fully open):
/// q(p) = q_closed + p * (q_open - q_closed).
struct ArticulatedObject {
  std::string name;
  int joint = 0;  // index into World::joints
  double q_closed = 0.0;
  double q_open = 0.0;
  double p0 = 0.0;  // initial position
  ArticulationCost cost;
  std::optional<Vec3> handle_in_child;  // handle position in the child link frame, if known
  std::string kind;  // free text: "door", "drawer", "sliding_door", ... (for ablations)

  double JointPosition(double p) const { return q_closed + p * (q_open - q_closed); }
};

/// A region of interest: a surface whose coverage is tracked texel by texel. The mesh lives in
/// the frame of `link`, and its uvs are *atlas* coordinates in [0,1]^2 of a texture of
/// texture_width x texture_height texels. texel_mask marks which texels belong to the ROI (an
/// automatic per-triangle atlas leaves gaps; the original's red-texture convention marks them
/// by colour). texel_count = number of set mask entries = the coverage denominator.
struct RoiSurface {
  std::string name;
  int link = 0;
  TriangleMesh mesh;
  int texture_width = 0;
  int texture_height = 0;
  std::vector<uint8_t> texel_mask;  // row-major, texture_width * texture_height, 1 = ROI texel
  int64_t texel_count = 0;
  double area_m2 = 0.0;
  double texels_per_m = 100.0;  // density used to build the atlas
};

/// A surface where the robot's camera can be placed.
struct ReachableSurface {
  enum class Kind : uint8_t { kPlane, kSphere };
  std::string name;
  Kind kind = Kind::kPlane;
  // kPlane (mobile base): the camera sits over region (x-y, world frame) at a height in
  // [z_min, z_max] (z_min == z_max for a fixed mast).
  AlignedBox2 region;
  double z_min = 1.4;
  double z_max = 1.4;
  // kSphere (arm): camera positions on a sphere around a centre.
  Vec3 center = Vec3::Zero();
  double radius = 0.0;
};

struct CameraIntrinsics {
  double fov_h_rad =
      1.0122;  // 58 deg, horizontal (the original's xfov; it wrongly used it as vertical)
  int width = 640;
  int height = 480;
  double near_m = 0.05;
  double far_m = 4.0;        // maximum sensing range
  double fov_v_rad() const;  // derived from fov_h and the aspect ratio
};

/// 2D pose of the mobile base.
struct Pose2 {
  double x = 0.0, y = 0.0, yaw = 0.0;
};

struct Robot {
  double footprint_radius_m = 0.3;
  CameraIntrinsics camera;
  double pan_min_rad = -3.14159265358979323846, pan_max_rad = 3.14159265358979323846;
  double tilt_min_rad = -1.5707963267948966, tilt_max_rad = 1.5707963267948966;
  double height_band_min_m = 0.02;  // geometry between these heights is an obstacle for the base
  double height_band_max_m = 1.8;
  Pose2 initial_pose;
};

/// A spherical panorama camera position named by the world (compat: Camera_001, Camera_002).
struct PanoramaAnchor {
  std::string name;
  int link = 0;  // moves with this link (e.g. a door)
  Vec3 position_in_link = Vec3::Zero();
};

/// Costs and utility weights of Eq. 1-2 as the world file sets them.
struct CostParams {
  double alpha = 1.0;            // per newly seen ROI texel... (see gain_per_texel)
  double gain_per_texel = 1e-4;  // the original's gainFactor: IG in texels times this
  double beta = 1.0;
  double travel_cost_per_m = 0.1;  // the original's costDistance
  double inflation_weight = 1.0;   // lambda: weight of the inflation cost in the path cost
};

/// The grid over the reachable region used by costmap, shortest paths and utility maps.
struct GridParams {
  double resolution_m = 0.05;
  double inscribed_radius_m = 0.3;    // defaults to the robot footprint radius
  double inflation_radius_m = 0.55;   // nav2 default
  double cost_scaling_factor = 10.0;  // nav2 default
};

// ------------------------------------------------------------------------------------------
// The world
// ------------------------------------------------------------------------------------------

/// What a loader noticed without failing: dropped zero-area triangles, ignored input.
struct LoadReport {
  int64_t degenerate_triangles_dropped = 0;
  std::vector<std::string> warnings;  // one line each
};

/// Automatic ROIs and articulations (docs/world-format.md, "Automatic ROIs and articulations"):
/// what the world file asks to be derived from its geometry by rendering it. A loader only
/// records the request; experiments::ResolveWorld (experiments/auto_world.h) computes the ROIs
/// and picks the articulations into a resolved copy, the world that every command which needs
/// ROIs works in.
struct AutoRequest {
  enum class Rois : uint8_t {
    kOff,       // the ROIs are the ones the file marks
    kRevealed,  // surfaces no reachable pose sees closed but some pose sees with an object open
    kVisible    // every surface some reachable pose sees in some configuration
  };
  Rois rois = Rois::kOff;
  bool all_faces = false;       // faces: all (default up: upward-facing triangles only)
  double texels_per_m = 100.0;  // atlas density of the automatic ROIs
  bool articulations = false;   // articulations: auto (World::objects are the candidates)
};

/// A movable joint that `articulations: auto` left out, and why (for `articover info`).
struct DroppedJoint {
  std::string joint;
  std::string reason;
};

/// What resolving an AutoRequest decided (empty until experiments::ResolveWorld ran).
struct AutoOutcome {
  bool resolved = false;
  std::string backend;  // the Alg. 4 backend that found the ROIs ("gles" or "cpu-raycast")
  bool cached = false;  // read from the cache rather than computed
  double wall_s = 0.0;  // of the computation (also when read from the cache)
  std::vector<DroppedJoint> dropped_joints;
};

struct World {
  std::string name;
  std::filesystem::path source;  // the file it was loaded from

  std::vector<Link> links;  // links[0] is the root ("world")
  std::vector<Joint> joints;
  std::vector<TriangleMesh> meshes;
  std::vector<Geometry> geometries;

  std::vector<RoiSurface> rois;
  std::vector<ArticulatedObject> objects;
  std::vector<ReachableSurface> reachable;
  std::vector<PanoramaAnchor> panorama_anchors;
  Robot robot;
  CostParams costs;
  GridParams grid;
  double floor_z = 0.0;
  LoadReport load_report;  // informational; never affects planning
  AutoRequest auto_request;
  AutoOutcome auto_outcome;

  int FindLink(const std::string& name) const;    // -1 if absent
  int FindJoint(const std::string& name) const;   // -1 if absent
  int FindObject(const std::string& name) const;  // -1 if absent
  int64_t TotalRoiTexels() const;
  AlignedBox3 Bounds() const;  // of all geometry at the initial state
};

// ------------------------------------------------------------------------------------------
// Mutable state
// ------------------------------------------------------------------------------------------

/// Everything about a run that moves: articulation positions p (one per World::objects entry),
/// the robot base pose and the camera's pan/tilt.
struct WorldState {
  std::vector<double> articulation;  // p in [0,1] per object
  Pose2 base;
  double camera_pan_rad = 0.0;
  double camera_tilt_rad = 0.0;
  double camera_height_m = 1.4;

  static WorldState Initial(const World& world);
};

/// Joint positions q for every joint of the world in the given state (objects drive their
/// joints, other joints stay at their default position).
std::vector<double> JointPositions(const World& world, const WorldState& state);

/// World-frame pose of every link: X_WL[i] for links[i].
std::vector<Iso3> LinkPoses(const World& world, const WorldState& state);

/// Camera pose in the world: camera frame with +X forward, +Y left, +Z up (ROS body
/// convention), at (base.x, base.y, camera_height_m), yaw = base.yaw + pan, pitch = tilt
/// (positive looks down).
Iso3 CameraPose(const WorldState& state);

/// Per-ROI observed-texel masks: the coverage state of a run.
struct CoverageState {
  std::vector<std::vector<uint8_t>> observed;  // per ROI, same layout as RoiSurface::texel_mask

  static CoverageState Empty(const World& world);
  /// Throws InputError unless there is one mask per ROI with that ROI's texel count.
  void CheckShape(const World& world) const;
  int64_t ObservedTexels() const;
  double Fraction(const World& world) const;  // observed / total ROI texels
};

}  // namespace articover
