# Bad sweep spec: a generator seed that is not a non-negative integer.
name: bad_seed
worlds:
  - {generate: kitchen, seed: 1}
  - {generate: kitchen, seed: -3}
planners: [static]
