# The bench's external Alg. 4 baseline (Embree ray casting, one ray per pixel) against closed
# forms and against the GLES backend on the cupboard. Without Embree in the build it checks that
# the baseline says so (EnvironmentError).
articover_add_test(NAME embree_info_gain_test SOURCES embree_info_gain_test.cpp
                   LIBS articover_experiments_bench GL)
