// Wind: mean wind with an altitude profile, Dryden turbulence (MIL-F-8785C, low altitude) realised by
// exactly discretised shaping filters, and "1 - cosine" gusts. Equations and their sources: docs/wind.md.
#include "engine/wind.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>

namespace alight::engine {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kSqrt3 = std::numbers::sqrt3;
constexpr double kFoot = 0.3048;               // [m]
constexpr double kKnot = 1852.0 / 3600.0;      // [m/s]
constexpr double kMaxHeight = 1000.0 * kFoot;  // [m] top of the low-altitude model
// Below this horizontal relative wind [m/s] the u axis keeps its last direction (hover in calm air).
constexpr double kAxisMinSpeed = 0.1;

// 1 - e^-x sum_{k=0}^{n} x^k / k!, given e^-x; summed as a series for small x (no cancellation).
double ExpTail(double x, double exp_minus_x, int n) {
  double term = 1.0;  // x^k / k!
  if (x >= 1.0) {
    double partial = 1.0;
    for (int k = 1; k <= n; ++k) partial += (term *= x / k);
    return 1.0 - exp_minus_x * partial;
  }
  for (int k = 1; k <= n; ++k) term *= x / k;
  double sum = 0.0;
  for (int k = n + 1; k < n + 40; ++k) {
    term *= x / k;
    sum += term;
    if (term <= 1e-17 * sum) break;
  }
  return exp_minus_x * sum;
}

// The exact discrete form of the normalised second-order filter over a = dt / T (see docs/wind.md):
// chi' = e^-a [[1, 0], [a, 1]] chi + L n with L L^T = [[I0, I1], [I1, I2]]; returns e^-a.
double SecondOrder(double a, double* l11, double* l21, double* l22) {
  const double em = std::expm1(-a);
  const double decay = 1.0 + em;
  const double e2 = decay * decay;  // e^-2a
  const double i0 = -em * (2.0 + em) / 2.0;
  const double i1 = ExpTail(2.0 * a, e2, 1) / 4.0;
  const double i2 = ExpTail(2.0 * a, e2, 2) / 4.0;
  *l11 = std::sqrt(i0);
  *l21 = *l11 > 0.0 ? i1 / *l11 : 0.0;
  *l22 = std::sqrt(std::max(0.0, i2 - *l21 * *l21));
  return decay;
}

Eigen::Vector2d MeanDirection(const MeanWindParams& params) {
  const double d = params.direction_deg * kPi / 180.0;
  return Eigen::Vector2d(std::cos(d), std::sin(d));
}

double MeanSpeedAt(const MeanWindParams& p, double height) {
  if (!(height >= 0.0)) return 0.0;
  switch (p.profile) {
    case MeanWindParams::Profile::kUniform: return p.speed;
    case MeanWindParams::Profile::kPowerLaw: return p.speed * std::pow(height / p.reference_height, p.power_exponent);
    case MeanWindParams::Profile::kLogarithmic:
      if (height <= p.roughness_length) return 0.0;
      return p.speed * std::log(height / p.roughness_length) / std::log(p.reference_height / p.roughness_length);
  }
  return 0.0;
}

[[noreturn]] void Invalid(const std::string& field, double value, const std::string& rule) {
  std::ostringstream s;
  s << "Invalid wind configuration; " << field << " (" << value << ") " << rule;
  throw std::invalid_argument(s.str());
}

void Require(bool ok, const std::string& field, double value, const std::string& rule) {
  if (!ok) Invalid(field, value, rule);
}

void CheckModelParams(const WindParams& p, double horizon) {
  const MeanWindParams& m = p.mean;
  Require(std::isfinite(m.speed) && m.speed >= 0.0, "mean.speed", m.speed, "must be finite and >= 0");
  Require(std::isfinite(m.direction_deg), "mean.direction_deg", m.direction_deg, "must be finite");
  if (m.profile != MeanWindParams::Profile::kUniform) {
    Require(std::isfinite(m.reference_height) && m.reference_height > 0.0, "mean.reference_height", m.reference_height,
            "must be finite and > 0");
  }
  if (m.profile == MeanWindParams::Profile::kPowerLaw) {
    Require(std::isfinite(m.power_exponent) && m.power_exponent >= 0.0, "mean.power_exponent", m.power_exponent,
            "must be finite and >= 0");
  }
  if (m.profile == MeanWindParams::Profile::kLogarithmic) {
    Require(m.roughness_length > 0.0 && m.roughness_length < m.reference_height, "mean.roughness_length",
            m.roughness_length, "must be > 0 and below mean.reference_height");
  }
  const TurbulenceParams& t = p.turbulence;
  if (t.severity == TurbulenceSeverity::kCustom) {
    Require(std::isfinite(t.w20) && t.w20 >= 0.0, "turbulence.w20", t.w20, "must be finite and >= 0");
  }
  Require(std::isfinite(t.airspeed_floor) && t.airspeed_floor > 0.0, "turbulence.airspeed_floor", t.airspeed_floor,
          "must be finite and > 0");
  Require(std::isfinite(t.min_height) && t.min_height > 0.0 && t.min_height <= kMaxHeight, "turbulence.min_height",
          t.min_height, "must be in (0, 304.8] m");
  for (std::size_t i = 0; i < p.gusts.size(); ++i) {
    const GustParams& g = p.gusts[i];
    const std::string name = "gusts[" + std::to_string(i) + "]";
    Require(std::isfinite(g.start), name + ".start", g.start, "must be finite");
    Require(std::isfinite(g.duration) && g.duration > 0.0, name + ".duration", g.duration, "must be finite and > 0");
    Require(g.amplitude_W.allFinite(), name + ".amplitude_W", g.amplitude_W.norm(), "must be finite");
  }
  const RandomGustParams& r = p.random_gusts;
  Require(std::isfinite(r.rate) && r.rate >= 0.0, "random_gusts.rate", r.rate, "must be finite and >= 0");
  if (r.rate > 0.0) {
    Require(std::isfinite(horizon), "horizon", horizon, "must be finite");
    Require(std::isfinite(r.amplitude_min) && r.amplitude_min >= 0.0, "random_gusts.amplitude_min", r.amplitude_min,
            "must be finite and >= 0");
    Require(std::isfinite(r.amplitude_max) && r.amplitude_max >= r.amplitude_min, "random_gusts.amplitude_max",
            r.amplitude_max, "must be finite and >= amplitude_min");
    Require(std::isfinite(r.duration_min) && r.duration_min > 0.0, "random_gusts.duration_min", r.duration_min,
            "must be finite and > 0");
    Require(std::isfinite(r.duration_max) && r.duration_max >= r.duration_min, "random_gusts.duration_max",
            r.duration_max, "must be finite and >= duration_min");
    Require(r.vertical_fraction >= 0.0 && r.vertical_fraction <= 1.0, "random_gusts.vertical_fraction",
            r.vertical_fraction, "must be in [0, 1]");
  }
}

}  // namespace

