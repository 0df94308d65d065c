# Smoke test of `articover bench` (tiny sizes, 2 frames): the report's structure, never timings.
articover_add_test(NAME bench_test SOURCES bench_test.cpp LIBS articover_experiments GL)
