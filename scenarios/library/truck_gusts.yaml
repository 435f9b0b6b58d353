# The demo (README): the truck on a straight road at 5 m/s in a gusty 5 m/s crosswind with moderate
# turbulence, a scheduled 1-cosine gust while the UAV descends and random ones, seen through the
# extended observation.
extends: truck_straight.yaml
name: truck_gusts
seed: 71
wind:
  mean: {speed: 5, direction_deg: {uniform: [60, 120]}, profile: power_law, reference_height: 10, exponent: 0.143}
  turbulence: {severity: moderate}
  gusts:
    - {start: 8, duration: 2, amplitude: [0, 2.5, 0]}
  random_gusts: {rate: 0.1, amplitude: [1, 2.5], duration: [0.5, 2], vertical_fraction: 0.2}
task:
  observation: extended
