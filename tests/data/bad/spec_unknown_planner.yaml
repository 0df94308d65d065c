# Bad sweep spec: the second planner does not exist (rejected before any run, line 6 named).
name: bad_planner
worlds:
  - ../../../worlds/cupboard/cupboard.yaml
planners:
  - greedy-panorama
  - greedy-panoramaa
seeds: [1]
