// The rectified view's maps (rectifier.h): each rectified pixel's source pixel through the camera's
// distortion (engine::CameraModel::Distort), and OpenCV's remap over them.
#include "render/rectifier.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace alight::render {

Rectifier::Rectifier(const engine::CameraModel& camera) : camera_(camera) {
  if (!camera.distorted()) throw std::invalid_argument("Rectifier: the camera has no distortion");
  const engine::RectifiedView& view = camera.rectified();
  const engine::CameraSpec& spec = camera.spec();
  size_ = cv::Size(view.width, view.height);
  map_x_.create(size_, CV_32FC1);
  map_y_.create(size_, CV_32FC1);
  imaged_.create(size_, CV_8UC1);
  for (int v = 0; v < size_.height; ++v)
    for (int u = 0; u < size_.width; ++u) {
      cv::Point2d s;
      const bool imaged = ToSource(cv::Point2d(u, v), &s);
      // Not imaged (past the fold): far outside the source, so that the remap's constant border
      // (black) fills it, as the renderer fills the image past the fold. Inside the fold but outside
      // the image: the nearest image pixel, so that what lies past the image's edge reads as it
      // would without distortion (a marker's black border does not run into a black band there).
      const double w = spec.width - 1.0, h = spec.height - 1.0;
      map_x_.at<float>(v, u) = imaged ? static_cast<float>(std::clamp(s.x, 0.0, w)) : -1e4f;
      map_y_.at<float>(v, u) = imaged ? static_cast<float>(std::clamp(s.y, 0.0, h)) : -1e4f;
      imaged_.at<uchar>(v, u) = imaged ? 255 : 0;
    }
  cv::convertMaps(map_x_, map_y_, fixed_xy_, fixed_frac_, CV_16SC2);
  whole_source_ = SourceOf(cv::Rect(cv::Point(0, 0), size_));
}

cv::Matx33d Rectifier::K() const {
  const engine::CameraSpec& c = camera_.spec();
  const engine::RectifiedView& view = camera_.rectified();
  return {c.fx, 0, view.cx, 0, c.fy, view.cy, 0, 0, 1};
}

bool Rectifier::ToSource(const cv::Point2d& q, cv::Point2d* s) const {
  const engine::CameraSpec& c = camera_.spec();
  const engine::RectifiedView& view = camera_.rectified();
  const double xn = (q.x - view.cx) / c.fx, yn = (q.y - view.cy) / c.fy;
  if (!(xn * xn + yn * yn < camera_.FoldRadius() * camera_.FoldRadius())) return false;
  const Eigen::Vector2d p = camera_.Distort(xn, yn);
  *s = cv::Point2d(p.x(), p.y());
  return true;
}

bool Rectifier::Inside(const cv::Point2d& q, double margin_px) const {
  cv::Point2d s;
  return ToSource(q, &s) && camera_.InsideImage({s.x, s.y}, {q.x, q.y}, margin_px);
}

cv::Rect Rectifier::SourceOf(const cv::Rect& r) const {
  const cv::Rect in = r & cv::Rect(cv::Point(0, 0), size_);
  if (in.size() == size_ && !whole_source_.empty()) return whole_source_;
  if (in.empty() || cv::countNonZero(imaged_(in)) == 0) return {};
  double lo_x, hi_x, lo_y, hi_y;
  cv::minMaxLoc(map_x_(in), &lo_x, &hi_x, nullptr, nullptr, imaged_(in));
  cv::minMaxLoc(map_y_(in), &lo_y, &hi_y, nullptr, nullptr, imaged_(in));
  // The bilinear interpolation reads the pixels either side of each source point (a pixel more for
  // the fixed-point rounding).
  const cv::Point tl(static_cast<int>(std::floor(lo_x)) - 1, static_cast<int>(std::floor(lo_y)) - 1);
  const cv::Point br(static_cast<int>(std::ceil(hi_x)) + 2, static_cast<int>(std::ceil(hi_y)) + 2);
  const engine::CameraSpec& c = camera_.spec();
  return cv::Rect(tl, br) & cv::Rect(0, 0, c.width, c.height);
}

void Rectifier::Remap(const cv::Mat& src, const cv::Rect& r, cv::Mat* dst) const {
  const cv::Rect in = r & cv::Rect(cv::Point(0, 0), size_);
  if (in.empty()) return;
  cv::Mat out = (*dst)(in);
  cv::remap(src, out, fixed_xy_(in), fixed_frac_(in), cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar::all(0));
}

double Rectifier::Scale(const cv::Point2d& q) const {
  // Central differences a quarter pixel each way (near the fold the map changes fast).
  constexpr double h = 0.25;
  cv::Point2d xm, xp, ym, yp;
  if (!ToSource(q - cv::Point2d(h, 0), &xm) || !ToSource(q + cv::Point2d(h, 0), &xp) ||
      !ToSource(q - cv::Point2d(0, h), &ym) || !ToSource(q + cv::Point2d(0, h), &yp))
    return 1.0;
  const cv::Point2d du = (xp - xm) / (2 * h), dv = (yp - ym) / (2 * h);
  return std::sqrt(std::abs(du.x * dv.y - du.y * dv.x));
}

}  // namespace alight::render
