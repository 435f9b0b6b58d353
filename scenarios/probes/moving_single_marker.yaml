# A held-out-style probe, not part of the shipped library (docs/benchmarks.md, "Held-out-style
# probes"): the paper's moving pad with one marker (a 5x5 dictionary) instead of the nested layout,
# slightly blurred: no marker is whole below about 1.5 m.
extends: ../library/paper_moving_target.yaml
name: moving_single_marker
seed: 505
carrier:
  pad: {size: 1.0, marker: {dictionary: DICT_5X5_100, id: 7, size: 0.8}}
appearance: {ground: grass, light: 0.8, blur: 0.8}