std::optional<common::FieldError> Validate(const WindParams& w) {
  using common::InRange;
  const MeanWindParams& m = w.mean;
  if (auto e = InRange("mean.speed", m.speed, 0, 40)) return e;
  if (auto e = InRange("mean.direction_deg", m.direction_deg, -360, 360)) return e;
  if (auto e = InRange("mean.reference_height", m.reference_height, 0.5, 300)) return e;
  if (auto e = InRange("mean.exponent", m.power_exponent, 0, 1)) return e;
  if (auto e = InRange("mean.roughness_length", m.roughness_length, 1e-4, 2, true)) return e;
  if (m.profile == MeanWindParams::Profile::kLogarithmic && m.roughness_length >= m.reference_height)
    return common::FieldError{"mean.roughness_length", common::FormatValue(m.roughness_length),
                              "must be below reference_height"};
  if (auto e = InRange("turbulence.w20", w.turbulence.w20, 0, 40)) return e;
  if (auto e = InRange("turbulence.airspeed_floor", w.turbulence.airspeed_floor, 0.1, 20)) return e;
  for (std::size_t i = 0; i < w.gusts.size(); ++i) {
    const GustParams& g = w.gusts[i];
    const std::string gp = "gusts[" + std::to_string(i) + "].";
    if (auto e = InRange(gp + "start", g.start, 0, 1e5)) return e;
    if (auto e = InRange(gp + "duration", g.duration, 0.05, 100, true)) return e;
    if (auto e = common::EachInRange(gp + "amplitude", g.amplitude_W, -40, 40)) return e;
  }
  const RandomGustParams& r = w.random_gusts;
  if (auto e = InRange("random_gusts.rate", r.rate, 0, 10)) return e;
  if (auto e = common::OrderedRange("random_gusts.amplitude", r.amplitude_min, r.amplitude_max, 0, 40)) return e;
  if (auto e = common::OrderedRange("random_gusts.duration", r.duration_min, r.duration_max, 0.05, 100)) return e;
  return InRange("random_gusts.vertical_fraction", r.vertical_fraction, 0, 1);
}

