# Sweeps and reports (experiments/sweep.h, report.h; docs/experiments.md). Both tests run the
# `articover` executable as a child process (sweep children, kill/resume, the emitted Slurm
# script), so they depend on it. sweep_spec_test is CPU-only: spec validation, bad specs and
# --set overrides all fail before any GL context is made. sweep_test runs real closed-loop runs
# on the cupboard (llvmpipe is enough) and needs /usr/bin/python3 with matplotlib for the plots.
articover_add_test(NAME sweep_spec_test SOURCES sweep_spec_test.cpp LIBS articover_experiments)
target_compile_definitions(sweep_spec_test PRIVATE ARTICOVER_CLI="$<TARGET_FILE:articover>")
add_dependencies(sweep_spec_test articover)
# Reports of hand-made run folders (identical groups, coverage of coverable, older logs): CPU.
articover_add_test(NAME report_test SOURCES report_test.cpp LIBS articover_experiments)
articover_add_test(NAME sweep_test SOURCES sweep_test.cpp LIBS articover_experiments GL)
target_compile_definitions(sweep_test PRIVATE ARTICOVER_CLI="$<TARGET_FILE:articover>")
add_dependencies(sweep_test articover)
