// The pad tracker: finds the landing pad in a camera image. ArUco detection of the pad's markers
// (OpenCV 4.6's aruco module) and the pad's pose from every whole one, a colour/contour fallback for
// far range (markers too small or blurred to read), and continuity from frame to frame (docs/tracker.md).
#pragma once

#include <functional>
#include <memory>
#include <string>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "engine/scenario.h"

namespace alight::render {

/// What the tracker reports for one image.
struct Detection {
  enum class Method { kNone, kMarker, kColour };
  bool found = false;  ///< false: "lost", or refused (no marker whole in the image, the ring cut by its border)
  Method method = Method::kNone;
  Eigen::Vector2d center_px = Eigen::Vector2d::Zero();  ///< [px] pad centre (OpenCV pixel coordinates)
  double confidence = 0.0;                              ///< [0, 1]
  cv::Rect box;                                         ///< [px] bounding box of what was found
  double px_sigma = 0.0;                                ///< [px] standard deviation of center_px per axis
  int markers = 0;                                      ///< kMarker: how many of the pad's markers were read
  /// kMarker with a camera model (the PadSpec constructor): the pad's pose from every marker read
  /// (cv::solvePnP, IPPE, with the camera's intrinsics and distortion; a distorted camera's in its
  /// rectified view, render/rectifier.h): the pad centre in the camera frame I [m], its covariance
  /// [m^2] (from the reprojection Jacobian and residual), the pad's rotation (pad axes to I) and the
  /// RMS reprojection residual [px] (the rectified view's pixels for a distorted camera).
  bool has_pose = false;
  Eigen::Vector3d pad_I = Eigen::Vector3d::Zero();
  Eigen::Matrix3d cov_I = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d R_IP = Eigen::Matrix3d::Identity();
  double reprojection_px = 0.0;
};

/// Finds the pad's marker (and, failing that, its orange border ring) in a camera image. Coordinates
/// are those of the image as given (distorted if the image is; with a distorted camera model the
/// search itself runs in the rectified view). Speed: OpenCV's default thread pool makes
/// ArUco detection on 640x480 more than 2x slower; callers that track every frame should call
/// cv::setNumThreads(1) once (the tracker does not change OpenCV's global state itself). One tracker per
/// camera and thread (it keeps the previous frame's detection).
class PadTracker {
 public:
  /// The pad of a scenario seen by its camera: every marker of the layout is sought, and the pad's
  /// pose and centre come from all those read whole. Throws std::invalid_argument for a pad that
  /// fails engine::Validate.
  PadTracker(const engine::PadSpec& pad, const engine::CameraSpec& camera);
  /// One marker centred on the pad, no camera model (no pose: the centre is the marker's diagonal
  /// intersection). dictionary: an OpenCV ArUco dictionary name ("DICT_4X4_50", ...). Throws
  /// std::invalid_argument for an unknown dictionary (or a marker id outside it).
  PadTracker(const std::string& dictionary, int marker_id);
  ~PadTracker();

  /// Finds the pad in a BGR image. Uses the previous detection (continuity) to search near it first.
  /// Marker detections have confidence in [0.7, 1], colour (ring) detections in (0, 0.5]. A fix is
  /// refused rather than guessed: a marker touching the image border is not used, and neither is a
  /// ring cut by it (the centre of the visible part is not the pad's). Throws std::invalid_argument
  /// unless bgr is a non-empty CV_8UC3 image.
  Detection Track(const cv::Mat& bgr);
  /// A frame whose pixels are made on request: returns the BGR image (the frame's size) with at least
  /// the pixels of the given rectangle valid.
  using FrameParts = std::function<const cv::Mat&(const cv::Rect&)>;
  /// The same, asking only for the pixels it reads: with a previous detection, first the search
  /// region around it (and a margin), the whole frame only when that finds no marker. The detection
  /// is the one Track(bgr) gives on the whole frame. Throws std::invalid_argument as Track(bgr) does,
  /// or if frame returns an image of another size.
  Detection Track(const FrameParts& frame, cv::Size size);
  /// Forgets the previous detection (the next Track searches the whole image).
  void Reset();

 private:
  // grey_first: converted to grey with the first part asked for (Track(bgr): the whole image).
  Detection Track(const FrameParts& frame, cv::Size size, const cv::Rect& grey_first);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace alight::render
