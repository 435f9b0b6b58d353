// The oracle's tracker error model fitted to rendered flights (`alight tracker fit`, docs/tracker.md):
// the frames of `alight render` logs, where the tracker's fix is set beside the truth and the oracle's
// visibility rule, become the pixel error law and the miss rates of engine::TrackerErrorModel.
#pragma once

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/pad_fix.h"
#include "engine/scenario.h"

namespace alight::render {

/// One rendered frame: the largest whole marker's side by the visibility rule, the view angle's
/// tangent, the kinds of fix of the rule and of the tracker, and the
/// tracker's pixel error against the truth (when it fixed the pad, by a marker or the colour).
struct TrackerSample {
  double side_px = 0.0;
  double tan_view = 0.0;
  Eigen::Vector2d error_px = Eigen::Vector2d::Constant(std::nan(""));  ///< NaN: no fix, or no truth in the image
  /// The rule's and the tracker's kind of fix (engine::FixKind), the pad's true depth along the
  /// optical axis [m] (NaN: behind the camera or not logged), and the tracked pose's error against
  /// the true pad centre in the camera frame [m] (NaN without a pose).
  engine::FixKind oracle_kind = engine::FixKind::kNone;
  engine::FixKind tracked_kind = engine::FixKind::kNone;
  bool oracle_marker() const { return oracle_kind == engine::FixKind::kMarker; }
  bool tracked_marker() const { return tracked_kind == engine::FixKind::kMarker; }
  double depth_m = std::nan("");
  Eigen::Vector3d pose_error_m = Eigen::Vector3d::Constant(std::nan(""));
  /// [-] the pad white's grey level as rendered (engine::WhiteLevel; NaN: a log without pad_white,
  /// read as unclipped).
  double white = std::nan("");
  /// false: the frame counts toward the miss rates only, not the error law (`alight tracker fit
  /// --miss-only`: flights chosen for the states they reach, not for their share of appearances).
  bool in_law = true;
};

/// The frames of an `alight render` log.csv (each frame once). Throws common::InputError naming the
/// file and the missing column, or the line of a bad value.
std::vector<TrackerSample> ReadTrackerSamples(const std::string& log_path);

struct TrackerFit {
  engine::TrackerErrorModel model;
  int frames = 0;                   ///< samples read
  int error_frames = 0;             ///< both the rule and the tracker saw a marker: the error law's data
  std::array<int, 4> bin_frames{};  ///< frames the rule counted readable, per side bin (the miss rates' data)
  double rms_px = 0.0;              ///< RMS pixel error per axis over error_frames
  double max_px = 0.0;              ///< the largest error (either axis)
  int depth_frames = 0;             ///< error_frames with a pose: the depth law's data
};

/// The least-squares fit of E[e^2] = base^2 + size^2 (12 / side)^2 + angle^2 tan^2(view) to the
/// squared per-axis errors, the three squared coefficients kept non-negative (the best of the
/// non-negative subsets), and the miss share per side bin. Errors beyond 10 px are left out of the
/// law (the rule and the tracker disagreed on which marker is which, a handful of frames). The depth
/// law, on those frames' poses (the same 10 px bound): the side's error e_z side / z fitted by least
/// squares as depth_bias_px + depth_clip_px x ClipShare(white) (depth_clip_px in [0, 100] from 100
/// frames or more with a clipped white, else the mean alone), and depth_px the RMS of what is left.
TrackerFit FitTrackerError(const std::vector<TrackerSample>& samples);

/// The model file: what made it, the frames, and the `tracker_error` map (scenarios::LoadTrackerError).
std::string TrackerErrorYaml(const TrackerFit& fit, const std::string& made_by);

}  // namespace alight::render
