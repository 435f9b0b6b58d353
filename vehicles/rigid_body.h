// The paper's rigid-body equations (1)-(4) and rotor model (5)-(6), templated on the scalar type
// so that the same code runs in double for the RK4 reference and in ceres::Jet for calibration.
#pragma once

#include <algorithm>
#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "vehicles/multicopter.h"

namespace alight::vehicles {

template <typename T>
using Vec3 = Eigen::Matrix<T, 3, 1>;
template <typename T>
using VecX = Eigen::Matrix<T, Eigen::Dynamic, 1>;
template <typename T>
using Mat3 = Eigen::Matrix<T, 3, 3>;

/// Equation (2): R_WB for Z(yaw psi)-X(roll phi)-Y(pitch theta) Euler angles,
/// euler = (phi, theta, psi) [rad]. R_WB = Rz(psi) Rx(phi) Ry(theta).
template <typename T>
Mat3<T> RotationZXY(const Vec3<T>& euler) {
  using std::cos;
  using std::sin;
  const T cf = cos(euler[0]), sf = sin(euler[0]);
  const T ct = cos(euler[1]), st = sin(euler[1]);
  const T cp = cos(euler[2]), sp = sin(euler[2]);
  Mat3<T> R;
  R << cp * ct - sf * sp * st, -cf * sp, cp * st + ct * sf * sp, ct * sp + cp * sf * st, cf * cp,
      sp * st - cp * ct * sf, -cf * st, sf, cf * ct;
  return R;
}

/// Euler angles (phi, theta, psi) [rad] of R_WB in the Z-X-Y order; phi in [-pi/2, pi/2].
inline Eigen::Vector3d EulerZXYFromRotation(const Eigen::Matrix3d& R) {
  const double phi = std::asin(std::clamp(R(2, 1), -1.0, 1.0));
  const double theta = std::atan2(-R(2, 0), R(2, 2));
  const double psi = std::atan2(-R(0, 1), R(1, 1));
  return {phi, theta, psi};
}

/// Equation (4), whose printed form is garbled, as it must read for the Z-X-Y order of equation (2)
/// (docs/physics.md): body rates (p, q, r) [rad/s] from Euler rates,
/// [p q r]^T = [[c theta, 0, -c phi s theta], [0, 1, s phi], [s theta, 0, c phi c theta]] [phi' theta' psi']^T.
template <typename T>
Vec3<T> BodyRatesFromEulerRates(const Vec3<T>& euler, const Vec3<T>& euler_dot) {
  using std::cos;
  using std::sin;
  const T cf = cos(euler[0]), sf = sin(euler[0]);
  const T ct = cos(euler[1]), st = sin(euler[1]);
  return {ct * euler_dot[0] - cf * st * euler_dot[2], euler_dot[1] + sf * euler_dot[2],
          st * euler_dot[0] + cf * ct * euler_dot[2]};
}

/// The inverse of equation (4) (its determinant is cos(phi)): Euler rates [rad/s] from (p, q, r).
template <typename T>
Vec3<T> EulerRatesFromBodyRates(const Vec3<T>& euler, const Vec3<T>& w_B) {
  using std::cos;
  using std::sin;
  const T cf = cos(euler[0]), sf = sin(euler[0]);
  const T ct = cos(euler[1]), st = sin(euler[1]);
  const T phi_dot = ct * w_B[0] + st * w_B[2];
  const T psi_dot = (-st * w_B[0] + ct * w_B[2]) / cf;
  const T theta_dot = w_B[1] - sf * psi_dot;
  return {phi_dot, theta_dot, psi_dot};
}

/// The physical parameters as scalars of type T (fitted ones become Jets in calibration).
template <typename T>
struct RigidBodyModel {
  T mass;                                    ///< [kg]
  Vec3<T> inertia;                           ///< [kg m^2] principal moments along B
  T k_thrust;                                ///< [N/rpm^2]
  T k_moment;                                ///< [N m/rpm^2]
  T motor_gain;                              ///< [1/s]
  Vec3<T> drag_linear;                       ///< [N/(m/s)]
  T rotor_drag;                              ///< [N/(rpm m/s)] k_D (RotorDragWrench)
  T hub_height;                              ///< [m] hubs above the centre of mass along Z_B
  Eigen::Matrix<T, 3, Eigen::Dynamic> p_B;   ///< [m] rotor hubs, one column a rotor
  Eigen::Matrix<T, 1, Eigen::Dynamic> spin;  ///< +1/-1 per rotor
  T gravity;                                 ///< [m/s^2]

