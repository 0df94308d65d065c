# Alg. 5 spherical panorama: projection math and a rendered box room against a CPU reference.
articover_add_test(NAME panorama_test SOURCES panorama_test.cpp LIBS articover_gpu articover_sim GL)
