# The oracle's model of the rendered tracker's error (docs/tracker.md): pixel sigma per axis
# sqrt(base^2 + (size x 12 px / side)^2 + (angle x tan(view))^2) and the share of frames whose
# readable marker (side in [miss_side_px[k], miss_side_px[k+1]) px) the tracker missed.
# 7065 frames, 6768 with both a readable and a read marker (RMS 0.131 px per axis, largest 1.38 px);
# frames per side bin: 0, 83, 1193, 5492.
made_by: "scripts/fit-tracker-model 12: alight render scenarios/library/train_randomized.yaml --episode 0..11 --pilot pid --processing-latency 0.01, then alight tracker fit"
frames: 7065
tracker_error:
  base_px: 0.1312
  size_px: 0.0000
  angle_px: 0.0000
  miss_side_px: [12, 16, 24, 48]
  miss_rate: [0.0000, 0.0000, 0.0000, 0.0000]
