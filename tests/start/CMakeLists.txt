# A start that works (gpu/start_repair.h, sim DefaultStart): the default start and floor of a bare
# generated cabinet and the repair of a start inside an obstacle on the CPU; `articover run` on the
# cabinet (opens the door, covers something), a repaired start in the manifest and a world with
# no free cell (exit 2) through the CLI with a GLES context.
articover_add_test(NAME start_repair_test SOURCES start_repair_test.cpp
                   LIBS articover_sim articover_gpu)
articover_add_test(NAME start_cli_test SOURCES start_cli_test.cpp LIBS articover_sim GL)
target_compile_definitions(start_cli_test PRIVATE ARTICOVER_CLI="$<TARGET_FILE:articover>")
add_dependencies(start_cli_test articover)
