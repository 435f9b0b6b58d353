// Ceres cost functors of the fit, on the templated vehicle equations (vehicles/rigid_body.h). Every
// parameter is a scalar block x holding value / scale (so that all are of order 1); the functors
// multiply by the scales they keep. Residuals are divided by their stated standard deviation sigma.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include <ceres/autodiff_cost_function.h>
#include <ceres/jet.h>
#include <Eigen/Core>

#include "calibration/calibration_config.h"
#include "calibration/rotor_drag_terms.h"
#include "vehicles/motor.h"
#include "vehicles/rigid_body.h"

namespace alight::calibration {

/// The real part of a scalar or a Jet (for branch decisions that carry no derivative).
inline double RealPart(double x) { return x; }
template <typename T, int N>
double RealPart(const ceres::Jet<T, N>& x) {
  return x.a;
}

/// The residual guard every functor ends with: true when all `count` residuals (and, for Jets, all
/// their derivatives) are finite. A false return makes Ceres reject the step quietly, so no
/// non-finite value reaches the solver's linear algebra (or its log).
inline bool FiniteValue(double x) { return std::isfinite(x); }
template <typename T, int N>
bool FiniteValue(const ceres::Jet<T, N>& x) {
  return ceres::isfinite(x);
}
template <typename T>
bool AllFinite(const T* r, int count) {
  for (int i = 0; i < count; ++i)
    if (!FiniteValue(r[i])) return false;
  return true;
}

/// Specific force over a short span (equation 1 without gravity, as an accelerometer sees it):
///   f_B = (k_F S - D (.) v_B + F_rd) / m,   F_rd = k_D (f0 + h f1)   (RotorDragTerms)
///   r   = (f_meas - f_B) / sigma                       [3 residuals, dimensionless]
/// S the span mean of sum_i w_i^2 over the measured rotor speeds [rpm^2], v_B the span mean of
/// R_WB^T v_W [m/s] (still air), f_meas [m/s^2] the span mean of the IMU's specific force or the
/// velocity difference over the span, F_rd the rotor drag at k_D and hub height h from the span means
/// of its terms. Blocks: k_thrust, mass, drag_x, drag_y, drag_z, rotor_drag, hub_height.
class SpecificForceResidual {
 public:
  /// scales: [N/rpm^2], [kg], [N/(m/s)] x3, [N/(rpm m/s)], [m]; sigma [m/s^2].
  SpecificForceResidual(double sum_rpm2, const Eigen::Vector3d& v_B, const RotorDragTerms& rotor_drag,
                        const Eigen::Vector3d& f_meas, double sigma, const std::array<double, 7>& scales)
      : sum_rpm2_(sum_rpm2),
        v_B_(v_B),
        rotor_drag_(rotor_drag),
        f_meas_(f_meas),
        inv_sigma_(1.0 / sigma),
        scales_(scales) {}

  template <typename T>
  bool operator()(const T* k_thrust, const T* mass, const T* dx, const T* dy, const T* dz, const T* k_drag,
                  const T* hub, T* r) const {
    const T m = mass[0] * scales_[1];
    const T d[3] = {dx[0] * scales_[2], dy[0] * scales_[3], dz[0] * scales_[4]};
    T f[3], moment[3];
    for (int a = 0; a < 3; ++a) {
      f[a] = -d[a] * v_B_[a];
      moment[a] = T(0.0);
    }
    f[2] += k_thrust[0] * scales_[0] * sum_rpm2_;
    AddRotorDrag(rotor_drag_, T(k_drag[0] * scales_[5]), T(hub[0] * scales_[6]), f, moment);
    for (int a = 0; a < 3; ++a) r[a] = (f_meas_[a] - f[a] / m) * inv_sigma_;
    return AllFinite(r, 3);
  }

