# The oracle's model of the rendered tracker's error (docs/tracker.md): pixel sigma per axis
# sqrt(base^2 + (size x 12 px / side)^2 + (angle x tan(view))^2) and the share of frames whose
# readable marker (side in [miss_side_px[k], miss_side_px[k+1]) px) the tracker missed.
# 14484 frames, 7173 in the error law (a readable and a read marker, not --miss-only; RMS 0.135 px per axis, largest 1.39 px);
# frames per side bin: 24, 12, 0, 13901.
made_by: "scripts/fit-tracker-model 12: alight render --episode 0..11 --processing-latency 0.01 of scenarios/library/train_randomized.yaml --pilot pid and (--miss-only) of scenarios/library/paper_moving_target.yaml --pilot policies/paper.yaml, then alight tracker fit"
frames: 14484
tracker_error:
  base_px: 0.1352
  size_px: 0.0000
  angle_px: 0.0000
  miss_side_px: [12, 13, 14, 16]
  miss_rate: [0.9583, 0.3333, 0.0000, 0.0000]
