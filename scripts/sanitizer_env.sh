# Sanitizer run-time options for `make test-asan` and `make fuzz` (sourced). Every finding
# aborts the process (halt_on_error, abort_on_error=0 so the exit code is the sanitizer's), with
# a symbolized stack. Leaks are checked with suppressions for the GL driver stack only
# (scripts/lsan.supp: Mesa/llvmpipe and libEGL keep per-process allocations until exit by
# design); articover's own leaks still fail.
# POSIX sh (make's recipes source it): the scripts folder is ARTICOVER_SCRIPTS, else
# ./scripts of the current directory (the repository root, where make runs).
_san_dir="${ARTICOVER_SCRIPTS:-$(pwd)/scripts}"
# ARTICOVER_ASAN_LEAKS=0 turns LeakSanitizer off (memory errors and UBSan stay on): for the GL
# tests, whose processes end after eglTerminate has dlclose'd Mesa's driver, so the driver's
# exit-time allocations show as "<unknown module>" frames that no suppression can name.
_san_leaks="${ARTICOVER_ASAN_LEAKS:-1}"
export ASAN_OPTIONS="halt_on_error=1:abort_on_error=0:detect_leaks=${_san_leaks}:detect_stack_use_after_return=0:strict_string_checks=1:check_initialization_order=1:detect_odr_violation=0:symbolize=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:report_error_type=1"
export LSAN_OPTIONS="suppressions=${_san_dir}/lsan.supp:print_suppressions=0"
