#include "canonical.h"

#include <numbers>

#include "apartment.h"
#include "articover/core/error.h"
#include "checks.h"
#include "furniture.h"
#include "writers.h"

namespace articover {
namespace gen {
namespace {

Reachable Plane(double x0, double y0, double x1, double y1) {
  Reachable r;
  r.min = {x0, y0};
  r.max = {x1, y1};
  return r;
}

void SetStart(Model& m, double x, double y, double yaw_deg) {
  m.start_x = x;
  m.start_y = y;
  m.start_yaw_deg = yaw_deg;
}

// A wall cabinet's door: one shelf without an ROI, the ROI on the bottom only.
Section UpperDoor(const std::string& name, const std::string& hinge, double upper = 1.6) {
  Section s = DoorSection(name, hinge, upper);
  s.shelves = {0.33};
  s.shelf_roi = false;
  s.door.mass = 3.5;
  s.door.cost = kUpperCost;
  s.door.handle = "bottom";
  return s;
}

Section Dishwasher() {
  Section s;
  s.type = "dishwasher";
  s.name = "dishwasher_door";
  s.Td = 0.03;
  s.mass = 6.0;
  s.door.upper = 1.55;
  s.stops_mat = "carcass";
  return s;
}

// Proud of the counter by 10 cm, hinged on the drawer side, opens to 115 degrees.
Section FridgeDoor() {
  Section s = FridgeDoorSection("left");
  s.stops_mat = "carcass";
  return s;
}

// The back row (fronts face -y) and the left leg (fronts face +x), from the corner.
void KitchenBaseCabinets(Model& m, double RY) {
  const double zb = 0.1, Hb = 0.77, Db = 0.6;  // plinth, carcass height, depth (top at 0.87)
  const double fy = RY - Db;                   // front plane of the back row
  Section corner = PanelSection();
  corner.roi = false;
  Cabinet(m, "base_corner", {0.325, fy, 0.0}, 0.0, 0.65, Db, Hb, zb, {corner});
  Cabinet(m, "base_a", {0.95, fy, 0.0}, 0.0, 0.6, Db, Hb, zb, {DoorSection("base_a_door", "left")});
  Cabinet(m, "sink", {1.55, fy, 0.0}, 0.0, 0.6, Db, Hb, zb,
          {DoubleDoorSection("sink_door_l", "sink_door_r", 3.0, "top")});
  Cabinet(m, "dishwasher", {2.15, fy, 0.0}, 0.0, 0.6, Db, Hb, zb, {Dishwasher()}, T, true, "steel");
  Cabinet(m, "drawers_a", {2.75, fy, 0.0}, 0.0, 0.6, Db, Hb, zb,
          {DrawerSection("drawer_a3", 0.0, 4.0), DrawerSection("drawer_a2", 0.22, 3.5),
           DrawerSection("drawer_a1", 0.16, 2.5)});  // numbered from the top
  Cabinet(m, "fridge", {3.4, RY - 0.7, 0.0}, 0.0, 0.7, 0.7, 1.85, 0.02, {FridgeDoor()}, 0.04, false,
          "appliance");
  // corner doors stop at 89 degrees: past 90 they would hit the neighbouring carcass front
  Cabinet(m, "base_b", {Db, 3.1, 0.0}, 90.0, 0.6, Db, Hb, zb,
          {DoorSection("base_b_door", "right", 1.55)});
  Cabinet(m, "drawers_b", {Db, 2.5, 0.0}, 90.0, 0.6, Db, Hb, zb,
          {DrawerSection("drawer_b2", 0.0, 4.0), DrawerSection("drawer_b1", 0.3, 3.5)});
  // countertops (a plain-view ROI on the back one)
  m.AddLink("countertop", "world");
  m.Box("countertop", "back", {0.0, fy - 0.02, zb + Hb}, {3.05, RY, zb + Hb + 0.03}, "counter");
  m.Box("countertop", "left", {0.0, 2.2, zb + Hb}, {Db + 0.02, fy - 0.02, zb + Hb + 0.03},
        "counter");
  const double ztop = zb + Hb + 0.03 + ROI_LIFT;
  m.rois.push_back({"countertop", "countertop", {2.15, fy + 0.28, ztop}, {1.7, 0.5, 0.0}, {}});
}

// Wall cabinets: bottom at 1.40 m, 0.35 m deep, one shelf, the ROI on the bottom only.
void KitchenWallCabinets(Model& m, double RY) {
  const double zu = 1.40, Hu = 0.7, Du = 0.35;
  const double fu = RY - Du;
  Cabinet(m, "upper_corner", {0.2, fu, 0.0}, 0.0, 0.4, Du, Hu, zu, {PanelSection()}, T, false);
  Cabinet(m, "upper_a", {0.7, fu, 0.0}, 0.0, 0.6, Du, Hu, zu, {UpperDoor("upper_a_door", "left")},
          T, false);
  Cabinet(m, "upper_b", {1.3, fu, 0.0}, 0.0, 0.6, Du, Hu, zu, {UpperDoor("upper_b_door", "right")},
          T, false);
  Cabinet(m, "upper_c", {1.9, fu, 0.0}, 0.0, 0.6, Du, Hu, zu, {UpperDoor("upper_c_door", "left")},
          T, false);
  Cabinet(m, "upper_d", {Du, fu - 0.3, 0.0}, 90.0, 0.6, Du, Hu, zu,
          {UpperDoor("upper_d_door", "right", 1.55)}, T, false);
}

void OfficeDesk(Model& m, double RY) {
  // along the north wall: a top on a side panel and a drawer pedestal
  JointSpec at;
  at.xyz = {1.0, RY - 0.72, 0.0};
  m.AddLink("desk", "world", at);
  m.Box("desk", "top", {-0.7, 0.0, 0.72}, {0.7, 0.72, 0.75}, "table");
  m.Box("desk", "side", {-0.7, 0.05, 0.0}, {-0.68, 0.7, 0.72}, "table");
  m.Box("desk", "modesty", {-0.68, 0.6, 0.35}, {0.25, 0.618, 0.72}, "table");
  m.Box("desk", "monitor", {-0.3, 0.45, 0.75}, {0.3, 0.48, 1.1}, "dark");
  m.Box("desk", "monitor_foot", {-0.1, 0.4, 0.75}, {0.1, 0.55, 0.76}, "dark");
  m.rois.push_back({"desk_top", "desk", {0.0, 0.22, 0.75 + ROI_LIFT}, {1.3, 0.36, 0.0}, {}});
  Cabinet(m, "pedestal", {1.49, RY - 0.7, 0.0}, 0.0, 0.42, 0.6, 0.7, 0.02,
          {DrawerSection("desk_drawer_2", 0.0, 3.5), DrawerSection("desk_drawer_1", 0.14, 2.0)});
  // filing cabinet (3 drawers) next to the desk
  Cabinet(m, "filing", {2.35, RY - 0.6, 0.0}, 0.0, 0.45, 0.6, 1.02, 0.03,
          {DrawerSection("filing_drawer_3", 0.0, 4.5, 0.5),
           DrawerSection("filing_drawer_2", 0.0, 4.0, 0.5),
           DrawerSection("filing_drawer_1", 0.0, 3.5, 0.5)},
          T, true, "steel");
}

}  // namespace

Model BuildCanonicalCupboard() {
  Model m("cupboard");
  m.AddLink("floor", "world");
  m.Box("floor", "slab", {-1.8, -1.8, -0.02}, {1.8, 1.8, 0.0}, "floor", "floor");
  const double W = 0.8, D = 0.4, H = 1.0;
  // centred on the origin: its front plane at y = -D/2
  SlidingCabinet(m, "cupboard", {0.0, -D / 2, 0.0}, 0.0, W, D, H, 0.0, {0.5}, "sliding_door", 5.0,
                 true);
  m.rois[0].name = "shelf_top";
  m.rois[1].name = "inside_bottom";
  Reachable floor = Plane(-1.8, -1.8, 1.8, 1.8);
  floor.height = 1.2;
  m.reachable = {floor};
  SetStart(m, 0.0, -1.5, 90.0);
  // panoramas at the opening's edges (the original's Camera_001/Camera_002 pair)
  const double xl = -W / 2 + T;
  const double yf = -(GAP + T) - 0.01;  // 1 cm in front of the door's front face
  for (const auto& [tag, z] : {std::pair{"upper", 0.75}, std::pair{"lower", 0.26}}) {
    m.anchors.push_back({std::string("door_edge_") + tag, "sliding_door", {xl + GAP, yf, z}});
    m.anchors.push_back({std::string("opening_edge_") + tag, "cupboard", {xl, yf, z}});
  }
  return m;
}

Model BuildCanonicalKitchen() {
  Model m("kitchen");
  const double RX = 5.0, RY = 4.0;
  FloorAndWalls(m, 0.0, 0.0, RX, RY, {{'S', 0.8, 1.8}});
  KitchenBaseCabinets(m, RY);
  KitchenWallCabinets(m, RY);
  // pantry on the east wall, sliding door moving towards -y
  SlidingCabinet(m, "pantry", {RX - 0.5, 2.05, 0.0}, -90.0, 0.9, 0.5, 2.0, 0.02, {0.45, 0.85, 1.25},
                 "pantry_door", 8.0, true);
  Table(m, "table", 3.0, 1.3, 1.2, 0.8);
  m.rois.push_back({"table_top", "table", {0.0, 0.0, 0.75 + ROI_LIFT}, {1.1, 0.7, 0.0}, {}});
  Chair(m, "chair_1", 2.7, 1.95, 0.0);
  Chair(m, "chair_2", 3.3, 1.95, 0.0);
  Chair(m, "chair_3", 2.7, 0.65, 180.0);
  Chair(m, "chair_4", 3.3, 0.65, 180.0);
  m.required_blocks = {{"base_a_door", "base_b_door"},
                       {"upper_a_door", "upper_d_door"},
                       {"fridge_door", "drawer_a3"}};
  m.reachable = {Plane(0.0, 0.0, RX, RY)};
  SetStart(m, 1.3, 0.8, 90.0);
  return m;
}

Model BuildCanonicalOffice() {
  Model m("office");
  const double RX = 4.0, RY = 3.0;
  FloorAndWalls(m, 0.0, 0.0, RX, RY, {{'S', 2.9, 3.8}});
  OfficeDesk(m, RY);
  // wardrobe against the west wall, two hinged doors, shelf at 1.0 m
  Section wardrobe = DoubleDoorSection("wardrobe_door_l", "wardrobe_door_r", 6.0, "middle");
  wardrobe.shelves = {0.95};
  Cabinet(m, "wardrobe", {0.6, 1.1, 0.0}, 90.0, 1.0, 0.6, 2.0, 0.04, {wardrobe});
  m.Cyl("wardrobe", "rail", {0.0, 0.3, 1.8}, 0.012, 0.92, "steel",
        {0.0, std::numbers::pi / 2, 0.0});
  // office chair in the desk's knee space (box seat on a cylinder post)
  JointSpec at;
  at.xyz = {0.8, 1.9, 0.0};
  m.AddLink("office_chair", "world", at);
  m.Cyl("office_chair", "base", {0.0, 0.0, 0.04}, 0.3, 0.06, "dark");
  m.Cyl("office_chair", "post", {0.0, 0.0, 0.255}, 0.03, 0.37, "dark");
  m.Box("office_chair", "seat", {-0.24, -0.24, 0.44}, {0.24, 0.24, 0.5}, "chair");
  m.Box("office_chair", "back", {-0.22, -0.27, 0.5}, {0.22, -0.24, 0.95}, "chair");
  Reachable floor = Plane(0.0, 0.0, RX, RY);
  floor.height = 1.4;
  m.reachable = {floor};
  SetStart(m, 3.0, 0.8, 90.0);
  return m;
}

}  // namespace gen

namespace {

// The header comments of a shipped world's files.
std::string Header(const std::string& kind, const std::string& source = "canonical.cpp") {
  return "Generated by `articover generate " + kind + " --canonical` (sim/src/generator/" + source +
         "); regenerate, do not edit.";
}
std::string ColladaHeader() {
  return "Generated by `articover generate compat_cupboard --canonical`";
}

const std::vector<std::string> kGainComment = {
    "# gain_per_texel: with 1 cm texels, the original's 1e-4 makes a 0.25 m^2 shelf worth",
    "# 0.25, less than opening anything costs; 1e-3 makes it worth 2.5."};

gen::Model CanonicalModel(const std::string& kind) {
  if (kind == "cupboard" || kind == "compat_cupboard") return gen::BuildCanonicalCupboard();
  if (kind == "kitchen") return gen::BuildCanonicalKitchen();
  if (kind == "office") return gen::BuildCanonicalOffice();
  if (kind == "apartment") return gen::BuildApartmentModel();
  throw InputError("", "kind",
                   "unknown shipped world '" + kind +
                       "' (known: cupboard, kitchen, office, compat_cupboard, apartment)");
}

}  // namespace

const std::vector<std::string>& CanonicalWorlds() {
  static const std::vector<std::string> kinds = {"cupboard", "kitchen", "office", "compat_cupboard",
                                                 "apartment"};
  return kinds;
}

std::vector<WorldFile> GenerateCanonicalWorld(const std::string& kind) {
  const gen::Model m = CanonicalModel(kind);
  if (kind == "compat_cupboard") return gen::WriteCompatCupboard(m, ColladaHeader());
  if (kind == "apartment") return gen::WriteApartment(Header(kind, "apartment.cpp"), kGainComment);
  const std::string urdf = kind + ".urdf";
  return {{urdf, gen::WriteUrdf(m, Header(kind))},
          {kind + ".yaml", gen::WriteYaml(m, {Header(kind), urdf, kGainComment})}};
}

std::vector<std::string> CheckCanonicalWorld(const std::string& kind) {
  const gen::Model m = CanonicalModel(kind);
  std::vector<std::string> errors = gen::CheckGeometry(m);
  for (auto& e : gen::CheckVisibility(m)) errors.push_back(std::move(e));
  return errors;
}

}  // namespace articover