double W20ForSeverity(TurbulenceSeverity severity) {
  switch (severity) {
    case TurbulenceSeverity::kNone: return 0.0;
    case TurbulenceSeverity::kLight: return 15.0 * kKnot;
    case TurbulenceSeverity::kModerate: return 30.0 * kKnot;
    case TurbulenceSeverity::kSevere: return 45.0 * kKnot;
    case TurbulenceSeverity::kCustom: return -1.0;
  }
  return -1.0;
}

DrydenScales DrydenLowAltitude(double height, double w20, double min_height) {
  // MIL-F-8785C low altitude, in feet: L_w = h, L_u = L_v = h / (0.177 + 0.000823 h)^1.2,
  // sigma_w = 0.1 W20, sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)^0.4.
  const double h = std::clamp(height, std::min(min_height, kMaxHeight), kMaxHeight) / kFoot;  // [ft]
  const double base = 0.177 + 0.000823 * h;
  const double p04 = std::pow(base, 0.4);
  DrydenScales s;
  s.sigma_w = 0.1 * w20;
  s.sigma_u = s.sigma_v = s.sigma_w / p04;
  s.L_w = h * kFoot;
  s.L_u = s.L_v = h / (p04 * p04 * p04) * kFoot;
  return s;
}

double DrydenPsdLongitudinal(double omega, double sigma, double L, double V) {
  const double x = L * omega / V;
  return sigma * sigma * (2.0 * L / (kPi * V)) / (1.0 + x * x);
}

double DrydenPsdLateral(double omega, double sigma, double L, double V) {
  const double x2 = (L * omega / V) * (L * omega / V);
  return sigma * sigma * (L / (kPi * V)) * (1.0 + 3.0 * x2) / ((1.0 + x2) * (1.0 + x2));
}

Eigen::Vector3d MeanWindAt(const MeanWindParams& params, double height) {
  const Eigen::Vector2d d = MeanDirection(params);
  const double speed = MeanSpeedAt(params, height);
  return Eigen::Vector3d(speed * d.x(), speed * d.y(), 0.0);
}

Eigen::Vector3d GustAt(const GustParams& gust, double t) {
  const double s = t - gust.start;
  if (!(s >= 0.0 && s <= gust.duration && gust.duration > 0.0)) return Eigen::Vector3d::Zero();
  return (0.5 * (1.0 - std::cos(2.0 * kPi * s / gust.duration))) * gust.amplitude_W;
}

WindModel::WindModel(const WindParams& params, std::uint64_t seed, double horizon) : params_(params), rng_(seed) {
  CheckModelParams(params_, horizon);
  mean_direction_ = MeanDirection(params_.mean);
  u_axis_ = params_.mean.speed > 0.0 ? mean_direction_ : Eigen::Vector2d::UnitX();
  const TurbulenceSeverity severity = params_.turbulence.severity;
  w20_ = severity == TurbulenceSeverity::kCustom ? params_.turbulence.w20 : W20ForSeverity(severity);

  // 1. The random gust schedule: a Poisson process on [0, horizon]; per gust, in this order: the
  // gap to it, its horizontal direction, magnitude, duration and, if vertical, the vertical sign.
  gusts_ = params_.gusts;
  const RandomGustParams& r = params_.random_gusts;
  if (r.rate > 0.0) {
    double t = 0.0;
    for (;;) {
      t += -std::log1p(-Uniform()) / r.rate;  // exponential gap; 1 - Uniform() is in (0, 1]
      if (!(t <= horizon)) break;
      GustParams g;
      g.start = t;
      const double heading = 2.0 * kPi * Uniform();
      const double magnitude = r.amplitude_min + (r.amplitude_max - r.amplitude_min) * Uniform();
      g.duration = r.duration_min + (r.duration_max - r.duration_min) * Uniform();
      const double horizontal = magnitude * std::sqrt(1.0 - r.vertical_fraction * r.vertical_fraction);
      double vertical = 0.0;
      if (r.vertical_fraction > 0.0) vertical = (Uniform() < 0.5 ? -1.0 : 1.0) * r.vertical_fraction * magnitude;
      g.amplitude_W = Eigen::Vector3d(horizontal * std::cos(heading), horizontal * std::sin(heading), vertical);
      gusts_.push_back(g);
    }
  }
  std::stable_sort(gusts_.begin(), gusts_.end(),
                   [](const GustParams& a, const GustParams& b) { return a.start < b.start; });

  // 2. The turbulence filters start in their stationary distribution (the same at every height and
  // airspeed in these normalised states), so the variance is right from the first step.
  if (w20_ > 0.0) {
    u_state_ = Normal();
    const double n1 = Normal(), n2 = Normal();
    v_state_ = Eigen::Vector2d(std::sqrt(0.5) * n1, std::sqrt(0.125) * (n1 + n2));
    const double m1 = Normal(), m2 = Normal();
    w_state_ = Eigen::Vector2d(std::sqrt(0.5) * m1, std::sqrt(0.125) * (m1 + m2));
  }
}

