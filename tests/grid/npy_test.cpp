// .npy writer/reader: round trips, the 64-byte header alignment, errors, and numpy itself
// (/usr/bin/python3 with python3-numpy, which scripts/setup.sh installs) reading our files.
#include "articover/experiments/npy.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include <unistd.h>

#include "articover/core/error.h"

namespace articover::experiments {
namespace {

namespace fs = std::filesystem;

fs::path TempDir() {
  const fs::path d = fs::temp_directory_path() /
                     ("articover_npy_test_" + std::to_string(static_cast<long>(::getpid())));
  fs::create_directories(d);
  return d;
}

std::string ReadAll(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

gpu::GridGeometry Geometry(int w, int h) {
  gpu::GridGeometry g;
  g.width = w;
  g.height = h;
  return g;
}

TEST(NpyTest, RoundTripAllDtypes) {
  const fs::path dir = TempDir();
  gpu::Grid<float> f(Geometry(7, 3));
  for (size_t i = 0; i < f.data.size(); ++i) f.data[i] = 0.25f * i - 1.0f;
  f.data[4] = std::numeric_limits<float>::infinity();
  gpu::Grid<int32_t> n(Geometry(5, 4));
  for (size_t i = 0; i < n.data.size(); ++i) n.data[i] = static_cast<int32_t>(i * 1000003) - 7;
  n.data[0] = INT32_MAX;
  n.data[1] = INT32_MIN;
  gpu::Grid<uint8_t> u(Geometry(9, 2));
  for (size_t i = 0; i < u.data.size(); ++i) u.data[i] = static_cast<uint8_t>(i * 29);
  WriteNpy((dir / "f.npy").string(), f);
  WriteNpy((dir / "n.npy").string(), n);
  WriteNpy((dir / "u.npy").string(), u);

  const NpyArray rf = ReadNpy((dir / "f.npy").string());
  EXPECT_EQ(rf.dtype, NpyDtype::kFloat32);
  EXPECT_EQ(rf.rows, 3);
  EXPECT_EQ(rf.cols, 7);
  EXPECT_EQ(rf.As<float>(), f.data);
  const NpyArray rn = ReadNpy((dir / "n.npy").string());
  EXPECT_EQ(rn.dtype, NpyDtype::kInt32);
  EXPECT_EQ(rn.rows, 4);
  EXPECT_EQ(rn.cols, 5);
  EXPECT_EQ(rn.As<int32_t>(), n.data);
  const NpyArray ru = ReadNpy((dir / "u.npy").string());
  EXPECT_EQ(ru.dtype, NpyDtype::kUInt8);
  EXPECT_EQ(ru.As<uint8_t>(), u.data);
  EXPECT_THROW(ru.As<float>(), InputError);

  // Version 1.0 header, data starting at a multiple of 64 bytes.
  for (const char* name : {"f.npy", "n.npy", "u.npy"}) {
    const std::string bytes = ReadAll(dir / name);
    ASSERT_GE(bytes.size(), 64u);
    EXPECT_EQ(bytes.substr(0, 6), "\x93NUMPY");
    EXPECT_EQ(bytes[6], 1);
    EXPECT_EQ(bytes[7], 0);
    const size_t header_len =
        static_cast<unsigned char>(bytes[8]) | (static_cast<unsigned char>(bytes[9]) << 8);
    EXPECT_EQ((10 + header_len) % 64, 0u) << name;
    EXPECT_EQ(bytes[10 + header_len - 1], '\n') << name;
  }
  fs::remove_all(dir);
}

TEST(NpyTest, EmptyAndRawPointerWrites) {
  const fs::path dir = TempDir();
  WriteNpy((dir / "e.npy").string(), static_cast<const float*>(nullptr), 0, 5);
  const NpyArray e = ReadNpy((dir / "e.npy").string());
  EXPECT_EQ(e.rows, 0);
  EXPECT_EQ(e.cols, 5);
  EXPECT_TRUE(e.As<float>().empty());
  fs::remove_all(dir);
}

TEST(NpyTest, BadFilesAreInputErrors) {
  const fs::path dir = TempDir();
  EXPECT_THROW(ReadNpy((dir / "missing.npy").string()), InputError);
  { std::ofstream((dir / "junk.npy").string(), std::ios::binary) << "not numpy at all"; }
  EXPECT_THROW(ReadNpy((dir / "junk.npy").string()), InputError);
  // Truncated data.
  gpu::Grid<int32_t> n(Geometry(10, 10), 3);
  WriteNpy((dir / "t.npy").string(), n);
  const std::string bytes = ReadAll(dir / "t.npy");
  {
    std::ofstream out((dir / "t.npy").string(), std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size() - 8));
  }
  try {
    ReadNpy((dir / "t.npy").string());
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), (dir / "t.npy").string());
    EXPECT_EQ(e.element(), "data");
  }
  EXPECT_THROW(WriteNpy((dir / "no_such_dir" / "x.npy").string(), n), InputError);
  fs::remove_all(dir);
}

TEST(NpyTest, NumpyReadsOurFiles) {
  if (!fs::exists("/usr/bin/python3")) GTEST_SKIP() << "/usr/bin/python3 not installed";
  const fs::path dir = TempDir();
  gpu::Grid<float> f(Geometry(4, 3));
  for (size_t i = 0; i < f.data.size(); ++i) f.data[i] = 0.5f * i;
  gpu::Grid<int32_t> n(Geometry(2, 5));
  for (size_t i = 0; i < n.data.size(); ++i) n.data[i] = -3 * static_cast<int32_t>(i);
  gpu::Grid<uint8_t> u(Geometry(3, 1));
  u.data = {0, 128, 255};
  WriteNpy((dir / "f.npy").string(), f);
  WriteNpy((dir / "n.npy").string(), n);
  WriteNpy((dir / "u.npy").string(), u);
  // numpy (python3-numpy, installed by scripts/setup.sh) must load every file with the right
  // dtype, shape and values; it also writes one file that our reader must load.
  const std::string script =
      "import numpy as np, sys\n"
      "d = sys.argv[1]\n"
      "f = np.load(d + '/f.npy'); n = np.load(d + '/n.npy'); u = np.load(d + '/u.npy')\n"
      "assert f.dtype == np.float32 and f.shape == (3, 4), (f.dtype, f.shape)\n"
      "assert (f == 0.5 * np.arange(12).reshape(3, 4)).all(), f\n"
      "assert n.dtype == np.int32 and n.shape == (5, 2), (n.dtype, n.shape)\n"
      "assert (n == -3 * np.arange(10).reshape(5, 2)).all(), n\n"
      "assert u.dtype == np.uint8 and u.shape == (1, 3) and list(u[0]) == [0, 128, 255]\n"
      "np.save(d + '/py.npy', np.arange(6, dtype=np.int32).reshape(2, 3) * 7)\n";
  { std::ofstream((dir / "check.py").string()) << script; }
  const std::string cmd = "/usr/bin/python3 " + (dir / "check.py").string() + " " + dir.string();
  ASSERT_EQ(std::system(cmd.c_str()), 0) << "numpy could not read our files: " << cmd;
  const NpyArray py = ReadNpy((dir / "py.npy").string());
  EXPECT_EQ(py.rows, 2);
  EXPECT_EQ(py.cols, 3);
  EXPECT_EQ(py.As<int32_t>(), (std::vector<int32_t>{0, 7, 14, 21, 28, 35}));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace articover::experiments
