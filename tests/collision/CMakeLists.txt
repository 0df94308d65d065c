articover_add_test(NAME collision_test SOURCES collision_test.cpp LIBS articover_sim)
