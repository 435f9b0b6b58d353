# A held-out-style probe, not part of the shipped library (docs/benchmarks.md, "Held-out-style
# probes"): the hexacopter (t810-hexa) over the gusty truck at dusk on asphalt, a little haze and
# image noise.
extends: ../library/truck_gusts.yaml
name: hexa_truck_dusk
seed: 501
uavs:
  - vehicle: t810-hexa
    position: [{uniform: [-1.5, 1.5]}, {uniform: [-1, 1]}, 10]
    drag: [0.15, 0.15, 0.2]
appearance: {ground: asphalt, light: 0.3, haze: 0.15, image_noise: 4}
