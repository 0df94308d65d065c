urdf: ../worlds_small/cupboard.urdf
roi:
  surfaces:
    - {name: a, link: body, visual: no_such_visual}
reachable:
  - {min_m: [-1, -1], max_m: [1, 1]}
