# The oracle's model of the rendered tracker's error (docs/tracker.md): pixel sigma per axis
# sqrt(base^2 + (size x 12 px / side)^2 + (angle x tan(view))^2), the pose's depth error
# z (depth_bias_px + depth_clip_px x the pad white's clip share) / side with sigma z depth_px / side,
# and the share of frames whose readable marker (side in
# [miss_side_px[k], miss_side_px[k+1]) px) the tracker missed.
# 23744 frames, 7190 in the error law (a readable and a read marker, not --miss-only; RMS 0.070 px per axis, largest 1.24 px), 7189 with a pose in the depth law;
# frames per side bin: 24, 675, 1081, 21386.
made_by: "scripts/fit-tracker-model 12: alight render --episode 0..11 --processing-latency 0.01 of scenarios/library/train_randomized.yaml --pilot pid and (--miss-only) of scenarios/library/paper_moving_target.yaml --pilot policies/paper.yaml and of scenarios/probes/small_pad.yaml --pilot pid, then alight tracker fit"
frames: 23744
tracker_error:
  base_px: 0.0592
  size_px: 0.1937
  angle_px: 0.0000
  depth_px: 0.1376
  depth_bias_px: 0.0570
  depth_clip_px: 1.8676
  miss_side_px: [12, 13, 14, 16]
  miss_rate: [0.9583, 0.6356, 0.0157, 0.0007]
