# Alg. 4 information gain: the GLES backend against closed forms and the CPU ray-casting oracle.
articover_add_test(NAME info_gain_test SOURCES info_gain_test.cpp LIBS articover_gpu articover_sim GL)
# The observation model (texels mode) on closed forms and on the shipped worlds.
articover_add_test(NAME observation_test SOURCES observation_test.cpp LIBS articover_gpu articover_sim GL)
