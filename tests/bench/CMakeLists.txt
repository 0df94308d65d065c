# Smoke test of `articover bench` (tiny sizes, 2 frames): the report's structure, never timings.
articover_add_test(NAME bench_test SOURCES bench_test.cpp LIBS articover_experiments_bench GL)
target_compile_definitions(bench_test PRIVATE ARTICOVER_CLI="$<TARGET_FILE:articover>")
add_dependencies(bench_test articover articover-bench)
# The bench's views (triangles in a view, clip space) and its rasterisation bound (internal API).
articover_add_test(NAME bench_views_test SOURCES bench_views_test.cpp
                   LIBS articover_experiments_bench GL)
