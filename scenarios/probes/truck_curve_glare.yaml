# A held-out-style probe, not part of the shipped library (docs/benchmarks.md, "Held-out-style
# probes"): the 80 m curve at 8 m/s (the shipped file drives it at 5) in bright light with the sun
# overhead and strong glare.
extends: ../library/truck_curve.yaml
name: truck_curve_glare
seed: 504
carrier:
  truck:
    speed: {profile: constant, speed: 8}
appearance: {ground: asphalt, light: 1.6, glare: 0.6, sun_direction: [0.0, 0.1, 1.0]}
