#pragma once
// Seeded generator of kitchen worlds (`articover generate kitchen --seed S --out DIR`).
//
// The furniture is built with the construction rules of scripts/gen_worlds.py (inset doors and
// drawer fronts with 2 mm gaps, stop strips behind every gap so closed ROIs are hidden, hinges at
// the outer front corner so doors swing outwards, drawers along -y, sliding doors between a jamb
// and tracks with a cleat); the generator varies the layout (single row, L-shape, galley), the
// room size, the run lengths, the modules and their sizes, which containers hold ROIs, the
// plain-view ROIs, the table and chairs and the robot's initial pose.
//
// Determinism: the same seed gives byte-identical files on every platform (std::mt19937_64 with
// an explicit uniform mapping, fixed-precision formatting, no libm calls on written values).
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "articover/core/world.h"

namespace articover {

/// Summary of one generated module (a cabinet, an appliance, the table...).
struct GeneratedModule {
  std::string name;
  std::string type;  // door, double, drawers, dishwasher, fridge, pantry, corner, wall, table...
  double width_m = 0.0;
  std::vector<std::string> objects;  // articulated objects it carries
  std::vector<std::string> rois;     // ROIs it holds
};

/// A generated world: the URDF and YAML texts plus what they contain.
struct GeneratedWorld {
  std::string kind;  // "kitchen"
  uint64_t seed = 0;
  int attempt = 0;     // how many layouts were rejected by the checks before this one
  std::string layout;  // single, L, galley
  double room_x_m = 0.0, room_y_m = 0.0;
  std::string urdf;  // file contents
  std::string yaml;  // file contents (refers to kitchen.urdf next to it)
  std::vector<GeneratedModule> modules;
  std::vector<std::string> objects;       // articulated objects, "name (kind)"
  std::vector<std::string> object_kinds;  // parallel to objects
  std::vector<std::string> rois;          // all ROI names
  int container_rois = 0;                 // ROIs inside a container
  Pose2 initial_pose;                     // yaw in radians
};

/// Builds a kitchen from a seed. Layouts that fail the geometric checks (closed parts touching,
/// an object that cannot open fully on its own, too few objects or kinds, a blocked start pose)
/// are rejected and the next attempt (a deterministic function of seed and attempt) is tried.
GeneratedWorld GenerateKitchen(uint64_t seed);

/// The geometric checks of scripts/gen_worlds.py the generator runs on its own model: returns
/// one line per problem (empty = passed). Exposed so tests can run them on a result.
std::vector<std::string> CheckGeneratedKitchen(uint64_t seed, int attempt);

/// Writes DIR/kitchen.urdf and DIR/kitchen.yaml (creating DIR). Throws InputError when DIR
/// cannot be created or written.
void WriteGeneratedWorld(const GeneratedWorld& g, const std::filesystem::path& dir);

/// Checks a loaded generated world: every ROI has texels, the initial pose is free of obstacles
/// (footprint circle vs obstacle bounds in the robot's height band), >= 10 objects of >= 3 kinds
/// and at least one ROI inside a container. Returns one line per problem (empty = passed).
std::vector<std::string> ValidateLoadedWorld(const GeneratedWorld& g, const World& world);

}  // namespace articover
