# The paper's experiment (Sec. V-C): greedy-panorama on the kitchen against the baselines
# random, static (never articulates), open-all-first and greedy-exhaustive (true utility by
# Alg. 4 at every reachable cell; slow), five seeds each. Each seed draws the start pose
# (variation: start: a free reachable cell and a yaw), so that the seeds are five different
# runs; every planner stops by its own default rule (docs/closed_loop.md, "Stop rules").
#   articover sweep experiments/kitchen_coverage.yaml --jobs 4 --out results/kitchen_coverage
#   articover report results/kitchen_coverage
# Format: docs/experiments.md. Paths are relative to this file.
name: kitchen_coverage
worlds:
  - ../worlds/kitchen/kitchen.yaml
planners: [greedy-panorama, random, static, open-all-first, greedy-exhaustive]
seeds: {first: 1, count: 5}
limits: {max_steps: 30, max_no_gain_steps: 2, max_wall_s: 3600}
params:
  variation: start
