# Bad sweep spec: the second world file does not exist.
name: bad_world
worlds:
  - ../../../worlds/cupboard/cupboard.yaml
  - {file: ../../../worlds/cupboard/no_such_world.yaml, name: missing}
planners: [static]
