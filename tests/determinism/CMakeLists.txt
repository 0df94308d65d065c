# The default kitchen run (scripts/run_default.sh, `make run`) against a committed golden: its
# steps.csv byte for byte and the sha256 of its mask files. Runs the `articover run` CLI as a
# child process (GL: llvmpipe in CI); scripts/update_determinism_golden.sh regenerates the golden.
# The golden is of the Release build `make test` makes. Sanitizer builds (other flags, -O1) check
# memory, not this golden; their reruns are compared with each other by
# ClosedLoopCli.SameSeedGivesByteIdenticalStepsCsv.
if(ARTICOVER_SANITIZE AND NOT ARTICOVER_SANITIZE STREQUAL "OFF")
  message(STATUS "tests/determinism: not in sanitizer builds (the golden is of the Release build)")
  return()
endif()
articover_add_test(NAME determinism_test SOURCES determinism_test.cpp sha256.cpp LIBS articover_sim GL)
target_compile_definitions(determinism_test PRIVATE ARTICOVER_CLI="$<TARGET_FILE:articover>")
add_dependencies(determinism_test articover)
