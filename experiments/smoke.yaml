# Smoke sweep (seconds; used in CI): the cupboard, two planners, two seeds, low resolutions.
# Format: docs/experiments.md. Paths are relative to this file.
name: smoke
description: cupboard, greedy-panorama vs open-all-first, 2 seeds, 2 steps at most
worlds:
  - ../worlds/cupboard/cupboard.yaml
planners: [greedy-panorama, open-all-first]
seeds: [1, 2]
limits: {max_steps: 2, max_no_gain_steps: 1}
observation: {width_px: 160, height_px: 120}
params:
  panorama_width_px: 128
  grid_resolution_m: 0.1
