# Articulation-cost ablation: every object's articulation cost c(p_prev, p_new) multiplied by a
# scale from 0 (opening is free) to beyond the value at which greedy-panorama stops opening
# anything (cupboard, measured: the sliding door is opened up to a scale of 2 and stays closed
# from 3 on, coverage 0.97 -> 0; the kitchen's drawers and doors each have their own threshold,
# depending on what is behind them). The report draws final coverage and cost vs the scale.
# The seeds turn the simulation's actuation and pose noise on (variation: noise, seeded by the
# run seed): with noise off every seed of a greedy run is the same run.
#   articover sweep experiments/articulation_cost_ablation.yaml --out results/ablation
#   articover report results/ablation
name: articulation_cost_ablation
worlds:
  - ../worlds/cupboard/cupboard.yaml
  - ../worlds/kitchen/kitchen.yaml
planners: [greedy-panorama]
seeds: {first: 1, count: 3}
limits: {max_steps: 20, max_no_gain_steps: 2}
params:
  variation: noise
grid:
  articulation_cost_scale: [0, 0.25, 0.5, 1, 1.5, 2, 3, 5, 10]
