// Ceres cost functors of the fit, on the templated vehicle equations (vehicles/rigid_body.h). Every
// parameter is a scalar block x holding value / scale (so that all are of order 1); the functors
// multiply by the scales they keep. Residuals are divided by their stated standard deviation sigma.
#pragma once

#include <cmath>
#include <vector>

#include <ceres/autodiff_cost_function.h>
#include <ceres/jet.h>
#include <Eigen/Core>

#include "vehicles/motor.h"
#include "vehicles/rigid_body.h"

namespace alight::calibration {

/// The real part of a scalar or a Jet (for branch decisions that carry no derivative).
inline double RealPart(double x) { return x; }
template <typename T, int N>
double RealPart(const ceres::Jet<T, N>& x) {
  return x.a;
}

/// Specific force over a short span (equation 1 without gravity, as an accelerometer sees it):
///   f_B = (k_F S - D (.) v_B) / m
///   r   = (f_meas - f_B) / sigma                       [3 residuals, dimensionless]
/// S the span mean of sum_i w_i^2 over the measured rotor speeds [rpm^2], v_B the span mean of
/// R_WB^T v_W [m/s] (still air), f_meas [m/s^2] the span mean of the IMU's specific force or the
/// velocity difference over the span. Blocks: k_thrust, mass, drag_x, drag_y, drag_z.
class SpecificForceResidual {
 public:
  /// scales: [N/rpm^2], [kg], [N/(m/s)] x3; sigma [m/s^2].
  SpecificForceResidual(double sum_rpm2, const Eigen::Vector3d& v_B, const Eigen::Vector3d& f_meas, double sigma,
                        const std::array<double, 5>& scales)
      : sum_rpm2_(sum_rpm2), v_B_(v_B), f_meas_(f_meas), inv_sigma_(1.0 / sigma), scales_(scales) {}

  template <typename T>
  bool operator()(const T* k_thrust, const T* mass, const T* dx, const T* dy, const T* dz, T* r) const {
    const T m = mass[0] * scales_[1];
    const T d[3] = {dx[0] * scales_[2], dy[0] * scales_[3], dz[0] * scales_[4]};
    for (int a = 0; a < 3; ++a) {
      T f = -d[a] * v_B_[a];
      if (a == 2) f += k_thrust[0] * scales_[0] * sum_rpm2_;
      r[a] = (f_meas_[a] - f / m) * inv_sigma_;
    }
    return true;
  }

  static ceres::CostFunction* Create(double sum_rpm2, const Eigen::Vector3d& v_B, const Eigen::Vector3d& f_meas,
                                     double sigma, const std::array<double, 5>& scales) {
    return new ceres::AutoDiffCostFunction<SpecificForceResidual, 3, 1, 1, 1, 1, 1>(
        new SpecificForceResidual(sum_rpm2, v_B, f_meas, sigma, scales));
  }

 private:
  double sum_rpm2_;      // [rpm^2] sum_i w_i^2
  Eigen::Vector3d v_B_;  // [m/s]
  Eigen::Vector3d f_meas_;
  double inv_sigma_;
  std::array<double, 5> scales_;
};

/// Angular acceleration over a short span (equations 3, 5, 6). The rotor moments are linear in k_F
/// and k_M, so their span means m_F (per unit k_F) and m_M (per unit k_M) are taken once, through
/// vehicles::RotorWrench, and the gyroscopic term needs only the span means of q r, p r and p q:
///   w_dot = I^-1 (k_F m_F + k_M m_M - g),  g = ((Iz - Iy) qr, (Ix - Iz) pr, (Iy - Ix) pq)
///   r     = (w_dot_meas - w_dot) / sigma               [3 residuals]
/// w_dot_meas [rad/s^2] = (w(t + h) - w(t - h)) / 2h: for a step integrator exactly the span mean of
/// w_dot, so measured and predicted average the same samples. Blocks: k_thrust, k_moment, inertia_x,
/// inertia_y, inertia_z.
class AngularAccelerationResidual {
 public:
  /// m_F [N m/(N/rpm^2)], m_M [N m/(N m/rpm^2)], products (qr, pr, pq) [rad^2/s^2]; scales: [N/rpm^2],
  /// [N m/rpm^2], [kg m^2] x3; sigma [rad/s^2].
  AngularAccelerationResidual(const Eigen::Vector3d& m_F, const Eigen::Vector3d& m_M, const Eigen::Vector3d& products,
                              const Eigen::Vector3d& w_dot_meas, double sigma, const std::array<double, 5>& scales)
      : m_F_(m_F), m_M_(m_M), products_(products), w_dot_meas_(w_dot_meas), inv_sigma_(1.0 / sigma), scales_(scales) {}

