# A boat under way at 3 m/s in sea state 3 (Hs 0.88 m, Tp 7.5 s), waves from 30 deg off the bow.
extends: base.yaml
name: boat_sea_state_3
seed: 31
uavs:
  - vehicle: paper-quad
    position: [{uniform: [-1.5, 1.5]}, {uniform: [-1, 1]}, 10]
    drag: [0.1, 0.1, 0.15]
carrier:
  type: boat
  deck: {size: [8.0, 6.0], thickness: 0.2}
  pad: {size: 2.0, dictionary: DICT_4X4_50, markers: [{id: 45, size: 1.6}, {id: 22, size: 0.16}]}
  boat:
    start: [0, 0]
    heading_deg: 0
    speed: 3
    deck_height: 2.0
    length: 20
    beam: 6
    sea: {state: 3, direction_deg: 210}
wind:
  mean: {speed: 4, direction_deg: 200, profile: log, reference_height: 10, roughness_length: 0.0002}
appearance: {ground: water}
