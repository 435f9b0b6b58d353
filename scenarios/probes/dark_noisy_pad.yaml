# A held-out-style probe, not part of the shipped library (docs/benchmarks.md, "Held-out-style
# probes"): the fixed pad at night-like light (0.15) with heavy image noise (16 grey levels) and blur.
extends: ../library/paper_fixed_target.yaml
name: dark_noisy_pad
seed: 511
appearance: {ground: grass, light: 0.15, image_noise: 16, blur: 2.0}
