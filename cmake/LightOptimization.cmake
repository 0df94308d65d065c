# Code that orchestrates rather than computes (the command line, the closed loop's bookkeeping,
# sweeps, reports, the world builder and the file readers) is compiled at -O1 in Release builds:
# every hot loop lives in core, gpu, sim's simulation and collision checks, the planner and the
# bench (whose CPU baselines are timed), which keep -O3, and -O1 takes about a third less compile time. Floating-point results
# do not depend on the level (no -ffast-math, no FMA contraction on the x86-64 baseline), so
# outputs stay the same byte for byte; the determinism test checks it.
function(articover_optimize_lightly target)
  target_compile_options(${target} PRIVATE $<$<CONFIG:Release>:-O1>)
endfunction()

function(articover_optimize_lightly_sources)
  set_source_files_properties(${ARGN} PROPERTIES COMPILE_OPTIONS $<$<CONFIG:Release>:-O1>)
endfunction()
