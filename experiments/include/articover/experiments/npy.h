#pragma once
// NumPy .npy files (format version 1.0) for maps: 2D, C order, little-endian float32, int32 or
// uint8. Written so that `numpy.load(path)` gives an array of shape (rows, cols) = (height,
// width) for a grid, row 0 = grid row y = 0. The header is padded with spaces to a multiple of
// 64 bytes, as numpy itself does.
#include <cstdint>
#include <string>
#include <vector>

#include "articover/gpu/grid.h"

namespace articover::experiments {

enum class NpyDtype { kFloat32, kInt32, kUInt8 };

/// "<f4", "<i4" or "|u1".
const char* NpyDescr(NpyDtype dtype);

/// A 2D array as read from a file: raw little-endian bytes of rows * cols elements.
struct NpyArray {
  NpyDtype dtype = NpyDtype::kFloat32;
  int64_t rows = 0;
  int64_t cols = 0;
  std::vector<uint8_t> bytes;

  int64_t size() const { return rows * cols; }
  /// The elements as T; T must match dtype (float, int32_t, uint8_t), else InputError.
  template <typename T>
  std::vector<T> As() const;
};

/// Writes rows * cols elements (row-major). Throws InputError(path, ...) when the file cannot be
/// written.
void WriteNpy(const std::string& path, const float* data, int64_t rows, int64_t cols);
void WriteNpy(const std::string& path, const int32_t* data, int64_t rows, int64_t cols);
void WriteNpy(const std::string& path, const uint8_t* data, int64_t rows, int64_t cols);

/// A grid as a (height, width) array.
template <typename T>
void WriteNpy(const std::string& path, const gpu::Grid<T>& grid) {
  WriteNpy(path, grid.data.data(), grid.height(), grid.width());
}

/// Reads a version 1.0 or 2.0 file holding a 1D (read as 1 x n) or 2D C-order array of one of the
/// three dtypes. Throws InputError(path, element, problem) for anything else.
NpyArray ReadNpy(const std::string& path);

}  // namespace articover::experiments
