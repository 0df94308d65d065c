#pragma once
// Loading worlds. Every failure throws articover::InputError naming the file, the element and
// the problem (see docs/world-format.md for the formats and their defaults).
#include <filesystem>
#include <string>
#include <vector>

#include "articover/core/world.h"

namespace articover {

struct LoadOptions {
  std::vector<std::filesystem::path> package_paths;  // extra roots for package://NAME/...
  double texels_per_m = 0.0;                         // 0 = the file's value or the default 100
};

/// Loads a world YAML (.yaml/.yml), a bare URDF (.urdf) or a bare Collada scene in the
/// original implementation's conventions (.dae), dispatching on the extension.
World LoadWorld(const std::filesystem::path& path, const LoadOptions& options = {});

}  // namespace articover
