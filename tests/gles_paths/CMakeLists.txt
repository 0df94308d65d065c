# GL tests of the GLES Bellman-Ford solvers (Alg. 2, Alg. 3, compute tiles): every one must give
# exactly cpu-dijkstra's distances. They FAIL (never skip) without a GLES 3.2 context.
articover_add_test(NAME gles_bellman_ford_test SOURCES gles_bellman_ford_test.cpp
                   LIBS articover_gpu GL)
target_include_directories(gles_bellman_ford_test PRIVATE ${PROJECT_SOURCE_DIR}/gpu/src)
