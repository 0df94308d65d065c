# The lookahead planner's horizon (docs/planner.md, "lookahead"): sequences of 1 (the greedy rule
# over the same sites), 2, 3 and 4 steps, on the kitchen and generated kitchens, seed 1 (the
# planner is deterministic; variation none). The report compares final coverage of coverable,
# the cost to 50 / 80 / 90 % of it and the planning time per step across the horizons.
#   articover sweep experiments/lookahead_horizon.yaml --jobs 2 --out results/lookahead_horizon
#   articover report results/lookahead_horizon
name: lookahead_horizon
worlds:
  - ../worlds/kitchen/kitchen.yaml
  - {generate: kitchen, seeds: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]}
planners: [lookahead]
seeds: {first: 1, count: 1}
limits: {max_steps: 30, max_no_gain_steps: 2, max_wall_s: 3600}
grid:
  lookahead_horizon: [1, 2, 3, 4]
