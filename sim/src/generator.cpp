// Seeded kitchen generator: a C++ port of the construction rules of scripts/gen_worlds.py
// (cabinet, add_door, add_drawer, add_stops, sliding_cabinet, floor_and_walls, table, chair,
// inertial, write_urdf, write_yaml) plus a random layout on top and the geometric checks.
#include "articover/sim/generator.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <numbers>
#include <optional>
#include <random>
#include <set>
#include <sstream>

#include "articover/core/error.h"

namespace articover {
namespace {

constexpr double T = 0.018;    // panel thickness
constexpr double TB = 0.008;   // back panel thickness
constexpr double GAP = 0.002;  // gap around doors and drawer fronts
constexpr double TS = 0.018;   // stop strip thickness (y)
constexpr double WS = 0.02;    // stop strip width at the sides and top
constexpr double WSB = 0.01;   // stop strip height at the bottom
constexpr double ROI_LIFT = 0.003;
constexpr double ROI_MARGIN = 0.005;
constexpr double DENSITY = 650.0;
constexpr double kCornerFiller = 0.05;  // L-shape: filler between the corner and the west run

using V3 = std::array<double, 3>;

const std::map<std::string, std::array<double, 4>>& Colors() {
  static const std::map<std::string, std::array<double, 4>> c = {
      {"carcass", {0.80, 0.70, 0.55, 1.0}}, {"front", {0.92, 0.92, 0.88, 1.0}},
      {"handle", {0.25, 0.25, 0.28, 1.0}},  {"appliance", {0.95, 0.95, 0.96, 1.0}},
      {"steel", {0.70, 0.72, 0.75, 1.0}},   {"glass", {0.75, 0.85, 0.92, 1.0}},
      {"rack", {0.55, 0.57, 0.62, 1.0}},    {"counter", {0.35, 0.33, 0.31, 1.0}},
      {"floor", {0.60, 0.56, 0.50, 1.0}},   {"wall", {0.90, 0.90, 0.87, 1.0}},
      {"table", {0.55, 0.40, 0.25, 1.0}},   {"chair", {0.30, 0.26, 0.22, 1.0}},
      {"dark", {0.15, 0.15, 0.17, 1.0}}};
  return c;
}

// ---------------------------------------------------------------------------------------------
// Deterministic random numbers (portable: no std distributions)
// ---------------------------------------------------------------------------------------------
class Rng {
 public:
  explicit Rng(uint64_t seed) : engine_(seed) {}
  double Uniform() { return double(engine_() >> 11) * 0x1.0p-53; }  // [0,1)
  double Uniform(double a, double b) { return a + (b - a) * Uniform(); }
  /// Uniform on a grid: a + k*step, k integer, within [a, b].
  double Grid(double a, double b, double step) {
    const int n = int(std::floor((b - a) / step + 1e-9)) + 1;
    return a + step * Index(n);
  }
  int Index(int n) { return std::min(n - 1, int(Uniform() * n)); }
  bool Chance(double p) { return Uniform() < p; }
  template <class T>
  const T& Pick(const std::vector<T>& v) {
    return v[size_t(Index(int(v.size())))];
  }

