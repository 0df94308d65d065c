# CPU backends of Alg. 1-3 (EDT, nav2 costs, Dijkstra / Dial) and the .npy writer. Label: cpu.
# The tests reach the internal CPU backend classes through gpu/src/cpu/cpu_backends.h.
articover_add_test(NAME grid_edt_test SOURCES edt_test.cpp LIBS articover_gpu)
target_include_directories(grid_edt_test PRIVATE ${PROJECT_SOURCE_DIR}/gpu/src)

articover_add_test(NAME grid_costmap_test SOURCES costmap_test.cpp LIBS articover_gpu)
target_include_directories(grid_costmap_test PRIVATE ${PROJECT_SOURCE_DIR}/gpu/src)

articover_add_test(NAME grid_shortest_path_test SOURCES shortest_path_test.cpp LIBS articover_gpu)
target_include_directories(grid_shortest_path_test PRIVATE ${PROJECT_SOURCE_DIR}/gpu/src)

articover_add_test(NAME grid_npy_test SOURCES npy_test.cpp LIBS articover_experiments)
