#pragma once
// An 8-bit RGBA picture in memory and PNG files (libpng). Row 0 is the TOP row of the picture
// (as image files and viewers have it; GL's glReadPixels gives the bottom row first, the
// renderers flip it).
#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace articover {

struct Image {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> rgba;  // width * height * 4 bytes, row-major from the top row

  Image() = default;
  Image(int w, int h) : width(w), height(h), rgba(size_t(w) * size_t(h) * 4, 0) {}

  uint8_t* pixel(int x, int y) { return rgba.data() + (size_t(y) * width + x) * 4; }
  const uint8_t* pixel(int x, int y) const { return rgba.data() + (size_t(y) * width + x) * 4; }
  std::array<uint8_t, 4> At(int x, int y) const {
    const uint8_t* p = pixel(x, y);
    return {p[0], p[1], p[2], p[3]};
  }
  bool empty() const { return width == 0 || height == 0; }
};

/// Writes an 8-bit RGBA PNG. Throws articover::InputError(path, "", why) if the file cannot be
/// written (missing directory, no permission).
void WritePng(const std::filesystem::path& path, const Image& image);

/// Reads any 8-bit or 16-bit PNG (grey, palette, RGB, with or without alpha) as RGBA8. Throws
/// articover::InputError(path, "", why) if it is missing or not a PNG.
Image ReadPng(const std::filesystem::path& path);

/// Width and height from a PNG header; nullopt if the data is not a readable PNG.
std::optional<std::pair<int, int>> PngSize(const std::filesystem::path& path);
std::optional<std::pair<int, int>> PngSize(const void* data, size_t size);

/// Decodes a texture PNG (any colour type) to RGBA8. Throws InputError(file, element, ...) when
/// it cannot be decoded or a side exceeds max_side.
Image LoadPng(const std::filesystem::path& path, int max_side, const std::string& file,
              const std::string& element);
Image LoadPng(const void* data, size_t size, int max_side, const std::string& file,
              const std::string& element);

}  // namespace articover
