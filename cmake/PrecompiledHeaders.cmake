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
endfunction()
