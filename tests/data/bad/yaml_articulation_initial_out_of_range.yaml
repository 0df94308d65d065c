urdf: ../worlds_small/cupboard.urdf
roi:
  surfaces:
    - {name: a, link: body, box: {size_m: [0.1, 0.1, 0]}}
reachable:
  - {min_m: [-1, -1], max_m: [1, 1]}
articulations:
  - {name: x, joint: drawer_slide, initial: 1.5}
