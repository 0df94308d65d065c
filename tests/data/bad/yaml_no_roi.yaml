urdf: ../worlds_small/cupboard.urdf
reachable:
  - {min_m: [-1, -1], max_m: [1, 1]}
