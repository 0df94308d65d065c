#pragma once
// Scene composition in the world YAML (`objects:` and `room:`, docs/world-format.md): URDF and
// mesh files placed on the floor under a name prefix, checked for overlaps, optionally inside a
// room with walls.
#include <filesystem>
#include <optional>
#include <vector>

#include "articover/core/yaml_reader.h"
#include "loader_common.h"
#include "urdf.h"

namespace articover::detail {

/// What a composition added, for the loader's defaults.
struct Composition {
  size_t first_joint = 0;           // World::joints from here on belong to placed objects
  int placed_objects = 0;           // how many `objects` entries were placed
  std::optional<AlignedBox2> room;  // the room's interior in the floor plane, if there is one

  bool empty() const { return placed_objects == 0 && !room; }
};

/// Reads `objects` and `room` of the world file's top-level map and adds them to `world`, with
/// their URDF shapes appended to `shapes` (for `visual:` and roi-marked ROIs). Link and joint
/// names are prefixed "NAME/"; each object hangs from links[0] by a fixed joint named NAME.
Composition Compose(StrictYamlMap& top, World& world, std::vector<UrdfShape>& shapes,
                    const std::filesystem::path& dir, LoadContext& ctx);

/// The reachable plane of a composition whose file gives none: the room's interior, else the
/// floor-plane bounds of all geometry grown by 1.5 m (room to drive around every object).
ReachableSurface ComposedReachable(const World& world, const Composition& composition);

}  // namespace articover::detail