  template <typename T>
  bool operator()(const T* k_thrust, const T* k_moment, const T* ix, const T* iy, const T* iz, T* r) const {
    const T kf = k_thrust[0] * scales_[0], km = k_moment[0] * scales_[1];
    const T I[3] = {ix[0] * scales_[2], iy[0] * scales_[3], iz[0] * scales_[4]};
    const T g[3] = {(I[2] - I[1]) * products_[0], (I[0] - I[2]) * products_[1], (I[1] - I[0]) * products_[2]};
    for (int a = 0; a < 3; ++a) r[a] = (w_dot_meas_[a] - (kf * m_F_[a] + km * m_M_[a] - g[a]) / I[a]) * inv_sigma_;
    return true;
  }

  static ceres::CostFunction* Create(const Eigen::Vector3d& m_F, const Eigen::Vector3d& m_M, const Eigen::Vector3d& products,
                                     const Eigen::Vector3d& w_dot_meas, double sigma, const std::array<double, 5>& scales) {
    return new ceres::AutoDiffCostFunction<AngularAccelerationResidual, 3, 1, 1, 1, 1, 1>(
        new AngularAccelerationResidual(m_F, m_M, products, w_dot_meas, sigma, scales));
  }

 private:
  Eigen::Vector3d m_F_, m_M_, products_, w_dot_meas_;
  double inv_sigma_;
  std::array<double, 5> scales_;
};

/// Motor model over a short window (multiple shooting: what one step cannot see, lag and delay).
/// From the measured speed w(t_0), each rotor follows equation (7) exactly over each sample step with
/// the command held (zero-order hold) and delayed by tau:
///   c(s)   = a0 + a1 u(s - tau) + a2 u(s - tau)^2    (identity for rpm commands: a = 0, 1, 0)
///   w'     = k (c - w),  k = k_up if c > w else k_down
///   r_ij   = (w_pred_i(t_j) - w_meas_i(t_j)) / sigma  [rotors x steps residuals]
/// A step of dt with tau = (m + f) dt sees command u_(j-m-1) for f dt, then u_(j-m): exact for held
/// commands, and differentiable in tau. Blocks: motor_gain (k_up), motor_gain_down (k_down; the same
/// block as k_up when the gains are tied, see TiedMotorWindowResidual), delay, command_a0..a2.
class MotorWindowResidual {
 public:
  /// u: commands from `lead` samples before the window start to its end (lead + steps + 1 rows, raw
  /// units); rpm_meas: measured speeds at the window's samples (steps + 1 rows, row 0 is the start);
  /// dt [s] the sample step; scales: [1/s], [1/s], [s], [rpm] x3; sigma [rpm].
  MotorWindowResidual(std::vector<Eigen::VectorXd> u, std::vector<Eigen::VectorXd> rpm_meas, int lead, double dt,
                      double sigma, const std::array<double, 6>& scales)
      : u_(std::move(u)), rpm_meas_(std::move(rpm_meas)), lead_(lead), dt_(dt), inv_sigma_(1.0 / sigma), scales_(scales) {}

