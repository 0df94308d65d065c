# Alg. 6 utility maps and the navigation pipeline: CPU oracle, pricing, anchors (cpu label) and
# the GLES integrator vs the oracle on synthetic and rendered panoramas (gl label; FAIL without
# a context).
articover_add_test(NAME utility_cpu_test SOURCES utility_cpu_test.cpp LIBS articover_gpu articover_sim)
target_include_directories(utility_cpu_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/info_gain)
articover_add_test(NAME utility_gles_test SOURCES utility_gles_test.cpp LIBS articover_gpu articover_sim GL)
target_include_directories(utility_gles_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/info_gain)
