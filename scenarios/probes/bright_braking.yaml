# A held-out-style probe, not part of the shipped library (docs/benchmarks.md, "Held-out-style
# probes"): the braking truck in light that clips the white (2.0) with glare.
extends: ../library/truck_braking.yaml
name: bright_braking
seed: 515
appearance: {ground: asphalt, light: 2.0, glare: 0.3, sun_direction: [-0.4, 0.3, 1.0]}
