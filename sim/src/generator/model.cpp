#include "model.h"

#include <numbers>

#include "articover/core/error.h"

namespace articover::gen {

const std::map<std::string, std::array<double, 4>>& Colors() {
  static const std::map<std::string, std::array<double, 4>> c = {
      {"carcass", {0.80, 0.70, 0.55, 1.0}}, {"front", {0.92, 0.92, 0.88, 1.0}},
      {"handle", {0.25, 0.25, 0.28, 1.0}},  {"appliance", {0.95, 0.95, 0.96, 1.0}},
      {"steel", {0.70, 0.72, 0.75, 1.0}},   {"glass", {0.75, 0.85, 0.92, 1.0}},
      {"rack", {0.55, 0.57, 0.62, 1.0}},    {"counter", {0.35, 0.33, 0.31, 1.0}},
      {"floor", {0.60, 0.56, 0.50, 1.0}},   {"wall", {0.90, 0.90, 0.87, 1.0}},
      {"table", {0.55, 0.40, 0.25, 1.0}},   {"chair", {0.30, 0.26, 0.22, 1.0}},
      {"dark", {0.15, 0.15, 0.17, 1.0}},    {"fabric", {0.36, 0.42, 0.52, 1.0}},
      {"book", {0.78, 0.62, 0.25, 1.0}},    {"book_dark", {0.22, 0.30, 0.45, 1.0}}};
  return c;
}

double Radians(double deg) { return deg * std::numbers::pi / 180.0; }

Model::Model(std::string n) : name(std::move(n)) {
  links.push_back({"world", std::nullopt, {}, -1});
  by_name["world"] = 0;
}

void Model::AddLink(const std::string& name, const std::string& parent, const JointSpec& js) {
  ARTICOVER_CHECK(by_name.count(name) == 0);
  ARTICOVER_CHECK(by_name.count(parent) == 1);
  by_name[name] = int(links.size());
  links.push_back({name, js.mass, {}, int(joints.size())});
  MJoint j;
  j.name = js.name.empty() ? name + "_joint" : js.name;
  j.type = js.type;
  j.parent = parent;
  j.child = name;
  j.xyz = js.xyz;
  j.rpy = js.rpy;
  j.axis = js.axis;
  j.lower = js.lower;
  j.upper = js.upper;
  j.dyn = js.dyn;
  joints.push_back(j);
}

void Model::Box(const std::string& link, const std::string& name, V3 lo, V3 hi,
                const std::string& material, const std::string& role) {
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

void Model::Cyl(const std::string& link, const std::string& name, V3 center, double r, double len,
                const std::string& material, V3 rpy) {
  Shape s;
  s.name = name;
  s.box = false;
  s.center = center;
  s.size = {2 * r, 2 * r, len};
  s.rpy = rpy;
  s.material = material;
  s.role = "obstacle";
  L(link).shapes.push_back(s);
}

const MJoint& Model::J(const std::string& n) const {
  for (const auto& j : joints)
    if (j.name == n) return j;
  ARTICOVER_CHECK(!"unknown joint");
  return joints[0];
}

}  // namespace articover::gen
