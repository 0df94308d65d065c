# lookahead against the paper's greedy-panorama on the kitchen and ten generated kitchens,
# seed 1 (both deterministic; variation none): docs/results.md, "lookahead".
#   articover sweep experiments/lookahead_vs_greedy.yaml --jobs 2 --out results/lookahead_vs_greedy
#   articover report results/lookahead_vs_greedy
name: lookahead_vs_greedy
worlds:
  - ../worlds/kitchen/kitchen.yaml
  - {generate: kitchen, seeds: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]}
planners: [greedy-panorama, lookahead]
seeds: {first: 1, count: 1}
limits: {max_steps: 30, max_no_gain_steps: 2, max_wall_s: 3600}
