#include "furniture.h"

#include <algorithm>
#include <array>

#include "articover/core/error.h"

namespace articover::gen {
namespace {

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

JointSpec Moving(const std::string& type, const std::string& name, V3 xyz, double mass, V3 axis,
                 double upper, JointDyn dyn) {
  JointSpec j;
  j.xyz = xyz;
  j.type = type;
  j.name = name;
  j.mass = mass;
  j.axis = axis;
  j.lower = 0.0;
  j.upper = upper;
  j.dyn = dyn;
  return j;
}

// An inset door between xl_door and xr_door (its edges), zb..zt (the opening's edges).
void AddDoor(Model& m, const std::string& cab, const std::string& oname, double xl_door,
             double xr_door, double zb, double zt, double Td, double yaw, const DoorSpec& d) {
  const double Wd = xr_door - xl_door, Hd = zt - zb - 2 * GAP;
  const bool left = d.hinge == "left";
  ARTICOVER_CHECK(left || d.hinge == "right");
  const V3 xyz = {left ? xl_door : xr_door, 0.0, zb + GAP};
  const V3 axis = {0.0, 0.0, left ? -1.0 : 1.0};
  const double x0 = left ? 0.0 : -Wd, x1 = left ? Wd : 0.0;
  const double hx = left ? Wd - 0.045 : -(Wd - 0.045);
  m.AddLink(oname, cab,
            Moving("revolute", oname + "_hinge", xyz, d.mass, axis, d.upper, kDoorJoint));
  m.Box(oname, "panel", {x0, 0.0, 0.0}, {x1, Td, Hd}, d.mat);
  ARTICOVER_CHECK(d.handle == "top" || d.handle == "bottom" || d.handle == "middle");
  const double hz = d.handle == "top" ? Hd - 0.12 : d.handle == "bottom" ? 0.12 : Hd / 2;
  const V3 handle = AddHandleBar(m, oname, "handle", hx, hz, true, d.handle_len, d.handle_depth);
  m.objects.push_back({oname, oname + "_hinge", d.kind, d.cost, handle, cab, oname, yaw});
}

void AddDrawer(Model& m, const std::string& cab, const std::string& oname, double xl, double xr,
               double zb, double zt, const Section& s, double yaw) {
  const double h = zt - zb;
  const double CL = 0.013, TBX = 0.012, BZ = 0.01, TBOT = 0.01;
  m.AddLink(oname, cab,
            Moving("prismatic", oname + "_slide", {0.0, 0.0, zb}, s.mass, {0.0, -1.0, 0.0},
                   s.travel, kDrawerJoint));
  m.Box(oname, "front", {xl + GAP, 0.0, GAP}, {xr - GAP, T, h - GAP}, "front");
  const double top = h - 0.04;
  const double bx0 = xl + CL, bx1 = xr - CL, by0 = T, by1 = T + s.depth;
  m.Box(oname, "side_l", {bx0, by0, BZ}, {bx0 + TBX, by1, top}, "carcass");
  m.Box(oname, "side_r", {bx1 - TBX, by0, BZ}, {bx1, by1, top}, "carcass");
  m.Box(oname, "back", {bx0 + TBX, by1 - TBX, BZ}, {bx1 - TBX, by1, top}, "carcass");
  m.Box(oname, "bottom", {bx0 + TBX, by0, BZ}, {bx1 - TBX, by1 - TBX, BZ + TBOT}, "carcass");
  const double hz = h - std::min(0.07, h / 2);
  const V3 handle =
      AddHandleBar(m, oname, "handle", 0.0, hz, false, std::min(0.2, 0.5 * (xr - xl)));
  m.objects.push_back({oname, oname + "_slide", "drawer", kDrawerCost, handle, cab, oname, yaw});
  if (s.roi) {
    m.rois.push_back(SurfaceRoi(oname + "_bottom", oname, bx0 + TBX + ROI_MARGIN,
                                bx1 - TBX - ROI_MARGIN, by0 + ROI_MARGIN, by1 - TBX - ROI_MARGIN,
                                BZ + TBOT + ROI_LIFT, {oname}));
  }
}

// The inside of a carcass and the section being built.
struct Inside {
  std::string cab;
  double xl, xr, D, yaw;
  std::string c;  // carcass material
};

// Dishwasher: a door hinged at its bottom edge about +x, and a rack on two rails.
void AddDishwasher(Model& m, const Inside& in, const Section& s, const std::string& pre, double zb,
                   double zt, double ys) {
  const std::string& oname = s.name;
  const double xl = in.xl, xr = in.xr;
  const double Wd = xr - xl - 2 * GAP, Hd = zt - zb - 2 * GAP;
  m.AddLink(oname, in.cab,
            Moving("revolute", oname + "_hinge", {0.0, 0.0, zb + GAP}, s.mass, {1.0, 0.0, 0.0},
                   s.door.upper, kDoorJoint));
  m.Box(oname, "panel", {-Wd / 2, 0.0, 0.0}, {Wd / 2, s.Td, Hd}, "appliance");
  const V3 handle = AddHandleBar(m, oname, "handle", 0.0, Hd - 0.05, false, 0.4);
  m.objects.push_back(
      {oname, oname + "_hinge", "dishwasher", kDishwasherCost, handle, in.cab, oname, in.yaw});
  const double rz = zb + 0.12;
  const double ry0 = ys + 0.03, ry1 = in.D - TB - 0.03;
  m.Box(in.cab, pre + "rail_l", {xl, ry0, rz - 0.01}, {xl + 0.035, ry1, rz}, "rack");
  m.Box(in.cab, pre + "rail_r", {xr - 0.035, ry0, rz - 0.01}, {xr, ry1, rz}, "rack");
  m.Box(in.cab, pre + "rack", {xl + 0.03, ry0, rz}, {xr - 0.03, ry1, rz + 0.008}, "rack");
  if (s.roi) {
    m.rois.push_back(SurfaceRoi(in.cab + "_rack", in.cab, xl + 0.03 + ROI_MARGIN,
                                xr - 0.03 - ROI_MARGIN, ry0 + ROI_MARGIN, ry1 - ROI_MARGIN,
                                rz + 0.008 + ROI_LIFT, {oname}));
  }
}

// A door, double-door or dishwasher section: stops, the door(s), shelves and the bottom ROI.
void AddClosedSection(Model& m, const Inside& in, const Section& s, const std::string& pre,
                      const std::string& rpre, double zb, double zt) {
  const double xl = in.xl, xr = in.xr, D = in.D;
  const std::string& smat = s.stops_mat.empty() ? in.c : s.stops_mat;
  const double ys = AddStops(m, in.cab, pre, xl, xr, zb, zt, s.Td, s.type == "double", smat);
  std::vector<std::string> reveal;
  if (s.type == "door") {
    AddDoor(m, in.cab, s.name, xl + GAP, xr - GAP, zb, zt, s.Td, in.yaw, s.door);
    reveal.push_back(s.name);
  } else if (s.type == "double") {
    DoorSpec l = s.door, r = s.door;
    l.hinge = "left";
    r.hinge = "right";
    AddDoor(m, in.cab, s.name, xl + GAP, -GAP / 2, zb, zt, s.Td, in.yaw, l);
    AddDoor(m, in.cab, s.name_r, GAP / 2, xr - GAP, zb, zt, s.Td, in.yaw, r);
    reveal = {s.name, s.name_r};
  } else {
    AddDishwasher(m, in, s, pre, zb, zt, ys);
    reveal = {s.name};
  }
  const double sy0 = ys + 0.02;
  for (size_t i = 0; i < s.shelves.size(); ++i) {
    const double zs = zb + s.shelves[i];
    m.Box(in.cab, pre + "shelf_" + std::to_string(i), {xl, sy0, zs}, {xr, D - TB, zs + s.shelf_t},
          s.shelf_mat.empty() ? in.c : s.shelf_mat);
    if (s.shelf_roi && s.roi) {
      m.rois.push_back(SurfaceRoi(in.cab + "_" + rpre + "shelf_" + std::to_string(i), in.cab,
                                  xl + ROI_MARGIN, xr - ROI_MARGIN, sy0 + ROI_MARGIN,
                                  D - TB - ROI_MARGIN, zs + s.shelf_t + ROI_LIFT, reveal));
    }
  }
  if (s.roi && s.type != "dishwasher") {
    m.rois.push_back(SurfaceRoi(in.cab + "_" + rpre + "bottom", in.cab, xl + ROI_MARGIN,
                                xr - ROI_MARGIN, ys + ROI_MARGIN, D - TB - ROI_MARGIN,
                                zb + ROI_LIFT, reveal));
  }
}

// The height of the sections without one: they share what the fixed ones leave.
double FreeHeight(const std::vector<Section>& sections, double avail) {
  double fixed = 0;
  int nfree = 0;
  for (const auto& s : sections) {
    if (s.h > 0)
      fixed += s.h;
    else
      ++nfree;
  }
  ARTICOVER_CHECK(nfree || std::abs(avail - fixed) < 1e-9);
  return nfree ? (avail - fixed) / nfree : 0.0;
}

}  // namespace

Roi SurfaceRoi(const std::string& name, const std::string& link, double x0, double x1, double y0,
               double y1, double z, std::vector<std::string> reveal) {
  return {
      name, link, {(x0 + x1) / 2, (y0 + y1) / 2, z}, {x1 - x0, y1 - y0, 0.0}, std::move(reveal)};
}

Section DoorSection(const std::string& name, const std::string& hinge, double upper) {
  Section s;
  s.type = "door";
  s.name = name;
  s.shelves = {0.32};
  s.door.hinge = hinge;
  s.door.upper = upper;
  return s;
}

Section DrawerSection(const std::string& name, double h, double mass, double depth) {
  Section s;
  s.type = "drawer";
  s.name = name;
  s.h = h;
  s.mass = mass;
  s.depth = depth;
  s.travel = depth;
  return s;
}

Section DoubleDoorSection(const std::string& left, const std::string& right, double mass,
                          const std::string& handle) {
  Section s;
  s.type = "double";
  s.name = left;
  s.name_r = right;
  s.door.mass = mass;
  s.door.handle = handle;
  return s;
}

Section PanelSection() {
  Section s;
  s.type = "panel";
  return s;
}

Section FridgeDoorSection(const std::string& hinge) {
  Section s;
  s.type = "door";
  s.name = "fridge_door";
  s.Td = 0.035;
  s.door.hinge = hinge;
  s.door.mass = 8.0;
  s.door.cost = kFridgeCost;
  s.door.kind = "fridge_door";
  s.door.upper = 2.0;
  s.door.handle = "middle";
  s.door.handle_len = 0.5;
  s.door.handle_depth = 0.04;
  s.door.mat = "appliance";
  s.shelves = {0.42, 0.82, 1.22};
  s.shelf_t = 0.006;
  s.shelf_mat = "glass";
  return s;
}

void Cabinet(Model& m, const std::string& name, V3 xyz, double yaw_deg, double W, double D,
             double H, double z0, const std::vector<Section>& sections, double Tc, bool plinth,
             const std::string& c) {
  const double yaw = Radians(yaw_deg);
  JointSpec at;
  at.xyz = xyz;
  at.rpy = {0.0, 0.0, yaw};
  m.AddLink(name, "world", at);
  m.Box(name, "side_l", {-W / 2, 0.0, z0}, {-W / 2 + Tc, D, z0 + H}, c);
  m.Box(name, "side_r", {W / 2 - Tc, 0.0, z0}, {W / 2, D, z0 + H}, c);
  m.Box(name, "bottom", {-W / 2 + Tc, 0.0, z0}, {W / 2 - Tc, D, z0 + Tc}, c);
  m.Box(name, "top", {-W / 2 + Tc, 0.0, z0 + H - Tc}, {W / 2 - Tc, D, z0 + H}, c);
  m.Box(name, "back", {-W / 2 + Tc, D - TB, z0 + Tc}, {W / 2 - Tc, D, z0 + H - Tc}, c);
  if (plinth && z0 > 0.0) m.Box(name, "plinth", {-W / 2, 0.06, 0.0}, {W / 2, D - 0.02, z0}, "dark");
  const Inside in{name, -W / 2 + Tc, W / 2 - Tc, D, yaw, c};
  const double zi0 = z0 + Tc, zi1 = z0 + H - Tc;
  const size_t n = sections.size();
  const double free_h = FreeHeight(sections, zi1 - zi0 - double(n - 1) * T);
  double z = zi0;
  for (size_t k = 0; k < n; ++k) {
    const Section& s = sections[k];
    const double h = s.h > 0 ? s.h : free_h;
    const double zb = z, zt = z + h;
    if (k < n - 1)
      m.Box(name, "divider_" + std::to_string(k), {in.xl, 0.0, zt}, {in.xr, D - TB, zt + T}, c);
    z = zt + T;
    const std::string pre = std::string("s") + std::to_string(k) + "_";
    if (s.type == "door" || s.type == "double" || s.type == "dishwasher") {
      AddClosedSection(m, in, s, pre, n == 1 ? "" : pre, zb, zt);
    } else if (s.type == "drawer") {
      AddDrawer(m, name, s.name, in.xl, in.xr, zb, zt, s, yaw);
    } else {
      ARTICOVER_CHECK(s.type == "panel");  // a fixed front (blind corner)
      m.Box(name, pre + "panel", {in.xl, 0.0, zb}, {in.xr, T, zt}, "front");
    }
  }
}

void SlidingCabinet(Model& m, const std::string& name, V3 xyz, double yaw_deg, double W, double D,
                    double H, double z0, const std::vector<double>& shelves,
                    const std::string& oname, double mass, bool roi) {
  const double yaw = Radians(yaw_deg);
  JointSpec at;
  at.xyz = xyz;
  at.rpy = {0.0, 0.0, yaw};
  m.AddLink(name, "world", at);
  const std::string c = "carcass";
  const double yf = -(GAP + T);  // door front plane
  m.Box(name, "side_l", {-W / 2, 0.0, z0}, {-W / 2 + T, D, z0 + H}, c);
  m.Box(name, "jamb_l", {-W / 2, yf, z0}, {-W / 2 + T, 0.0, z0 + H}, c);
  m.Box(name, "side_r", {W / 2 - T, 0.0, z0}, {W / 2, D, z0 + H}, c);
  m.Box(name, "bottom", {-W / 2 + T, yf, z0}, {W / 2 - T, D, z0 + T}, c);
  m.Box(name, "top", {-W / 2 + T, yf, z0 + H - T}, {W / 2 - T, D, z0 + H}, c);
  m.Box(name, "back", {-W / 2 + T, D - TB, z0 + T}, {W / 2 - T, D, z0 + H - T}, c);
  const double xl = -W / 2 + T, xr = W / 2 - T, zb = z0 + T, zt = z0 + H - T;
  const double y1 = TS;
  m.Box(name, "stop_l", {xl, 0.0, zb}, {xl + WS, y1, zt}, c);
  m.Box(name, "stop_r", {xr - WS, 0.0, zb + WSB}, {xr, y1, zt - WS}, c);
  m.Box(name, "stop_b", {xl + WS, 0.0, zb}, {xr, y1, zb + WSB}, c);
  m.Box(name, "stop_t", {xl + WS, 0.0, zt - WS}, {xr, y1, zt}, c);
  // the door: child frame = cabinet frame at q = 0
  m.AddLink(
      oname, name,
      Moving("prismatic", oname + "_slide", {}, mass, {1.0, 0.0, 0.0}, xr - xl, kDrawerJoint));
  const double WC = 0.02, DC = 0.03;  // cleat width (x) and depth behind the door (y)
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
      m.rois.push_back(SurfaceRoi(name + "_shelf_" + std::to_string(i), name, xl + ROI_MARGIN,
                                  xr - ROI_MARGIN, sy0 + ROI_MARGIN, D - TB - ROI_MARGIN,
                                  zs + T + ROI_LIFT, {oname}));
    }
  }
  if (roi) {
    m.rois.push_back(SurfaceRoi(name + "_bottom", name, xl + ROI_MARGIN, xr - ROI_MARGIN,
                                y1 + ROI_MARGIN, D - TB - ROI_MARGIN, zb + ROI_LIFT, {oname}));
  }
}

void FloorAndWalls(Model& m, double x0, double y0, double x1, double y1,
                   const std::vector<WallGap>& gaps, double height, double thick) {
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
           double height, double top_t, double leg_r) {
  JointSpec at;
  at.xyz = {cx, cy, 0.0};
  m.AddLink(name, "world", at);
  m.Box(name, "top", {-sx / 2, -sy / 2, height - top_t}, {sx / 2, sy / 2, height}, "table");
  const int sgn[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
  for (int i = 0; i < 4; ++i) {
    m.Cyl(name, "leg_" + std::to_string(i),
          {sgn[i][0] * (sx / 2 - 0.06), sgn[i][1] * (sy / 2 - 0.06), (height - top_t) / 2}, leg_r,
          height - top_t, "table");
  }
}

void Chair(Model& m, const std::string& name, double cx, double cy, double yaw_deg, double seat,
           double seat_h, double back_h) {
  JointSpec at;
  at.xyz = {cx, cy, 0.0};
  at.rpy = {0.0, 0.0, Radians(yaw_deg)};
  m.AddLink(name, "world", at);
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

}  // namespace articover::gen
