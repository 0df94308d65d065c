# The seeded kitchen generator (CPU only): determinism, variety, loadable and checked worlds,
# bad options of `articover generate`.
articover_add_test(NAME generator_test SOURCES generator_test.cpp LIBS articover_sim)
target_compile_definitions(generator_test PRIVATE ARTICOVER_BIN="$<TARGET_FILE:articover>")
add_dependencies(generator_test articover)
# Rendered check: closed containers hide their ROIs from every feasible view (llvmpipe).
articover_add_test(NAME generator_gl_test SOURCES generator_gl_test.cpp LIBS articover_gpu articover_sim GL)
