# greedy-exhaustive, the ground-truth greedy planner of the paper's experiment
# (kitchen_coverage.yaml has the others): the full Alg. 4 orientation search at every
# exhaustive_stride_cells-th reachable cell, about 100 s per planning step on two cores, so
# seed 1 on the kitchen only (docs/results.md), capped at an hour of wall time (the manifest's
# stop_reason says when the cap ended the run).
#   articover sweep experiments/kitchen_coverage_exhaustive.yaml --jobs 1 \
#       --out results/kitchen_coverage_exhaustive
# Format: docs/experiments.md. Paths are relative to this file.
name: kitchen_coverage_exhaustive
worlds:
  - ../worlds/kitchen/kitchen.yaml
planners: [greedy-exhaustive]
seeds: [1]
limits: {max_steps: 30, max_no_gain_steps: 2, max_wall_s: 3600}
params:
  variation: start
