# A truck on a straight road at 5 m/s; the UAV starts 10 m above its deck, flying along with it.
extends: base.yaml
name: truck_straight
seed: 21
uavs:
  - vehicle: paper-quad
    position: [{uniform: [-1.5, 1.5]}, {uniform: [-1, 1]}, 10]
    drag: [0.1, 0.1, 0.15]
carrier:
  type: truck
  deck: {size: [6.0, 2.4], thickness: 0.1}
  pad: {size: 1.5, dictionary: DICT_4X4_50, markers: [{id: 16, size: 1.2}, {id: 21, size: 0.12}]}
  truck:
    deck_height: 1.4
    path: {type: straight, start: [0, 0], heading_deg: 0}
    speed: {profile: constant, speed: 5}
    vibration: {heave: 0.01, roll_deg: 0.3, pitch_deg: 0.3, frequency: [1.5, 8], components: 6, reference_speed: 10}
appearance: {ground: asphalt}
task:
  normalisation: {velocity: 10}   # [m/s] u, v over this: a deck at 5 m/s must not saturate eq. (9)