  static ceres::CostFunction* Create(double sum_rpm2, const Eigen::Vector3d& v_B, const RotorDragTerms& rotor_drag,
                                     const Eigen::Vector3d& f_meas, double sigma, const std::array<double, 7>& scales) {
    return new ceres::AutoDiffCostFunction<SpecificForceResidual, 3, 1, 1, 1, 1, 1, 1, 1>(
        new SpecificForceResidual(sum_rpm2, v_B, rotor_drag, f_meas, sigma, scales));
  }

 private:
  double sum_rpm2_;      // [rpm^2] sum_i w_i^2
  Eigen::Vector3d v_B_;  // [m/s]
  RotorDragTerms rotor_drag_;
  Eigen::Vector3d f_meas_;
  double inv_sigma_;
  std::array<double, 7> scales_;
};

/// Angular acceleration over a short span (equations 3, 5, 6). The rotor moments are linear in k_F
/// and k_M, so their span means m_F (per unit k_F) and m_M (per unit k_M) are taken once, through
/// vehicles::RotorWrench, and the gyroscopic term needs only the span means of q r, p r and p q:
///   w_dot = I^-1 (k_F m_F + k_M m_M + M_rd - g),  g = ((Iz - Iy) qr, (Ix - Iz) pr, (Iy - Ix) pq)
///   M_rd  = k_D (m0 + h m1 + h^2 m2)                  (rotor drag at the hubs, RotorDragTerms)
///   r     = (w_dot_meas - w_dot) / sigma               [3 residuals]
/// w_dot_meas [rad/s^2] = (w(t + h) - w(t - h)) / 2h: for a step integrator exactly the span mean of
/// w_dot, so measured and predicted average the same samples. Blocks: k_thrust, k_moment, inertia_x,
/// inertia_y, inertia_z, rotor_drag, hub_height.
class AngularAccelerationResidual {
 public:
  /// m_F [N m/(N/rpm^2)], m_M [N m/(N m/rpm^2)], products (qr, pr, pq) [rad^2/s^2]; scales: [N/rpm^2],
  /// [N m/rpm^2], [kg m^2] x3, [N/(rpm m/s)], [m]; sigma [rad/s^2].
  AngularAccelerationResidual(const Eigen::Vector3d& m_F, const Eigen::Vector3d& m_M, const RotorDragTerms& rotor_drag,
                              const Eigen::Vector3d& products, const Eigen::Vector3d& w_dot_meas, double sigma,
                              const std::array<double, 7>& scales)
      : m_F_(m_F),
        m_M_(m_M),
        rotor_drag_(rotor_drag),
        products_(products),
        w_dot_meas_(w_dot_meas),
        inv_sigma_(1.0 / sigma),
        scales_(scales) {}

  template <typename T>
  bool operator()(const T* k_thrust, const T* k_moment, const T* ix, const T* iy, const T* iz, const T* k_drag,
                  const T* hub, T* r) const {
    const T kf = k_thrust[0] * scales_[0], km = k_moment[0] * scales_[1];
    const T I[3] = {ix[0] * scales_[2], iy[0] * scales_[3], iz[0] * scales_[4]};
    const T g[3] = {(I[2] - I[1]) * products_[0], (I[0] - I[2]) * products_[1], (I[1] - I[0]) * products_[2]};
    T force[3], moment[3];
    for (int a = 0; a < 3; ++a) {
      force[a] = T(0.0);
      moment[a] = kf * m_F_[a] + km * m_M_[a] - g[a];
    }
    AddRotorDrag(rotor_drag_, T(k_drag[0] * scales_[5]), T(hub[0] * scales_[6]), force, moment);
    for (int a = 0; a < 3; ++a) r[a] = (w_dot_meas_[a] - moment[a] / I[a]) * inv_sigma_;
    return AllFinite(r, 3);
  }

  static ceres::CostFunction* Create(const Eigen::Vector3d& m_F, const Eigen::Vector3d& m_M,
                                     const RotorDragTerms& rotor_drag, const Eigen::Vector3d& products,
                                     const Eigen::Vector3d& w_dot_meas, double sigma,
                                     const std::array<double, 7>& scales) {
    return new ceres::AutoDiffCostFunction<AngularAccelerationResidual, 3, 1, 1, 1, 1, 1, 1, 1>(
        new AngularAccelerationResidual(m_F, m_M, rotor_drag, products, w_dot_meas, sigma, scales));
  }

