#pragma once
// Collada scenes in the original implementation's conventions ("compat mode", docs/compat.md).
#include <filesystem>

#include "loader_common.h"

namespace articover::detail {

/// Loads the scene with every default filled in (reachable plane from `Plane`, or the default
/// one when there is no `Plane`; ROIs from `target*`; animated nodes as keyframed joints and
/// articulated objects).
World LoadColladaCompat(const std::filesystem::path& path, LoadContext& ctx);

/// A bare mesh file (.obj, .stl, .ply, .gltf, .glb): one static link, no ROI.
World LoadBareMesh(const std::filesystem::path& path, LoadContext& ctx);

}  // namespace articover::detail
