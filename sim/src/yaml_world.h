#pragma once
// The world YAML (docs/world-format.md), read strictly: unknown keys, duplicate keys and values of
// the wrong type are errors naming the key path (robot.camera.fov_h_deg) and the line.
#include <filesystem>

#include "loader_common.h"

namespace articover::detail {

World LoadYamlWorld(const std::filesystem::path& path, LoadContext& ctx);

}  // namespace articover::detail