 private:
  std::mt19937_64 engine_;
};

uint64_t SplitMix(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// ---------------------------------------------------------------------------------------------
// Formatting (scripts/gen_worlds.py fmt/yf)
// ---------------------------------------------------------------------------------------------
std::string Fmt(double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.6f", v);
  std::string s = buf;
  if (s.find('.') != std::string::npos) {
    while (!s.empty() && s.back() == '0') s.pop_back();
    if (!s.empty() && s.back() == '.') s.pop_back();
  }
  if (s == "-0" || s.empty() || s == "-") return "0";
  return s;
}
std::string Fv(const V3& v) { return Fmt(v[0]) + " " + Fmt(v[1]) + " " + Fmt(v[2]); }
std::string Fv4(const std::array<double, 4>& v) {
  return Fmt(v[0]) + " " + Fmt(v[1]) + " " + Fmt(v[2]) + " " + Fmt(v[3]);
}
std::string Yf(double v) {
  std::string s = Fmt(v);
  return (s.find('.') != std::string::npos || s.find('e') != std::string::npos) ? s : s + ".0";
}
std::string Yv(const std::vector<double>& v) {
  std::string s = "[";
  for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + Yf(v[i]);
  return s + "]";
}
std::string Yv(const V3& v) { return Yv(std::vector<double>{v[0], v[1], v[2]}); }

// ---------------------------------------------------------------------------------------------
// Model (scripts/gen_worlds.py Model, Link, Joint, Obj, Roi)
// ---------------------------------------------------------------------------------------------
struct Shape {
  std::string name;
  bool box = true;  // else cylinder: size = (2r, 2r, length) along local z
  V3 center{}, size{};
  std::string material, role;
};

struct MLink {
  std::string name;
  std::optional<double> mass;
  std::vector<Shape> shapes;
  int joint = -1;
};

struct MJoint {
  std::string name, type, parent, child;
  V3 xyz{}, rpy{}, axis{1, 0, 0};
  double lower = 0, upper = 0, effort = 0, velocity = 0, damping = 0, friction = 0;
};

struct JointDyn {
  double effort, velocity, damping, friction;
};
constexpr JointDyn kDoorJoint{20.0, 1.5, 0.5, 0.1};
constexpr JointDyn kDrawerJoint{60.0, 0.5, 5.0, 1.0};

struct Obj {
  std::string name, joint, kind;
  std::array<double, 2> cost{};
  V3 handle{};
  std::string container, link;
  double yaw = 0;  // of the container (front normal (sin yaw, -cos yaw, 0))
};

struct Roi {
  std::string name, link;
  V3 center{}, size{};
  std::vector<std::string> reveal;
};

struct Model {
  std::string name;
  std::vector<MLink> links;
  std::map<std::string, int> by_name;
  std::vector<MJoint> joints;
  std::vector<Obj> objects;
  std::vector<Roi> rois;

  explicit Model(std::string n) : name(std::move(n)) {
    links.push_back({"world", std::nullopt, {}, -1});
    by_name["world"] = 0;
  }
  MLink& L(const std::string& n) { return links[size_t(by_name.at(n))]; }
  void AddLink(const std::string& name, const std::string& parent, V3 xyz = {}, V3 rpy = {},
               const std::string& jtype = "fixed", std::string jname = "",
               std::optional<double> mass = std::nullopt, V3 axis = {1, 0, 0}, double lower = 0,
               double upper = 0, JointDyn dyn = {0, 0, 0, 0}) {
    ARTICOVER_CHECK(by_name.count(name) == 0);
    by_name[name] = int(links.size());
    links.push_back({name, mass, {}, int(joints.size())});
    MJoint j;
    j.name = jname.empty() ? name + "_joint" : jname;
    j.type = jtype;
    j.parent = parent;
    j.child = name;
    j.xyz = xyz;
    j.rpy = rpy;
    j.axis = axis;
    j.lower = lower;
    j.upper = upper;
    j.effort = dyn.effort;
    j.velocity = dyn.velocity;
    j.damping = dyn.damping;
    j.friction = dyn.friction;
    joints.push_back(j);
  }
  void Box(const std::string& link, const std::string& name, V3 lo, V3 hi,
           const std::string& material, const std::string& role = "obstacle") {
    Shape s;
    s.name = name;
    for (int i = 0; i < 3; ++i) {
      s.size[i] = hi[i] - lo[i];
      s.center[i] = (hi[i] + lo[i]) / 2;
      ARTICOVER_CHECK(s.size[i] > 0);
    }
    s.material = material;
    s.role = role;
    for (const auto& o : L(link).shapes) ARTICOVER_CHECK(o.name != name);
    L(link).shapes.push_back(s);
  }
  void Cyl(const std::string& link, const std::string& name, V3 center, double r, double len,
           const std::string& material) {
    Shape s;
    s.name = name;
    s.box = false;
    s.center = center;
    s.size = {2 * r, 2 * r, len};
    s.material = material;
    s.role = "obstacle";
    L(link).shapes.push_back(s);
  }
  const MJoint& J(const std::string& n) const {
    for (const auto& j : joints)
      if (j.name == n) return j;
    ARTICOVER_CHECK(false);
    return joints[0];
  }
};

using Cost = std::array<double, 2>;
const Cost kDrawerCost{0.3, 0.5}, kDoorCost{0.5, 0.8}, kUpperCost{0.6, 0.8},
    kDishwasherCost{0.7, 1.0}, kFridgeCost{1.0, 1.5}, kSlidingCost{0.5, 1.0};

// ---------------------------------------------------------------------------------------------
// Furniture builders (cabinet frame: front plane y = 0, front faces -y)
// ---------------------------------------------------------------------------------------------
double AddStops(Model& m, const std::string& link, const std::string& pre, double xl, double xr,
                double zb, double zt, double Td, bool mullion, const std::string& mat) {
  const double y0 = Td + GAP, y1 = Td + GAP + TS;
  m.Box(link, pre + "stop_l", {xl, y0, zb}, {xl + WS, y1, zt}, mat);
  m.Box(link, pre + "stop_r", {xr - WS, y0, zb}, {xr, y1, zt}, mat);
  m.Box(link, pre + "stop_b", {xl + WS, y0, zb}, {xr - WS, y1, zb + WSB}, mat);
  m.Box(link, pre + "stop_t", {xl + WS, y0, zt - WS}, {xr - WS, y1, zt}, mat);
  if (mullion) m.Box(link, pre + "stop_m", {-WS, y0, zb + WSB}, {WS, y1, zt - WS}, mat);
  return y1;
}

V3 AddHandleBar(Model& m, const std::string& link, const std::string& name, double x, double z,
                bool vertical, double length, double depth = 0.028, double y_front = 0.0,
                double thick = 0.014) {
  V3 lo, hi;
  if (vertical) {
    lo = {x - thick / 2, y_front - depth, z - length / 2};
    hi = {x + thick / 2, y_front, z + length / 2};
  } else {
    lo = {x - length / 2, y_front - depth, z - thick / 2};
    hi = {x + length / 2, y_front, z + thick / 2};
  }
  m.Box(link, name, lo, hi, "handle");
  return {x, y_front - depth, z};
}

struct DoorSpec {
  std::string hinge = "left";
  double mass = 4.0;
  Cost cost = kDoorCost;
  std::string kind = "door";
  double upper = 1.6;
  std::string handle = "top";  // top, bottom, middle
  std::string mat = "front";
  double handle_len = 0.14, handle_depth = 0.028;
};

void AddDoor(Model& m, const std::string& cab, const std::string& oname, double xl_door,
             double xr_door, double zb, double zt, double Td, double yaw, const DoorSpec& d) {
  const double Wd = xr_door - xl_door, Hd = zt - zb - 2 * GAP;
  V3 xyz, axis;
  double x0, x1, hx;
  if (d.hinge == "left") {
    xyz = {xl_door, 0.0, zb + GAP};
    axis = {0.0, 0.0, -1.0};
    x0 = 0.0;
    x1 = Wd;
    hx = Wd - 0.045;
  } else {
    xyz = {xr_door, 0.0, zb + GAP};
    axis = {0.0, 0.0, 1.0};
    x0 = -Wd;
    x1 = 0.0;
    hx = -(Wd - 0.045);
  }
  m.AddLink(oname, cab, xyz, {}, "revolute", oname + "_hinge", d.mass, axis, 0.0, d.upper,
            kDoorJoint);
  m.Box(oname, "panel", {x0, 0.0, 0.0}, {x1, Td, Hd}, d.mat);
  const double hz = d.handle == "top" ? Hd - 0.12 : d.handle == "bottom" ? 0.12 : Hd / 2;
  const V3 handle = AddHandleBar(m, oname, "handle", hx, hz, true, d.handle_len, d.handle_depth);
  m.objects.push_back({oname, oname + "_hinge", d.kind, d.cost, handle, cab, oname, yaw});
}

void AddDrawer(Model& m, const std::string& cab, const std::string& oname, double xl, double xr,
               double zb, double zt, double depth, double travel, double mass, double yaw,
               bool roi) {
  const double h = zt - zb;
  const double CL = 0.013, TBX = 0.012, BZ = 0.01, TBOT = 0.01;
  m.AddLink(oname, cab, {0.0, 0.0, zb}, {}, "prismatic", oname + "_slide", mass, {0.0, -1.0, 0.0},
            0.0, travel, kDrawerJoint);
  m.Box(oname, "front", {xl + GAP, 0.0, GAP}, {xr - GAP, T, h - GAP}, "front");
  const double top = h - 0.04;
  const double bx0 = xl + CL, bx1 = xr - CL, by0 = T, by1 = T + depth;
  m.Box(oname, "side_l", {bx0, by0, BZ}, {bx0 + TBX, by1, top}, "carcass");
  m.Box(oname, "side_r", {bx1 - TBX, by0, BZ}, {bx1, by1, top}, "carcass");
  m.Box(oname, "back", {bx0 + TBX, by1 - TBX, BZ}, {bx1 - TBX, by1, top}, "carcass");
  m.Box(oname, "bottom", {bx0 + TBX, by0, BZ}, {bx1 - TBX, by1 - TBX, BZ + TBOT}, "carcass");
  const double hz = h - std::min(0.07, h / 2);
  const V3 handle =
      AddHandleBar(m, oname, "handle", 0.0, hz, false, std::min(0.2, 0.5 * (xr - xl)));
  m.objects.push_back({oname, oname + "_slide", "drawer", kDrawerCost, handle, cab, oname, yaw});
  if (roi) {
    const double x0 = bx0 + TBX + ROI_MARGIN, x1 = bx1 - TBX - ROI_MARGIN;
    const double y0 = by0 + ROI_MARGIN, y1 = by1 - TBX - ROI_MARGIN;
    m.rois.push_back({oname + "_bottom",
                      oname,
                      {(x0 + x1) / 2, (y0 + y1) / 2, BZ + TBOT + ROI_LIFT},
                      {x1 - x0, y1 - y0, 0.0},
                      {oname}});
  }
}

struct Section {
  std::string type;          // door, double, drawer, dishwasher, panel
  double h = 0.0;            // 0 = share the rest
  std::string name, name_r;  // double: name = left door, name_r = right door
  DoorSpec door;
  std::vector<double> shelves;
  bool roi = true, shelf_roi = true;
  double Td = T, shelf_t = T;
  std::string shelf_mat;  // empty = carcass material
  double depth = 0.45, travel = 0.45, mass = 4.0;
};

void Cabinet(Model& m, const std::string& name, V3 xyz, double yaw_deg, double W, double D,
             double H, double z0, const std::vector<Section>& sections, double Tc = T,
             bool plinth = true, const std::string& c = "carcass") {
  const double yaw = yaw_deg * std::numbers::pi / 180.0;
  m.AddLink(name, "world", xyz, {0.0, 0.0, yaw});
  m.Box(name, "side_l", {-W / 2, 0.0, z0}, {-W / 2 + Tc, D, z0 + H}, c);
  m.Box(name, "side_r", {W / 2 - Tc, 0.0, z0}, {W / 2, D, z0 + H}, c);
  m.Box(name, "bottom", {-W / 2 + Tc, 0.0, z0}, {W / 2 - Tc, D, z0 + Tc}, c);
  m.Box(name, "top", {-W / 2 + Tc, 0.0, z0 + H - Tc}, {W / 2 - Tc, D, z0 + H}, c);
  m.Box(name, "back", {-W / 2 + Tc, D - TB, z0 + Tc}, {W / 2 - Tc, D, z0 + H - Tc}, c);
  if (plinth && z0 > 0.0) m.Box(name, "plinth", {-W / 2, 0.06, 0.0}, {W / 2, D - 0.02, z0}, "dark");
  const double xl = -W / 2 + Tc, xr = W / 2 - Tc;
  const double zi0 = z0 + Tc, zi1 = z0 + H - Tc;
  const size_t n = sections.size();
  const double avail = zi1 - zi0 - double(n - 1) * T;
  double fixed = 0;
  int nfree = 0;
  for (const auto& s : sections) {
    if (s.h > 0)
      fixed += s.h;
    else
      ++nfree;
  }
  const double free_h = nfree ? (avail - fixed) / nfree : 0.0;
  ARTICOVER_CHECK(nfree || std::abs(avail - fixed) < 1e-9);
  double z = zi0;
  for (size_t k = 0; k < n; ++k) {
    const Section& s = sections[k];
    const double h = s.h > 0 ? s.h : free_h;
    const double zb = z, zt = z + h;
    if (k < n - 1)
      m.Box(name, "divider_" + std::to_string(k), {xl, 0.0, zt}, {xr, D - TB, zt + T}, c);
    z = zt + T;
    const std::string pre = "s" + std::to_string(k) + "_";
    const std::string rpre = n == 1 ? "" : pre;
    if (s.type == "door" || s.type == "double" || s.type == "dishwasher") {
      const double Td = s.Td;
      const double ys = AddStops(m, name, pre, xl, xr, zb, zt, Td, s.type == "double", c);
      std::vector<std::string> reveal;
      if (s.type == "door") {
        AddDoor(m, name, s.name, xl + GAP, xr - GAP, zb, zt, Td, yaw, s.door);
        reveal.push_back(s.name);
      } else if (s.type == "double") {
        DoorSpec l = s.door, r = s.door;
        l.hinge = "left";
        r.hinge = "right";
        AddDoor(m, name, s.name, xl + GAP, -GAP / 2, zb, zt, Td, yaw, l);
        AddDoor(m, name, s.name_r, GAP / 2, xr - GAP, zb, zt, Td, yaw, r);
        reveal = {s.name, s.name_r};
      } else {  // dishwasher: door hinged at its bottom edge about +x
        const std::string& oname = s.name;
        const double Wd = xr - xl - 2 * GAP, Hd = zt - zb - 2 * GAP;
        m.AddLink(oname, name, {0.0, 0.0, zb + GAP}, {}, "revolute", oname + "_hinge", s.mass,
                  {1.0, 0.0, 0.0}, 0.0, s.door.upper, kDoorJoint);
        m.Box(oname, "panel", {-Wd / 2, 0.0, 0.0}, {Wd / 2, Td, Hd}, "appliance");
        const V3 handle = AddHandleBar(m, oname, "handle", 0.0, Hd - 0.05, false, 0.4);
        m.objects.push_back(
            {oname, oname + "_hinge", "dishwasher", kDishwasherCost, handle, name, oname, yaw});
        reveal = {oname};
        const double rz = zb + 0.12;
        const double ry0 = ys + 0.03, ry1 = D - TB - 0.03;
        m.Box(name, pre + "rail_l", {xl, ry0, rz - 0.01}, {xl + 0.035, ry1, rz}, "rack");
        m.Box(name, pre + "rail_r", {xr - 0.035, ry0, rz - 0.01}, {xr, ry1, rz}, "rack");
        m.Box(name, pre + "rack", {xl + 0.03, ry0, rz}, {xr - 0.03, ry1, rz + 0.008}, "rack");
        if (s.roi) {
          const double x0 = xl + 0.03 + ROI_MARGIN, x1 = xr - 0.03 - ROI_MARGIN;
          const double y0 = ry0 + ROI_MARGIN, y1 = ry1 - ROI_MARGIN;
          m.rois.push_back({name + "_rack",
                            name,
                            {(x0 + x1) / 2, (y0 + y1) / 2, rz + 0.008 + ROI_LIFT},
                            {x1 - x0, y1 - y0, 0.0},
                            reveal});
        }
      }
      const double sy0 = ys + 0.02;
      for (size_t i = 0; i < s.shelves.size(); ++i) {
        const double zs = zb + s.shelves[i];
        m.Box(name, pre + "shelf_" + std::to_string(i), {xl, sy0, zs}, {xr, D - TB, zs + s.shelf_t},
              s.shelf_mat.empty() ? c : s.shelf_mat);
        if (s.shelf_roi && s.roi) {
          const double x0 = xl + ROI_MARGIN, x1 = xr - ROI_MARGIN;
          const double y0 = sy0 + ROI_MARGIN, y1 = D - TB - ROI_MARGIN;
          m.rois.push_back({name + "_" + rpre + "shelf_" + std::to_string(i),
                            name,
                            {(x0 + x1) / 2, (y0 + y1) / 2, zs + s.shelf_t + ROI_LIFT},
                            {x1 - x0, y1 - y0, 0.0},
                            reveal});
        }
      }
      if (s.roi && s.type != "dishwasher") {
        const double x0 = xl + ROI_MARGIN, x1 = xr - ROI_MARGIN;
        const double y0 = ys + ROI_MARGIN, y1 = D - TB - ROI_MARGIN;
        m.rois.push_back({name + "_" + rpre + "bottom",
                          name,
                          {(x0 + x1) / 2, (y0 + y1) / 2, zb + ROI_LIFT},
                          {x1 - x0, y1 - y0, 0.0},
                          reveal});
      }
    } else if (s.type == "drawer") {
      AddDrawer(m, name, s.name, xl, xr, zb, zt, s.depth, s.travel, s.mass, yaw, s.roi);
    } else if (s.type == "panel") {
      m.Box(name, pre + "panel", {xl, 0.0, zb}, {xr, T, zt}, "front");
    }
  }
}

void SlidingCabinet(Model& m, const std::string& name, V3 xyz, double yaw_deg, double W, double D,
                    double H, double z0, const std::vector<double>& shelves,
                    const std::string& oname, double mass, bool roi) {
  const double yaw = yaw_deg * std::numbers::pi / 180.0;
  m.AddLink(name, "world", xyz, {0.0, 0.0, yaw});
  const std::string c = "carcass";
  const double Td = T;
  const double yf = -(GAP + Td);
  m.Box(name, "side_l", {-W / 2, 0.0, z0}, {-W / 2 + T, D, z0 + H}, c);
  m.Box(name, "jamb_l", {-W / 2, yf, z0}, {-W / 2 + T, 0.0, z0 + H}, c);
  m.Box(name, "side_r", {W / 2 - T, 0.0, z0}, {W / 2, D, z0 + H}, c);
  m.Box(name, "bottom", {-W / 2 + T, yf, z0}, {W / 2 - T, D, z0 + T}, c);
  m.Box(name, "top", {-W / 2 + T, yf, z0 + H - T}, {W / 2 - T, D, z0 + H}, c);
  m.Box(name, "back", {-W / 2 + T, D - TB, z0 + T}, {W / 2 - T, D, z0 + H - T}, c);
  const double xl = -W / 2 + T, xr = W / 2 - T, zb = z0 + T, zt = z0 + H - T;
  const double y0 = 0.0, y1 = TS;
  m.Box(name, "stop_l", {xl, y0, zb}, {xl + WS, y1, zt}, c);
  m.Box(name, "stop_r", {xr - WS, y0, zb + WSB}, {xr, y1, zt - WS}, c);
  m.Box(name, "stop_b", {xl + WS, y0, zb}, {xr, y1, zb + WSB}, c);
  m.Box(name, "stop_t", {xl + WS, y0, zt - WS}, {xr, y1, zt}, c);
  const double travel = xr - xl;
  m.AddLink(oname, name, {}, {}, "prismatic", oname + "_slide", mass, {1.0, 0.0, 0.0}, 0.0, travel,
            kDrawerJoint);
  const double WC = 0.02, DC = 0.03;
  const double dx0 = xl + GAP, dx1 = W / 2 + GAP + WC;
  m.Box(oname, "panel", {dx0, yf, zb + GAP}, {dx1, -GAP, zt - GAP}, "front");
  m.Box(oname, "cleat", {W / 2 + GAP, -GAP, z0 + GAP}, {dx1, DC, z0 + H}, "front");
  const V3 handle = AddHandleBar(m, oname, "handle", dx0 + 0.05, (zb + zt) / 2, true,
                                 std::min(0.3, 0.4 * H), 0.028, yf);
  m.objects.push_back(
      {oname, oname + "_slide", "sliding_door", kSlidingCost, handle, name, oname, yaw});
  const double sy0 = y1 + 0.02;
  for (size_t i = 0; i < shelves.size(); ++i) {
    const double zs = shelves[i];
    m.Box(name, "shelf_" + std::to_string(i), {xl, sy0, zs}, {xr, D - TB, zs + T}, c);
    if (roi) {
      const double x0 = xl + ROI_MARGIN, x1 = xr - ROI_MARGIN, ya = sy0 + ROI_MARGIN,
                   yb = D - TB - ROI_MARGIN;
      m.rois.push_back({name + "_shelf_" + std::to_string(i),
                        name,
                        {(x0 + x1) / 2, (ya + yb) / 2, zs + T + ROI_LIFT},
                        {x1 - x0, yb - ya, 0.0},
                        {oname}});
    }
  }
  if (roi) {
    const double x0 = xl + ROI_MARGIN, x1 = xr - ROI_MARGIN, ya = y1 + ROI_MARGIN,
                 yb = D - TB - ROI_MARGIN;
    m.rois.push_back({name + "_bottom",
                      name,
                      {(x0 + x1) / 2, (ya + yb) / 2, zb + ROI_LIFT},
                      {x1 - x0, yb - ya, 0.0},
                      {oname}});
  }
}

struct WallGap {
  char side;
  double a, b;
};

void FloorAndWalls(Model& m, double x0, double y0, double x1, double y1,
                   const std::vector<WallGap>& gaps, double height = 2.5, double thick = 0.1) {
  m.AddLink("floor", "world");
  m.Box("floor", "slab", {x0 - thick, y0 - thick, -0.02}, {x1 + thick, y1 + thick, 0.0}, "floor",
        "floor");
  m.AddLink("walls", "world");
  const std::vector<std::pair<char, std::array<double, 2>>> spans = {
      {'S', {x0 - thick, x1 + thick}},
      {'N', {x0 - thick, x1 + thick}},
      {'W', {y0, y1}},
      {'E', {y0, y1}}};
  for (const auto& [side, span] : spans) {
    std::vector<std::array<double, 2>> cuts;
    for (const auto& g : gaps)
      if (g.side == side) cuts.push_back({g.a, g.b});
    std::sort(cuts.begin(), cuts.end());
    std::vector<std::array<double, 2>> pieces;
    double cur = span[0];
    for (const auto& c : cuts) {
      pieces.push_back({cur, c[0]});
      cur = c[1];
    }
    pieces.push_back({cur, span[1]});
    for (size_t i = 0; i < pieces.size(); ++i) {
      const double pa = pieces[i][0], pb = pieces[i][1];
      if (pb - pa < 1e-6) continue;
      const std::string nm = std::string("wall_") + side + std::to_string(i);
      if (side == 'S')
        m.Box("walls", nm, {pa, y0 - thick, 0.0}, {pb, y0, height}, "wall", "wall");
      else if (side == 'N')
        m.Box("walls", nm, {pa, y1, 0.0}, {pb, y1 + thick, height}, "wall", "wall");
      else if (side == 'W')
        m.Box("walls", nm, {x0 - thick, pa, 0.0}, {x0, pb, height}, "wall", "wall");
      else
        m.Box("walls", nm, {x1, pa, 0.0}, {x1 + thick, pb, height}, "wall", "wall");
    }
  }
}

void Table(Model& m, const std::string& name, double cx, double cy, double sx, double sy,
           double height = 0.75, double top_t = 0.03, double leg_r = 0.025) {
  m.AddLink(name, "world", {cx, cy, 0.0});
  m.Box(name, "top", {-sx / 2, -sy / 2, height - top_t}, {sx / 2, sy / 2, height}, "table");
  const int sgn[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
  for (int i = 0; i < 4; ++i) {
    m.Cyl(name, "leg_" + std::to_string(i),
          {sgn[i][0] * (sx / 2 - 0.06), sgn[i][1] * (sy / 2 - 0.06), (height - top_t) / 2}, leg_r,
          height - top_t, "table");
  }
}

void Chair(Model& m, const std::string& name, double cx, double cy, double yaw_deg,
           double seat = 0.42, double seat_h = 0.45, double back_h = 0.9) {
  m.AddLink(name, "world", {cx, cy, 0.0}, {0.0, 0.0, yaw_deg * std::numbers::pi / 180.0});
  const double s = seat / 2;
  m.Box(name, "seat", {-s, -s, seat_h - 0.03}, {s, s, seat_h}, "chair");
  m.Box(name, "back", {-s, s - 0.03, seat_h}, {s, s, back_h}, "chair");
  const int sgn[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
  for (int i = 0; i < 4; ++i) {
    const double x = sgn[i][0] * (s - 0.02), y = sgn[i][1] * (s - 0.02);
    m.Box(name, "leg_" + std::to_string(i), {x - 0.015, y - 0.015, 0.0},
          {x + 0.015, y + 0.015, seat_h - 0.03}, "chair");
  }
}

// ---------------------------------------------------------------------------------------------
// Writers (write_urdf, write_yaml)
// ---------------------------------------------------------------------------------------------
double Volume(const Shape& s) {
  if (s.box) return s.size[0] * s.size[1] * s.size[2];
  const double r = s.size[0] / 2;
  return std::numbers::pi * r * r * s.size[2];
}

// Mass, centre of mass and inertia tensor (all shapes axis-aligned in their link: rpy = 0).
void Inertial(const MLink& link, double& M, V3& com, double I[3][3]) {
  double vol = 0;
  for (const auto& s : link.shapes) vol += Volume(s);
  M = link.mass ? *link.mass : std::max(0.1, DENSITY * vol);
  com = {0, 0, 0};
  for (const auto& s : link.shapes)
    for (int k = 0; k < 3; ++k) com[k] += s.center[k] * (Volume(s) / vol);
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) I[a][b] = 0;
  for (const auto& s : link.shapes) {
    const double mi = M * Volume(s) / vol;
    const double sx = s.size[0], sy = s.size[1], sz = s.size[2];
    V3 d;
    if (s.box) {
      d = {mi * (sy * sy + sz * sz) / 12, mi * (sx * sx + sz * sz) / 12,
           mi * (sx * sx + sy * sy) / 12};
    } else {
      const double r = sx / 2, L = sz;
      d = {mi * (3 * r * r + L * L) / 12, mi * (3 * r * r + L * L) / 12, mi * r * r / 2};
    }
    const V3 dv = {s.center[0] - com[0], s.center[1] - com[1], s.center[2] - com[2]};
    const double dd = dv[0] * dv[0] + dv[1] * dv[1] + dv[2] * dv[2];
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        I[a][b] += (a == b ? d[a] : 0.0) + mi * ((a == b ? dd : 0.0) - dv[a] * dv[b]);
  }
}

std::string WriteUrdf(const Model& m, const std::string& header) {
  std::ostringstream o;
  o << "<?xml version=\"1.0\"?>\n<!-- " << header << " -->\n<robot name=\"" << m.name << "\">\n";
  std::set<std::string> used;
  for (const auto& l : m.links)
    for (const auto& s : l.shapes) used.insert(s.material);
  for (const auto& mat : used)
    o << "  <material name=\"" << mat << "\"><color rgba=\"" << Fv4(Colors().at(mat))
      << "\"/></material>\n";
  for (const auto& link : m.links) {
    if (link.name == "world") {
      o << "  <link name=\"world\"/>\n";
      continue;
    }
    o << "  <link name=\"" << link.name << "\">\n";
    double M, I[3][3];
    V3 com;
    Inertial(link, M, com, I);
    o << "    <inertial><origin xyz=\"" << Fv(com) << "\" rpy=\"0 0 0\"/><mass value=\"" << Fmt(M)
      << "\"/>\n";
    o << "      <inertia ixx=\"" << Fmt(I[0][0]) << "\" ixy=\"" << Fmt(I[0][1]) << "\" ixz=\""
      << Fmt(I[0][2]) << "\" iyy=\"" << Fmt(I[1][1]) << "\" iyz=\"" << Fmt(I[1][2]) << "\" izz=\""
      << Fmt(I[2][2]) << "\"/></inertial>\n";
    for (const auto& s : link.shapes) {
      const std::string g = s.box ? "<box size=\"" + Fv(s.size) + "\"/>"
                                  : "<cylinder radius=\"" + Fmt(s.size[0] / 2) + "\" length=\"" +
                                        Fmt(s.size[2]) + "\"/>";
      const std::string org = "<origin xyz=\"" + Fv(s.center) + "\" rpy=\"0 0 0\"/>";
      o << "    <visual name=\"" << s.name << "\">" << org << "<geometry>" << g
        << "</geometry><material name=\"" << s.material << "\"/></visual>\n";
      o << "    <collision name=\"" << s.name << "\">" << org << "<geometry>" << g
        << "</geometry></collision>\n";
    }
    o << "  </link>\n";
  }
  for (const auto& j : m.joints) {
    o << "  <joint name=\"" << j.name << "\" type=\"" << j.type << "\">\n";
    o << "    <parent link=\"" << j.parent << "\"/><child link=\"" << j.child << "\"/>\n";
    o << "    <origin xyz=\"" << Fv(j.xyz) << "\" rpy=\"" << Fv(j.rpy) << "\"/>\n";
    if (j.type != "fixed") {
      o << "    <axis xyz=\"" << Fv(j.axis) << "\"/>\n";
      o << "    <limit lower=\"" << Fmt(j.lower) << "\" upper=\"" << Fmt(j.upper) << "\" effort=\""
        << Fmt(j.effort) << "\" velocity=\"" << Fmt(j.velocity) << "\"/>\n";
      o << "    <dynamics damping=\"" << Fmt(j.damping) << "\" friction=\"" << Fmt(j.friction)
        << "\"/>\n";
    }
    o << "  </joint>\n";
  }
  o << "</robot>\n";
  return o.str();
}

struct Scene {
  Model m{"kitchen"};
  double rx = 5, ry = 4;
  Pose2 start;  // yaw in radians
  double start_yaw_deg = 90;
  std::string layout;
  std::vector<GeneratedModule> modules;
};

std::string WriteYaml(const Scene& sc, const std::string& header) {
  const Model& m = sc.m;
  std::ostringstream o;
  o << "# " << header << "\n# Schema: docs/world-format.md. Z-up, metres.\n";
  o << "name: " << m.name << "\nurdf: kitchen.urdf\nfloor_z_m: 0.0\nfloor_links: [floor]\n\n";
  o << "roi:\n  texels_per_m: 100.0\n  surfaces:\n";
  for (const auto& r : m.rois) {
    o << "    - name: " << r.name << "\n      link: " << r.link
      << "\n      box: {center_m: " << Yv(r.center) << ", size_m: " << Yv(r.size)
      << "}\n      faces: [+z]\n";
  }
  o << "\narticulations:\n";
  for (const auto& ob : m.objects) {
    const MJoint& j = m.J(ob.joint);
    o << "  - name: " << ob.name << "\n    joint: " << ob.joint << "\n    kind: " << ob.kind
      << "\n    closed: " << Yf(j.lower) << "\n    open: " << Yf(j.upper)
      << "\n    initial: 0.0\n    cost: {fixed: " << Yf(ob.cost[0])
      << ", per_unit: " << Yf(ob.cost[1]) << "}\n    handle_m: " << Yv(ob.handle) << "\n";
  }
  o << "\nreachable:\n  - name: floor_area\n    type: plane\n    min_m: [0.0, 0.0]\n    max_m: "
    << Yv(std::vector<double>{sc.rx, sc.ry}) << "\n    height_range_m: [1.2, 1.6]\n";
  o << "\nrobot:\n  footprint_radius_m: 0.3\n  height_band_m: [0.02, 1.8]\n"
    << "  initial_pose: {x_m: " << Yf(sc.start.x) << ", y_m: " << Yf(sc.start.y)
    << ", yaw_deg: " << Yf(sc.start_yaw_deg) << "}\n"
    << "  camera:\n    fov_h_deg: 58.0\n    width_px: 640\n    height_px: 480\n"
    << "    near_m: 0.05\n    far_m: 4.0\n    pan_deg: [-180.0, 180.0]\n"
    << "    tilt_deg: [-90.0, 90.0]\n";
  o << "\n# gain_per_texel: as in the shipped worlds (worlds/README.md, Costs).\n"
    << "costs:\n  alpha: 1.0\n  gain_per_texel: 1.0e-3\n  beta: 1.0\n"
    << "  travel_cost_per_m: 0.1\n  inflation_weight: 1.0\n\n"
    << "grid:\n  resolution_m: 0.05\n  inscribed_radius_m: 0.3\n  inflation_radius_m: 0.55\n"
    << "  cost_scaling_factor: 10.0\n";
  return o.str();
}

// ---------------------------------------------------------------------------------------------
// Geometric checks (scripts/gen_worlds.py check(): 1, 2 and 4)
// ---------------------------------------------------------------------------------------------
struct Obb {
  Eigen::Vector3d c;
  Eigen::Matrix3d ax;  // columns: unit axes
  Eigen::Vector3d h;
  Eigen::Vector3d lo, hi;
  int link;
  std::string name, role;
};

Eigen::Isometry3d JointOrigin(const MJoint& j) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(j.xyz[0], j.xyz[1], j.xyz[2]);
  X.linear() = (Eigen::AngleAxisd(j.rpy[2], Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(j.rpy[1], Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(j.rpy[0], Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  return X;
}

std::vector<Obb> WorldBoxes(const Model& m, const std::map<std::string, double>& p,
                            int only_link = -1) {
  std::vector<Eigen::Isometry3d> pose(m.links.size(), Eigen::Isometry3d::Identity());
  std::map<std::string, double> q;
  for (const auto& o : m.objects) {
    const MJoint& j = m.J(o.joint);
    auto it = p.find(o.name);
    q[j.name] = j.lower + (it == p.end() ? 0.0 : it->second) * (j.upper - j.lower);
  }
  for (const auto& j : m.joints) {  // parent-first
    Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
    const double v = q.count(j.name) ? q[j.name] : 0.0;
    const Eigen::Vector3d axis(j.axis[0], j.axis[1], j.axis[2]);
    if (j.type == "revolute") motion.linear() = Eigen::AngleAxisd(v, axis).toRotationMatrix();
    if (j.type == "prismatic") motion.translation() = axis * v;
    pose[size_t(m.by_name.at(j.child))] =
        pose[size_t(m.by_name.at(j.parent))] * JointOrigin(j) * motion;
  }
  std::vector<Obb> out;
  for (size_t li = 0; li < m.links.size(); ++li) {
    if (only_link >= 0 && int(li) != only_link) continue;
    for (const auto& s : m.links[li].shapes) {
      Obb b;
      b.c = pose[li] * Eigen::Vector3d(s.center[0], s.center[1], s.center[2]);
      b.ax = pose[li].linear();
      b.h = Eigen::Vector3d(s.size[0], s.size[1], s.size[2]) * 0.5;
      const Eigen::Vector3d ext = b.ax.cwiseAbs() * b.h;
      b.lo = b.c - ext;
      b.hi = b.c + ext;
      b.link = int(li);
      b.name = s.name;
      b.role = s.role;
      out.push_back(b);
    }
  }
  return out;
}

bool AabbOverlap(const Obb& a, const Obb& b, double margin) {
  for (int k = 0; k < 3; ++k)
    if (a.lo[k] - margin > b.hi[k] + margin || b.lo[k] - margin > a.hi[k] + margin) return false;
  return true;
}

// Separating axis test (Ericson, RTCD 4.4.1), both boxes grown by margin.
bool ObbOverlap(const Obb& a, const Obb& b, double margin) {
  const Eigen::Vector3d ha = a.h.array() + margin, hb = b.h.array() + margin;
  const Eigen::Matrix3d R = a.ax.transpose() * b.ax;
  const Eigen::Matrix3d AR = R.cwiseAbs().array() + 1e-9;
  const Eigen::Vector3d t = a.ax.transpose() * (b.c - a.c);
  for (int i = 0; i < 3; ++i)
    if (std::abs(t[i]) > ha[i] + hb.dot(AR.row(i))) return false;
  for (int j = 0; j < 3; ++j)
    if (std::abs(t.dot(R.col(j))) > ha.dot(AR.col(j)) + hb[j]) return false;
  for (int i = 0; i < 3; ++i) {
    const int i1 = (i + 1) % 3, i2 = (i + 2) % 3;
    for (int j = 0; j < 3; ++j) {
      const int j1 = (j + 1) % 3, j2 = (j + 2) % 3;
      const double ra = ha[i1] * AR(i2, j) + ha[i2] * AR(i1, j);
      const double rb = hb[j1] * AR(i, j2) + hb[j2] * AR(i, j1);
      if (std::abs(t[i2] * R(i1, j) - t[i1] * R(i2, j)) > ra + rb) return false;
    }
  }
  return true;
}

double FootprintClearance(const std::vector<Obb>& boxes, double x, double y) {
  double best = 1e9;
  for (const auto& b : boxes) {
    if (b.role == "floor" || b.hi[2] < 0.02 || b.lo[2] > 1.8) continue;
    const double dx = std::max({b.lo[0] - x, 0.0, x - b.hi[0]});
    const double dy = std::max({b.lo[1] - y, 0.0, y - b.hi[1]});
    best = std::min(best, std::sqrt(dx * dx + dy * dy));
  }
  return best;
}

std::vector<std::string> CheckModel(const Scene& sc) {
  const Model& m = sc.m;
  std::vector<std::string> errors;
  std::set<int> moving;
  for (const auto& o : m.objects) moving.insert(m.by_name.at(o.link));
  const std::vector<Obb> closed = WorldBoxes(m, {});
  // 1. closed parts keep >= 1.8 mm from everything else
  for (const auto& a : closed) {
    if (!moving.count(a.link)) continue;
    for (const auto& b : closed) {
      if (b.link == a.link || (moving.count(b.link) && b.link < a.link)) continue;
      if (AabbOverlap(a, b, 0.0009) && ObbOverlap(a, b, 0.0009)) {
        errors.push_back("closed: " + m.links[size_t(a.link)].name + "/" + a.name +
                         " within 1.8 mm of " + m.links[size_t(b.link)].name + "/" + b.name);
      }
    }
  }
  // 2. each object opens fully (others closed) without touching anything; outward motion
  for (const auto& o : m.objects) {
    const int link = m.by_name.at(o.link);
    Eigen::Vector3d c0 = Eigen::Vector3d::Zero(), c1 = c0;
    bool hit = false;
    for (int k = 0; k <= 20 && !hit; ++k) {
      const std::vector<Obb> mine = WorldBoxes(m, {{o.name, k / 20.0}}, link);
      for (const auto& a : mine) {
        for (const auto& b : closed) {
          if (b.link == link) continue;
          if (AabbOverlap(a, b, 0.0002) && ObbOverlap(a, b, 0.0002)) {
            char buf[32];
            std::snprintf(buf, sizeof(buf), "%.2f", k / 20.0);
            errors.push_back(o.name + " at p=" + buf + " touches " + m.links[size_t(b.link)].name +
                             "/" + b.name);
            hit = true;
            break;
          }
        }
        if (hit) break;
      }
      if (k == 0) c0 = mine[0].c;
      c1 = mine[0].c;
    }
    if (hit) continue;
    const Eigen::Vector3d n(std::sin(o.yaw), -std::cos(o.yaw), 0.0);
    const Eigen::Vector3d disp = c1 - c0;
    if (o.kind == "sliding_door") {
      if (disp.norm() < 0.3) errors.push_back(o.name + ": slides only " + Fmt(disp.norm()) + " m");
    } else if (disp.dot(n) <= 0.05) {
      errors.push_back(o.name + ": does not open outwards");
    }
  }
  // 4. initial pose
  if (FootprintClearance(closed, sc.start.x, sc.start.y) < 0.3)
    errors.push_back("initial pose within 0.3 m of an obstacle");
  // counts the task asks for
  std::set<std::string> kinds;
  for (const auto& o : m.objects) kinds.insert(o.kind);
  int inside = 0;
  for (const auto& r : m.rois) inside += r.reveal.empty() ? 0 : 1;
  if (m.objects.size() < 10) errors.push_back("fewer than 10 articulated objects");
  if (kinds.size() < 3) errors.push_back("fewer than 3 kinds of articulated objects");
  if (inside < 1) errors.push_back("no ROI inside a container");
  return errors;
}

// ---------------------------------------------------------------------------------------------
// Layout
// ---------------------------------------------------------------------------------------------
// A row of base (or wall) modules along a wall. Positions s run along the row; `dir` is the
// world direction of increasing s; the cabinet's +x axis is `cab_x` (+1: along dir, -1: against).
struct ModulePlan {
  std::string type;  // door, double, drawers, dishwasher, corner
  double width = 0.6;
  int drawers = 0;
  std::vector<bool> roi;                  // per container in the module
  bool free_lo = false, free_hi = false;  // neighbour along -s / +s is an ordinary module
};

std::vector<ModulePlan> PlanRow(Rng& rng, double length, bool& dishwasher_used, bool upper) {
  std::vector<ModulePlan> row;
  double left = length;
  const std::vector<double> narrow = {0.4, 0.45, 0.5, 0.6};
  while (left >= 0.4 - 1e-9) {
    ModulePlan p;
    if (upper) {
      p.type = "door";
      std::vector<double> w;
      for (double v : {0.4, 0.5, 0.6})
        if (v <= left + 1e-9) w.push_back(v);
      p.width = rng.Pick(w);
    } else {
      const double u = rng.Uniform();
      if (!dishwasher_used && left >= 0.6 - 1e-9 && u < 0.15) {
        p.type = "dishwasher";
        p.width = 0.6;
        dishwasher_used = true;
      } else if (left >= 0.8 - 1e-9 && u < 0.3) {
        p.type = "double";
        std::vector<double> w;
        for (double v : {0.8, 0.9, 1.0})
          if (v <= left + 1e-9) w.push_back(v);
        p.width = rng.Pick(w);
      } else {
        p.type = u < 0.65 ? "drawers" : "door";
        std::vector<double> w;
        for (double v : narrow)
          if (v <= left + 1e-9) w.push_back(v);
        p.width = rng.Pick(w);
        if (p.type == "drawers") p.drawers = 2 + rng.Index(3);
      }
    }
    left -= p.width;
    row.push_back(p);
  }
  for (size_t i = 0; i < row.size(); ++i) {
    row[i].free_lo = i > 0;
    row[i].free_hi = i + 1 < row.size();
  }
  return row;
}

double RowLength(const std::vector<ModulePlan>& row) {
  double s = 0;
  for (const auto& p : row) s += p.width;
  return s;
}

struct Builder {
  Scene& sc;
  Rng& rng;
  std::map<std::string, int> type_count;

  std::string NextName(const std::string& type) {
    return type + "_" + std::to_string(++type_count[type]);
  }

  // Places a module at row position s (centre) of row `row` (N, W, S).
  void Place(char row, double s, double depth, V3& xyz, double& yaw_deg) const {
    if (row == 'N') {
      xyz = {s, sc.ry - depth, 0.0};
      yaw_deg = 0.0;
    } else if (row == 'W') {
      xyz = {depth, s, 0.0};
      yaw_deg = 90.0;
    } else {  // S
      xyz = {s, depth, 0.0};
      yaw_deg = 180.0;
    }
  }

  // Builds a base (upper = false) or wall row. s0: row start; sign: +1 if the row runs towards
  // increasing world coordinate, -1 otherwise. cab_x_along: whether the cabinet's +x points
  // along the row direction.
  void BuildRow(char row, double s0, int sign, const std::vector<ModulePlan>& plans, bool upper) {
    double s = s0;
    // The cabinet's +x runs along +world x (N), +world y (W), -world x (S).
    const int cab_x = row == 'N' ? 1 : row == 'W' ? 1 : -1;
    const bool along = cab_x * sign > 0;  // cabinet +x along the row direction
    for (const auto& p : plans) {
      const double centre = s + sign * p.width / 2;
      s += sign * p.width;
      // free on the cabinet's -x / +x side
      const bool free_xl = along ? p.free_lo : p.free_hi;
      const bool free_xr = along ? p.free_hi : p.free_lo;
      const double depth = upper ? 0.35 : 0.6;
      V3 xyz;
      double yaw;
      Place(row, centre, depth, xyz, yaw);
      GeneratedModule gm;
      gm.type = upper ? "wall_" + p.type : p.type;
      gm.width_m = p.width;
      const size_t obj0 = sc.m.objects.size(), roi0 = sc.m.rois.size();
      const double W = p.width;
      if (upper) {
        gm.name = NextName("upper");
        Section sec;
        sec.type = "door";
        sec.name = gm.name + "_door";
        sec.shelves = {0.33};
        sec.shelf_roi = false;
        sec.roi = p.roi[0];
        sec.door.mass = 3.5;
        sec.door.cost = kUpperCost;
        sec.door.handle = "bottom";
        if (free_xr) {
          sec.door.hinge = "right";
        } else {
          sec.door.hinge = free_xl ? "left" : (rng.Chance(0.5) ? "left" : "right");
          if (!free_xl) sec.door.upper = 1.45;
        }
        Cabinet(sc.m, gm.name, xyz, yaw, W, 0.35, 0.7, 1.40, {sec}, T, false);
      } else if (p.type == "door" || p.type == "double") {
        gm.name = NextName(p.type == "door" ? "cupboard" : "double");
        Section sec;
        sec.type = p.type;
        sec.name = gm.name + (p.type == "door" ? "_door" : "_door_l");
        sec.name_r = gm.name + "_door_r";
        sec.shelves = {0.32};
        sec.roi = p.roi[0];
        sec.door.mass = p.type == "door" ? 4.0 : 3.0;
        if (p.type == "door") {
          if (free_xr && (!free_xl || rng.Chance(0.5))) {
            sec.door.hinge = "right";
          } else if (free_xl) {
            sec.door.hinge = "left";
          } else {
            sec.door.hinge = "left";
            sec.door.upper = 1.45;
          }
        } else if (!free_xl || !free_xr) {
          sec.door.upper = 1.45;
        }
        Cabinet(sc.m, gm.name, xyz, yaw, W, 0.6, 0.77, 0.1, {sec});
      } else if (p.type == "dishwasher") {
        gm.name = NextName("dishwasher");
        Section sec;
        sec.type = "dishwasher";
        sec.name = gm.name + "_door";
        sec.Td = 0.03;
        sec.mass = 6.0;
        sec.door.upper = 1.55;
        sec.roi = p.roi[0];
        Cabinet(sc.m, gm.name, xyz, yaw, W, 0.6, 0.77, 0.1, {sec}, T, true, "steel");
      } else if (p.type == "drawers") {
        gm.name = NextName("drawers");
        // heights of the upper drawers (bottom to top after the free bottom one)
        std::vector<double> hs;
        if (p.drawers == 2) hs = {0.3};
        if (p.drawers == 3) hs = {0.22, 0.16};
        if (p.drawers == 4) hs = {0.2, 0.16, 0.14};
        std::vector<Section> secs;
        for (int i = 0; i < p.drawers; ++i) {
          Section sec;
          sec.type = "drawer";
          sec.name = gm.name + "_" + std::to_string(p.drawers - i);  // numbered from the top
          sec.h = i == 0 ? 0.0 : hs[size_t(i - 1)];
          sec.mass = i == 0 ? 4.0 : (i == 1 ? 3.5 : 2.5);
          sec.roi = p.roi[size_t(i)];
          secs.push_back(sec);
        }
        Cabinet(sc.m, gm.name, xyz, yaw, W, 0.6, 0.77, 0.1, secs);
      } else if (p.type == "corner") {
        gm.name = NextName(upper ? "upper_corner" : "corner");
        Section sec;
        sec.type = "panel";
        sec.roi = false;
        Cabinet(sc.m, gm.name, xyz, yaw, W, 0.6, 0.77, 0.1, {sec});
      }
      for (size_t i = obj0; i < sc.m.objects.size(); ++i)
        gm.objects.push_back(sc.m.objects[i].name);
      for (size_t i = roi0; i < sc.m.rois.size(); ++i) gm.rois.push_back(sc.m.rois[i].name);
      sc.modules.push_back(gm);
    }
  }

  void Record(const std::string& name, const std::string& type, double width, size_t obj0,
              size_t roi0) {
    GeneratedModule gm;
    gm.name = name;
    gm.type = type;
    gm.width_m = width;
    for (size_t i = obj0; i < sc.m.objects.size(); ++i) gm.objects.push_back(sc.m.objects[i].name);
    for (size_t i = roi0; i < sc.m.rois.size(); ++i) gm.rois.push_back(sc.m.rois[i].name);
    sc.modules.push_back(gm);
  }
};

struct Rect {
  double x0, y0, x1, y1;
  bool Overlaps(const Rect& o) const { return x0 < o.x1 && o.x0 < x1 && y0 < o.y1 && o.y0 < y1; }
};

// One kitchen: the plan (room, layout, rows, which containers hold ROIs, doorway) is drawn
// first, then the rows, appliances, countertops, table and robot start are built. The units run
// in a fixed order because every one of them draws from the same random sequence.
class KitchenBuilder {
 public:
  KitchenBuilder(uint64_t seed, int attempt)
      : rng_(SplitMix(seed ^ SplitMix(uint64_t(attempt) + 0x5EEDull))), b_{sc_, rng_, {}} {}

  Scene Build() {
    PlanRoom();
    PlanRows();
    PlanRois();
    AddRoomShell();
    BuildRows();
    BuildFridge();
    BuildPantry();
    BuildCountertops();
    keepout_.push_back(doorway_keepout_);
    PlaceTable();
    PlaceRobotStart();
    return std::move(sc_);
  }

 private:
  // The room, the layout, the fridge and the pantry.
  void PlanRoom() {
    rx_ = rng_.Grid(4.0, 6.0, 0.05);
    ry_ = rng_.Grid(3.0, 5.0, 0.05);
    sc_.rx = rx_;
    sc_.ry = ry_;
    const int li = rng_.Index(3);
    sc_.layout = li == 0 ? "single" : li == 1 ? "L" : "galley";
    l_shape_ = sc_.layout == "L";
    galley_ = sc_.layout == "galley";
    fridge_ = rng_.Chance(0.85);
    fw_ = rng_.Pick(std::vector<double>{0.6, 0.65, 0.7});
    fh_ = rng_.Grid(1.75, 1.9, 0.01);
    fridge_west_ = fridge_ && !l_shape_ && rng_.Chance(0.5);
    pantry_ = rng_.Chance(galley_ ? 0.6 : 0.7);
    pw_ = rng_.Grid(0.6, 1.0, 0.05);
  }

  // The base rows (north; west for L; south for galley) and the wall rows above them.
  void PlanRows() {
    // north row range [n0, n1] of base modules (fridge outside it)
    n0_ = l_shape_ ? 0.65 : (fridge_west_ ? fw_ : 0.0);
    const double n_avail_end =
        rx_ - ((pantry_ && !galley_) ? 0.6 : 0.0) - ((fridge_ && !fridge_west_) ? fw_ : 0);
    const double n_target = std::max(2.0, rng_.Uniform(0.6, 1.0) * (n_avail_end - n0_));
    bool dishwasher_used = false;
    north_ = PlanRow(rng_, std::min(n_target, n_avail_end - n0_), dishwasher_used, false);
    if (l_shape_) {
      const double avail = ry_ - 0.6 - kCornerFiller - 0.3;
      const double w_len = std::max(1.2, rng_.Uniform(0.5, 1.0) * avail);
      west_ = PlanRow(rng_, std::min(w_len, avail), dishwasher_used, false);
    }
    if (galley_) {
      const double avail = rx_ - (pantry_ ? 2 * pw_ + 0.15 : 0.0);
      const double s_len = std::max(1.2, rng_.Uniform(0.5, 1.0) * avail);
      south_ = PlanRow(rng_, std::min(s_len, avail), dishwasher_used, false);
    }
    uppers_n_ = rng_.Chance(0.85);
    uppers_w_ = l_shape_ && rng_.Chance(0.85);
    n1_ = n0_ + RowLength(north_);
    un0_ = l_shape_ ? 0.4 : n0_;
    if (uppers_n_) upper_n_ = PlanRow(rng_, n1_ - un0_, dishwasher_used, true);
    // south end of the west base row
    w_end_ = ry_ - 0.6 - (l_shape_ ? kCornerFiller : 0.0) - RowLength(west_);
    if (uppers_w_) upper_w_ = PlanRow(rng_, (ry_ - 0.35) - w_end_, dishwasher_used, true);
  }

  // Which containers hold ROIs: a random subset, at least 3.
  void PlanRois() {
    std::vector<std::vector<bool>*> flags;
    for (auto* row : {&north_, &west_, &south_, &upper_n_, &upper_w_}) {
      for (auto& p : *row) {
        p.roi.assign(size_t(std::max(1, p.drawers)), false);
        for (size_t i = 0; i < p.roi.size(); ++i) p.roi[i] = rng_.Chance(0.6);
        flags.push_back(&p.roi);
      }
    }
    fridge_roi_ = rng_.Chance(0.6);
    pantry_roi_ = rng_.Chance(0.6);
    auto count_rois = [&] {
      int n = (fridge_ && fridge_roi_ ? 1 : 0) + (pantry_ && pantry_roi_ ? 1 : 0);
      for (auto* f : flags)
        for (bool v : *f) n += v;
      return n;
    };
    for (int guard = 0; count_rois() < 3 && guard < 100 && !flags.empty(); ++guard) {
      auto* f = flags[size_t(rng_.Index(int(flags.size())))];
      (*f)[size_t(rng_.Index(int(f->size())))] = true;
    }
  }

  // Floor and walls with the doorway (east wall for galley, else south).
  void AddRoomShell() {
    std::vector<WallGap> gaps;
    if (galley_) {
      const double lo = pantry_ ? 1.0 : 0.8, hi = ry_ - 0.75 - 0.9;
      const double a = hi > lo ? rng_.Grid(lo, hi, 0.05) : lo;
      gaps.push_back({'E', a, a + 0.9});
      doorway_keepout_ = {rx_ - 1.0, a, rx_, a + 0.9};
    } else {
      const double a = rng_.Grid(l_shape_ ? 1.0 : 0.6, rx_ - 1.6, 0.05);
      gaps.push_back({'S', a, a + 0.9});
      doorway_keepout_ = {a, 0.0, a + 0.9, 1.0};
    }
    FloorAndWalls(sc_.m, 0.0, 0.0, rx_, ry_, gaps);
  }

  // The planned rows; the table keeps out of the fronts + 1 m.
  void BuildRows() {
    Model& m = sc_.m;
    if (l_shape_) {
      ModulePlan corner;
      corner.type = "corner";
      corner.width = 0.65;
      b_.BuildRow('N', 0.0, +1, {corner}, false);
    }
    b_.BuildRow('N', n0_, +1, north_, false);
    keepout_.push_back({0.0, ry_ - 1.75, rx_, ry_});
    if (l_shape_) {
      // A filler between the corner and the west run: without it a west drawer (or the
      // dishwasher door) next to the corner runs into the handles of the north run's first
      // module.
      m.AddLink("corner_filler", "world");
      m.Box("corner_filler", "panel", {0.0, ry_ - 0.6 - kCornerFiller, 0.1}, {0.6, ry_ - 0.6, 0.87},
            "front");
      m.Box("corner_filler", "plinth", {0.02, ry_ - 0.6 - kCornerFiller, 0.0},
            {0.54, ry_ - 0.6, 0.1}, "dark");
      b_.BuildRow('W', ry_ - 0.6 - kCornerFiller, -1, west_, false);
      keepout_.push_back({0.0, w_end_ - 0.3, 1.75, ry_});
    }
    if (galley_) {
      b_.BuildRow('S', 0.0, +1, south_, false);
      keepout_.push_back({0.0, 0.0, rx_, 1.75});
    }
    if (uppers_n_) {
      if (l_shape_) {
        const size_t roi0 = m.rois.size(), obj0 = m.objects.size();
        Section sec;
        sec.type = "panel";
        sec.roi = false;
        Cabinet(m, "upper_corner", {0.2, ry_ - 0.35, 0.0}, 0.0, 0.4, 0.35, 0.7, 1.40, {sec}, T,
                false);
        b_.Record("upper_corner", "wall_corner", 0.4, obj0, roi0);
      }
      b_.BuildRow('N', un0_, +1, upper_n_, true);
    }
    if (uppers_w_) b_.BuildRow('W', ry_ - 0.35, -1, upper_w_, true);
  }

  // The fridge at an end of the north row, hinged towards the counter.
  void BuildFridge() {
    if (!fridge_) return;
    Model& m = sc_.m;
    const size_t roi0 = m.rois.size(), obj0 = m.objects.size();
    const double cx = fridge_west_ ? fw_ / 2 : n1_ + fw_ / 2;
    Section sec;
    sec.type = "door";
    sec.name = "fridge_door";
    sec.Td = 0.035;
    sec.door.hinge = fridge_west_ ? "right" : "left";
    sec.door.mass = 8.0;
    sec.door.cost = kFridgeCost;
    sec.door.kind = "fridge_door";
    sec.door.upper = 2.0;
    sec.door.handle = "middle";
    sec.door.handle_len = 0.5;
    sec.door.handle_depth = 0.04;
    sec.door.mat = "appliance";
    sec.shelves = {0.42, 0.82, 1.22};
    sec.shelf_t = 0.006;
    sec.shelf_mat = "glass";
    sec.roi = fridge_roi_;
    Cabinet(m, "fridge", {cx, ry_ - 0.7, 0.0}, 0.0, fw_, 0.7, fh_, 0.02, {sec}, 0.04, false,
            "appliance");
    b_.Record("fridge", "fridge", fw_, obj0, roi0);
  }

  // The pantry with a sliding door: on the east wall (door slides towards -y), or at the east
  // end of the galley's south row (door slides towards -x into the free gap).
  void BuildPantry() {
    if (!pantry_) return;
    Model& m = sc_.m;
    const size_t roi0 = m.rois.size(), obj0 = m.objects.size();
    Rect pantry_rect{};
    if (galley_) {
      SlidingCabinet(m, "pantry", {rx_ - pw_ / 2 - 0.02, 0.5, 0.0}, 180.0, pw_, 0.5, 2.0, 0.02,
                     {0.45, 0.85, 1.25}, "pantry_door", 8.0, pantry_roi_);
      pantry_rect = {rx_ - 2 * pw_ - 0.1, 0.0, rx_, 1.6};
    } else {
      const double cy = ry_ - 0.1 - pw_ / 2;
      SlidingCabinet(m, "pantry", {rx_ - 0.5, cy, 0.0}, -90.0, pw_, 0.5, 2.0, 0.02,
                     {0.45, 0.85, 1.25}, "pantry_door", 8.0, pantry_roi_);
      pantry_rect = {rx_ - 1.6, cy - 1.5 * pw_ - 0.1, rx_, ry_};
    }
    keepout_.push_back(pantry_rect);
    b_.Record("pantry", "pantry", pw_, obj0, roi0);
  }

  // Countertops over the base rows, maybe with an ROI on the north one.
  void BuildCountertops() {
    Model& m = sc_.m;
    const size_t roi0 = m.rois.size();
    m.AddLink("countertop", "world");
    const double fy = ry_ - 0.6, zc = 0.87;
    const double c0 = l_shape_ ? 0.0 : n0_;
    if (n1_ > c0 + 1e-9)
      m.Box("countertop", "north", {c0, fy - 0.02, zc}, {n1_, ry_, zc + 0.03}, "counter");
    if (l_shape_ && !west_.empty())
      m.Box("countertop", "west", {0.0, w_end_, zc}, {0.62, fy - 0.02, zc + 0.03}, "counter");
    const double s1 = RowLength(south_);
    if (galley_ && s1 > 0)
      m.Box("countertop", "south", {0.0, 0.0, zc}, {s1, 0.62, zc + 0.03}, "counter");
    if (n1_ - n0_ >= 1.0 && rng_.Chance(0.7)) {
      const double len = rng_.Grid(0.8, std::min(1.7, n1_ - n0_ - 0.1), 0.05);
      const double x = rng_.Uniform(n0_ + 0.05 + len / 2, n1_ - 0.05 - len / 2);
      m.rois.push_back(
          {"countertop", "countertop", {x, fy + 0.28, zc + 0.03 + ROI_LIFT}, {len, 0.5, 0.0}, {}});
    }
    if (m.L("countertop").shapes.empty()) {
      m.Box("countertop", "north", {c0, fy - 0.02, zc}, {c0 + 0.1, ry_, zc + 0.03}, "counter");
    }
    b_.Record("countertop", "countertop", n1_ - c0, m.objects.size(), roi0);
  }

  // Table and chairs in the free floor (1 m in front of every front, 0.35 m from walls).
  void PlaceTable() {
    if (!rng_.Chance(0.8)) return;
    const std::vector<std::array<double, 2>> sizes = {
        {1.2, 0.8}, {1.0, 0.7}, {1.4, 0.8}, {0.8, 0.8}};
    const auto ts = rng_.Pick(sizes);
    const int chairs = rng_.Chance(0.5) ? 4 : 2;
    for (int tries = 0; tries < 60; ++tries) {
      const double hx = ts[0] / 2 + 0.05, hy = 0.86 + 0.05;
      if (rx_ - 2 * hx - 0.7 <= 0 || ry_ - 2 * hy - 0.7 <= 0) break;
      const double cx = rng_.Grid(0.35 + hx, rx_ - 0.35 - hx, 0.05);
      const double cy = rng_.Grid(0.35 + hy, ry_ - 0.35 - hy, 0.05);
      const Rect r{cx - hx, cy - hy, cx + hx, cy + hy};
      bool ok = true;
      for (const auto& k : keepout_) ok = ok && !r.Overlaps(k);
      if (!ok) continue;
      AddTable(ts, chairs, cx, cy);
      keepout_.push_back(r);
      break;
    }
  }

  void AddTable(const std::array<double, 2>& ts, int chairs, double cx, double cy) {
    Model& m = sc_.m;
    const size_t roi0 = m.rois.size();
    Table(m, "table", cx, cy, ts[0], ts[1]);
    if (rng_.Chance(0.7)) {
      m.rois.push_back(
          {"table_top", "table", {0.0, 0.0, 0.75 + ROI_LIFT}, {ts[0] - 0.1, ts[1] - 0.1, 0.0}, {}});
    }
    // chairs along the long sides (backs away from the table), as in worlds/kitchen
    const double off = ts[0] >= 1.2 ? 0.3 : 0.0;
    const std::vector<double> dxs =
        chairs == 4 && off > 0 ? std::vector<double>{-off, off} : std::vector<double>{0.0};
    int k = 0;
    for (double dx : dxs) {
      Chair(m, "chair_" + std::to_string(++k), cx + dx, cy + 0.65, 0.0);
      Chair(m, "chair_" + std::to_string(++k), cx + dx, cy - 0.65, 180.0);
    }
    b_.Record("table", "table", ts[0], m.objects.size(), roi0);
  }

  // Robot start: a free spot (>= 0.35 m from every obstacle in the height band).
  void PlaceRobotStart() {
    const std::vector<Obb> closed = WorldBoxes(sc_.m, {});
    sc_.start = {rx_ / 2, ry_ / 2, std::numbers::pi / 2};
    for (int tries = 0; tries < 400; ++tries) {
      const double x = rng_.Grid(0.4, rx_ - 0.4, 0.05), y = rng_.Grid(0.4, ry_ - 0.4, 0.05);
      if (FootprintClearance(closed, x, y) >= 0.35) {
        sc_.start.x = x;
        sc_.start.y = y;
        break;
      }
    }
    const double yaws[4] = {0.0, 90.0, 180.0, -90.0};
    sc_.start_yaw_deg = yaws[rng_.Index(4)];
    sc_.start.yaw = sc_.start_yaw_deg * std::numbers::pi / 180.0;
  }

  Rng rng_;
  Scene sc_;
  Builder b_;  // refers to sc_ and rng_
  double rx_ = 0, ry_ = 0;
  bool l_shape_ = false, galley_ = false;
  bool fridge_ = false, fridge_west_ = false, pantry_ = false;
  double fw_ = 0, fh_ = 0, pw_ = 0;
  double n0_ = 0, n1_ = 0, un0_ = 0, w_end_ = 0;
  std::vector<ModulePlan> north_, west_, south_, upper_n_, upper_w_;
  bool uppers_n_ = false, uppers_w_ = false;
  bool fridge_roi_ = false, pantry_roi_ = false;
  Rect doorway_keepout_{};
  std::vector<Rect> keepout_;  // table keep-out
};

Scene BuildKitchen(uint64_t seed, int attempt) { return KitchenBuilder(seed, attempt).Build(); }

GeneratedWorld Finish(const Scene& sc, uint64_t seed, int attempt) {
  GeneratedWorld g;
  g.kind = "kitchen";
  g.seed = seed;
  g.attempt = attempt;
  g.layout = sc.layout;
  g.room_x_m = sc.rx;
  g.room_y_m = sc.ry;
  const std::string header = "Generated by `articover generate kitchen --seed " +
                             std::to_string(seed) + "` (layout " + sc.layout +
                             "); regenerate, do not edit.";
  g.urdf = WriteUrdf(sc.m, header);
  g.yaml = WriteYaml(sc, header);
  g.modules = sc.modules;
  for (const auto& o : sc.m.objects) {
    g.objects.push_back(o.name);
    g.object_kinds.push_back(o.kind);
  }
  for (const auto& r : sc.m.rois) {
    g.rois.push_back(r.name);
    g.container_rois += r.reveal.empty() ? 0 : 1;
  }
  g.initial_pose = sc.start;
  return g;
}

}  // namespace

std::vector<std::string> CheckGeneratedKitchen(uint64_t seed, int attempt) {
  return CheckModel(BuildKitchen(seed, attempt));
}

GeneratedWorld GenerateKitchen(uint64_t seed) {
  constexpr int kMaxAttempts = 200;
  for (int attempt = 0; attempt < kMaxAttempts; ++attempt) {
    const Scene sc = BuildKitchen(seed, attempt);
    if (CheckModel(sc).empty()) return Finish(sc, seed, attempt);
  }
  ARTICOVER_CHECK(!"no valid kitchen layout in 200 attempts");
  return {};
}

void WriteGeneratedWorld(const GeneratedWorld& g, const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir)) {
    throw InputError(
        dir.string(), "--out",
        "cannot create the directory" + (ec ? " (" + ec.message() + ")" : std::string()));
  }
  for (const auto& [name, text] :
       {std::pair{g.kind + ".urdf", &g.urdf}, std::pair{g.kind + ".yaml", &g.yaml}}) {
    const std::filesystem::path p = dir / name;
    std::ofstream f(p, std::ios::binary | std::ios::trunc);
    if (!f) throw InputError(p.string(), "--out", "cannot write the file");
    f << *text;
    f.close();
    if (!f) throw InputError(p.string(), "--out", "cannot write the file");
  }
}

std::vector<std::string> ValidateLoadedWorld(const GeneratedWorld& g, const World& world) {
  std::vector<std::string> errors;
  for (const auto& r : world.rois) {
    if (r.texel_count <= 0) errors.push_back("ROI " + r.name + " has no texels");
  }
  if (world.rois.size() != g.rois.size())
    errors.push_back("ROI count differs from the generator's");
  if (world.objects.size() != g.objects.size())
    errors.push_back("object count differs from the generator's");
  std::set<std::string> kinds;
  for (const auto& o : world.objects) kinds.insert(o.kind);
  if (world.objects.size() < 10) errors.push_back("fewer than 10 articulated objects");
  if (kinds.size() < 3) errors.push_back("fewer than 3 kinds of articulated objects");
  if (g.container_rois < 1) errors.push_back("no ROI inside a container");
  // initial pose: footprint circle vs obstacle bounds (link frame boxes in the world, closed)
  const WorldState state = WorldState::Initial(world);
  const std::vector<Iso3> X_WL = LinkPoses(world, state);
  const Pose2 p = world.robot.initial_pose;
  for (const auto& geo : world.geometries) {
    if (geo.role != GeometryRole::kObstacle || !geo.collision) continue;
    const auto& mesh = world.meshes[size_t(geo.mesh)];
    AlignedBox3 box;
    for (const auto& v : mesh.positions) box.extend(X_WL[size_t(geo.link)] * v.cast<double>());
    if (box.isEmpty()) continue;
    if (box.max().z() < world.robot.height_band_min_m ||
        box.min().z() > world.robot.height_band_max_m)
      continue;
    const double dx = std::max({box.min().x() - p.x, 0.0, p.x - box.max().x()});
    const double dy = std::max({box.min().y() - p.y, 0.0, p.y - box.max().y()});
    if (dx * dx + dy * dy < world.robot.footprint_radius_m * world.robot.footprint_radius_m) {
      errors.push_back("initial pose overlaps " + world.links[size_t(geo.link)].name + "/" +
                       mesh.name);
    }
  }
  return errors;
}

}  // namespace articover
