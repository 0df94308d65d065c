# Bad sweep spec: the cupboard has no object of kind "drawer" (its only object is a sliding_door).
name: bad_kind
worlds:
  - ../../../worlds/cupboard/cupboard.yaml
planners: [static]
grid:
  articulation_cost_scale.drawer: [0.5, 2.0]
