urdf: ../worlds_small/cupboard.urdf
roi: {auto: hidden}
reachable:
  - {min_m: [-1, -1], max_m: [1, 1]}
