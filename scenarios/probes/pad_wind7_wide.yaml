# A held-out-style probe, not part of the shipped library (docs/benchmarks.md, "Held-out-style
# probes"): the fixed pad in a 7 m/s wind with moderate turbulence, seen by a wide (90 deg) 1280 x 720
# camera with barrel distortion.
extends: ../library/paper_fixed_target.yaml
name: pad_wind7_wide
seed: 503
wind:
  mean: {speed: 7, direction_deg: {uniform: [0, 360]}, profile: power_law, reference_height: 10, exponent: 0.143}
  turbulence: {severity: moderate}
camera:
  resolution: [1280, 720]
  fov_deg: 90
  distortion: [-0.25, 0.08, 0.001, -0.001, 0]
