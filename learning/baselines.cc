// PidGuidancePilot and StateFeedbackPilot.
#include "learning/baselines.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "engine/camera.h"
#include "vehicles/multicopter.h"

namespace alight::learning {
namespace {
constexpr double kDeg = std::numbers::pi / 180.0;

Eigen::Vector2d ToHeading(const Eigen::Vector2d& w, double yaw) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  return {c * w.x() + s * w.y(), -s * w.x() + c * w.y()};
}
}  // namespace

engine::PilotAction TiltFor(const Eigen::Vector2d& a, double max_tilt) {
  engine::PilotAction act;
  act.pitch = std::clamp(std::atan(a.x() / vehicles::kGravity) / max_tilt, -1.0, 1.0);
  act.roll = std::clamp(-std::atan(a.y() / vehicles::kGravity) / max_tilt, -1.0, 1.0);
  return act;
}

PidGuidancePilot::PidGuidancePilot(const engine::Scenario& s, PidGuidanceGains gains)
    : g_(gains), max_tilt_(s.episode_spec.max_tilt_deg * kDeg), blind_height_(s.episode_spec.blind_height) {
  const engine::CameraModel camera(s.camera);
  fx_ = camera.spec().fx;
  fy_ = camera.spec().fy;
}

engine::PilotAction PidGuidancePilot::Act(const engine::Observation& o) {
  const double dt = last_t_ < 0 ? 0.0 : o.t - last_t_;
  last_t_ = o.t;
  // The UAV's own velocity in heading axes (body u, v are close to it at small tilt).
  const Eigen::Vector2d v_uav = o.uv_B;
  const double h = std::max(std::isnan(o.h) ? 10.0 : o.h, g_.min_height);
  const double frame_t = o.t - o.frame_age;
  if (o.target_seen && frame_t != last_frame_t_) {
    // Image x is the right wing, image y the tail: the pad from the UAV in (forward, left) metres.
    const Eigen::Vector2d rel(-o.d_px.y() * h / fy_, -o.d_px.x() * h / fx_);
    if (have_fix_ && frame_t > last_frame_t_) {
      // Carrier velocity = own velocity + the rate of the relative position, low-passed.
      const double fdt = frame_t - last_frame_t_;
      const Eigen::Vector2d v_meas = v_uav + (rel - rel_) / fdt;
      const double k = have_velocity_ ? std::min(1.0, fdt / g_.carrier_tau) : 1.0;
      carrier_v_ += k * (v_meas - carrier_v_);
      have_velocity_ = true;
    }
    rel_ = rel;
    last_frame_t_ = frame_t;
    have_fix_ = true;
  }
  const Eigen::Vector2d rel_v = carrier_v_ - v_uav;
  Eigen::Vector2d a = g_.kd * rel_v;
  if (have_fix_ && h > blind_height_ * 0.5) {
    // The pad now: the last fix carried forward by the relative velocity over its age.
    const Eigen::Vector2d rel_now = rel_ + rel_v * std::clamp(o.t - last_frame_t_, 0.0, 0.5);
    integral_ += g_.ki * rel_now * dt;
    const double lim = g_.i_limit;
    integral_ = integral_.cwiseMax(-lim).cwiseMin(lim);
    a += g_.kp * rel_now + integral_;
  }
  return TiltFor(a, max_tilt_);
}

StateFeedbackPilot::StateFeedbackPilot(const engine::Scenario& s, double kp, double kd, double ki)
    : kp_(kp), kd_(kd), ki_(ki), max_tilt_(s.episode_spec.max_tilt_deg * kDeg) {}

engine::PilotAction StateFeedbackPilot::Act(const engine::Observation& o) {
  const double dt = last_t_ < 0 ? 0.0 : o.t - last_t_;
  last_t_ = o.t;
  const double yaw = o.euler[2];
  const Eigen::Vector2d e = ToHeading((o.pad_W - o.p_W).head<2>(), yaw);
  const Eigen::Vector2d ev = ToHeading((o.pad_v_W - o.v_W).head<2>(), yaw);
  integral_ = (integral_ + ki_ * e * dt).cwiseMax(-2.0).cwiseMin(2.0);
  return TiltFor(kp_ * e + kd_ * ev + integral_, max_tilt_);
}

}  // namespace alight::learning
