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
option(ARTICOVER_SANITIZE "Build with ASan + UBSan" OFF)

if(ARTICOVER_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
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
find_package(Threads REQUIRED)
find_package(ompl REQUIRED)   # OMPL_INCLUDE_DIRS / OMPL_LIBRARIES (no imported target)
find_library(EGL_LIBRARY EGL REQUIRED)
find_library(GLESv2_LIBRARY GLESv2 REQUIRED)
find_program(GLSLANG_VALIDATOR glslangValidator)

# git revision for run manifests
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE ARTICOVER_GIT_REV OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT ARTICOVER_GIT_REV)
  set(ARTICOVER_GIT_REV "unknown")
endif()

include(cmake/EmbedShaders.cmake)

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
