# The learning benchmark's moving task (docs/training.md): the straight-road truck at 5 m/s with a
# 3 m/s crosswind and moderate Dryden turbulence, seen through the extended observation (the pad's
# image drift and the previous action) that a moving deck needs.
extends: truck_straight.yaml
name: truck_moderate_turbulence
seed: 61
wind:
  mean: {speed: 3, direction_deg: {uniform: [0, 360]}, profile: power_law, reference_height: 10, exponent: 0.143}
  turbulence: {severity: moderate}
task:
  observation: extended
