# Alg. 4 information gain: the GLES backend against closed forms and the CPU ray-casting oracle.
articover_add_test(NAME info_gain_test SOURCES info_gain_test.cpp LIBS articover_gpu GL)
