// Where the pad is and how fast the deck moves, from what a camera pilot sees: the pad's pixel
// deviation becomes metres through the rangefinder height and the camera's focal lengths, the
// deck's velocity is the UAV's own velocity plus the rate of that relative position (low-passed),
// and between frames, or once the camera no longer sees the pad, the last fix is carried forward by
// the relative velocity (dead reckoning). Shared by the PID baseline and the blind-height hand-off.
#pragma once

#include <algorithm>
#include <cmath>

#include <Eigen/Core>

#include "engine/scenario.h"
#include "guidance/pilot.h"

namespace alight::guidance {

class PadEstimator {
 public:
  /// carrier_tau [s]: time constant of the deck-velocity filter; min_height [m]: the height used
  /// for pixel scaling never drops below it; horizon [s]: how long after the last fix the relative
  /// position is still carried forward (after that it stays where it was).
  explicit PadEstimator(const engine::Scenario& scenario, double carrier_tau = 0.8, double min_height = 0.3,
                        double horizon = 0.5);

  /// Call at every pilot step with that step's observation.
  void Update(const engine::Observation& o);

  bool HasFix() const { return have_fix_; }
  /// [m/s] the deck's velocity in heading axes (forward, left); zero before two fixes.
  const Eigen::Vector2d& CarrierVelocity() const { return carrier_v_; }
  /// [m/s] the deck's velocity relative to the UAV at the last update.
  Eigen::Vector2d RelativeVelocity() const { return carrier_v_ - v_uav_; }
  /// [m] the pad from the UAV in heading axes now (at the last update): the last fix carried
  /// forward by the relative velocity, integrated step by step.
  Eigen::Vector2d RelativePosition() const { return rel_ + drift_; }

 private:
  double fx_, fy_, carrier_tau_, min_height_, horizon_;
  double last_frame_t_ = -1.0;
  bool have_fix_ = false, have_velocity_ = false;
  Eigen::Vector2d v_uav_ = Eigen::Vector2d::Zero();      // own velocity, heading axes [m/s]
  Eigen::Vector2d rel_ = Eigen::Vector2d::Zero();        // pad from UAV at the last frame [m]
  Eigen::Vector2d carrier_v_ = Eigen::Vector2d::Zero();  // deck velocity estimate [m/s]
  // The relative position integrated since the last fix (dead reckoning with the UAV's own
  // velocity measured at every step, rather than its value at the fix).
  Eigen::Vector2d drift_ = Eigen::Vector2d::Zero();
  double last_t_ = -1.0;
};

}  // namespace alight::guidance
