# A held-out-style probe, not part of the shipped library (docs/benchmarks.md, "The rectified view"):
# the gusty truck through the shipped 640x480 camera with pincushion and tangential distortion (its
# rectified view is smaller than its image). The parent's seed.
extends: ../library/truck_gusts.yaml
name: pincushion_truck
camera:
  distortion: [0.15, 0.02, 0.002, -0.002, 0]
