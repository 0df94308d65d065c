urdf: ../worlds_small/cupboard.urdf
roi:
  surfaces:
    - {name: a, quad_m: [[0,0,0],[1,0,0],[1,1,0.5],[0,1,0]]}
reachable:
  - {min_m: [-1, -1], max_m: [1, 1]}
