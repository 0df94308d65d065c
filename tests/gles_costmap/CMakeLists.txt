# GL tests of Alg. 1 on GLES (llvmpipe in CI): occupancy by rendering vs its CPU reference, the
# jump flood backends vs the exact EDT, the auto backend policy. They FAIL without a context.
articover_add_test(NAME gles_jfa_test SOURCES gles_jfa_test.cpp LIBS articover_gpu GL)
articover_add_test(NAME gles_occupancy_test SOURCES gles_occupancy_test.cpp LIBS articover_gpu articover_sim GL)
target_include_directories(gles_jfa_test PRIVATE ${PROJECT_SOURCE_DIR}/gpu/src)
target_include_directories(gles_occupancy_test PRIVATE ${PROJECT_SOURCE_DIR}/gpu/src)
articover_add_test(NAME gles_auto_backend_test SOURCES auto_backend_test.cpp LIBS articover_gpu GL)
target_include_directories(gles_auto_backend_test PRIVATE ${PROJECT_SOURCE_DIR}/gpu/src)
