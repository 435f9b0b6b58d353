# Domain randomisation across every shipped situation: the carrier (fixed pad, moving pad, truck on a
# straight, curved or stop-and-go road, boat in sea state 3 to 5), wind, turbulence and gusts, the
# start, the camera's latency, noise and dropouts, and the drag. Train on this; evaluate on the others.
# The ranges stop short of the hardest evaluation cases (severe turbulence, 6 m/s crosswinds: see
# truck_severe_turbulence.yaml) so that most training episodes can be landed: with mean winds to
# 8 m/s and severe turbulence, the true-state upper bound landed only 67 % and a learner never left
# the first two seconds (docs/training.md).
# The `easy:` keys are where a training curriculum starts (alight train --set curriculum_start=0:
# slow decks, calm air and sea, a short latency; docs/scenario-format.md); without one, and in every
# evaluation, they change nothing.
extends: base.yaml
name: train_randomized
seed: 1000
uavs:
  - vehicle: paper-quad
    position: [{uniform: [-2, 2]}, {uniform: [-1.5, 1.5]}, {uniform: [8, 12]}]
    velocity: [{uniform: [-0.5, 0.5], easy: [0, 0]}, {uniform: [-0.5, 0.5], easy: [0, 0]}, 0]
    external_force: [{normal: [0, 0.05], clip: [-0.15, 0.15], easy: [0, 0]},
                     {normal: [0, 0.05], clip: [-0.15, 0.15], easy: [0, 0]}, 0]
    drag: [{uniform: [0.05, 0.2]}, {uniform: [0.05, 0.2]}, {uniform: [0.1, 0.25]}]
carrier:
  choice:
    - type: pad
      position: [0, 0, 0]
    - type: moving_pad
      position: [0, 0, 0]
      velocity: [{uniform: [0.5, 2.0], easy: [0.5, 1.0]}, {uniform: [-0.5, 0.5], easy: [0, 0]}]
    - type: truck
      deck: {size: [6.0, 2.4], thickness: 0.1}
      pad: {size: 1.5, dictionary: DICT_4X4_50, markers: [{id: 16, size: 1.2}, {id: 21, size: 0.12}]}
      truck:
        deck_height: 1.4
        path: {choice: [{type: straight, heading_deg: {uniform: [0, 360]}},
                        {type: arc, heading_deg: {uniform: [0, 360]}, radius: {choice: [-80, -60, 60, 80]}}],
               easy: 1}
        speed: {choice: [{profile: constant, speed: {uniform: [2, 8], easy: [2, 3]}},
                         {profile: stop_and_go, speed: {uniform: [3, 6], easy: [3, 4]}, accel: 1.5, drive_time: 6, stop_time: 3},
                         {profile: brake, speed: {uniform: [4, 8], easy: [4, 5]}, target_speed: 0, accel: 1.0, start_time: {uniform: [2, 10]}}],
                easy: 1}
    - type: boat
      deck: {size: [8.0, 6.0], thickness: 0.2}
      pad: {size: 2.0, dictionary: DICT_4X4_50, markers: [{id: 45, size: 1.6}, {id: 22, size: 0.16}]}
      boat:
        speed: {uniform: [0, 4], easy: [0, 1]}
        heading_deg: {uniform: [0, 360]}
        deck_height: 2.0
        sea: {state: {choice: [3, 4, 5], easy: 1}, direction_deg: {uniform: [0, 360]}}
wind:
  mean: {speed: {uniform: [0, 5], easy: [0, 1]}, direction_deg: {uniform: [0, 360]}, profile: power_law, reference_height: 10, exponent: 0.143}
  turbulence: {severity: {choice: [none, light, moderate], easy: 1}}
  random_gusts: {rate: {uniform: [0, 0.1], easy: [0, 0]}, amplitude: [1, 2.5], duration: [0.5, 2], vertical_fraction: 0.2}
camera:
  latency: {uniform: [0.02, 0.2], easy: [0.02, 0.05]}   # the paper measured up to 200 ms from camera to command
  pixel_noise: {log_uniform: [0.2, 3], easy: [0.2, 0.5]}
  dropout: {uniform: [0, 0.1], easy: [0, 0]}
appearance:
  ground: {choice: [grass, asphalt, water]}
  light: {uniform: [0.4, 1.4]}
  sun_direction: [{uniform: [-0.5, 0.5]}, {uniform: [-0.5, 0.5]}, 1.0]
  haze: {uniform: [0, 0.3]}
  glare: {uniform: [0, 0.3]}
  image_noise: {uniform: [0, 6]}
  blur: {uniform: [0, 1.2]}
task:
  normalisation: {velocity: 10}   # [m/s] trucks up to 8 m/s must not saturate eq. (9)
