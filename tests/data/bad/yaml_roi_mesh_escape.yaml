urdf: ../worlds_small/cupboard.urdf
roi:
  surfaces:
    - {name: a, mesh: ../../../../../../../../../../etc/hostname}
reachable:
  - {min_m: [-1, -1], max_m: [1, 1]}
