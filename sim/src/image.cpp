#include "image.h"

#include <png.h>

#include <cstring>
#include <fstream>

#include "articover/sim/error.h"

namespace articover::detail {

namespace {

std::optional<std::pair<int, int>> SizeFromHeader(const uint8_t* d, size_t n) {
  static const uint8_t kSig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (n < 24 || std::memcmp(d, kSig, 8) != 0 || std::memcmp(d + 12, "IHDR", 4) != 0) {
    return std::nullopt;
  }
  auto be32 = [](const uint8_t* p) {
    return (uint32_t(p[0]) << 24) | (uint32_t(p[1]) << 16) | (uint32_t(p[2]) << 8) | p[3];
  };
  const uint32_t w = be32(d + 16), h = be32(d + 20);
  if (w == 0 || h == 0 || w > 0x7fffffffu || h > 0x7fffffffu) return std::nullopt;
  return std::make_pair(static_cast<int>(w), static_cast<int>(h));
}

RgbaImage Finish(png_image& image, const std::string& file, const std::string& element,
                 int max_side, bool ok_begin) {
  if (!ok_begin) {
    const std::string msg = image.message;
    png_image_free(&image);
    throw InputError(file, element, "cannot decode PNG: " + msg);
  }
  if (static_cast<int64_t>(image.width) > max_side ||
      static_cast<int64_t>(image.height) > max_side) {
    png_image_free(&image);
    throw InputError(file, element,
                     "texture is " + std::to_string(image.width) + "x" +
                         std::to_string(image.height) + ", above the limit of " +
                         std::to_string(max_side) + " per side");
  }
  image.format = PNG_FORMAT_RGBA;
  RgbaImage out;
  out.width = static_cast<int>(image.width);
  out.height = static_cast<int>(image.height);
  out.rgba.resize(PNG_IMAGE_SIZE(image));
  if (!png_image_finish_read(&image, nullptr, out.rgba.data(), 0, nullptr)) {
    const std::string msg = image.message;
    png_image_free(&image);
    throw InputError(file, element, "cannot decode PNG: " + msg);
  }
  return out;
}

}  // namespace

std::optional<std::pair<int, int>> PngSize(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  uint8_t header[24];
  if (!in.read(reinterpret_cast<char*>(header), sizeof(header))) return std::nullopt;
  return SizeFromHeader(header, sizeof(header));
}

std::optional<std::pair<int, int>> PngSize(const void* data, size_t size) {
  return SizeFromHeader(static_cast<const uint8_t*>(data), size);
}

RgbaImage LoadPng(const std::filesystem::path& path, int max_side, const std::string& file,
                  const std::string& element) {
  png_image image;
  std::memset(&image, 0, sizeof(image));
  image.version = PNG_IMAGE_VERSION;
  const bool ok = png_image_begin_read_from_file(&image, path.c_str()) != 0;
  return Finish(image, file, element, max_side, ok);
}

RgbaImage LoadPng(const void* data, size_t size, int max_side, const std::string& file,
                  const std::string& element) {
  png_image image;
  std::memset(&image, 0, sizeof(image));
  image.version = PNG_IMAGE_VERSION;
  const bool ok = png_image_begin_read_from_memory(&image, data, size) != 0;
  return Finish(image, file, element, max_side, ok);
}

}  // namespace articover::detail
