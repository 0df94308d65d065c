# Bad sweep spec: a grid axis without values.
name: bad_grid
worlds:
  - ../../../worlds/cupboard/cupboard.yaml
planners: [static]
grid:
  alpha: [1.0]
  articulation_cost_scale: []
