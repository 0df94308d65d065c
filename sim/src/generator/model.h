#pragma once
// The generator's world model: links with box and cylinder shapes, joints, articulated objects,
// ROIs and the task settings the world YAML carries. Built by the furniture builders, written by
// the URDF/YAML writers and checked by the geometric checks; every world (seeded or shipped)
// goes through the same model.
//
// Furniture is built in a *cabinet frame*: x across the front (left to right seen from the
// front), y into the cabinet (y = 0 is the front plane, the front faces -y), z up from the floor.
#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace articover::gen {

constexpr double T = 0.018;           // panel thickness
constexpr double TB = 0.008;          // back panel thickness
constexpr double GAP = 0.002;         // gap around doors and drawer fronts
constexpr double TS = 0.018;          // stop strip thickness (y)
constexpr double WS = 0.02;           // stop strip width at the sides and top
constexpr double WSB = 0.01;          // stop strip height at the bottom (it shadows the ROI)
constexpr double ROI_LIFT = 0.003;    // ROI quads float this far above their surface
constexpr double ROI_MARGIN = 0.005;  // ROI quads keep this far from walls
constexpr double DENSITY = 650.0;     // kg/m^3 (particle board) for static furniture

using V3 = std::array<double, 3>;
using Cost = std::array<double, 2>;  // fixed, per unit

const std::map<std::string, std::array<double, 4>>& Colors();

/// Degrees to radians, the one conversion every builder uses (written values depend on it).
double Radians(double deg);

struct Shape {
  std::string name;
  bool box = true;  // else cylinder: size = (2r, 2r, length) along local z
  V3 center{}, size{}, rpy{};
  std::string material, role;
};

struct MLink {
  std::string name;
  std::optional<double> mass;
  std::vector<Shape> shapes;
  int joint = -1;
};

struct JointDyn {
  double effort = 0, velocity = 0, damping = 0, friction = 0;
};
constexpr JointDyn kDoorJoint{20.0, 1.5, 0.5, 0.1};
constexpr JointDyn kDrawerJoint{60.0, 0.5, 5.0, 1.0};

struct MJoint {
  std::string name, type, parent, child;
  V3 xyz{}, rpy{}, axis{1, 0, 0};
  double lower = 0, upper = 0;
  JointDyn dyn;
};

/// How a link hangs off its parent (AddLink's joint; the defaults make a fixed joint).
struct JointSpec {
  V3 xyz{}, rpy{};
  std::string type = "fixed";
  std::string name;  // empty: LINK_joint
  std::optional<double> mass;
  V3 axis{1, 0, 0};
  double lower = 0, upper = 0;
  JointDyn dyn;
};

/// An articulated object (one YAML `articulations` entry).
struct Obj {
  std::string name, joint, kind;
  Cost cost{};
  V3 handle{};
  std::string container, link;
  double yaw = 0;  // of the container (front normal (sin yaw, -cos yaw, 0))
};

struct Roi {
  std::string name, link;
  V3 center{}, size{};
  std::vector<std::string> reveal;  // objects that must open to see it (empty: plain view)
};

/// A reachable plane of the YAML: one height, or a height range.
struct Reachable {
  std::string name = "floor_area";
  std::array<double, 2> min{}, max{};
  std::optional<double> height;
  std::array<double, 2> height_range{1.2, 1.6};
};

struct Anchor {
  std::string name, link;
  V3 position{};
};

struct Model {
  std::string name;
  std::vector<MLink> links;
  std::map<std::string, int> by_name;
  std::vector<MJoint> joints;
  std::vector<Obj> objects;
  std::vector<Roi> rois;
  // Task settings of the world YAML.
  std::vector<Reachable> reachable;
  double start_x = 0, start_y = 0, start_yaw_deg = 90;
  double far_m = 4.0;
  std::vector<Anchor> anchors;
  std::vector<std::array<std::string, 2>> required_blocks;  // pairs that must be able to block

  explicit Model(std::string n);
  MLink& L(const std::string& n) { return links[size_t(by_name.at(n))]; }
  const MLink& L(const std::string& n) const { return links[size_t(by_name.at(n))]; }
  void AddLink(const std::string& name, const std::string& parent, const JointSpec& j = {});
  void Box(const std::string& link, const std::string& name, V3 lo, V3 hi,
           const std::string& material, const std::string& role = "obstacle");
  void Cyl(const std::string& link, const std::string& name, V3 center, double r, double len,
           const std::string& material, V3 rpy = {});
  const MJoint& J(const std::string& n) const;
};

}  // namespace articover::gen
