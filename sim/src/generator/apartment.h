#pragma once
// The apartment world (worlds/apartment): a kitchen-living room composed in the world YAML
// (`objects:` + `room:`) from object files, each written in one of the field's asset conventions
// (conventions.h). The checks run on one model of the whole room (BuildApartmentModel), in which
// every object is placed as the loader places its file; the YAML writes no ROIs (the world's
// ROIs are to come from the loader's automatic ROIs), but the model keeps the ROIs the
// furniture builders mark, so that the visibility checks prove the containers hide them.
#include <functional>
#include <string>
#include <vector>

#include "articover/sim/generator.h"
#include "conventions.h"
#include "model.h"

namespace articover::gen {

/// One object of the apartment: its model in its own frame, where that frame goes in the room,
/// and the convention its file is written in.
struct ApartmentObject {
  std::string name;        // the YAML object name, its links' and joints' prefix
  std::string convention;  // the YAML comment above the entry
  Model model;
  double x = 0, y = 0, yaw_deg = 0;  // the object frame's origin on the floor, and its yaw
  std::function<WrittenObject(const Model&)> write;
};

/// The objects in the order the YAML lists them.
std::vector<ApartmentObject> ApartmentObjects();

/// The object models (apartment_furniture.cpp), each in its own frame (origin on the floor at
/// the middle of the front edge, front facing -y).
Model KitchenCounter();  // cupboard, three drawers, double-door cupboard under one top
Model FridgeModel();     // freezer drawer below, door with glass shelves above
Model Sideboard();       // a drawer over a double-door compartment with a shelf
Model Sofa();
Model Bookshelf();    // open shelves with books
Model DiningTable();  // the top is the root link, 0.75 m up; four legs on fixed joints
Model ChairModel();

/// The model `m` placed into `room` as the loader places an object file: its links and joints
/// renamed NAME/..., its root (`world`) a link NAME hung from the room's `world` at (x, y, yaw).
void PlaceObject(Model& room, const Model& m, const std::string& name, double x, double y,
                 double yaw_deg);

/// The whole room: every object placed, the floor and walls of `room:`, the reachable plane and
/// the start of the YAML. Its articulated objects are named as the YAML's articulations.
Model BuildApartmentModel();

/// apartment.yaml first, then every object's files (paths relative to worlds/apartment).
std::vector<WorldFile> WriteApartment(const std::string& header,
                                      const std::vector<std::string>& gain_comment);

}  // namespace articover::gen
