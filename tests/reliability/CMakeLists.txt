# Reliability promises of docs/reliability.md that no module's own suite covers: cross-backend
# determinism (gles vs cpu), forced GL fallbacks logged in the run manifest, and a resource soak.
articover_add_test(NAME cross_backend_test SOURCES cross_backend_test.cpp
                   LIBS articover_planner articover_gpu GL)
articover_add_test(NAME fallback_test SOURCES fallback_test.cpp LIBS articover_experiments GL)
target_compile_definitions(fallback_test PRIVATE ARTICOVER_CLI="$<TARGET_FILE:articover>")
add_dependencies(fallback_test articover)
articover_add_test(NAME soak_test SOURCES soak_test.cpp LIBS articover_experiments GL)
target_link_libraries(soak_test PRIVATE ${GLESv2_LIBRARY})
# 200 steps, the soak docs/reliability.md promises; override (e.g. -DARTICOVER_SOAK_STEPS=60) on a
# slow machine.
set(ARTICOVER_SOAK_STEPS 200 CACHE STRING "steps of the soak test (tests/reliability)")
target_compile_definitions(soak_test PRIVATE ARTICOVER_SOAK_STEPS=${ARTICOVER_SOAK_STEPS})
