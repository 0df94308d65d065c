#include "articover/core/image.h"

#include <png.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <string>

#include "articover/core/error.h"

namespace articover {

namespace {
struct FileCloser {
  void operator()(FILE* f) const {
    if (f) std::fclose(f);
  }
};
using File = std::unique_ptr<FILE, FileCloser>;

[[noreturn]] void PngError(png_structp png, png_const_charp msg) {
  // libpng requires that an error handler does not return; longjmp back into WritePng/ReadPng.
  auto* buf = static_cast<std::string*>(png_get_error_ptr(png));
  if (buf) *buf = msg ? msg : "libpng error";
  png_longjmp(png, 1);
}
void PngWarning(png_structp, png_const_charp) {}
}  // namespace

void WritePng(const std::filesystem::path& path, const Image& image) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgba.size() != size_t(image.width) * size_t(image.height) * 4) {
    throw InputError(path.string(), "", "cannot write an empty or malformed image");
  }
  File f(std::fopen(path.c_str(), "wb"));
  if (!f) {
    throw InputError(path.string(), "", std::string("cannot write: ") + std::strerror(errno));
  }
  std::string error;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &error, PngError, PngWarning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    png_destroy_write_struct(&png, &info);
    throw InputError(path.string(), "", "libpng initialisation failed");
  }
  std::vector<png_bytep> rows(size_t(image.height));
  for (int y = 0; y < image.height; ++y) {
    rows[size_t(y)] = const_cast<png_bytep>(image.pixel(0, y));
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw InputError(path.string(), "", "PNG write failed: " + error);
  }
  png_init_io(png, f.get());
  png_set_IHDR(png, info, png_uint_32(image.width), png_uint_32(image.height), 8,
               PNG_COLOR_TYPE_RGBA, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  png_write_image(png, rows.data());
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  if (std::fflush(f.get()) != 0 || std::ferror(f.get())) {
    throw InputError(path.string(), "", std::string("write failed: ") + std::strerror(errno));
  }
}

Image ReadPng(const std::filesystem::path& path) {
  File f(std::fopen(path.c_str(), "rb"));
  if (!f) throw InputError(path.string(), "", std::string("cannot open: ") + std::strerror(errno));
  png_byte sig[8];
  if (std::fread(sig, 1, 8, f.get()) != 8 || png_sig_cmp(sig, 0, 8) != 0) {
    throw InputError(path.string(), "", "not a PNG file");
  }
  std::string error;
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &error, PngError, PngWarning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw InputError(path.string(), "", "libpng initialisation failed");
  }
  Image image;
  std::vector<png_bytep> rows;
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw InputError(path.string(), "", "PNG read failed: " + error);
  }
  png_init_io(png, f.get());
  png_set_sig_bytes(png, 8);
  png_read_info(png, info);
  const png_uint_32 w = png_get_image_width(png, info), h = png_get_image_height(png, info);
  const int color = png_get_color_type(png, info);
  if (png_get_bit_depth(png, info) == 16) png_set_strip_16(png);
  if (color == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if (color == PNG_COLOR_TYPE_GRAY || color == PNG_COLOR_TYPE_GRAY_ALPHA) {
    png_set_expand_gray_1_2_4_to_8(png);
    png_set_gray_to_rgb(png);
  }
  if (png_get_valid(png, info, PNG_INFO_tRNS)) png_set_tRNS_to_alpha(png);
  if (!(color & PNG_COLOR_MASK_ALPHA)) png_set_filler(png, 0xFF, PNG_FILLER_AFTER);
  png_read_update_info(png, info);
  image = Image(int(w), int(h));
  rows.resize(h);
  for (png_uint_32 y = 0; y < h; ++y) rows[y] = image.pixel(0, int(y));
  png_read_image(png, rows.data());
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  return image;
}

// ---- Textures: size checks and decoding through libpng's simplified API ----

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

Image Finish(png_image& image, const std::string& file, const std::string& element, int max_side,
             bool ok_begin) {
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
  Image out;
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

Image LoadPng(const std::filesystem::path& path, int max_side, const std::string& file,
              const std::string& element) {
  png_image image;
  std::memset(&image, 0, sizeof(image));
  image.version = PNG_IMAGE_VERSION;
  const bool ok = png_image_begin_read_from_file(&image, path.c_str()) != 0;
  return Finish(image, file, element, max_side, ok);
}

Image LoadPng(const void* data, size_t size, int max_side, const std::string& file,
              const std::string& element) {
  png_image image;
  std::memset(&image, 0, sizeof(image));
  image.version = PNG_IMAGE_VERSION;
  const bool ok = png_image_begin_read_from_memory(&image, data, size) != 0;
  return Finish(image, file, element, max_side, ok);
}

}  // namespace articover
