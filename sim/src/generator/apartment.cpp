// The apartment: where each object stands, in which convention it is written, the model of the
// whole room the checks run on, and the world YAML that composes the written files.
#include "apartment.h"

#include <cmath>
#include <sstream>

#include "articover/core/error.h"
#include "format.h"
#include "furniture.h"
#include "writers.h"

namespace articover::gen {
namespace {

constexpr double kRoomX = 7.0, kRoomY = 5.0;  // the room's interior, [0, X] x [0, Y]

// The object's YAML entry: name, where its file's root goes, then the writer's keys.
std::string Entry(const ApartmentObject& a, const WrittenObject& w) {
  const double yaw = Radians(a.yaw_deg), c = std::cos(yaw), s = std::sin(yaw);
  const V3& r = w.root_in_object;
  const std::vector<double> xy = {a.x + c * r[0] - s * r[1], a.y + s * r[0] + c * r[1]};
  std::string e = "  # " + a.convention + "\n  - name: " + a.name + "\n";
  e += "    " + w.keys[0].first + ": " + w.keys[0].second + "\n";
  e += "    xyz_m: " + Yv(xy) + "\n    yaw_deg: " + Yf(a.yaw_deg) + "\n";
  for (size_t i = 1; i < w.keys.size(); ++i) {
    e += "    " + w.keys[i].first + ": " + w.keys[i].second + "\n";
  }
  return e;
}

// The articulations of one object, named as in the room's model, on the file's joints.
std::string Articulations(const ApartmentObject& a, const WrittenObject& w) {
  std::string s;
  for (const Obj& o : a.model.objects) {
    s += "  - name: " + a.name + "/" + o.name + "\n    joint: " + a.name + "/" +
         w.joint_of.at(o.name) + "\n    kind: " + o.kind +
         "\n    initial: 0.0\n    cost: {fixed: " + Yf(o.cost[0]) + ", per_unit: " + Yf(o.cost[1]) +
         "}\n    handle_m: " + Yv(w.handle_of.at(o.name)) + "\n";
  }
  return s;
}

// Adds the files, once each: objects that share a file (the chairs) write the same bytes.
void AddFiles(std::vector<WorldFile>& all, const std::vector<WorldFile>& files) {
  for (const WorldFile& f : files) {
    bool known = false;
    for (const WorldFile& g : all) {
      if (g.name != f.name) continue;
      ARTICOVER_CHECK(g.bytes == f.bytes);
      known = true;
    }
    if (!known) all.push_back(f);
  }
}

}  // namespace

std::vector<ApartmentObject> ApartmentObjects() {
  return {
      {"counter", "ReplicaCAD/Habitat: Y-up URDF and .glb, commas in numbers", KitchenCounter(),
       1.05, 4.4, 0.0, [](const Model& m) { return WriteHabitat(m, "counter"); }},
      {"fridge", "ROS package: package:// URIs, Z_UP Collada visuals, STL collisions",
       FridgeModel(), 2.45, 4.3, 0.0,
       [](const Model& m) { return WriteRosPackage(m, "fridge_description"); }},
      {"bookshelf", "glTF 2 (.gltf + .bin), Y-up as the specification says", Bookshelf(), 4.1, 4.68,
       0.0, [](const Model& m) { return WriteGltfMesh(m, "bookshelf/bookshelf.gltf", false); }},
      {"sideboard", "PartNet-Mobility: mobility.urdf, normalised units, Y-up meshes", Sideboard(),
       6.55, 2.6, -90.0,
       [](const Model& m) { return WritePartNet(m, "sideboard", "StorageFurniture"); }},
      {"sofa", "Isaac style: an OBJ centred on z = 0", Sofa(), 4.8, 0.9, 180.0,
       [](const Model& m) { return WriteCentredObj(m, "sofa/sofa.obj"); }},
      {"dining_table", "SolidWorks URDF export: .STL meshes, one attribute per line", DiningTable(),
       1.4, 2.4, 0.0, [](const Model& m) { return WriteSolidWorks(m, "dining_table"); }},
      {"chair_1", "binary glTF 2 (.glb), Y-up as the specification says", ChairModel(), 0.45, 2.4,
       90.0, [](const Model& m) { return WriteGltfMesh(m, "chair/chair.glb", true); }},
      {"chair_2", "the same .glb again", ChairModel(), 2.35, 2.4, -90.0,
       [](const Model& m) { return WriteGltfMesh(m, "chair/chair.glb", true); }},
  };
}

void PlaceObject(Model& room, const Model& m, const std::string& name, double x, double y,
                 double yaw_deg) {
  auto pre = [&](const std::string& n) { return n == "world" ? name : name + "/" + n; };
  JointSpec at;
  at.xyz = {x, y, 0.0};
  at.rpy = {0.0, 0.0, Radians(yaw_deg)};
  at.name = name;
  room.AddLink(name, "world", at);
  for (const MJoint& j : m.joints) {  // parent-first, as the model keeps them
    JointSpec js;
    js.xyz = j.xyz, js.rpy = j.rpy, js.type = j.type, js.name = pre(j.name);
    js.mass = m.L(j.child).mass, js.axis = j.axis, js.lower = j.lower, js.upper = j.upper;
    js.dyn = j.dyn;
    room.AddLink(pre(j.child), pre(j.parent), js);
    room.L(pre(j.child)).shapes = m.L(j.child).shapes;
  }
  for (Obj o : m.objects) {
    o.name = pre(o.name), o.joint = pre(o.joint), o.container = pre(o.container);
    o.link = pre(o.link);
    o.yaw += Radians(yaw_deg);
    room.objects.push_back(o);
  }
  for (Roi r : m.rois) {
    r.name = pre(r.name), r.link = pre(r.link);
    for (std::string& o : r.reveal) o = pre(o);
    room.rois.push_back(r);
  }
}

Model BuildApartmentModel() {
  Model room("apartment");
  FloorAndWalls(room, 0.0, 0.0, kRoomX, kRoomY, {});
  for (const ApartmentObject& a : ApartmentObjects()) {
    PlaceObject(room, a.model, a.name, a.x, a.y, a.yaw_deg);
  }
  Reachable floor;
  floor.min = {0.0, 0.0};
  floor.max = {kRoomX, kRoomY};
  room.reachable = {floor};
  room.start_x = 3.3;
  room.start_y = 2.5;
  room.start_yaw_deg = 90.0;
  return room;
}

std::vector<WorldFile> WriteApartment(const std::string& header,
                                      const std::vector<std::string>& gain_comment) {
  std::vector<WorldFile> files;
  std::string objects, articulations;
  for (const ApartmentObject& a : ApartmentObjects()) {
    const WrittenObject w = a.write(a.model);
    AddFiles(files, w.files);
    objects += Entry(a, w);
    articulations += Articulations(a, w);
  }
  std::ostringstream o;
  o << "# " << header << "\n# Schema: docs/world-format.md. Z-up, metres.\n"
    << "# A kitchen-living room composed from object files in the field's asset conventions\n"
    << "# (worlds/README.md). No ROIs are written: the loader's automatic ROIs supply them.\n"
    << "name: apartment\npackage_paths: [.]\nfloor_z_m: 0.0\n\nobjects:\n"
    << objects << "room: {size_m: " << Yv(std::vector<double>{kRoomX, kRoomY})
    << ", wall_height_m: 2.5, center_m: " << Yv(std::vector<double>{kRoomX / 2, kRoomY / 2})
    << "}\n\narticulations:\n"
    << articulations << ReachableAndRobotYaml(BuildApartmentModel())
    << CostsAndGridYaml(gain_comment);
  files.insert(files.begin(), {"apartment.yaml", o.str()});
  return files;
}

}  // namespace articover::gen
