// The pad tracker: finds the landing pad in a camera image. ArUco detection of the pad's marker
// (OpenCV 4.6's aruco module), with a colour/contour fallback for when the marker is too small, blurred
// or partly out of the frame, and continuity from frame to frame (docs/tracker.md).
#pragma once

#include <memory>
#include <string>

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace alight::render {

/// What the tracker reports for one image.
struct Detection {
  enum class Method { kNone, kMarker, kColour };
  bool found = false;  ///< false: "lost"
  Method method = Method::kNone;
  Eigen::Vector2d center_px = Eigen::Vector2d::Zero();  ///< [px] pad centre (OpenCV pixel coordinates)
  double confidence = 0.0;                              ///< [0, 1]
  cv::Rect box;                                         ///< [px] bounding box of what was found
};

/// Finds the pad's marker (and, failing that, its orange border ring) in a camera image. Coordinates
/// are those of the image as given (distorted if the image is). Speed: OpenCV's default thread pool makes
/// ArUco detection on 640x480 more than 2x slower; callers that track every frame should call
/// cv::setNumThreads(1) once (the tracker does not change OpenCV's global state itself). One tracker per
/// camera and thread (it keeps the previous frame's detection).
class PadTracker {
 public:
  /// dictionary: an OpenCV ArUco dictionary name ("DICT_4X4_50", ...); marker_id: the pad's marker.
  /// Throws std::invalid_argument for an unknown dictionary (or a marker id outside it).
  PadTracker(const std::string& dictionary, int marker_id);
  ~PadTracker();

  /// Finds the pad in a BGR image. Uses the previous detection (continuity) to search near it first.
  /// Marker detections have confidence in [0.7, 1], colour (ring) detections in (0, 0.5], and at most
  /// 0.25 when the ring touches the image border (the pad partly out of view: the centre is then that of
  /// the visible part). Throws std::invalid_argument unless bgr is a non-empty CV_8UC3 image.
  Detection Track(const cv::Mat& bgr);
  /// Forgets the previous detection (the next Track searches the whole image).
  void Reset();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace alight::render
