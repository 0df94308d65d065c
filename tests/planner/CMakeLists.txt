# Planner: strategies on tiny analytic worlds (CPU ray-cast IG, no GL) and the OMPL base-path
# validation; plus one GL test running the GLES IG backend through the same planner.
articover_add_test(NAME planner_test SOURCES planner_test.cpp LIBS articover_planner)
articover_add_test(NAME base_path_test SOURCES base_path_test.cpp LIBS articover_planner)
articover_add_test(NAME planner_gl_test SOURCES planner_gl_test.cpp LIBS articover_planner GL)
articover_add_test(NAME approach_test SOURCES approach_test.cpp LIBS articover_planner)
