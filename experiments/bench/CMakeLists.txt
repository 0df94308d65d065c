# articover_bench: Google Benchmark timings of the grid stages (bench_grid.cpp) and of Alg. 4-6
# (bench_ig.cpp) (costmap distance transforms and
# shortest-path solvers, CPU and GLES, interleaved in one process). See docs/benchmarks.md.
find_package(benchmark REQUIRED)
add_executable(articover_bench bench_grid.cpp bench_ig.cpp)
# bench_ig.cpp (Alg. 4-6) loads worlds/cupboard from the source tree.
set_source_files_properties(bench_ig.cpp PROPERTIES COMPILE_DEFINITIONS
                            ARTICOVER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(articover_bench PRIVATE ${PROJECT_SOURCE_DIR}/gpu/src)
target_link_libraries(articover_bench PRIVATE articover_experiments_bench benchmark::benchmark)
set_target_properties(articover_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
