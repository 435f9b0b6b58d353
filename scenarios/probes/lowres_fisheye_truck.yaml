# A held-out-style probe, not part of the shipped library (docs/benchmarks.md, "Held-out-style
# probes"): the gusty truck through a 320 x 240, 120 deg camera with strong distortion and 150 ms
# latency.
extends: ../library/truck_gusts.yaml
name: lowres_fisheye_truck
seed: 513
camera:
  resolution: [320, 240]
  fov_deg: 120
  distortion: [-0.3, 0.09, 0, 0, -0.01]
  latency: 0.15
