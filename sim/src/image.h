#pragma once
// Minimal PNG access through libpng (ROI textures in compat mode, texture size limits).
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace articover::detail {

/// 8-bit RGBA image, rows top to bottom as stored in the file.
struct RgbaImage {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> rgba;  // width * height * 4
};

/// Width and height from a PNG header; nullopt if the file is not a readable PNG.
std::optional<std::pair<int, int>> PngSize(const std::filesystem::path& path);
std::optional<std::pair<int, int>> PngSize(const void* data, size_t size);

/// Decodes a PNG (any colour type) to RGBA8. Throws InputError(file, element, ...) on failure
/// or when a side exceeds max_side.
RgbaImage LoadPng(const std::filesystem::path& path, int max_side, const std::string& file,
                  const std::string& element);
RgbaImage LoadPng(const void* data, size_t size, int max_side, const std::string& file,
                  const std::string& element);

}  // namespace articover::detail
