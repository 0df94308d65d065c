// The apartment's furniture, built with the shipped worlds' furniture builders (inset fronts,
// stop strips: closed containers hide what they hold), each object in its own frame.
#include <string>
#include <tuple>

#include "apartment.h"
#include "furniture.h"

namespace articover::gen {

Model KitchenCounter() {
  Model m("kitchen_counter");
  const double zb = 0.1, Hb = 0.77, D = 0.6;  // plinth, carcass height, depth (top at 0.9 m)
  // Hinged on the side of the drawer stack, as the kitchens' doors next to a module are.
  Cabinet(m, "cupboard", {-0.7, 0.0, 0.0}, 0.0, 0.6, D, Hb, zb,
          {DoorSection("cupboard_door", "right")});
  // Three drawers of one height: their links' meshes are the same, so Habitat shares one file.
  Cabinet(m, "drawers", {-0.1, 0.0, 0.0}, 0.0, 0.6, D, Hb, zb,
          {DrawerSection("drawer_3", 0.0, 4.0), DrawerSection("drawer_2", 0.0, 3.5),
           DrawerSection("drawer_1", 0.0, 3.0)});  // numbered from the top
  Section sink = DoubleDoorSection("sink_door_l", "sink_door_r", 3.0, "top");
  sink.shelves = {0.32};
  Cabinet(m, "sink", {0.6, 0.0, 0.0}, 0.0, 0.8, D, Hb, zb, {sink});
  m.AddLink("countertop", "world");
  m.Box("countertop", "top", {-1.0, -0.02, zb + Hb}, {1.0, D, zb + Hb + 0.03}, "counter");
  return m;
}

Model FridgeModel() {
  Model m("fridge");
  Section freezer = DrawerSection("freezer_drawer", 0.45, 5.0, 0.55);
  freezer.travel = 0.48;  // ROS kitchens' drawers travel about 0.48 m
  Section door = FridgeDoorSection("right");
  door.shelves = {0.33, 0.73};
  door.stops_mat = "carcass";
  const double W = 0.7, D = 0.7, z0 = 0.02;
  Cabinet(m, "fridge_body", {0.0, 0.0, 0.0}, 0.0, W, D, 1.85, z0, {freezer, door}, 0.04, false,
          "appliance");
  // Feet under the corners: floor: auto rests the lowest point on the floor, and a carcass
  // floating 2 cm up would be lowered onto it.
  for (int i = 0; i < 4; ++i) {
    const double x = (i % 2 ? 1 : -1) * (W / 2 - 0.04), y = i / 2 ? D - 0.06 : 0.06;
    m.Box("fridge_body", "foot_" + std::to_string(i), {x - 0.02, y - 0.02, 0.0},
          {x + 0.02, y + 0.02, z0}, "dark");
  }
  return m;
}

Model Sideboard() {
  Model m("sideboard");
  Section doors = DoubleDoorSection("door_l", "door_r", 3.0, "top");
  doors.shelves = {0.26};
  Section drawer = DrawerSection("drawer", 0.16, 2.5, 0.35);
  drawer.travel = 0.3;
  Cabinet(m, "body", {0.0, 0.0, 0.0}, 0.0, 1.2, 0.45, 0.72, 0.08, {doors, drawer});
  return m;
}

Model Sofa() {
  Model m("sofa");
  m.AddLink("sofa", "world");
  const double W = 2.0, D = 0.85, arm = 0.18, back = 0.2;
  m.Box("sofa", "base", {-W / 2, 0.0, 0.08}, {W / 2, D, 0.42}, "fabric");
  m.Box("sofa", "back", {-W / 2, D - back, 0.42}, {W / 2, D, 0.85}, "fabric");
  m.Box("sofa", "arm_l", {-W / 2, 0.0, 0.42}, {-W / 2 + arm, D - back, 0.62}, "fabric");
  m.Box("sofa", "arm_r", {W / 2 - arm, 0.0, 0.42}, {W / 2, D - back, 0.62}, "fabric");
  const double fx = W / 2 - 0.08, f0 = 0.05, f1 = D - 0.1;
  for (const auto& [name, x, y] : {std::tuple{"foot_0", -fx, f0}, std::tuple{"foot_1", fx, f0},
                                   std::tuple{"foot_2", -fx, f1}, std::tuple{"foot_3", fx, f1}}) {
    m.Box("sofa", name, {x - 0.025, y - 0.025, 0.0}, {x + 0.025, y + 0.025, 0.08}, "dark");
  }
  return m;
}

Model Bookshelf() {
  Model m("bookshelf");
  m.AddLink("bookshelf", "world");
  const double W = 0.8, D = 0.32, H = 1.8;
  m.Box("bookshelf", "side_l", {-W / 2, 0.0, 0.0}, {-W / 2 + T, D, H}, "carcass");
  m.Box("bookshelf", "side_r", {W / 2 - T, 0.0, 0.0}, {W / 2, D, H}, "carcass");
  m.Box("bookshelf", "top", {-W / 2 + T, 0.0, H - T}, {W / 2 - T, D, H}, "carcass");
  m.Box("bookshelf", "back", {-W / 2 + T, D - TB, 0.0}, {W / 2 - T, D, H - T}, "carcass");
  const double xl = -W / 2 + T, xr = W / 2 - T;
  const std::vector<double> boards = {0.06, 0.46, 0.86, 1.26};  // the lowest is the bottom
  for (size_t i = 0; i < boards.size(); ++i) {
    const double z = boards[i], n = double(i);
    m.Box("bookshelf", "board_" + std::to_string(i), {xl, 0.0, z}, {xr, D - TB, z + T}, "carcass");
    // Two rows of books per board, of heights that differ from board to board.
    const double zt = z + T, a = 0.22 + 0.02 * n, b = 0.26 - 0.02 * n;
    m.Box("bookshelf", "books_" + std::to_string(i) + "a", {xl + 0.02, 0.04, zt},
          {xl + 0.02 + 0.28, D - 0.04, zt + a}, i % 2 ? "book" : "book_dark");
    m.Box("bookshelf", "books_" + std::to_string(i) + "b", {xr - 0.02 - 0.2, 0.06, zt},
          {xr - 0.02, D - 0.04, zt + b}, i % 2 ? "book_dark" : "book");
  }
  m.Box("bookshelf", "plinth", {xl, 0.02, 0.0}, {xr, D - TB, 0.06}, "dark");
  return m;
}

Model DiningTable() {
  Model m("dining_table");
  const double H = 0.75, top = 0.03;
  JointSpec at;
  at.xyz = {0.0, 0.0, H};  // an exporter's origin: the top's centre
  at.name = "base_link_joint";
  m.AddLink("base_link", "world", at);
  m.Box("base_link", "top", {-0.7, -0.4, -top}, {0.7, 0.4, 0.0}, "table");
  const double len = H - top;
  for (int i = 0; i < 4; ++i) {
    const std::string leg = "leg_" + std::to_string(i + 1);
    JointSpec j;
    j.xyz = {(i % 2 ? 1 : -1) * 0.64, (i / 2 ? 1 : -1) * 0.34, -top - len / 2};
    j.name = leg + "_joint";
    m.AddLink(leg, "base_link", j);
    m.Cyl(leg, "leg", {0.0, 0.0, 0.0}, 0.025, len, "table");
  }
  return m;
}

Model ChairModel() {
  Model m("chair");
  Chair(m, "chair", 0.0, 0.0, 0.0);
  return m;
}

}  // namespace articover::gen
