#include "articover/experiments/npy.h"

#include <bit>
#include <cstring>
#include <fstream>
#include <sstream>
#include <type_traits>

#include "articover/core/error.h"

namespace articover::experiments {
namespace {

static_assert(std::endian::native == std::endian::little, "npy I/O assumes a little-endian host");

size_t ElementSize(NpyDtype d) { return d == NpyDtype::kUInt8 ? 1 : 4; }

void Write(const std::string& path, NpyDtype dtype, const void* data, int64_t rows, int64_t cols) {
  if (rows < 0 || cols < 0) {
    throw InputError(path, "shape",
                     "negative shape (" + std::to_string(rows) + ", " + std::to_string(cols) + ")");
  }
  std::string header = std::string("{'descr': '") + NpyDescr(dtype) +
                       "', 'fortran_order': False, 'shape': (" + std::to_string(rows) + ", " +
                       std::to_string(cols) + "), }";
  // magic (6) + version (2) + header length (2) + header + '\n', padded to a multiple of 64.
  const size_t unpadded = 10 + header.size() + 1;
  const size_t total = (unpadded + 63) / 64 * 64;
  header.append(total - unpadded, ' ');
  header.push_back('\n');
  if (header.size() > 65535) throw InputError(path, "shape", "header too long");
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw InputError(path, "", "cannot open for writing");
  const char magic[8] = {'\x93', 'N', 'U', 'M', 'P', 'Y', 1, 0};
  out.write(magic, 8);
  const uint16_t len = static_cast<uint16_t>(header.size());
  const char len_le[2] = {static_cast<char>(len & 0xff), static_cast<char>(len >> 8)};
  out.write(len_le, 2);
  out.write(header.data(), static_cast<std::streamsize>(header.size()));
  out.write(static_cast<const char*>(data),
            static_cast<std::streamsize>(rows * cols * ElementSize(dtype)));
  out.close();
  if (!out) throw InputError(path, "", "write failed");
}

/// The text after 'key': in a header dict, up to (not including) the next top-level ',' or '}'.
std::string DictValue(const std::string& path, const std::string& header, const std::string& key) {
  size_t k = header.find("'" + key + "'");
  if (k == std::string::npos) k = header.find("\"" + key + "\"");
  if (k == std::string::npos) throw InputError(path, "header", "no '" + key + "' entry");
  size_t p = header.find(':', k);
  if (p == std::string::npos) throw InputError(path, "header", "malformed '" + key + "' entry");
  ++p;
  while (p < header.size() && header[p] == ' ') ++p;
  size_t e = p;
  int depth = 0;
  while (e < header.size()) {
    const char c = header[e];
    if (c == '(') ++depth;
    if (c == ')') --depth;
    if (depth == 0 && (c == ',' || c == '}')) break;
    if (depth < 0) break;
    ++e;
  }
  if (e < header.size() && header[e] == ')') ++e;
  return header.substr(p, e - p);
}

}  // namespace

const char* NpyDescr(NpyDtype dtype) {
  switch (dtype) {
    case NpyDtype::kFloat32:
      return "<f4";
    case NpyDtype::kInt32:
      return "<i4";
    case NpyDtype::kUInt8:
      return "|u1";
  }
  return "?";
}

void WriteNpy(const std::string& path, const float* data, int64_t rows, int64_t cols) {
  Write(path, NpyDtype::kFloat32, data, rows, cols);
}
void WriteNpy(const std::string& path, const int32_t* data, int64_t rows, int64_t cols) {
  Write(path, NpyDtype::kInt32, data, rows, cols);
}
void WriteNpy(const std::string& path, const uint8_t* data, int64_t rows, int64_t cols) {
  Write(path, NpyDtype::kUInt8, data, rows, cols);
}

NpyArray ReadNpy(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open for reading");
  char magic[8];
  if (!in.read(magic, 8) || std::memcmp(magic, "\x93NUMPY", 6) != 0) {
    throw InputError(path, "", "not a .npy file (bad magic)");
  }
  const int major = static_cast<unsigned char>(magic[6]);
  uint32_t header_len = 0;
  if (major == 1) {
    unsigned char b[2];
    if (!in.read(reinterpret_cast<char*>(b), 2)) throw InputError(path, "header", "truncated");
    header_len = b[0] | (b[1] << 8);
  } else if (major == 2 || major == 3) {
    unsigned char b[4];
    if (!in.read(reinterpret_cast<char*>(b), 4)) throw InputError(path, "header", "truncated");
    header_len = b[0] | (b[1] << 8) | (b[2] << 16) | (static_cast<uint32_t>(b[3]) << 24);
  } else {
    throw InputError(path, "version", "unsupported .npy version " + std::to_string(major));
  }
  if (header_len > (1u << 20)) throw InputError(path, "header", "implausibly long header");
  std::string header(header_len, '\0');
  if (!in.read(header.data(), header_len)) throw InputError(path, "header", "truncated");

  NpyArray a;
  std::string descr = DictValue(path, header, "descr");
  if (descr.size() >= 2 && (descr.front() == '\'' || descr.front() == '"')) {
    descr = descr.substr(1, descr.size() - 2);
  }
  if (descr == "<f4") {
    a.dtype = NpyDtype::kFloat32;
  } else if (descr == "<i4") {
    a.dtype = NpyDtype::kInt32;
  } else if (descr == "|u1" || descr == "<u1" || descr == "u1") {
    a.dtype = NpyDtype::kUInt8;
  } else {
    throw InputError(path, "descr", "unsupported dtype '" + descr + "' (need <f4, <i4 or |u1)");
  }
  const std::string fortran = DictValue(path, header, "fortran_order");
  if (fortran != "False") {
    throw InputError(path, "fortran_order", "only C-order arrays are supported, got " + fortran);
  }
  const std::string shape = DictValue(path, header, "shape");
  std::vector<int64_t> dims;
  {
    std::string s;
    for (char c : shape) s.push_back(c == '(' || c == ')' || c == ',' ? ' ' : c);
    std::istringstream ss(s);
    std::string tok;
    while (ss >> tok) {
      try {
        size_t used = 0;
        const long long v = std::stoll(tok, &used);
        if (used != tok.size() || v < 0) throw std::invalid_argument(tok);
        dims.push_back(v);
      } catch (const std::exception&) {
        throw InputError(path, "shape", "bad shape " + shape);
      }
    }
  }
  if (dims.size() == 1) {
    a.rows = 1;
    a.cols = dims[0];
  } else if (dims.size() == 2) {
    a.rows = dims[0];
    a.cols = dims[1];
  } else {
    throw InputError(path, "shape", "need a 1D or 2D array, got shape " + shape);
  }
  const int64_t nbytes = a.size() * static_cast<int64_t>(ElementSize(a.dtype));
  a.bytes.resize(static_cast<size_t>(nbytes));
  if (nbytes > 0 && !in.read(reinterpret_cast<char*>(a.bytes.data()), nbytes)) {
    throw InputError(path, "data",
                     "truncated: expected " + std::to_string(nbytes) + " bytes of data");
  }
  return a;
}

template <typename T>
std::vector<T> NpyArray::As() const {
  constexpr NpyDtype want = std::is_same_v<T, float>     ? NpyDtype::kFloat32
                            : std::is_same_v<T, int32_t> ? NpyDtype::kInt32
                                                         : NpyDtype::kUInt8;
  if (dtype != want) {
    throw InputError(
        "", "descr",
        std::string("array has dtype ") + NpyDescr(dtype) + ", requested " + NpyDescr(want));
  }
  std::vector<T> v(static_cast<size_t>(size()));
  if (!v.empty()) std::memcpy(v.data(), bytes.data(), bytes.size());
  return v;
}

template std::vector<float> NpyArray::As<float>() const;
template std::vector<int32_t> NpyArray::As<int32_t>() const;
template std::vector<uint8_t> NpyArray::As<uint8_t>() const;

}  // namespace articover::experiments
