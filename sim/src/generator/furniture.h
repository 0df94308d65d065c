#pragma once
// Furniture builders shared by the seeded kitchens and the shipped worlds (cabinet frame: front
// plane y = 0, front faces -y).
//
// Closed containers must hide their ROIs exactly, not just from most camera positions. Doors are
// therefore *inset* (front flush with the carcass, 2 mm gaps all round) with a ring of stop
// strips right behind the gaps: a straight ray would have to run along the thin edge gap and then
// turn into the slot between door and stop (a labyrinth). Drawers get the same effect from their
// box (the ROI lies on the box bottom, well below the front's top edge). Sliding doors run in
// front of the carcass between a jamb and top/bottom tracks; at their trailing end a cleat on the
// door's back closes the slot. Hinges sit at the outer front corner so doors swing outwards.
#include <string>
#include <vector>

#include "model.h"

namespace articover::gen {

inline const Cost kDrawerCost{0.3, 0.5}, kDoorCost{0.5, 0.8}, kUpperCost{0.6, 0.8},
    kDishwasherCost{0.7, 1.0}, kFridgeCost{1.0, 1.5}, kSlidingCost{0.5, 1.0};

/// A hinged door (and the doors of a double section).
struct DoorSpec {
  std::string hinge = "left";  // left, right
  double mass = 4.0;
  Cost cost = kDoorCost;
  std::string kind = "door";
  double upper = 1.6;
  std::string handle = "top";  // top, bottom, middle
  std::string mat = "front";
  double handle_len = 0.14, handle_depth = 0.028;
};

/// One opening of a cabinet, stacked bottom to top.
struct Section {
  std::string type;          // door, double, drawer, dishwasher, panel
  double h = 0.0;            // opening height; 0 = share the rest
  std::string name, name_r;  // double: name = left door, name_r = right door
  DoorSpec door;
  std::vector<double> shelves;  // offsets above the opening bottom
  bool roi = true, shelf_roi = true;
  double Td = T, shelf_t = T;
  std::string shelf_mat;  // empty = carcass material
  std::string stops_mat;  // empty = carcass material
  double depth = 0.45, travel = 0.45, mass = 4.0;
};

/// A hinged door section with one shelf 0.32 m above the opening bottom.
Section DoorSection(const std::string& name, const std::string& hinge, double upper = 1.6);

/// A drawer section of opening height h (0: share the rest) and full extension (travel = depth).
Section DrawerSection(const std::string& name, double h, double mass, double depth = 0.45);

/// Two doors hinged at the outer edges, meeting in the middle.
Section DoubleDoorSection(const std::string& left, const std::string& right, double mass,
                          const std::string& handle);

/// A fixed front (a blind corner).
Section PanelSection();

/// The fridge's door section (glass shelves, a long handle in the middle, 115 degrees) hinged
/// on `hinge` ("left" or "right"); the shipped kitchen and the seeded ones share it.
Section FridgeDoorSection(const std::string& hinge);

/// A carcass with stacked sections; its link hangs off the world at xyz, turned by yaw_deg.
void Cabinet(Model& m, const std::string& name, V3 xyz, double yaw_deg, double W, double D,
             double H, double z0, const std::vector<Section>& sections, double Tc = T,
             bool plinth = true, const std::string& c = "carcass");

/// A carcass with a door sliding along +x in front of it: a jamb on the left, the top and bottom
/// panels reaching forward under/over the door (tracks), stop strips behind the gaps and a cleat
/// on the door's back beyond the right side panel. roi: shelf and bottom ROIs.
void SlidingCabinet(Model& m, const std::string& name, V3 xyz, double yaw_deg, double W, double D,
                    double H, double z0, const std::vector<double>& shelves,
                    const std::string& oname, double mass, bool roi);

struct WallGap {
  char side;    // S N W E
  double a, b;  // opening along the wall
};

/// Floor slab (link floor) and room walls (link walls) around [x0,x1]x[y0,y1].
void FloorAndWalls(Model& m, double x0, double y0, double x1, double y1,
                   const std::vector<WallGap>& gaps, double height = 2.5, double thick = 0.1);

void Table(Model& m, const std::string& name, double cx, double cy, double sx, double sy,
           double height = 0.75, double top_t = 0.03, double leg_r = 0.025);

/// A chair whose back is on the +y side of its frame (faces -y), turned by yaw_deg.
void Chair(Model& m, const std::string& name, double cx, double cy, double yaw_deg,
           double seat = 0.42, double seat_h = 0.45, double back_h = 0.9);

/// A quad ROI on a surface at height z spanning [x0,x1]x[y0,y1] of its link.
Roi SurfaceRoi(const std::string& name, const std::string& link, double x0, double x1, double y0,
               double y1, double z, std::vector<std::string> reveal);

}  // namespace articover::gen
