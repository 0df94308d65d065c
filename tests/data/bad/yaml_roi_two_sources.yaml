urdf: ../worlds_small/cupboard.urdf
roi:
  surfaces:
    - {name: a, box: {size_m: [1, 1, 1]}, quad_m: [[0,0,0],[1,0,0],[1,1,0],[0,1,0]]}
reachable:
  - {min_m: [-1, -1], max_m: [1, 1]}
