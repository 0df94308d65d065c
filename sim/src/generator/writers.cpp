#include "writers.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>
#include <sstream>

#include "format.h"

namespace articover::gen {
namespace {

M3 RotRpy(const V3& rpy) {
  const double cr = std::cos(rpy[0]), sr = std::sin(rpy[0]), cp = std::cos(rpy[1]),
               sp = std::sin(rpy[1]), cy = std::cos(rpy[2]), sy = std::sin(rpy[2]);
  return {{{cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr},
           {sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr},
           {-sp, cp * sr, cp * cr}}};
}

M3 Mul(const M3& A, const M3& B) {
  M3 C{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double acc = 0.0;
      for (int k = 0; k < 3; ++k) acc += A[i][k] * B[k][j];
      C[i][j] = acc;
    }
  return C;
}

M3 Transpose(const M3& A) {
  M3 B{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) B[i][j] = A[j][i];
  return B;
}

double Volume(const Shape& s) {
  if (s.box) return s.size[0] * s.size[1] * s.size[2];
  const double r = s.size[0] / 2;
  return std::numbers::pi * r * r * s.size[2];
}

// The principal moments of a shape of mass mi about its centre, in its own frame.
V3 ShapeMoments(const Shape& s, double mi) {
  const double sx = s.size[0], sy = s.size[1], sz = s.size[2];
  if (s.box) {
    return {mi * (sy * sy + sz * sz) / 12, mi * (sx * sx + sz * sz) / 12,
            mi * (sx * sx + sy * sy) / 12};
  }
  const double r = sx / 2, L = sz;
  return {mi * (3 * r * r + L * L) / 12, mi * (3 * r * r + L * L) / 12, mi * r * r / 2};
}

}  // namespace

// The shapes' volumes share the mass, moved to the centre of mass with the parallel-axis theorem.
void Inertial(const MLink& link, double& M, V3& com, M3& I) {
  double vol = 0;
  for (const auto& s : link.shapes) vol += Volume(s);
  M = link.mass ? *link.mass : std::max(0.1, DENSITY * vol);
  com = {0, 0, 0};
  for (const auto& s : link.shapes)
    for (int k = 0; k < 3; ++k) com[k] += s.center[k] * (Volume(s) / vol);
  I = M3{};
  for (const auto& s : link.shapes) {
    const double mi = M * Volume(s) / vol;
    const V3 d = ShapeMoments(s, mi);
    const M3 R = RotRpy(s.rpy);
    const M3 Il = Mul(Mul(R, M3{{{d[0], 0, 0}, {0, d[1], 0}, {0, 0, d[2]}}}), Transpose(R));
    const V3 dv = {s.center[0] - com[0], s.center[1] - com[1], s.center[2] - com[2]};
    const double dd = dv[0] * dv[0] + dv[1] * dv[1] + dv[2] * dv[2];
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) I[a][b] += Il[a][b] + mi * ((a == b ? dd : 0.0) - dv[a] * dv[b]);
  }
}

namespace {

void WriteLink(std::ostringstream& o, const MLink& link) {
  o << "  <link name=\"" << link.name << "\">\n";
  double M;
  V3 com;
  M3 I;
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
    const std::string org = "<origin xyz=\"" + Fv(s.center) + "\" rpy=\"" + Fv(s.rpy) + "\"/>";
    o << "    <visual name=\"" << s.name << "\">" << org << "<geometry>" << g
      << "</geometry><material name=\"" << s.material << "\"/></visual>\n";
    o << "    <collision name=\"" << s.name << "\">" << org << "<geometry>" << g
      << "</geometry></collision>\n";
  }
  o << "  </link>\n";
}

void WriteJoint(std::ostringstream& o, const MJoint& j) {
  o << "  <joint name=\"" << j.name << "\" type=\"" << j.type << "\">\n";
  o << "    <parent link=\"" << j.parent << "\"/><child link=\"" << j.child << "\"/>\n";
  o << "    <origin xyz=\"" << Fv(j.xyz) << "\" rpy=\"" << Fv(j.rpy) << "\"/>\n";
  if (j.type != "fixed") {
    o << "    <axis xyz=\"" << Fv(j.axis) << "\"/>\n";
    o << "    <limit lower=\"" << Fmt(j.lower) << "\" upper=\"" << Fmt(j.upper) << "\" effort=\""
      << Fmt(j.dyn.effort) << "\" velocity=\"" << Fmt(j.dyn.velocity) << "\"/>\n";
    o << "    <dynamics damping=\"" << Fmt(j.dyn.damping) << "\" friction=\"" << Fmt(j.dyn.friction)
      << "\"/>\n";
  }
  o << "  </joint>\n";
}

