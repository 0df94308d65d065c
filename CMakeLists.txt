cmake_minimum_required(VERSION 3.25)
project(articover VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# ccache, when present, shares compiled objects between build directories.
find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

option(ARTICOVER_BUILD_TESTS "Build the test suite" ON)
option(ARTICOVER_BUILD_BENCHMARKS "Build the benchmark target" ON)
option(ARTICOVER_GL_CHECKS "glGetError after every pass (always on in tests)" ON)
# Sanitizers on every target: a -fsanitize list ("address,undefined"; ON means that list too).
# UBSan findings abort (-fno-sanitize-recover) so that ctest sees them; `make test-asan` runs the
# suite so (docs/reliability.md).
set(ARTICOVER_SANITIZE "" CACHE STRING "Sanitizers for every target, e.g. address,undefined")
option(ARTICOVER_FUZZ "Build the libFuzzer targets in tests/fuzz (clang only)" OFF)
if(ARTICOVER_SANITIZE STREQUAL "ON")
  set(ARTICOVER_SANITIZE "address,undefined")
endif()
if(ARTICOVER_FUZZ)
  # libFuzzer's coverage instrumentation on every library the targets link (tests/fuzz).
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "ARTICOVER_FUZZ needs clang (CC=clang CXX=clang++); `make fuzz` sets it")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(ARTICOVER_SANITIZE AND NOT ARTICOVER_SANITIZE STREQUAL "OFF")
  add_compile_options(-fsanitize=${ARTICOVER_SANITIZE} -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${ARTICOVER_SANITIZE})
endif()
add_compile_options(-Wall -Wextra -Wno-unused-parameter)

# ---- Dependencies (all from Debian 12; scripts/setup.sh installs them) ----
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
# Bullet: Debian ships float32 and float64 builds. We use the float32 build through pkg-config
# and check sizeof(btScalar) in a test (a define/library mismatch corrupts memory silently).
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet)
find_package(assimp 5.2 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(tinyxml2 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PNG REQUIRED)
find_package(ZLIB REQUIRED)  # the world builder writes target.png with zlib directly (byte-stable)
find_package(Threads REQUIRED)
find_package(ompl REQUIRED)   # OMPL_INCLUDE_DIRS / OMPL_LIBRARIES (no imported target)
find_library(EGL_LIBRARY EGL REQUIRED)
find_library(GLESv2_LIBRARY GLESv2 REQUIRED)
find_program(GLSLANG_VALIDATOR glslangValidator)
# The Python module (python/): Debian's interpreter, whose numpy and pybind11 the set-up
# installs (a pyenv or venv python3 earlier on PATH would lack them).
if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 3.9 REQUIRED COMPONENTS Interpreter Development.Module NumPy)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.10 REQUIRED CONFIG)
include(cmake/ExternalBaselines.cmake)

include(cmake/EmbedShaders.cmake)
include(cmake/LightOptimization.cmake)

add_subdirectory(core)
add_subdirectory(sim)
add_subdirectory(gpu)
add_subdirectory(planner)
add_subdirectory(experiments)

if(ARTICOVER_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
# After enable_testing(): python/ adds the Python tests. Not in sanitizer builds: the
# interpreter would need the sanitizer runtime preloaded, and the C++ tests cover the same
# library code there.
if(ARTICOVER_SANITIZE AND NOT ARTICOVER_SANITIZE STREQUAL "OFF")
  message(STATUS "python/: not built with sanitizers (${ARTICOVER_SANITIZE})")
else()
  add_subdirectory(python)
endif()

# The command line and the Python module: what `make run` leaves built (it builds `articover`
# first, runs the kitchen job, then this).
add_custom_target(articover_run_targets)
add_dependencies(articover_run_targets articover)
if(TARGET _articover)
  add_dependencies(articover_run_targets _articover)
endif()
