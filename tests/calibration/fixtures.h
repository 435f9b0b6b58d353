// Shared by the calibration tests: the known-answer vehicles (no Ceres here: glog's CHECK would
// replace Catch's; the gradient probe is in gradient_check.h).
#pragma once

#include <memory>

#include "calibration/excitation.h"
#include "vehicles/multicopter.h"

namespace alight_test {

/// The paper quad with Izz below Ixx + Iyy, so that a fit a little above the truth is still a body.
inline std::shared_ptr<const alight::vehicles::MulticopterModel> Truth() {
  alight::vehicles::MulticopterParams p;
  p.name = "truth";
  p.inertia[2] = 5.4e-4;
  return std::make_shared<const alight::vehicles::MulticopterModel>(alight::vehicles::Compile(p));
}

/// Up to +-40 % away from the truth: where the known-answer fits start.
inline alight::vehicles::MulticopterParams Perturbed(const alight::vehicles::MulticopterParams& t) {
  alight::vehicles::MulticopterParams p = t;
  p.name = "perturbed";
  p.k_thrust *= 1.3;
  p.k_moment *= 0.65;
  p.inertia = t.inertia.cwiseProduct(Eigen::Vector3d(0.7, 1.3, 0.75));
  p.motor_gain *= 0.6;
  return p;
}

/// The known-answer flights' sensor noise (calibration::NoisyExcitation).
inline alight::calibration::ExcitationOptions Noisy(double duration) {
  return alight::calibration::NoisyExcitation(duration);
}

}  // namespace alight_test
