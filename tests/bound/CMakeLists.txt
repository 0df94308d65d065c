# The coverable bound (experiments/bound.h) on the cupboard, its cache and its bad inputs.
articover_add_test(NAME bound_test SOURCES bound_test.cpp LIBS articover_experiments GL)
