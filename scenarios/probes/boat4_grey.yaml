# A held-out-style probe, not part of the shipped library (docs/benchmarks.md, "Held-out-style
# probes"): the beam-sea boat of sea state 4 in grey light: dim, hazy, noisy and blurred, glare off
# the water.
extends: ../library/boat_sea_state_4.yaml
name: boat4_grey
seed: 502
appearance: {ground: water, light: 0.5, haze: 0.4, image_noise: 8, blur: 1.5, sun_direction: [0.1, -0.3, 1.0], glare: 0.2}
