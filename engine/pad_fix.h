// One camera frame's fix of the pad, as the oracle or a frame source (the renderer and tracker) makes
// it: where the pad centre is in the image, how sure that is, and, from a whole marker, the pad's
// position relative to the camera in metres.
#pragma once

#include <Eigen/Core>

namespace alight::engine {

/// What a fix came from: a whole marker (its pose: pixel and metric position), or the pad's outline
/// alone (the colour fallback: far range only, pixel only). kNone: no fix (the pad was not found, or
/// the tracker refused to guess, e.g. when no marker is whole in the image).
enum class FixKind { kNone, kMarker, kColour };

struct PadFix {
  FixKind kind = FixKind::kNone;
  Eigen::Vector2d px = Eigen::Vector2d::Zero();  ///< [px] pad centre, OpenCV pixel coordinates (distorted)
  double px_sigma = 0.0;                         ///< [px] standard deviation of px per axis
  /// kMarker: the pad centre in the camera frame I (x right, y down, z the optical axis) [m] and its
  /// covariance [m^2].
  bool has_pose = false;
  Eigen::Vector3d pad_I = Eigen::Vector3d::Zero();
  Eigen::Matrix3d cov_I = Eigen::Matrix3d::Zero();
  bool found() const { return kind != FixKind::kNone; }
};

}  // namespace alight::engine
