# The closed loop (experiments/closed_loop.h) and its logs. run_log_test and run_options_test are
# CPU-only; closed_loop_test needs a GLES context (llvmpipe) and runs the `articover run` CLI as a
# child process (kill / SIGTERM / determinism), so it depends on the executable.
articover_add_test(NAME run_log_test SOURCES run_log_test.cpp LIBS articover_experiments)
# Stop rules, variations and their validation (CPU: bad values fail before any GL context).
articover_add_test(NAME run_options_test SOURCES run_options_test.cpp LIBS articover_experiments)
target_compile_definitions(run_options_test PRIVATE ARTICOVER_CLI="$<TARGET_FILE:articover>")
add_dependencies(run_options_test articover articover-bench)
articover_add_test(NAME closed_loop_test SOURCES closed_loop_test.cpp LIBS articover_experiments GL)
target_compile_definitions(closed_loop_test PRIVATE ARTICOVER_CLI="$<TARGET_FILE:articover>")
add_dependencies(closed_loop_test articover)
# Crash safety / resume / first_seen masks through the CLI (SIGKILL at seeded random steps).
articover_add_test(NAME resume_test SOURCES resume_test.cpp LIBS articover_experiments GL)
target_compile_definitions(resume_test PRIVATE ARTICOVER_CLI="$<TARGET_FILE:articover>")
add_dependencies(resume_test articover)
# External planners over the exec: protocol (docs/external-planners.md): Python 3 scripts
# (/usr/bin/python3, standard library only) as planners, in process and through the CLI.
articover_add_test(NAME external_planner_test SOURCES external_planner_test.cpp
                   LIBS articover_experiments articover_planner GL)
target_compile_definitions(external_planner_test PRIVATE ARTICOVER_CLI="$<TARGET_FILE:articover>"
                           ARTICOVER_BINARY_DIR="${CMAKE_BINARY_DIR}")
add_dependencies(external_planner_test articover)
