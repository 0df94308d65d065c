# The paper's experiment (Sec. V-C): greedy-panorama against the baselines random, static
# (never articulates) and open-all-first (opens every object, nearest first, then views), five
# seeds each, on the kitchen and five generated kitchens. Each seed draws the start pose
# (variation: start: a free reachable cell and a yaw), so that the seeds are five different
# runs; every planner stops by its own default rule (docs/closed_loop.md, "Stop rules"). The
# fifth planner of the paper, greedy-exhaustive (true utility by Alg. 4 at every lattice cell,
# about 100 s per step on two cores), has its own spec: kitchen_coverage_exhaustive.yaml.
# docs/results.md is this sweep and that one:
#   articover sweep experiments/kitchen_coverage.yaml --jobs 2 --out results/kitchen_coverage
#   articover sweep experiments/kitchen_coverage_exhaustive.yaml --jobs 2 \
#       --out results/kitchen_coverage_exhaustive
#   articover report results/kitchen_coverage results/kitchen_coverage_exhaustive
# Format: docs/experiments.md. Paths are relative to this file.
name: kitchen_coverage
worlds:
  - ../worlds/kitchen/kitchen.yaml
  - {generate: kitchen, seeds: [1, 2, 3, 4, 5]}
planners: [greedy-panorama, random, static, open-all-first]
seeds: {first: 1, count: 5}
limits: {max_steps: 30, max_no_gain_steps: 2, max_wall_s: 3600}
params:
  variation: start
