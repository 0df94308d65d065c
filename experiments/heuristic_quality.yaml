# Heuristic quality: the estimated utility (Alg. 6, panoramas at the opening edges) against the
# exhaustive ground truth (Alg. 4 at every stride-th reachable cell) for every articulated object
# of three generated kitchens, each object opened fully (`articover utility WORLD --object NAME
# --exhaustive`). The report draws the estimated-vs-exhaustive scatter with the correlations.
#   articover sweep experiments/heuristic_quality.yaml --jobs 2 --out results/heuristic
#   articover report results/heuristic
name: heuristic_quality
kind: utility
worlds:
  - {generate: kitchen, seeds: [1, 2, 3]}
objects: all
utility:
  open: 1.0
  stride: 4            # exhaustive: every 4th cell in x and y
  ig_width: 80         # exhaustive Alg. 4 camera
  ig_height: 60
  yaw_samples: 12
  pitch_samples: 4
  roi_scope: 1.5       # only ROIs near the object's opening count (both maps)
