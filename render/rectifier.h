// A distorted camera's image remapped to its rectified view (engine::CameraModel::rectified): a pinhole
// image with the camera's focal lengths. There a marker's edges are straight and its cells lie where the
// homography of its four corners puts them, as ArUco reads them (docs/tracker.md, "Distortion").
#pragma once

#include <opencv2/core.hpp>

#include "engine/camera.h"

namespace alight::render {

/// The map between a distorted camera's image (the source) and its rectified view, both ways.
class Rectifier {
 public:
  /// Throws std::invalid_argument for a camera without distortion (its image is its rectified view).
  explicit Rectifier(const engine::CameraModel& camera);

  cv::Size size() const { return size_; }  ///< the rectified image's
  cv::Matx33d K() const;                   ///< its camera matrix (it has no distortion)
  /// The source pixel that rectified pixel q images; false beyond the fold (nothing imaged there).
  bool ToSource(const cv::Point2d& q, cv::Point2d* s) const;
  /// Whether rectified pixel q lies margin_px inside the rectified image's border, and its source pixel
  /// that far inside the source image's border and the fold's circle (CameraModel::InsideImage, the
  /// oracle's rule too).
  bool Inside(const cv::Point2d& q, double margin_px) const;
  /// The source pixels from which the rectified pixels of r are interpolated (empty when none is imaged).
  cv::Rect SourceOf(const cv::Rect& r) const;
  /// Fills (*dst)(r), dst being of size() and src's type, from the source image src by bilinear
  /// interpolation; it reads src only in SourceOf(r). Pixels past the fold are black; those inside
  /// it but outside the image take the nearest image pixel.
  void Remap(const cv::Mat& src, const cv::Rect& r, cv::Mat* dst) const;
  /// [source px per rectified px] the map's local scale at q (the square root of its Jacobian's
  /// determinant); 1 where q is not imaged.
  double Scale(const cv::Point2d& q) const;

 private:
  engine::CameraModel camera_;
  cv::Size size_;
  cv::Mat map_x_, map_y_;          // [source px] per rectified pixel (CV_32FC1); imaged_ false: not imaged
  cv::Mat imaged_;                 // CV_8UC1
  cv::Mat fixed_xy_, fixed_frac_;  // cv::remap's fixed-point form of the maps
  cv::Rect whole_source_;          // SourceOf the whole view
};

}  // namespace alight::render
