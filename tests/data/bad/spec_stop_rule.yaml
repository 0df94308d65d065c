# A stop rule that is not one: coverage beyond 1.
name: bad_stop
worlds:
  - ../../../worlds/cupboard/cupboard.yaml
planners: [greedy-panorama]
grid:
  stop: [utility, "coverage:1.5"]