  static RigidBodyModel FromModel(const MulticopterModel& m) {
    RigidBodyModel r;
    const auto& p = m.params;
    r.mass = T(p.mass);
    r.inertia = p.inertia.cast<T>();
    r.k_thrust = T(p.k_thrust);
    r.k_moment = T(p.k_moment);
    r.motor_gain = T(p.motor_gain);
    r.drag_linear = p.drag_linear.cast<T>();
    r.rotor_drag = T(p.rotor_drag);
    r.hub_height = T(p.hub_height);
    r.p_B.resize(3, m.RotorCount());
    r.spin.resize(m.RotorCount());
    for (int i = 0; i < m.RotorCount(); ++i) {
      r.p_B.col(i) = m.rotors[i].p_B.cast<T>();
      r.spin[i] = T(m.rotors[i].spin);
    }
    r.gravity = T(kGravity);
    return r;
  }
};

/// Net force and moment on the body in B.
template <typename T>
struct BodyWrench {
  Vec3<T> force_B;   ///< [N]
  Vec3<T> moment_B;  ///< [N m] about the centre of mass
};

/// Equations (5)-(6) summed over the rotors: F_i = k_F w_i^2 along +Z_B at p_i, reaction moment
/// spin_i k_M w_i^2 about Z_B. For the plus frame this is exactly the moment column of (3).
template <typename T>
BodyWrench<T> RotorWrench(const RigidBodyModel<T>& model, const VecX<T>& rpm) {
  BodyWrench<T> w{Vec3<T>::Zero(), Vec3<T>::Zero()};
  for (int i = 0; i < rpm.size(); ++i) {
    const T w2 = rpm[i] * rpm[i];
    const T f = model.k_thrust * w2;
    w.force_B[2] += f;
    // p x (0, 0, f) = (y f, -x f, 0)
    w.moment_B[0] += model.p_B(1, i) * f;
    w.moment_B[1] -= model.p_B(0, i) * f;
    w.moment_B[2] += model.spin[i] * model.k_moment * w2;
  }
  return w;
}

/// Linear drag [N] in B against the air-relative velocity v_air_B = v_B - wind_B.
template <typename T>
Vec3<T> DragForce(const RigidBodyModel<T>& model, const Vec3<T>& v_air_B) {
  return -model.drag_linear.cwiseProduct(v_air_B);
}

/// Rotor drag, the H-force (blade flapping and induced drag; Kai et al. 2017, "Nonlinear feedback control
/// of quadrotors exploiting first-order drag effects", IFAC; Faessler et al. 2018, "Differential flatness
/// of quadrotor dynamics subject to rotor drag", RA-L): each rotor i at the hub
/// h_i = p_i + hub_height Z_B feels the force in its plane (normal Z_B)
///   F_i = -k_D w_i P (v_air_B + w_B x h_i),   P = I - Z_B Z_B^T   [N, in B]
/// w_i [rpm] its speed, v_air_B [m/s] the body's velocity relative to the air, w_B [rad/s] the body
/// rates; the wrench is sum F_i at the centre of mass and sum h_i x F_i about it. The force is linear
/// in k_D and w_i and in hub_height, the moment quadratic in hub_height.
template <typename T>
BodyWrench<T> RotorDragWrench(const RigidBodyModel<T>& model, const VecX<T>& rpm, const Vec3<T>& v_air_B,
                              const Vec3<T>& w_B) {
  BodyWrench<T> w{Vec3<T>::Zero(), Vec3<T>::Zero()};
  for (int i = 0; i < rpm.size(); ++i) {
    Vec3<T> hub = model.p_B.col(i);
    hub[2] += model.hub_height;
    Vec3<T> f = v_air_B + w_B.cross(hub);
    f[2] = T(0.0);
    f *= -model.rotor_drag * rpm[i];
    w.force_B += f;
    w.moment_B += hub.cross(f);
  }
  return w;
}

/// Everything the air and the rotors do to the body, in B: RotorWrench, DragForce against v_air_B and,
/// with k_D != 0, RotorDragWrench (without it the same operations as before rotor drag existed).
template <typename T>
BodyWrench<T> AirframeWrench(const RigidBodyModel<T>& model, const VecX<T>& rpm, const Vec3<T>& v_air_B,
                             const Vec3<T>& w_B) {
  BodyWrench<T> wrench = RotorWrench<T>(model, rpm);
  wrench.force_B += DragForce<T>(model, v_air_B);
  if (model.rotor_drag != T(0.0)) {
    const BodyWrench<T> rotor_drag = RotorDragWrench<T>(model, rpm, v_air_B, w_B);
    wrench.force_B += rotor_drag.force_B;
    wrench.moment_B += rotor_drag.moment_B;
  }
  return wrench;
}

/// Layout of the reference state vector: [p_W (3), v_W (3), euler (3), w_B (3), rpm (n)].
struct StateIndex {
  static constexpr int kP = 0, kV = 3, kEuler = 6, kW = 9, kRpm = 12;
  static int Size(int rotors) { return kRpm + rotors; }
};

/// Time derivative of the reference state: equations (1), (3), (4) inverted, and (7).
/// `rpm_des` is held over the step; `wind_W` is the air velocity [m/s] at the vehicle.
template <typename T>
VecX<T> Derivative(const RigidBodyModel<T>& model, const VecX<T>& x, const VecX<T>& rpm_des, const Vec3<T>& wind_W) {
  using I = StateIndex;
  const int n = static_cast<int>(rpm_des.size());
  const Vec3<T> v_W = x.template segment<3>(I::kV);
  const Vec3<T> euler = x.template segment<3>(I::kEuler);
  const Vec3<T> w_B = x.template segment<3>(I::kW);
  const VecX<T> rpm = x.segment(I::kRpm, n);

  const Mat3<T> R = RotationZXY<T>(euler);
  const BodyWrench<T> wrench = AirframeWrench<T>(model, rpm, Vec3<T>(R.transpose() * (v_W - wind_W)), w_B);

  VecX<T> dx(x.size());
  dx.template segment<3>(I::kP) = v_W;
  // (1): m r'' = -m g Z_W + R F_B
  Vec3<T> a_W = R * wrench.force_B / model.mass;
  a_W[2] -= model.gravity;
  dx.template segment<3>(I::kV) = a_W;
  dx.template segment<3>(I::kEuler) = EulerRatesFromBodyRates<T>(euler, w_B);
  // (3): I w' = M - w x I w
  const Vec3<T> Iw = model.inertia.cwiseProduct(w_B);
  dx.template segment<3>(I::kW) = (wrench.moment_B - w_B.cross(Iw)).cwiseQuotient(model.inertia);
  // (7): w_i' = k_m (w_i^des - w_i)
  dx.segment(I::kRpm, n) = model.motor_gain * (rpm_des - rpm);
  return dx;
}

/// One classical fourth-order Runge-Kutta step of `f(x)` over dt (inputs held over the step).
template <typename T, typename F>
VecX<T> Rk4Step(F&& f, const VecX<T>& x, T dt) {
  const VecX<T> k1 = f(x);
  const VecX<T> k2 = f(VecX<T>(x + (dt / T(2)) * k1));
  const VecX<T> k3 = f(VecX<T>(x + (dt / T(2)) * k2));
  const VecX<T> k4 = f(VecX<T>(x + dt * k3));
  return x + (dt / T(6)) * (k1 + T(2) * k2 + T(2) * k3 + k4);
}

}  // namespace alight::vehicles
