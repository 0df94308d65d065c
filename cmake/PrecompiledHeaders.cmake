# Precompiled headers: Eigen, nlohmann-json and the standard library headers are parsed by
# almost every translation unit, and parsing them is a large part of a fresh build on a small
# machine. Each library target precompiles them once (a target's headers must be built with its
# own flags). OFF builds every file from plain includes, which also catches a missing #include.
option(ARTICOVER_PRECOMPILE_HEADERS "Precompile the widely used third-party headers" ON)

function(articover_precompile_headers target)
  if(NOT ARTICOVER_PRECOMPILE_HEADERS)
    return()
  endif()
  target_precompile_headers(${target} PRIVATE
    <algorithm> <cmath> <cstdint> <filesystem> <functional> <map> <memory> <optional> <set>
    <sstream> <string> <unordered_map> <vector>
    <Eigen/Core> <Eigen/Geometry> <nlohmann/json.hpp> ${ARGN})
  # With the standard headers precompiled, GCC 12's -O3 inliner reports std::string's own
  # memcpy in string concatenations as out of bounds (a known false-positive class of
  # -Warray-bounds; the same files compiled from plain includes give no warning). The bounds
  # stay checked where it matters: by ASan in `make test-asan` and by clang in `make fuzz`.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(${target} PRIVATE -Wno-array-bounds)
  endif()
endfunction()
