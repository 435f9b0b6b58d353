# A held-out-style probe, not part of the shipped library (docs/benchmarks.md, "Held-out-style
# probes"): the boat of sea state 5 in thick haze (0.8) and glare.
extends: ../library/boat_sea_state_5.yaml
name: hazy_boat5
seed: 512
appearance: {ground: water, light: 0.7, haze: 0.8, glare: 0.4, sun_direction: [0.3, 0.0, 1.0]}
