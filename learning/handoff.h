// The hand-off below the blind height (the paper cut its AI pilot at 1.5 m): from there to touchdown
// the learned pilot's place is taken by a velocity hold at the velocity the UAV had when it handed
// over, so it keeps matching the deck it was tracking. Used by the training environment and by
// PolicyPilot alike, so that what is trained is what is evaluated (docs/training.md).
#pragma once

#include <cmath>

#include <Eigen/Core>

#include "engine/pilot.h"
#include "learning/baselines.h"

namespace alight::learning {

class BlindHandoff {
 public:
  /// blind_height [m]: the task's; max_tilt [rad]; gain [1/s] of the velocity hold.
  BlindHandoff(double blind_height, double max_tilt, double gain = 1.5)
      : blind_height_(blind_height), max_tilt_(max_tilt), gain_(gain) {}

  /// True once the UAV has reached the blind height (the rangefinder's height); latches.
  bool Engaged(const engine::Observation& o) {
    if (!engaged_ && std::isfinite(o.h) && o.h < blind_height_) {
      engaged_ = true;
      hold_ = o.uv_B;
    }
    return engaged_;
  }
  /// The velocity hold (body u, v stand in for the heading axes at these small tilts).
  engine::PilotAction Act(const engine::Observation& o) const {
    return TiltFor(gain_ * (hold_ - o.uv_B), max_tilt_);
  }
  void Reset() { engaged_ = false; }

 private:
  double blind_height_, max_tilt_, gain_;
  bool engaged_ = false;
  Eigen::Vector2d hold_ = Eigen::Vector2d::Zero();
};

}  // namespace alight::learning