constexpr double kCoefficientTolerance = 0.002;

void WindModel::UpdateCoefficients(double height, double airspeed, double dt) {
  Coefficients& c = coeffs_;
  // The scales follow height and airspeed to within kCoefficientTolerance (0.2 %): recomputing the
  // pow()s of the scales and the filter coefficients every millisecond would double Step's cost.
  if (dt == c.dt && std::abs(height - c.height) <= kCoefficientTolerance * c.height &&
      std::abs(airspeed - c.airspeed) <= kCoefficientTolerance * c.airspeed)
    return;
  c.height = height;
  c.airspeed = airspeed;
  c.dt = dt;
  const DrydenScales s = DrydenLowAltitude(height, w20_, params_.turbulence.min_height);
  c.sigma_u = s.sigma_u;
  c.sigma_v = s.sigma_v;
  c.sigma_w = s.sigma_w;
  // a = dt / T with T = L / V; L_u = L_v, so u and v share a and e^-a.
  c.a_uv = dt * airspeed / s.L_u;
  c.decay_uv = SecondOrder(c.a_uv, &c.l11_uv, &c.l21_uv, &c.l22_uv);
  c.gain_u = std::sqrt(2.0) * c.l11_uv;  // sqrt(1 - e^-2a)
  c.a_w = dt * airspeed / s.L_w;
  c.decay_w = SecondOrder(c.a_w, &c.l11_w, &c.l21_w, &c.l22_w);
}

Eigen::Vector3d WindModel::Step(double t, double dt, const Eigen::Vector3d& p_W, const Eigen::Vector3d& v_W) {
  const double height = p_W.z();

  // Mean wind at the UAV's height.
  const double speed = MeanSpeedAt(params_.mean, height);
  mean_W_ = Eigen::Vector3d(speed * mean_direction_.x(), speed * mean_direction_.y(), 0.0);

  // Gusts: sorted by start, so stop at the first one still to come.
  gust_W_.setZero();
  for (const GustParams& g : gusts_) {
    if (g.start > t) break;
    gust_W_ += GustAt(g, t);
  }

  // Turbulence: advance the normalised filters by dt at this height and airspeed, then scale.
  if (w20_ > 0.0) {
    const Eigen::Vector3d relative_W = mean_W_ - v_W;  // the air's velocity past the UAV
    const double airspeed = std::max(relative_W.norm(), params_.turbulence.airspeed_floor);
    const double h = std::clamp(height, params_.turbulence.min_height, kMaxHeight);
    UpdateCoefficients(h, airspeed, std::max(dt, 0.0));  // dt <= 0: scales only, no advance
    const Coefficients& c = coeffs_;
    if (dt > 0.0) {
      u_state_ = c.decay_uv * u_state_ + c.gain_u * Normal();
      const double v1 = Normal(), v2 = Normal();
      v_state_ = Eigen::Vector2d(c.decay_uv * v_state_.x() + c.l11_uv * v1,
                                 c.decay_uv * (c.a_uv * v_state_.x() + v_state_.y()) + c.l21_uv * v1 + c.l22_uv * v2);
      const double w1 = Normal(), w2 = Normal();
      w_state_ = Eigen::Vector2d(c.decay_w * w_state_.x() + c.l11_w * w1,
                                 c.decay_w * (c.a_w * w_state_.x() + w_state_.y()) + c.l21_w * w1 + c.l22_w * w2);
    }
    const double u = c.sigma_u * u_state_;
    const double v = c.sigma_v * (kSqrt3 * v_state_.x() + (1.0 - kSqrt3) * v_state_.y());
    const double w = c.sigma_w * (kSqrt3 * w_state_.x() + (1.0 - kSqrt3) * w_state_.y());

    // Axes: u along the horizontal relative wind (held when it is too small to have a direction),
    // v to its left, w up.
    const Eigen::Vector2d horizontal = relative_W.head<2>();
    const double horizontal_speed = horizontal.norm();
    if (horizontal_speed >= kAxisMinSpeed) u_axis_ = horizontal / horizontal_speed;
    turbulence_W_ = Eigen::Vector3d(u * u_axis_.x() - v * u_axis_.y(), u * u_axis_.y() + v * u_axis_.x(), w);
  }
  return mean_W_ + turbulence_W_ + gust_W_;
}

}  // namespace alight::engine