  int Steps() const { return static_cast<int>(rpm_meas_.size()) - 1; }
  int Rotors() const { return static_cast<int>(rpm_meas_[0].size()); }
  int ResidualCount() const { return Steps() * Rotors(); }

  template <typename T>
  bool Evaluate(const T& k_up, const T& k_down, const T& delay, const T* a, T* r) const {
    using std::exp;
    using std::floor;
    const T tau_steps = delay / dt_;
    int m = static_cast<int>(floor(RealPart(tau_steps)));
    m = std::clamp(m, 0, lead_ - 1);
    const T f = tau_steps - double(m);
    const T one_minus_f = T(1.0) - f;
    for (int i = 0; i < Rotors(); ++i) {
      T w = T(rpm_meas_[0][i]);
      for (int j = 0; j < Steps(); ++j) {
        // Commands in force: the older one for f dt, then the newer one.
        const double u_old = u_[lead_ + j - m - 1][i], u_new = u_[lead_ + j - m][i];
        const T c_old = a[0] + a[1] * u_old + a[2] * u_old * u_old;
        const T c_new = a[0] + a[1] * u_new + a[2] * u_new * u_new;
        const T k1 = c_old > w ? k_up : k_down;
        w = c_old + (w - c_old) * exp(-k1 * f * dt_);
        const T k2 = c_new > w ? k_up : k_down;
        w = c_new + (w - c_new) * exp(-k2 * one_minus_f * dt_);
        r[j * Rotors() + i] = (w - rpm_meas_[j + 1][i]) * inv_sigma_;
      }
    }
    return true;
  }

  template <typename T>
  bool operator()(const T* k_up, const T* k_down, const T* delay, const T* a0, const T* a1, const T* a2, T* r) const {
    const T a[3] = {a0[0] * scales_[3], a1[0] * scales_[4], a2[0] * scales_[5]};
    return Evaluate(T(k_up[0] * scales_[0]), T(k_down[0] * scales_[1]), T(delay[0] * scales_[2]), a, r);
  }

  static ceres::CostFunction* Create(std::vector<Eigen::VectorXd> u, std::vector<Eigen::VectorXd> rpm_meas, int lead,
                                     double dt, double sigma, const std::array<double, 6>& scales) {
    auto* f = new MotorWindowResidual(std::move(u), std::move(rpm_meas), lead, dt, sigma, scales);
    return new ceres::AutoDiffCostFunction<MotorWindowResidual, ceres::DYNAMIC, 1, 1, 1, 1, 1, 1>(f, f->ResidualCount());
  }

 private:
  std::vector<Eigen::VectorXd> u_;
  std::vector<Eigen::VectorXd> rpm_meas_;
  int lead_;
  double dt_;
  double inv_sigma_;
  std::array<double, 6> scales_;
};

/// MotorWindowResidual with one gain for both directions (k_down = k_up): blocks motor_gain, delay,
/// command_a0..a2. Scales as MotorWindowResidual's (the k_down scale unused).
class TiedMotorWindowResidual {
 public:
  explicit TiedMotorWindowResidual(MotorWindowResidual window) : window_(std::move(window)) {}

  template <typename T>
  bool operator()(const T* k, const T* delay, const T* a0, const T* a1, const T* a2, T* r) const {
    return window_(k, k, delay, a0, a1, a2, r);
  }

  static ceres::CostFunction* Create(std::vector<Eigen::VectorXd> u, std::vector<Eigen::VectorXd> rpm_meas, int lead,
                                     double dt, double sigma, std::array<double, 6> scales) {
    scales[1] = scales[0];
    auto* f = new TiedMotorWindowResidual(MotorWindowResidual(std::move(u), std::move(rpm_meas), lead, dt, sigma, scales));
    return new ceres::AutoDiffCostFunction<TiedMotorWindowResidual, ceres::DYNAMIC, 1, 1, 1, 1, 1>(
        f, f->window_.ResidualCount());
  }

 private:
  MotorWindowResidual window_;
};

}  // namespace alight::calibration