void WriteRoisAndObjects(std::ostringstream& o, const Model& m) {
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
}

}  // namespace

std::string ReachableAndRobotYaml(const Model& m) {
  std::ostringstream o;
  o << "\nreachable:\n";
  for (const auto& r : m.reachable) {
    o << "  - name: " << r.name
      << "\n    type: plane\n    min_m: " << Yv(std::vector<double>{r.min[0], r.min[1]})
      << "\n    max_m: " << Yv(std::vector<double>{r.max[0], r.max[1]}) << "\n";
    if (r.height)
      o << "    height_m: " << Yf(*r.height) << "\n";
    else
      o << "    height_range_m: " << Yv(std::vector<double>{r.height_range[0], r.height_range[1]})
        << "\n";
  }
  o << "\nrobot:\n  footprint_radius_m: 0.3\n  height_band_m: [0.02, 1.8]\n"
    << "  initial_pose: {x_m: " << Yf(m.start_x) << ", y_m: " << Yf(m.start_y)
    << ", yaw_deg: " << Yf(m.start_yaw_deg) << "}\n"
    << "  camera:\n    fov_h_deg: 58.0\n    width_px: 640\n    height_px: 480\n"
    << "    near_m: 0.05\n    far_m: " << Yf(m.far_m) << "\n    pan_deg: [-180.0, 180.0]\n"
    << "    tilt_deg: [-90.0, 90.0]\n";
  if (!m.anchors.empty()) {
    o << "\npanorama_anchors:\n";
    for (const auto& a : m.anchors)
      o << "  - {name: " << a.name << ", link: " << a.link << ", position_m: " << Yv(a.position)
        << "}\n";
  }
  return o.str();
}

std::string CostsAndGridYaml(const std::vector<std::string>& gain_comment) {
  std::ostringstream o;
  o << "\n";
  for (const auto& line : gain_comment) o << line << "\n";
  o << "costs:\n  alpha: 1.0\n  gain_per_texel: 1.0e-3\n  beta: 1.0\n"
    << "  travel_cost_per_m: 0.1\n  inflation_weight: 1.0\n\n"
    << "grid:\n  resolution_m: 0.05\n  inscribed_radius_m: 0.3\n  inflation_radius_m: 0.55\n"
    << "  cost_scaling_factor: 10.0\n";
  return o.str();
}

std::string WriteUrdf(const Model& m, const std::string& header) {
  std::ostringstream o;
  o << "<?xml version=\"1.0\"?>\n<!-- " << header << " -->\n<robot name=\"" << m.name << "\">\n";
  std::set<std::string> used;
  for (const auto& l : m.links)
    for (const auto& s : l.shapes) used.insert(s.material);
  for (const auto& mat : used) {
    const auto& c = Colors().at(mat);
    o << "  <material name=\"" << mat << "\"><color rgba=\""
      << Fv(std::vector<double>(c.begin(), c.end())) << "\"/></material>\n";
  }
  for (const auto& link : m.links) {
    if (link.name == "world")
      o << "  <link name=\"world\"/>\n";
    else
      WriteLink(o, link);
  }
  for (const auto& j : m.joints) WriteJoint(o, j);
  o << "</robot>\n";
  return o.str();
}

std::string WriteYaml(const Model& m, const YamlText& text) {
  std::ostringstream o;
  o << "# " << text.header << "\n# Schema: docs/world-format.md. Z-up, metres.\n";
  o << "name: " << m.name << "\nurdf: " << text.urdf
    << "\nfloor_z_m: 0.0\nfloor_links: [floor]\n\n";
  WriteRoisAndObjects(o, m);
  o << ReachableAndRobotYaml(m) << CostsAndGridYaml(text.gain_comment);
  return o.str();
}

}  // namespace articover::gen
