articover_add_test(NAME physics_test SOURCES physics_test.cpp LIBS articover_sim)
