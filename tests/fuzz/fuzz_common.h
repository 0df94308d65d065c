#pragma once
// Shared by the libFuzzer targets (tests/fuzz/README.md): the loaders read files by path, so
// each input is written to a file in a per-process scratch directory that also links the
// shipped worlds' files (so that a mutated world YAML still finds "cupboard.urdf" next to it
// and a spec's "../../../worlds/..." resolves) and the loader runs on that path.
//
// A loader may reject an input only with articover::InputError (bad input, exit code 2) or
// EnvironmentError; any other exception escaping is a bug and aborts the fuzzer like a crash.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

#include "articover/core/error.h"

namespace articover::fuzz {

inline const std::filesystem::path& ScratchDir() {
  static const std::filesystem::path dir = [] {
    namespace fs = std::filesystem;
    const fs::path d = fs::temp_directory_path() / ("articover_fuzz_" + std::to_string(::getpid()));
    fs::remove_all(d);
    fs::create_directories(d / "a" / "b" / "c");
    std::error_code ec;
    const fs::path worlds = fs::path(ARTICOVER_SOURCE_DIR) / "worlds";
    fs::create_directory_symlink(worlds, d / "worlds", ec);
    for (const char* sub : {"cupboard", "kitchen", "office", "compat_cupboard"}) {
      for (const auto& e : fs::directory_iterator(worlds / sub, ec)) {
        fs::create_symlink(e.path(), d / e.path().filename(), ec);
      }
    }
    // Removed at a normal exit; a crash leaves it for the post-mortem.
    std::atexit([] {
      std::error_code e;
      std::filesystem::remove_all(
          std::filesystem::temp_directory_path() / ("articover_fuzz_" + std::to_string(::getpid())),
          e);
    });
    return d;
  }();
  return dir;
}

inline std::filesystem::path WriteInput(const std::string& relative, const uint8_t* data,
                                        size_t size) {
  const std::filesystem::path p = ScratchDir() / relative;
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
  return p;
}

// Runs `load`; the expected rejections are swallowed, anything else aborts with its message.
template <typename Fn>
void ExpectOnlyInputErrors(Fn&& load) {
  try {
    load();
  } catch (const InputError&) {
  } catch (const EnvironmentError&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz: a non-InputError exception escaped: %s\n", e.what());
    std::abort();
  }
}

}  // namespace articover::fuzz
