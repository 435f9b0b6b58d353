// Camera projection through OpenCV and the oracle's timing.
#include "engine/camera.h"

#include <cmath>

namespace alight::engine {

CameraModel::CameraModel(const CameraSpec& spec) : spec_(spec) {}

Eigen::Matrix3d CameraModel::CameraToWorld(double yaw) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  Eigen::Matrix3d R;
  // Columns: x_I = -Y_heading (right), y_I = -X_heading (aft, image down), z_I = -Z_W.
  R << s, -c, 0, -c, -s, 0, 0, 0, -1;
  return R;
}

bool CameraModel::Project(const Eigen::Vector3d& p_W, const Eigen::Vector3d& cam_W, double yaw,
                          Eigen::Vector2d* px) const {
  const Eigen::Vector3d p_I = CameraToWorld(yaw).transpose() * (p_W - cam_W);
  if (!(p_I.z() > 1e-6)) return false;
  // Reject points far outside the ideal image first: the distortion polynomial folds far-off points back.
  const double xn = p_I.x() / p_I.z(), yn = p_I.y() / p_I.z();
  const double margin = 0.25;
  if (spec_.fx * xn + spec_.cx < -margin * spec_.width || spec_.fx * xn + spec_.cx > (1 + margin) * spec_.width ||
      spec_.fy * yn + spec_.cy < -margin * spec_.height || spec_.fy * yn + spec_.cy > (1 + margin) * spec_.height)
    return false;
  // OpenCV's model (cv::projectPoints, Brown-Conrady k1, k2, p1, p2, k3), written out: the test
  // checks it against cv::projectPoints itself. Inline because this runs at the camera rate per UAV.
  const auto& d = spec_.distortion;
  const double r2 = xn * xn + yn * yn;
  const double radial = 1.0 + r2 * (d[0] + r2 * (d[1] + r2 * d[4]));
  const double xd = xn * radial + 2.0 * d[2] * xn * yn + d[3] * (r2 + 2.0 * xn * xn);
  const double yd = yn * radial + d[2] * (r2 + 2.0 * yn * yn) + 2.0 * d[3] * xn * yn;
  *px = Eigen::Vector2d(spec_.fx * xd + spec_.cx, spec_.fy * yd + spec_.cy);
  // Inside the image: pixel centres from 0 to width - 1, so the border runs from -0.5 to width - 0.5.
  return px->x() >= -0.5 && px->x() <= spec_.width - 0.5 && px->y() >= -0.5 && px->y() <= spec_.height - 0.5;
}

OracleCamera::OracleCamera(const CameraSpec& spec, std::uint64_t seed) : model_(spec), rng_(seed) {
  queue_.resize(static_cast<size_t>(std::ceil(spec.latency * spec.rate)) + 2);
}

void OracleCamera::TakeFrame(double t, const Eigen::Vector3d& pad_W, const Eigen::Vector3d& cam_W, double yaw) {
  const CameraSpec& s = model_.spec();
  ++next_frame_;
  PadMeasurement m;
  m.t_frame = t;
  Eigen::Vector2d px;
  in_view_ = model_.Project(pad_W, cam_W, yaw, &px);
  // Noise and dropouts are drawn every frame so the stream does not depend on visibility.
  const double n_x = rng_.Normal(), n_y = rng_.Normal();
  const Eigen::Vector2d n(n_x, n_y);
  const bool dropped = rng_.Uniform() < s.dropout;
  m.seen = in_view_ && !dropped;
  if (m.seen) m.px = px + s.pixel_noise * n;
  true_px_ = in_view_ ? px : Eigen::Vector2d(std::nan(""), std::nan(""));
  m.t_ready = t + s.latency;
  Push(m);
}

void OracleCamera::TakeProcessedFrame(double t, const Eigen::Vector3d& pad_W, const Eigen::Vector3d& cam_W, double yaw,
                                      bool found, const Eigen::Vector2d& px, double processing_time) {
  ++next_frame_;
  Eigen::Vector2d truth;
  in_view_ = model_.Project(pad_W, cam_W, yaw, &truth);
  true_px_ = in_view_ ? truth : Eigen::Vector2d(std::nan(""), std::nan(""));
  PadMeasurement m;
  m.t_frame = t;
  m.t_ready = t + model_.spec().latency + std::max(0.0, processing_time);
  m.seen = found;
  m.px = px;
  Push(m);
}

void OracleCamera::Push(const PadMeasurement& m) {
  if (size_ == queue_.size()) {  // full: a frame waits longer than the queue was sized for; grow
    std::vector<PadMeasurement> bigger(queue_.size() * 2);
    for (size_t i = 0; i < size_; ++i) bigger[i] = queue_[(head_ + i) % queue_.size()];
    queue_ = std::move(bigger);
    head_ = 0;
  }
  queue_[(head_ + size_) % queue_.size()] = m;
  ++size_;
}

void OracleCamera::Deliver(double t) {
  while (size_ > 0 && queue_[head_].t_ready <= t + 1e-9) {
    latest_ = queue_[head_];
    head_ = (head_ + 1) % queue_.size();
    --size_;
  }
}

}  // namespace alight::engine
