# articover_experiments wires everything: the closed loop, logs, sweeps, reports; src/ holds one
# folder per concern (docs/architecture.md). articover_experiments_bench is `articover bench`,
# a target of its own so that its external baselines reach nothing else.
# The `articover` executable is the command line; each subcommand is one cli/cmd_*.cpp that
# registers itself (compiled into the executable, so static registration is never dropped).
set(_src ${CMAKE_CURRENT_SOURCE_DIR}/src)
file(GLOB_RECURSE ARTICOVER_EXP_SOURCES CONFIGURE_DEPENDS ${_src}/loop/*.cpp ${_src}/sweep/*.cpp
     ${_src}/report/*.cpp ${_src}/quality/*.cpp)
add_library(articover_experiments STATIC ${ARTICOVER_EXP_SOURCES})
articover_optimize_lightly(articover_experiments)
target_include_directories(articover_experiments PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# src/: the private headers the folders share (json_file.h).
target_include_directories(articover_experiments PRIVATE ${_src})
target_link_libraries(articover_experiments PUBLIC articover_planner articover_gpu articover_sim
                      nlohmann_json::nlohmann_json)
# yaml-cpp: sweep specs (src/sweep/sweep_spec.cpp); the source dir locates scripts/report.py.
target_link_libraries(articover_experiments PRIVATE yaml-cpp)
target_compile_definitions(articover_experiments PRIVATE ARTICOVER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# python:MODULE:CLASS planners run articover's Python host from here
# (src/loop/external_planner.cpp).
target_compile_definitions(articover_experiments PRIVATE
                           ARTICOVER_PYTHON_DIR="${CMAKE_BINARY_DIR}/python")
# The git revision of run manifests, taken at every build (cmake/GitRevision.cmake).
set(ARTICOVER_GIT_REV_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/articover_git_rev.h)
add_custom_target(articover_git_rev ALL
                  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                          -DOUT=${ARTICOVER_GIT_REV_HEADER} -P ${PROJECT_SOURCE_DIR}/cmake/GitRevision.cmake
                  BYPRODUCTS ${ARTICOVER_GIT_REV_HEADER}
                  COMMENT "git revision for run manifests" VERBATIM)
add_dependencies(articover_experiments articover_git_rev)
target_include_directories(articover_experiments PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)

# The Table II benchmark (src/bench/). Not named articover_bench: that is the Google Benchmark
# executable of bench/ (docs/benchmarks.md).
file(GLOB_RECURSE ARTICOVER_EXP_BENCH_SOURCES CONFIGURE_DEPENDS ${_src}/bench/*.cpp)
add_library(articover_experiments_bench STATIC ${ARTICOVER_EXP_BENCH_SOURCES})
target_link_libraries(articover_experiments_bench PUBLIC articover_experiments)
# The bench's external baselines, when found (cmake/ExternalBaselines.cmake). PUBLIC definitions:
# the bench tests check that a baseline the build has is measured.
if(ARTICOVER_HAVE_OPENCV)
  target_link_libraries(articover_experiments_bench PRIVATE articover_opencv)
  target_compile_definitions(articover_experiments_bench PUBLIC ARTICOVER_HAVE_OPENCV=1)
endif()
if(ARTICOVER_HAVE_EMBREE)
  target_link_libraries(articover_experiments_bench PRIVATE embree)
  target_compile_definitions(articover_experiments_bench PUBLIC ARTICOVER_HAVE_EMBREE=1)
endif()

file(GLOB ARTICOVER_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
# `articover bench` runs the harness `articover-bench` beside it (cli/cmd_bench_forward.cpp), so
# the command line that `make run` builds does not wait for the bench library.
list(REMOVE_ITEM ARTICOVER_CLI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/cli/cmd_bench.cpp)
add_executable(articover-bench cli/main.cpp cli/cmd_bench.cpp)
articover_optimize_lightly(articover-bench)
target_include_directories(articover-bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cli)
target_link_libraries(articover-bench PRIVATE articover_experiments_bench CLI11::CLI11)
set_target_properties(articover-bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
add_executable(articover ${ARTICOVER_CLI_SOURCES})
articover_optimize_lightly(articover)
# The subcommand files are small and each parses CLI11, nlohmann-json and the experiments
# headers: compiled as two unity sources (one per core of the smallest machine) they parse
# them twice instead of fourteen times. Each file keeps its names in its own namespace.
set_target_properties(articover PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 7)
target_include_directories(articover PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cli)
target_link_libraries(articover PRIVATE articover_experiments CLI11::CLI11)
set_target_properties(articover PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

if(ARTICOVER_BUILD_BENCHMARKS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
