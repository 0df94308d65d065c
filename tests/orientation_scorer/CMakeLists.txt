# Orientation scoring from one id cube: analytic worlds against closed forms and Alg. 4, the GL id
# cube against the CPU ray-casting id cube, the counting step against a per-pixel reference, and
# top-k confirmation against brute-force Alg. 4 on the shipped cupboard.
articover_add_test(NAME orientation_scorer_test SOURCES orientation_scorer_test.cpp
                   LIBS articover_gpu articover_sim GL)
