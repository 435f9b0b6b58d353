# A probe, not part of the shipped library (docs/tracker.md, "The read limit in flight"): the paper's
# fixed pad at half the size (0.5 m, markers of 0.4 and 0.04 m) and a start at 12 m, so that the large
# marker comes into view at 13 px, the size where ArUco stops reading it, and grows through 13-18 px
# in the first metres of the descent. Flown through the renderer (`alight render ... --pilot pid`)
# and read with `alight tracker error`, it measures the read share near that limit in flight, where
# the tracker keeps its region of interest from frame to frame.
extends: ../library/paper_fixed_target.yaml
name: small_pad
uavs:
  - vehicle: paper-quad
    position: [{uniform: [-2, 2]}, {uniform: [-1.5, 1.5]}, 12]
    velocity: [{uniform: [-0.5, 0.5]}, {uniform: [-0.5, 0.5]}, 0]
    external_force: [{normal: [0, 0.05], clip: [-0.15, 0.15]}, {normal: [0, 0.05], clip: [-0.15, 0.15]}, 0]
    drag: [0.1, 0.1, 0.15]
carrier:
  type: pad
  position: [0, 0, 0]
  pad:
    size: 0.5
    dictionary: DICT_4X4_50
    markers: [{id: 10, size: 0.4}, {id: 20, size: 0.04}]
