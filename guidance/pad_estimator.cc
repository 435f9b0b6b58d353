// PadEstimator: the camera pilot's estimate of the pad's relative position and the deck's velocity.
#include "guidance/pad_estimator.h"

#include "engine/camera.h"

namespace alight::guidance {

PadEstimator::PadEstimator(const engine::Scenario& s, double carrier_tau, double min_height, double horizon)
    : carrier_tau_(carrier_tau), min_height_(min_height), horizon_(horizon) {
  const engine::CameraModel camera(s.camera);
  fx_ = camera.spec().fx;
  fy_ = camera.spec().fy;
}

void PadEstimator::Update(const engine::Observation& o) {
  const double dt = last_t_ < 0 ? 0.0 : o.t - last_t_;
  last_t_ = o.t;
  // Carry the last fix forward over the step just flown, with the velocity measured at its start.
  if (have_fix_ && o.t - last_frame_t_ <= horizon_) drift_ += RelativeVelocity() * dt;
  // The UAV's own velocity in heading axes (body u, v are close to it at small tilt).
  v_uav_ = o.uv_B;
  const double frame_t = o.t - o.frame_age;
  if (!o.target_seen || frame_t == last_frame_t_) return;
  const double h = std::max(std::isnan(o.h) ? 10.0 : o.h, min_height_);
  // Image x is the right wing, image y the tail: the pad from the UAV in (forward, left) metres.
  const Eigen::Vector2d rel(-o.d_px.y() * h / fy_, -o.d_px.x() * h / fx_);
  if (have_fix_ && frame_t > last_frame_t_) {
    // Deck velocity = own velocity + the rate of the relative position, low-passed.
    const double fdt = frame_t - last_frame_t_;
    const Eigen::Vector2d v_meas = v_uav_ + (rel - rel_) / fdt;
    const double k = have_velocity_ ? std::min(1.0, fdt / carrier_tau_) : 1.0;
    carrier_v_ += k * (v_meas - carrier_v_);
    have_velocity_ = true;
  }
  rel_ = rel;
  last_frame_t_ = frame_t;
  have_fix_ = true;
  // The frame is frame_age old: the pad has moved on by the relative velocity since.
  drift_ = RelativeVelocity() * std::clamp(o.frame_age, 0.0, horizon_);
}

}  // namespace alight::guidance
