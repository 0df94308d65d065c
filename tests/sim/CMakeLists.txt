# World model and loaders (CPU only).
articover_add_test(NAME sim_urdf_test SOURCES urdf_test.cpp LIBS articover_sim)
articover_add_test(NAME sim_roi_atlas_test SOURCES roi_atlas_test.cpp LIBS articover_sim)
articover_add_test(NAME sim_yaml_world_test SOURCES yaml_world_test.cpp LIBS articover_sim)
articover_add_test(NAME sim_collada_compat_test SOURCES collada_compat_test.cpp LIBS articover_sim PNG::PNG)
articover_add_test(NAME sim_bad_inputs_test SOURCES bad_inputs_test.cpp LIBS articover_sim)
target_compile_definitions(sim_bad_inputs_test PRIVATE ARTICOVER_BIN="$<TARGET_FILE:articover>")
add_dependencies(sim_bad_inputs_test articover)
