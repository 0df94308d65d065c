# Automatic ROIs and articulations (experiments/auto_world.h): recovery of the shipped worlds'
# hand-made ROIs, the bound on automatic ROIs, determinism and the cache, the CPU backend
# against GLES, the size rule of `articulations: auto` (llvmpipe); and through the CLI: a bare
# cabinet URDF run as is, `info` and `render --roi-only` on automatic ROIs.
articover_add_test(NAME auto_world_test SOURCES auto_world_test.cpp LIBS articover_experiments GL)
articover_add_test(NAME auto_world_cli_test SOURCES auto_world_cli_test.cpp LIBS articover_core GL)
target_compile_definitions(auto_world_cli_test PRIVATE ARTICOVER_CLI="$<TARGET_FILE:articover>")
add_dependencies(auto_world_cli_test articover)
# The texel centres of the recovery comparison (gpu/src/roi_samples.h, as Alg. 4 tests them).
target_include_directories(auto_world_test PRIVATE ${PROJECT_SOURCE_DIR}/gpu/src)
