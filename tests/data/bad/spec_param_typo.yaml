# Bad sweep spec: a typo in a grid parameter name (did you mean articulation_cost_scale?).
name: bad_param
worlds:
  - ../../../worlds/cupboard/cupboard.yaml
planners: [static]
grid:
  articulation_cost_scal: [0.0, 1.0]
