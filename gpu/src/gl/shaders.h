#pragma once
// The shader table generated at build time by cmake/EmbedShaders.cmake from shaders/:
// file name ("scene_roi.frag", "common.glsl") -> source text. Internal to articover_gpu.
#include <map>
#include <string>
#include <string_view>

namespace articover::gpu::detail {

const std::map<std::string, std::string_view>& EmbeddedShaders();

}  // namespace articover::gpu::detail
