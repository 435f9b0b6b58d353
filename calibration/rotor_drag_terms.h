// The rotor drag (vehicles::RotorDragWrench) as the fit needs it: per unit k_D, a polynomial in the hub
// height whose coefficients are taken once from the log, so that the functors move k_D and the hub
// height without re-evaluating the vehicle equations at every sample.
#pragma once

#include <Eigen/Core>

#include "vehicles/rigid_body.h"

namespace alight::calibration {

/// vehicles::RotorDragWrench at k_D = 1 as polynomials in the hub height h (both exact: the force is
/// linear in h, the moment quadratic):
///   F(k_D, h) = k_D (f0 + h f1)                [N per N/(rpm m/s)]
///   M(k_D, h) = k_D (m0 + h m1 + h^2 m2)       [N m per N/(rpm m/s)]
/// Linear in the rotor speeds and in the air and body velocities it was taken at, so span means of
/// the terms are the terms of span means of the wrench.
struct RotorDragTerms {
  Eigen::Vector3d f0 = Eigen::Vector3d::Zero(), f1 = Eigen::Vector3d::Zero();
  Eigen::Vector3d m0 = Eigen::Vector3d::Zero(), m1 = Eigen::Vector3d::Zero(), m2 = Eigen::Vector3d::Zero();

  RotorDragTerms& operator+=(const RotorDragTerms& o) {
    f0 += o.f0;
    f1 += o.f1;
    m0 += o.m0;
    m1 += o.m1;
    m2 += o.m2;
    return *this;
  }
  RotorDragTerms& operator*=(double s) {
    f0 *= s;
    f1 *= s;
    m0 *= s;
    m1 *= s;
    m2 *= s;
    return *this;
  }
};

/// The terms of `model`'s rotors (its k_D and hub height are ignored) at rotor speeds rpm [rpm], air
/// velocity v_air_B [m/s] and body rates w_B [rad/s]: RotorDragWrench at h = -1, 0, 1 m.
inline RotorDragTerms RotorDragTermsOf(vehicles::RigidBodyModel<double> model, const Eigen::VectorXd& rpm,
                                       const Eigen::Vector3d& v_air_B, const Eigen::Vector3d& w_B) {
  model.rotor_drag = 1.0;
  auto at = [&](double h) {
    model.hub_height = h;
    return vehicles::RotorDragWrench<double>(model, rpm, v_air_B, w_B);
  };
  const vehicles::BodyWrench<double> lo = at(-1.0), mid = at(0.0), hi = at(1.0);
  RotorDragTerms t;
  t.f0 = mid.force_B;
  t.f1 = 0.5 * (hi.force_B - lo.force_B);
  t.m0 = mid.moment_B;
  t.m1 = 0.5 * (hi.moment_B - lo.moment_B);
  t.m2 = 0.5 * (hi.moment_B + lo.moment_B) - mid.moment_B;
  return t;
}

/// Adds the rotor drag of `t` at k_D and hub height h to force[3] [N] and moment[3] [N m].
template <typename T>
void AddRotorDrag(const RotorDragTerms& t, const T& k_drag, const T& h, T* force, T* moment) {
  for (int a = 0; a < 3; ++a) {
    force[a] += k_drag * (t.f0[a] + h * t.f1[a]);
    moment[a] += k_drag * (t.m0[a] + h * (t.m1[a] + h * t.m2[a]));
  }
}

}  // namespace alight::calibration