 private:
  Eigen::Vector3d m_F_, m_M_;
  RotorDragTerms rotor_drag_;
  Eigen::Vector3d products_, w_dot_meas_;
  double inv_sigma_;
  std::array<double, 7> scales_;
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
      : u_(std::move(u)),
        rpm_meas_(std::move(rpm_meas)),
        lead_(lead),
        dt_(dt),
        inv_sigma_(1.0 / sigma),
        scales_(scales) {}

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
    return AllFinite(r, ResidualCount());
  }

  template <typename T>
  bool operator()(const T* k_up, const T* k_down, const T* delay, const T* a0, const T* a1, const T* a2, T* r) const {
    const T a[3] = {a0[0] * scales_[3], a1[0] * scales_[4], a2[0] * scales_[5]};
    return Evaluate(T(k_up[0] * scales_[0]), T(k_down[0] * scales_[1]), T(delay[0] * scales_[2]), a, r);
  }

  static ceres::CostFunction* Create(std::vector<Eigen::VectorXd> u, std::vector<Eigen::VectorXd> rpm_meas, int lead,
                                     double dt, double sigma, const std::array<double, 6>& scales) {
    auto* f = new MotorWindowResidual(std::move(u), std::move(rpm_meas), lead, dt, sigma, scales);
    return new ceres::AutoDiffCostFunction<MotorWindowResidual, ceres::DYNAMIC, 1, 1, 1, 1, 1, 1>(f,
                                                                                                  f->ResidualCount());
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
    auto* f =
        new TiedMotorWindowResidual(MotorWindowResidual(std::move(u), std::move(rpm_meas), lead, dt, sigma, scales));
    return new ceres::AutoDiffCostFunction<TiedMotorWindowResidual, ceres::DYNAMIC, 1, 1, 1, 1, 1>(
        f, f->window_.ResidualCount());
  }

 private:
  MotorWindowResidual window_;
};

/// What a log shows over one span of a command window (the one-step residuals' span means).
struct CommandSpan {
  Eigen::Vector3d f_meas;      ///< [m/s^2] span mean of the specific force in B
  Eigen::Vector3d w_dot_meas;  ///< [rad/s^2] (w(t + h) - w(t - h)) / 2h
  Eigen::Vector3d v_B;         ///< [m/s] span mean of R_WB^T v_W (zero without velocity)
  Eigen::Vector3d products;    ///< [rad^2/s^2] span means of q r, p r, p q of the logged rates
  /// Rotor drag terms per unit rotor speed [1/rpm] of each sample of the span (2h of them, the samples
  /// whose step lies inside it) and rotor: [j * rotors + i], taken at that sample's v_B and w_B. Empty:
  /// the model has no rotor drag (rotor_drag held at 0), and none is computed.
  std::vector<RotorDragTerms> rotor_drag;
};

