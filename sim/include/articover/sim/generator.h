#pragma once
// The world builder: the shipped worlds (`articover generate KIND --canonical --out DIR`, the
// files under worlds/) and seeded kitchens (`articover generate kitchen --seed S --out DIR`).
//
// Both are built with the same furniture construction rules (sim/src/generator/furniture.h:
// inset doors and drawer fronts with 2 mm gaps, stop strips behind every gap so closed ROIs are
// hidden, hinges at the outer front corner so doors swing outwards, drawers along -y, sliding
// doors between a jamb and tracks with a cleat) and the same URDF/YAML writers. The seeded
// generator varies the layout (single row, L-shape, galley), the room size, the run lengths, the
// modules and their sizes, which containers hold ROIs, the plain-view ROIs, the table and chairs
// and the robot's initial pose.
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

/// The geometric checks the generator runs on its own model (closed parts clear, each object
/// opens fully on its own and outwards, the start pose free, enough objects, kinds and container
/// ROIs): returns one line per problem (empty = passed). Exposed so tests can run them.
std::vector<std::string> CheckGeneratedKitchen(uint64_t seed, int attempt);

/// Writes DIR/kitchen.urdf and DIR/kitchen.yaml (creating DIR). Throws InputError when DIR
/// cannot be created or written.
void WriteGeneratedWorld(const GeneratedWorld& g, const std::filesystem::path& dir);

/// One file of a world: its name in the output directory and its bytes.
struct WorldFile {
  std::string name;
  std::string bytes;
};

/// The shipped worlds, each a folder of worlds/: cupboard, kitchen, office, compat_cupboard.
const std::vector<std::string>& CanonicalWorlds();

/// The generated files of a shipped world, byte for byte those under worlds/KIND/ (compat_cupboard:
/// cupboard.dae and target.png; its README.md is written by hand). Throws InputError for a kind
/// that is not in CanonicalWorlds().
std::vector<WorldFile> GenerateCanonicalWorld(const std::string& kind);

/// The geometric checks of a shipped world's model (compat_cupboard: the cupboard's): closed
/// parts clear, each object opens fully on its own and outwards, the required blocking pairs
/// block, the start pose free, and ray-cast visibility (ROIs in closed containers hidden from
/// every feasible camera position and through the gaps, visible once opened; plain-view ROIs
/// visible; opening one compartment reveals no other's ROI). One line per problem.
std::vector<std::string> CheckCanonicalWorld(const std::string& kind);

/// Writes the files into DIR (creating it). Throws InputError when DIR cannot be created or a
/// file cannot be written.
void WriteWorldFiles(const std::vector<WorldFile>& files, const std::filesystem::path& dir);

/// Checks a loaded generated world: every ROI has texels, the initial pose is free of obstacles
/// (footprint circle vs obstacle bounds in the robot's height band), >= 10 objects of >= 3 kinds
/// and at least one ROI inside a container. Returns one line per problem (empty = passed).
std::vector<std::string> ValidateLoadedWorld(const GeneratedWorld& g, const World& world);

}  // namespace articover
