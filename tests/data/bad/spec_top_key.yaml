# Bad sweep spec: a misspelt top-level key.
name: bad_key
worlds:
  - ../../../worlds/cupboard/cupboard.yaml
planers: [static]