/// Body accelerations from the motor commands alone, for logs without measured rotor speeds
/// (multiple shooting over windows of spans). The motor model predicts the speeds from the logged
/// commands: starting at the steady state of the (mapped, delayed) command `warmup` samples before
/// the window, equation (7) runs exactly over each sample step as in MotorWindowResidual,
///   c(s) = a0 + a1 u(s - tau) + a2 u(s - tau)^2,   w' = k (c - w),  k = k_up if c > w else k_down,
/// so that at the window's start the speed is the response to the commands, its starting error
/// decayed by exp(-k warmup dt) (no per-window free state). Over span q of the window (samples
/// k-h .. k+h, side by side, as the one-step residuals) with the predicted speeds w(t_j):
///   S     = mean_j sum_i w_i^2,   m_F = mean_j A_F w^2,   m_M = mean_j A_M w^2
///   f_B   = (k_F S - D (.) v_B) / m                          r[6q + a]     = (f_meas_a - f_B,a) / sigma_f
///   w_dot = I^-1 (k_F m_F + k_M m_M + M_rd - g),             r[6q + 3 + a] = (w_dot_meas_a - w_dot_a) / sigma_w
///   g     = ((Iz - Iy) qr, (Ix - Iz) pr, (Iy - Ix) pq)       (logged rates' span means)
///   F_rd, M_rd = k_D (f0 + h f1), k_D (m0 + h m1 + h^2 m2)   with each term mean_j sum_i w_i t_ij
/// (rotor drag: t_ij the RotorDragTerms per unit speed of rotor i at sample j; f_B gains F_rd / m).
/// A_F, A_M [3 x rotors]: each rotor's moment per unit k_F and k_M per rpm^2 (vehicles::RotorWrench).
/// k_F and the map's scale enter only as k_F c^2: scaling the map by s and k_F, k_M by 1/s^2 changes
/// nothing, so one of them must be held. Blocks: every parameter, in ParameterId order (k_thrust ..
/// command_a2); TiedCommandWindowResidual drops motor_gain_down.
class CommandWindowResidual {
 public:
  /// u: raw commands from `lead + warmup` samples before the window's start to its last step
  /// (lead + warmup + 2h Spans() rows; row `lead` is the run-in's first sample, the rows before it
  /// the delay's history); spans: the log's span means, in order; h [samples]; dt [s];
  /// sigmas [m/s^2], [rad/s^2]; scales: one per ParameterId, in its unit.
  CommandWindowResidual(std::vector<Eigen::VectorXd> u, std::vector<CommandSpan> spans,
                        Eigen::Matrix<double, 3, Eigen::Dynamic> a_F, Eigen::Matrix<double, 3, Eigen::Dynamic> a_M,
                        int lead, int warmup, int half_span, double dt, double sigma_f, double sigma_w,
                        const std::array<double, kParameterCount>& scales)
      : u_(std::move(u)),
        spans_(std::move(spans)),
        a_F_(std::move(a_F)),
        a_M_(std::move(a_M)),
        lead_(lead),
        warmup_(warmup),
        h_(half_span),
        dt_(dt),
        inv_sigma_f_(1.0 / sigma_f),
        inv_sigma_w_(1.0 / sigma_w),
        scales_(scales) {}

  int Spans() const { return static_cast<int>(spans_.size()); }
  int Rotors() const { return static_cast<int>(a_F_.cols()); }
  int ResidualCount() const { return 6 * Spans(); }

