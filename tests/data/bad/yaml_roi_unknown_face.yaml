urdf: ../worlds_small/cupboard.urdf
roi:
  surfaces:
    - {name: a, box: {size_m: [1, 1, 1]}, faces: [+w]}
reachable:
  - {min_m: [-1, -1], max_m: [1, 1]}
