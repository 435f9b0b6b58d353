// The hand-off below the blind height (the paper cut its AI pilot at 1.5 m): from there to touchdown
// the learned pilot's place is taken by a velocity hold at the UAV's velocity averaged over the last
// second before it handed over (a first-order filter), with the average tilt of that second as its
// feed-forward (the trim that held that speed against drag and wind), so it keeps matching the deck.
// Used by the training environment and by PolicyPilot alike, so that what is trained is what is
// evaluated (docs/training.md).
#pragma once

#include <algorithm>
#include <cmath>

#include <Eigen/Core>

#include "engine/pilot.h"
#include "learning/baselines.h"
#include "vehicles/multicopter.h"

namespace alight::learning {

class BlindHandoff {
 public:
  /// blind_height [m]: the task's; max_tilt [rad]; gain [1/s] of the velocity hold.
  BlindHandoff(double blind_height, double max_tilt, double gain = 1.5)
      : blind_height_(blind_height), max_tilt_(max_tilt), gain_(gain) {}

  /// Call at every pilot step: true once the UAV has reached the blind height (the rangefinder's
  /// height), and from then on; until then it averages the velocity.
  bool Engaged(const engine::Observation& o) {
    if (engaged_) return true;
    const bool first = last_t_ < 0.0;
    const double dt = first ? 0.0 : o.t - last_t_;
    last_t_ = o.t;
    const double k = first ? 1.0 : std::min(1.0, dt / kAverage);
    hold_ += k * (o.uv_B - hold_);
    // The trim as an acceleration in heading axes: pitch forward, roll toward the right wing.
    const Eigen::Vector2d trim(vehicles::kGravity * std::tan(o.euler[1]), -vehicles::kGravity * std::tan(o.euler[0]));
    trim_ += k * (trim - trim_);
    if (std::isfinite(o.h) && o.h < blind_height_) engaged_ = true;
    return engaged_;
  }
  /// The velocity hold (body u, v stand in for the heading axes at these small tilts).
  engine::PilotAction Act(const engine::Observation& o) const {
    return TiltFor(trim_ + gain_ * (hold_ - o.uv_B), max_tilt_);
  }
  void Reset() {
    engaged_ = false;
    last_t_ = -1.0;
  }

 private:
  static constexpr double kAverage = 1.0;  // [s] time constant of the velocity average
  double blind_height_, max_tilt_, gain_;
  bool engaged_ = false;
  double last_t_ = -1.0;
  Eigen::Vector2d hold_ = Eigen::Vector2d::Zero();  // [m/s] body u, v to hold
  Eigen::Vector2d trim_ = Eigen::Vector2d::Zero();  // [m/s^2] feed-forward
};

}  // namespace alight::learning