  /// v: the parameters in physical units, in ParameterId order.
  template <typename T>
  bool Evaluate(const std::array<T, kParameterCount>& v, T* r) const {
    using std::exp;
    using std::floor;
    const int n = Rotors(), rows = static_cast<int>(u_.size());
    const T tau_steps = v[kDelay] / dt_;
    const int m = std::clamp(static_cast<int>(floor(RealPart(tau_steps))), 0, lead_ - 1);
    const T f = tau_steps - double(m);
    const T one_minus_f = T(1.0) - f;
    // Mapped commands, once per row.
    std::vector<T> c(static_cast<size_t>(rows) * n);
    for (int row = 0; row < rows; ++row)
      for (int i = 0; i < n; ++i) {
        const double x = u_[row][i];
        c[row * n + i] = v[kCommandA0] + v[kCommandA1] * x + v[kCommandA2] * x * x;
      }
    // The motor model from the steady state warmup samples before the window.
    std::vector<T> w(n), sum_w2(n);
    for (int i = 0; i < n; ++i) w[i] = c[(lead_ - m) * n + i];
    const T k_up = v[kMotorGain], k_down = v[kMotorGainDown];
    const T kf = v[kKThrust], km = v[kKMoment], mass = v[kMass], k_drag = v[kRotorDrag], hub = v[kHubHeight];
    const T I[3] = {v[kInertiaX], v[kInertiaY], v[kInertiaZ]};
    const T d[3] = {v[kDragX], v[kDragY], v[kDragZ]};
    const double inv = 1.0 / double(2 * h_);
    int p = 0;  // samples since the start of the run-in; w is the speed at sample p
    auto step = [&]() {
      for (int i = 0; i < n; ++i) {
        const T& c_old = c[(lead_ + p - m - 1) * n + i];
        const T& c_new = c[(lead_ + p - m) * n + i];
        const T k1 = c_old > w[i] ? k_up : k_down;
        w[i] = c_old + (w[i] - c_old) * exp(-k1 * f * dt_);
        const T k2 = c_new > w[i] ? k_up : k_down;
        w[i] = c_new + (w[i] - c_new) * exp(-k2 * one_minus_f * dt_);
      }
      ++p;
    };
    while (p < warmup_) step();
    // Rotor drag terms, summed over the span with the predicted speeds: f0 f1 m0 m1 m2 (3 each).
    std::array<T, 15> drag_sum;
    for (int q = 0; q < Spans(); ++q) {
      const std::vector<RotorDragTerms>& terms = spans_[q].rotor_drag;
      for (int i = 0; i < n; ++i) sum_w2[i] = T(0.0);
      for (T& x : drag_sum) x = T(0.0);
      for (int j = 0; j < 2 * h_; ++j) {  // the samples whose step lies inside the span
        for (int i = 0; i < n; ++i) sum_w2[i] += w[i] * w[i];
        if (!terms.empty()) AccumulateRotorDrag(terms, j, w, &drag_sum);
        if (q + 1 < Spans() || j + 1 < 2 * h_) step();  // the last sample's step is not needed
      }
      T S(0.0), m_F[3] = {T(0.0), T(0.0), T(0.0)}, m_M[3] = {T(0.0), T(0.0), T(0.0)};
      for (int i = 0; i < n; ++i) {
        const T w2 = sum_w2[i] * inv;
        S += w2;
        for (int a = 0; a < 3; ++a) {
          m_F[a] += a_F_(a, i) * w2;
          m_M[a] += a_M_(a, i) * w2;
        }
      }
      const CommandSpan& sp = spans_[q];
      const T g[3] = {(I[2] - I[1]) * sp.products[0], (I[0] - I[2]) * sp.products[1], (I[1] - I[0]) * sp.products[2]};
      T force[3], moment[3];
      for (int a = 0; a < 3; ++a) {
        force[a] = -d[a] * sp.v_B[a];
        moment[a] = kf * m_F[a] + km * m_M[a] - g[a];
      }
      force[2] += kf * S;
      if (!terms.empty()) {
        // k_D (f0 + h f1) and k_D (m0 + h m1 + h^2 m2) of the span means.
        for (int a = 0; a < 3; ++a) {
          force[a] += k_drag * inv * (drag_sum[a] + hub * drag_sum[3 + a]);
          moment[a] += k_drag * inv * (drag_sum[6 + a] + hub * (drag_sum[9 + a] + hub * drag_sum[12 + a]));
        }
      }
      for (int a = 0; a < 3; ++a) {
        r[6 * q + a] = (sp.f_meas[a] - force[a] / mass) * inv_sigma_f_;
        r[6 * q + 3 + a] = (sp.w_dot_meas[a] - moment[a] / I[a]) * inv_sigma_w_;
      }
    }
    return AllFinite(r, ResidualCount());
  }

  /// Adds sample j's rotor drag terms, weighted by the predicted speeds w, to sum (f0 f1 m0 m1 m2).
  template <typename T>
  void AccumulateRotorDrag(const std::vector<RotorDragTerms>& terms, int j, const std::vector<T>& w,
                           std::array<T, 15>* sum) const {
    for (int i = 0; i < Rotors(); ++i) {
      const RotorDragTerms& t = terms[j * Rotors() + i];
      const Eigen::Vector3d* parts[5] = {&t.f0, &t.f1, &t.m0, &t.m1, &t.m2};
      for (int k = 0; k < 5; ++k)
        for (int a = 0; a < 3; ++a) (*sum)[3 * k + a] += w[i] * (*parts[k])[a];
    }
  }

