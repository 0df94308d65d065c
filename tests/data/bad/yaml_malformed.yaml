urdf: ../worlds_small/cupboard.urdf
roi: [unclosed
