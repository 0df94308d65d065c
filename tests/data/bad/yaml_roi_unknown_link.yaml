urdf: ../worlds_small/cupboard.urdf
roi:
  surfaces:
    - {name: a, link: attic, box: {size_m: [1, 1, 1]}}
reachable:
  - {min_m: [-1, -1], max_m: [1, 1]}