  template <typename T>
  bool operator()(const T* k_thrust, const T* k_moment, const T* mass, const T* ix, const T* iy, const T* iz,
                  const T* dx, const T* dy, const T* dz, const T* k_drag, const T* hub, const T* k_up, const T* k_down,
                  const T* delay, const T* a0, const T* a1, const T* a2, T* r) const {
    const T* x[kParameterCount] = {k_thrust, k_moment, mass, ix,     iy,    iz, dx, dy, dz,
                                   k_drag,   hub,      k_up, k_down, delay, a0, a1, a2};
    std::array<T, kParameterCount> v;
    for (int id = 0; id < kParameterCount; ++id) v[id] = x[id][0] * scales_[id];
    return Evaluate(v, r);
  }

  static ceres::CostFunction* Create(std::vector<Eigen::VectorXd> u, std::vector<CommandSpan> spans,
                                     Eigen::Matrix<double, 3, Eigen::Dynamic> a_F,
                                     Eigen::Matrix<double, 3, Eigen::Dynamic> a_M, int lead, int warmup, int half_span,
                                     double dt, double sigma_f, double sigma_w,
                                     const std::array<double, kParameterCount>& scales) {
    auto* f = new CommandWindowResidual(std::move(u), std::move(spans), std::move(a_F), std::move(a_M), lead, warmup,
                                        half_span, dt, sigma_f, sigma_w, scales);
    return new ceres::AutoDiffCostFunction<CommandWindowResidual, ceres::DYNAMIC, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1,
                                           1, 1, 1, 1>(f, f->ResidualCount());
  }

 private:
  std::vector<Eigen::VectorXd> u_;
  std::vector<CommandSpan> spans_;
  Eigen::Matrix<double, 3, Eigen::Dynamic> a_F_, a_M_;
  int lead_, warmup_, h_;
  double dt_;
  double inv_sigma_f_, inv_sigma_w_;
  std::array<double, kParameterCount> scales_;
};

/// CommandWindowResidual with one motor gain for both directions (k_down = k_up): every block but
/// motor_gain_down, in ParameterId order.
class TiedCommandWindowResidual {
 public:
  explicit TiedCommandWindowResidual(CommandWindowResidual window) : window_(std::move(window)) {}

  template <typename T>
  bool operator()(const T* k_thrust, const T* k_moment, const T* mass, const T* ix, const T* iy, const T* iz,
                  const T* dx, const T* dy, const T* dz, const T* k_drag, const T* hub, const T* k, const T* delay,
                  const T* a0, const T* a1, const T* a2, T* r) const {
    return window_(k_thrust, k_moment, mass, ix, iy, iz, dx, dy, dz, k_drag, hub, k, k, delay, a0, a1, a2, r);
  }

  static ceres::CostFunction* Create(std::vector<Eigen::VectorXd> u, std::vector<CommandSpan> spans,
                                     Eigen::Matrix<double, 3, Eigen::Dynamic> a_F,
                                     Eigen::Matrix<double, 3, Eigen::Dynamic> a_M, int lead, int warmup, int half_span,
                                     double dt, double sigma_f, double sigma_w,
                                     std::array<double, kParameterCount> scales) {
    scales[kMotorGainDown] = scales[kMotorGain];
    auto* f = new TiedCommandWindowResidual(CommandWindowResidual(std::move(u), std::move(spans), std::move(a_F),
                                                                  std::move(a_M), lead, warmup, half_span, dt, sigma_f,
                                                                  sigma_w, scales));
    return new ceres::AutoDiffCostFunction<TiedCommandWindowResidual, ceres::DYNAMIC, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1,
                                           1, 1, 1, 1, 1>(f, f->window_.ResidualCount());
  }

 private:
  CommandWindowResidual window_;
};

}  // namespace alight::calibration
