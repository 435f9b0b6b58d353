# A held-out-style probe, not part of the shipped library (docs/benchmarks.md, "Held-out-style
# probes"): a faster moving pad (1.5-2.5 m/s) with a board of four markers side by side
# (DICT_ARUCO_ORIGINAL) instead of nested ones.
extends: ../library/paper_moving_target.yaml
name: board_moving
seed: 514
carrier:
  velocity: [{uniform: [1.5, 2.5]}, {uniform: [-0.5, 0.5]}]
  pad:
    size: 2.0
    dictionary: DICT_ARUCO_ORIGINAL
    markers: [{id: 1, size: 0.4, offset: [-0.26, 0.26]}, {id: 2, size: 0.4, offset: [0.26, 0.26]},
              {id: 3, size: 0.4, offset: [-0.26, -0.26]}, {id: 4, size: 0.4, offset: [0.26, -0.26]}]
appearance: {ground: asphalt, light: 1.2}
