// DeckHeaveFilter: the deck's vertical motion under the UAV and its prediction.
#include "guidance/deck_heave.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <Eigen/Dense>
#include <unsupported/Eigen/MatrixFunctions>

namespace alight::guidance {
namespace {
constexpr int kPeriods = 60;         // the period scan's grid (geometric)
constexpr double kFitSpacing = 0.2;  // [s] the fit uses one height in this interval (5 Hz)
}  // namespace

DeckHeaveFilter::DeckHeaveFilter(const engine::Scenario& s, DeckHeaveParams params)
    : DeckHeaveFilter(s.sensors.rangefinder.noise_std, [&] {
        // Two pilot periods at least, whatever the pilot's rate (a step with no range between).
        if (s.episode_spec.pilot_rate > 0.0)
          params.vibration_gap = std::max(params.vibration_gap, 2.0 / s.episode_spec.pilot_rate);
        return params;
      }()) {}

DeckHeaveFilter::DeckHeaveFilter(double range_sigma, DeckHeaveParams params)
    : p_(params), range_sigma_(std::max(range_sigma, params.min_sigma)), range_noise_(std::max(range_sigma, 0.0)) {}

void DeckHeaveFilter::Update(const engine::Observation& o) {
  // The UAV's own height, dead-reckoned from its climb rate (trapezoids between steps).
  if (stepped_) z_u_ += 0.5 * (last_climb_ + o.climb) * (o.t - last_t_);
  last_climb_ = o.climb;
  Step(o.t, std::isfinite(o.h) ? z_u_ - o.h : std::nan(""), range_sigma_, range_noise_);
}

void DeckHeaveFilter::UpdateTruth(double t, double uav_z, double deck_z) {
  z_u_ = uav_z;
  Step(t, deck_z, p_.min_sigma, 0.0);
}

Eigen::Matrix2d DeckHeaveFilter::Transition(double dt) const {
  if (omega_ <= 0.0) return (Eigen::Matrix2d() << 1.0, dt, 0.0, 1.0).finished();
  Eigen::Matrix2d A;
  A << 0.0, 1.0, -omega_ * omega_, -2.0 * p_.damping * omega_;
  return (A * dt).exp();
}

double DeckHeaveFilter::PredictVelocity(double tau) const {
  if (tau <= 0.0) return x_[2];
  return (Transition(tau) * x_.tail<2>())[1];
}

void DeckHeaveFilter::Predict(double dt) {
  if (dt <= 0.0) return;
  Matrix3d F = Matrix3d::Identity();
  F.bottomRightCorner<2, 2>() = Transition(dt);
  Matrix3d Q = Matrix3d::Zero();
  Q(0, 0) = p_.mean_psd * dt;
  const double q = p_.accel_psd;
  Q.bottomRightCorner<2, 2>() << q * dt * dt * dt / 3.0, q * dt * dt / 2.0, q * dt * dt / 2.0, q * dt;
  x_ = F * x_;
  P_ = F * P_ * F.transpose() + Q;
}

void DeckHeaveFilter::Initialise(double y, double sigma) {
  // The level is the height; how it splits between mean and heave is learnt from what follows.
  x_ << y, 0.0, 0.0;
  P_ = Eigen::Vector3d(sigma * sigma, 0.25, 1.0).asDiagonal();
  initialised_ = true;
  above_in_a_row_ = 0;
  history_.clear();
}

void DeckHeaveFilter::Step(double t, double y, double sigma, double noise) {
  if (initialised_) Predict(t - last_t_);
  last_t_ = t;
  stepped_ = true;
  while (!differences_.empty() && differences_.front().t < t - p_.vibration_window) differences_.pop_front();
  if (!std::isfinite(y)) return;
  if (!initialised_) {
    Initialise(y, sigma);
    last_good_t_ = t;
    history_.push_back({t, y});
    last_y_ = y;
    last_y_t_ = t;
    return;
  }
  const Eigen::RowVector3d H(1.0, 1.0, 0.0);
  const double nu = y - H.dot(x_);
  const double S = H * P_ * H.transpose() + sigma * sigma;
  if (std::abs(nu) > std::max(p_.gate_sigma * std::sqrt(S), p_.gate_floor)) {
    ++rejected_;
    // Above: the deck came under the ray (or rose unseen); below: the ray most likely missed it.
    const bool restart = nu > 0.0 ? ++above_in_a_row_ >= p_.reset_after : t - last_good_t_ > p_.miss_hold;
    if (restart) {
      Initialise(y, sigma);
      ++resets_;
      last_good_t_ = t;
      history_.push_back({t, y});
      differences_.clear();
      last_y_ = y;
      last_y_t_ = t;
    }
    return;
  }
  above_in_a_row_ = 0;
  last_good_t_ = t;
  if (t - last_y_t_ <= p_.vibration_gap + 1e-9) {
    differences_.push_back({t, y - last_y_, t - last_y_t_, 2.0 * noise * noise});
  }
  last_y_ = y;
  last_y_t_ = t;
  const Eigen::Vector3d K = P_ * H.transpose() / S;
  x_ += K * nu;
  const Matrix3d I_KH = Matrix3d::Identity() - K * H;
  P_ = I_KH * P_ * I_KH.transpose() + sigma * sigma * K * K.transpose();  // Joseph form
  if (history_.empty() || t - history_.back().t >= kFitSpacing - 1e-9) history_.push_back({t, y});
  while (!history_.empty() && history_.front().t < t - p_.window) history_.pop_front();
  if (t - last_fit_t_ >= p_.refit_every - 1e-9) Refit(t);
}

double DeckHeaveFilter::VibrationSpeed() const {
  // A heaving deck's changes are the wave's, which the heave model follows (a boat does not vibrate).
  if (period_ > 0.0 || differences_.size() < 10) return 0.0;
  // The changes about the window's mean rate (a deck that climbs or falls steadily does not vibrate).
  double sum_d = 0.0, sum_dt = 0.0;
  for (const Difference& d : differences_) {
    sum_d += d.d;
    sum_dt += d.dt;
  }
  const double rate = sum_dt > 0.0 ? sum_d / sum_dt : 0.0;
  // The noise's share, sum of 2 sigma^2, has itself a spread: consecutive differences share a sample,
  // so the sum of their squares varies by 12 sigma^4 per difference. Only the excess over two of its
  // standard errors is counted (a one-sided 97.7 % test that the deck moves at all).
  double r2 = 0.0, dt2 = 0.0, noise_var = 0.0;
  for (const Difference& d : differences_) {
    const double r = d.d - rate * d.dt;
    r2 += r * r - d.noise2;
    dt2 += d.dt * d.dt;
    noise_var += 3.0 * d.noise2 * d.noise2;
  }
  r2 -= 2.0 * std::sqrt(noise_var);
  return r2 > 0.0 && dt2 > 0.0 ? std::sqrt(r2 / dt2) : 0.0;
}

void DeckHeaveFilter::Refit(double t) {
  last_fit_t_ = t;
  const int n = static_cast<int>(history_.size());
  const double span = n > 1 ? history_.back().t - history_.front().t : 0.0;
  double best_share = 0.0, best_period = 0.0, best_a = 0.0, best_b = 0.0;
  if (n >= 8) {
    const double t_mid = 0.5 * (history_.front().t + history_.back().t);
    // The trend alone (mean and slope): the variance a sinusoid has to explain.
    Eigen::Matrix2d A2 = Eigen::Matrix2d::Zero();
    Eigen::Vector2d b2 = Eigen::Vector2d::Zero();
    double yy = 0.0;
    for (const Sample& s : history_) {
      const Eigen::Vector2d phi(1.0, s.t - t_mid);
      A2 += phi * phi.transpose();
      b2 += phi * s.y;
      yy += s.y * s.y;
    }
    const double rss0 = yy - b2.dot(A2.ldlt().solve(b2));
    const double ratio = std::pow(p_.max_period / p_.min_period, 1.0 / (kPeriods - 1));
    double period = p_.min_period;
    for (int k = 0; k < kPeriods; ++k, period *= ratio) {
      if (span < p_.min_cycles * period) break;
      const double w = 2.0 * std::numbers::pi / period;
      Eigen::Matrix4d A = Eigen::Matrix4d::Zero();
      Eigen::Vector4d b = Eigen::Vector4d::Zero();
      for (const Sample& s : history_) {
        // Phase referred to now: the cosine's coefficient is the heave now.
        const Eigen::Vector4d phi(1.0, s.t - t_mid, std::cos(w * (s.t - t)), std::sin(w * (s.t - t)));
        A += phi * phi.transpose();
        b += phi * s.y;
      }
      const Eigen::LDLT<Eigen::Matrix4d> ldlt(A);
      const Eigen::Vector4d c = ldlt.solve(b);
      const double rss = yy - b.dot(c);
      const double share = rss0 > 0.0 ? 1.0 - rss / rss0 : 0.0;
      if (share > best_share) {
        best_share = share;
        best_period = period;
        best_a = c[2];
        best_b = c[3];
      }
    }
  }
  const double amplitude = std::hypot(best_a, best_b);
  if (best_share >= p_.min_fit_share && amplitude >= p_.min_amplitude) {
    if (omega_ <= 0.0) {
      // From the constant-rate model, where mean and heave were one: split the level by the fit.
      const double level = x_[0] + x_[1];
      x_[1] = best_a;
      x_[0] = level - best_a;
      P_(0, 1) = P_(1, 0) = 0.0;
    }
    period_ = best_period;
    omega_ = 2.0 * std::numbers::pi / best_period;
  } else {
    period_ = 0.0;
    omega_ = 0.0;
  }
}

}  // namespace alight::guidance
