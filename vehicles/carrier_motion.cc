// Carrier kinematics: fixed and moving pads, trucks on straight / arc / spline roads with speed
// profiles and road vibration, and boats in a JONSWAP sea seen at the encounter frequency.
#include "vehicles/carrier_motion.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "common/random.h"
#include "vehicles/multicopter.h"  // kGravity

namespace alight::vehicles {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDegToRad = kPi / 180.0;
constexpr double kMaxVibrationScale = 1.5;    // [-] vibration amplitude cap, as a speed ratio
constexpr double kMinWaypointSpacing = 1e-3;  // [m]
constexpr double kSplineTableStep = 0.25;     // [m] arc-length table spacing on splines
constexpr int kMaxSplitsPerInterval = 256;    // halvings of one such interval where the road turns sharply
constexpr double kMaxSplineLength = 1e5;      // [m] sum of the chords of a spline road
constexpr double kMaxSplineTurnDeg = 179.0;   // [deg] sharpest turn at a spline's waypoint
constexpr int kMaxVibrationComponents = 256;
constexpr int kMaxWaveComponents = 1024;
constexpr double kBandLow = 0.5, kBandHigh = 3.0;  // [-] realised sea band, in units of omega_p

// ---------------------------------------------------------------------------------------------
// Validation helpers (messages read "field (value) rule", like the vehicle file's).

std::optional<common::FieldError> Finite(const std::string& field, double v) {
  if (!std::isfinite(v)) return common::FieldError{field, common::FormatValue(v), "must be finite"};
  return std::nullopt;
}
std::optional<common::FieldError> Finite(const std::string& field, const Eigen::Vector2d& v) {
  if (!v.allFinite())
    return common::FieldError{field, common::FormatValue(v.x()) + ", " + common::FormatValue(v.y()), "must be finite"};
  return std::nullopt;
}
std::optional<common::FieldError> Finite(const std::string& field, const Eigen::Vector3d& v) {
  if (!v.allFinite()) {
    return common::FieldError{
        field, common::FormatValue(v.x()) + ", " + common::FormatValue(v.y()) + ", " + common::FormatValue(v.z()),
        "must be finite"};
  }
  return std::nullopt;
}
std::optional<common::FieldError> IntInRange(const std::string& field, int v, int lo, int hi) {
  if (v < lo || v > hi) {
    return common::FieldError{field, std::to_string(v),
                              "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]"};
  }
  return std::nullopt;
}

void ThrowIf(const std::optional<common::FieldError>& e) {
  if (e) throw std::invalid_argument(e->Message());
}

// ---------------------------------------------------------------------------------------------
// Small numerics.

// sin(x) / x.
double Sinc(double x) {
  if (std::abs(x) < 1e-4) return 1.0 - x * x / 6.0;
  return std::sin(x) / x;
}

// 3 (sin x - x cos x) / x^3: the least-squares slope of cos(k xi) over xi in [-L/2, L/2], x = k L / 2,
// relative to the point slope k (-> 1 for long waves).
double SlopeFactor(double x) {
  const double x2 = x * x;
  if (std::abs(x) < 1e-2) return 1.0 - x2 / 10.0 + x2 * x2 / 280.0;
  return 3.0 * (std::sin(x) - x * std::cos(x)) / (x2 * x);
}

// Composite Simpson's rule of f over [a, b] with n (even) intervals.
template <typename F>
double Simpson(F&& f, double a, double b, int n) {
  const double h = (b - a) / n;
  double sum = f(a) + f(b);
  for (int i = 1; i < n; ++i) sum += f(a + i * h) * (i % 2 == 1 ? 4.0 : 2.0);
  return sum * h / 3.0;
}

// Deck attitude R = Rz(yaw) Rx(roll) Ry(pitch) (the project's Z-X-Y order, equation 2) and its
// angular velocity in W from the Euler rates: w = yaw' z + roll' Rz x + pitch' Rz Rx y.
void SetAttitude(double yaw, double roll, double pitch, double yaw_dot, double roll_dot, double pitch_dot,
                 CarrierPose* pose) {
  const double cz = std::cos(0.5 * yaw), sz = std::sin(0.5 * yaw);
  const double cx = std::cos(0.5 * roll), sx = std::sin(0.5 * roll);
  const double cy = std::cos(0.5 * pitch), sy = std::sin(0.5 * pitch);
  pose->q_WC = Eigen::Quaterniond(cz, 0, 0, sz) * Eigen::Quaterniond(cx, sx, 0, 0) * Eigen::Quaterniond(cy, 0, sy, 0);
  const double cyaw = std::cos(yaw), syaw = std::sin(yaw);
  const double croll = std::cos(roll), sroll = std::sin(roll);
  pose->w_W = Eigen::Vector3d(roll_dot * cyaw - pitch_dot * syaw * croll, roll_dot * syaw + pitch_dot * cyaw * croll,
                              yaw_dot + pitch_dot * sroll);
}

// ---------------------------------------------------------------------------------------------
// Speed profiles, in closed form per piece.

struct ProfileState {
  double s = 0.0;  // [m] distance
  double v = 0.0;  // [m/s] speed
  double a = 0.0;  // [m/s^2] its rate of change
};

// Speed v0 until t0, then a ramp at rate `accel` to v1, then v1.
ProfileState Ramp(double v0, double v1, double accel, double t0, double t) {
  if (t <= t0) return {v0 * t, v0, 0.0};
  const double ramp_time = accel > 0.0 ? std::abs(v1 - v0) / accel : 0.0;
  const double signed_accel = v1 >= v0 ? accel : -accel;
  const double tau = t - t0;
  if (tau < ramp_time) {
    return {v0 * t0 + v0 * tau + 0.5 * signed_accel * tau * tau, v0 + signed_accel * tau, signed_accel};
  }
  return {v0 * t0 + 0.5 * (v0 + v1) * ramp_time + v1 * (tau - ramp_time), v1, 0.0};
}

// Cruise for drive_time, ramp down at accel, stand for stop_time, ramp up; repeat from t = 0.
ProfileState StopAndGo(const SpeedProfileParams& p, double t) {
  const double v = std::max(p.speed, 0.0);
  const double a = p.accel;
  const double t_drive = std::max(p.drive_time, 0.0), t_stop = std::max(p.stop_time, 0.0);
  const double t_ramp = (a > 0.0) ? v / a : 0.0;
  const double period = t_drive + 2.0 * t_ramp + t_stop;
  if (!(period > 0.0) || v == 0.0) return {};
  const double cycle_distance = v * t_drive + v * t_ramp;  // two ramps of v t_ramp / 2 each
  const double n = std::floor(t / period);
  const double tau = std::max(t - n * period, 0.0);
  const double s0 = n * cycle_distance;
  if (tau < t_drive) return {s0 + v * tau, v, 0.0};
  const double s_drive = v * t_drive;
  if (tau < t_drive + t_ramp) {
    const double x = tau - t_drive;
    return {s0 + s_drive + v * x - 0.5 * a * x * x, v - a * x, -a};
  }
  const double s_stopped = s_drive + 0.5 * v * t_ramp;
  if (tau < t_drive + t_ramp + t_stop) return {s0 + s_stopped, 0.0, 0.0};
  const double x = std::min(tau - t_drive - t_ramp - t_stop, t_ramp);
  return {s0 + s_stopped + 0.5 * a * x * x, a * x, a};
}

ProfileState EvaluateProfile(const SpeedProfileParams& p, double t) {
  t = std::max(t, 0.0);
  const double v0 = std::max(p.speed, 0.0);
  switch (p.kind) {
    case SpeedProfileParams::Kind::kConstant: return {v0 * t, v0, 0.0};
    case SpeedProfileParams::Kind::kAccelerate:
      return Ramp(v0, std::max(p.target_speed, 0.0), p.accel, std::max(p.start_time, 0.0), t);
    case SpeedProfileParams::Kind::kBrake:
      return Ramp(v0, std::clamp(p.target_speed, 0.0, v0), p.accel, std::max(p.start_time, 0.0), t);
    case SpeedProfileParams::Kind::kStopAndGo: return StopAndGo(p, t);
  }
  return {};
}

// ---------------------------------------------------------------------------------------------
// Paths, parameterised by arc length s [m].

struct PathPoint {
  Eigen::Vector2d p = Eigen::Vector2d::Zero();         // [m]
  Eigen::Vector2d tangent = Eigen::Vector2d::UnitX();  // unit direction of travel
  double curvature = 0.0;                              // [1/m], > 0 turning left
};

class Path {
 public:
  virtual ~Path() = default;
  virtual PathPoint At(double s) const = 0;
  /// [m] total length; infinity for straight lines and arcs.
  virtual double Length() const { return std::numeric_limits<double>::infinity(); }
};

class StraightPath final : public Path {
 public:
  StraightPath(const Eigen::Vector2d& start, double heading)
      : start_(start), dir_(std::cos(heading), std::sin(heading)) {}
  PathPoint At(double s) const override { return {start_ + s * dir_, dir_, 0.0}; }

 private:
  Eigen::Vector2d start_, dir_;
};

// A circle of signed radius R (> 0 left): heading h0 + s / R, centre start + R n(h0) with n the left
// normal, position centre + R (sin h, -cos h).
class ArcPath final : public Path {
 public:
  ArcPath(const Eigen::Vector2d& start, double heading, double radius)
      : heading_(heading),
        radius_(radius),
        centre_(start + radius * Eigen::Vector2d(-std::sin(heading), std::cos(heading))) {}
  PathPoint At(double s) const override {
    const double h = heading_ + s / radius_;
    const double c = std::cos(h), sn = std::sin(h);
    return {centre_ + radius_ * Eigen::Vector2d(sn, -c), Eigen::Vector2d(c, sn), 1.0 / radius_};
  }

 private:
  double heading_, radius_;
  Eigen::Vector2d centre_;
};

// A polyline: per segment a cubic p(u) = a + b u + c u^2 + d u^3, u in [0, 1] (straight segments, or
// the Hermite form of a centripetal Catmull-Rom segment). The arc length is tabulated at construction:
// intervals [s0, s1] on which u(s) is the cubic Hermite interpolant of the nodes' u and du/ds = 1/|p'(u)|.
class PolylinePath final : public Path {
 public:
  PolylinePath(const std::vector<Eigen::Vector2d>& w, bool spline) {
    const int n = static_cast<int>(w.size());
    if (!spline) {
      for (int i = 0; i + 1 < n; ++i) {
        cubics_.push_back({w[i], w[i + 1] - w[i], Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()});
      }
    } else {
      // Phantom end points continue the first and last segments straight.
      std::vector<Eigen::Vector2d> q;
      q.reserve(n + 2);
      q.push_back(2.0 * w[0] - w[1]);
      q.insert(q.end(), w.begin(), w.end());
      q.push_back(2.0 * w[n - 1] - w[n - 2]);
      for (int i = 1; i + 2 < static_cast<int>(q.size()); ++i) {
        const Eigen::Vector2d &p0 = q[i - 1], &p1 = q[i], &p2 = q[i + 1], &p3 = q[i + 2];
        // Centripetal knot spacing: sqrt of the chord length.
        const double d01 = std::sqrt((p1 - p0).norm()), d12 = std::sqrt((p2 - p1).norm());
        const double d23 = std::sqrt((p3 - p2).norm());
        // Tangents with respect to the knot parameter (Barry-Goldman pyramid at the segment ends).
        const Eigen::Vector2d m1 = (p1 - p0) / d01 - (p2 - p0) / (d01 + d12) + (p2 - p1) / d12;
        const Eigen::Vector2d m2 = (p2 - p1) / d12 - (p3 - p1) / (d12 + d23) + (p3 - p2) / d23;
        const Eigen::Vector2d t1 = m1 * d12, t2 = m2 * d12;  // with respect to u in [0, 1]
        cubics_.push_back({p1, t1, -3.0 * p1 + 3.0 * p2 - 2.0 * t1 - t2, 2.0 * p1 - 2.0 * p2 + t1 + t2});
      }
    }
    BuildTable(spline);
  }

  PathPoint At(double s) const override {
    s = std::clamp(s, 0.0, length_);
    // The interval holding s: the last one starting at or before it.
    const auto it = std::upper_bound(starts_.begin(), starts_.end(), s);
    const std::size_t k = it == starts_.begin() ? 0 : static_cast<std::size_t>(it - starts_.begin()) - 1;
    const Interval& iv = intervals_[k];
    const double u = iv.U(s);
    const Cubic& c = cubics_[iv.seg];
    PathPoint out;
    out.p = c.a + u * (c.b + u * (c.c + u * c.d));
    const Eigen::Vector2d d1 = c.b + u * (2.0 * c.c + 3.0 * u * c.d);
    const Eigen::Vector2d d2 = 2.0 * c.c + 6.0 * u * c.d;
    const double speed = d1.norm();
    out.tangent = d1 / speed;
    out.curvature = (d1.x() * d2.y() - d1.y() * d2.x()) / (speed * speed * speed);
    return out;
  }

  double Length() const override { return length_; }

 private:
  struct Cubic {
    Eigen::Vector2d a, b, c, d;
    Eigen::Vector2d Derivative(double u) const { return b + u * (2.0 * c + 3.0 * u * d); }
  };
  struct Interval {
    double s0, s1;  // [m]
    double h;       // [m] its length, kept apart from s1 - s0 (which loses digits far along the path)
    double u0, u1;  // segment parameter at the ends
    double m0, m1;  // [1/m] du/ds at the ends
    int seg;
    double U(double s) const { return ULocal(s - s0); }
    // u(s0 + r), the cubic Hermite interpolant of the ends, and its derivative du/ds.
    double ULocal(double r) const {
      const double x = r / h, x2 = x * x, x3 = x2 * x;
      return (2 * x3 - 3 * x2 + 1) * u0 + (x3 - 2 * x2 + x) * h * m0 + (-2 * x3 + 3 * x2) * u1 + (x3 - x2) * h * m1;
    }
    double DuDsLocal(double r) const {
      const double x = r / h, x2 = x * x;
      return (6 * x2 - 6 * x) * (u0 - u1) / h + (3 * x2 - 4 * x + 1) * m0 + (3 * x2 - 2 * x) * m1;
    }
  };

  // |p'| integrated over [u0, u1] with 5-point Gauss-Legendre.
  static double SegmentLength(const Cubic& c, double u0, double u1) {
    static constexpr double kX[5] = {0.0, -0.5384693101056831, 0.5384693101056831, -0.9061798459386640,
                                     0.9061798459386640};
    static constexpr double kW[5] = {0.5688888888888889, 0.4786286704993665, 0.4786286704993665, 0.2369268850561891,
                                     0.2369268850561891};
    const double mid = 0.5 * (u0 + u1), half = 0.5 * (u1 - u0);
    double sum = 0.0;
    for (int i = 0; i < 5; ++i) sum += kW[i] * c.Derivative(mid + half * kX[i]).norm();
    return sum * half;
  }

  // Appends [u0, u1] of segment `seg` starting at s, halving it until u(s) matches the spline: at the
  // interval's quarter points the position is within 1e-8 m and |dp/ds| within 1e-8 of 1. The test is
  // made in the interval's own coordinates (s - s0 loses digits far along a long road), and `splits`
  // bounds the halvings per coarse interval: near a waypoint where the road nearly turns back, |p'|
  // is so small that rounding fails the test at every scale, and unbounded halving never ends.
  void AddInterval(int seg, double u0, double u1, double s, int depth, int* splits) {
    const Cubic& c = cubics_[seg];
    const double ds = SegmentLength(c, u0, u1);
    // du/ds at the ends, at most 3x the mean slope (u(s) then stays monotone, and finite where p' = 0).
    const double secant = (u1 - u0) / ds, cap = 3.0 * secant;
    auto slope = [&](double u) { return std::min(1.0 / c.Derivative(u).norm(), cap); };
    const Interval iv{s, s + ds, ds, u0, u1, slope(u0), slope(u1), seg};
    bool good = true;
    for (int q = 1; q <= 3 && good && depth < 40 && *splits > 0; ++q) {
      const double uq = u0 + 0.25 * q * (u1 - u0);
      const double rq = SegmentLength(c, u0, uq);
      const double speed = c.Derivative(uq).norm();
      good = std::abs(iv.ULocal(rq) - uq) * speed < 1e-8 && std::abs(iv.DuDsLocal(rq) * speed - 1.0) < 1e-8;
    }
    if (!good) {
      --*splits;
      const double um = 0.5 * (u0 + u1);
      AddInterval(seg, u0, um, s, depth + 1, splits);
      AddInterval(seg, um, u1, intervals_.back().s1, depth + 1, splits);
      return;
    }
    intervals_.push_back(iv);
    starts_.push_back(s);
  }

  void BuildTable(bool spline) {
    double s = 0.0;
    for (int seg = 0; seg < static_cast<int>(cubics_.size()); ++seg) {
      const Cubic& c = cubics_[seg];
      // Straight segments are exactly linear in s: one interval. Splines: start at one interval per
      // kSplineTableStep and refine where the curve turns sharply.
      int pieces = 1;
      if (spline) {
        double coarse = 0.0;
        for (int j = 0; j < 16; ++j) coarse += SegmentLength(c, j / 16.0, (j + 1) / 16.0);
        pieces = static_cast<int>(std::clamp(std::ceil(coarse / kSplineTableStep), 8.0, 1e6));
      }
      for (int j = 0; j < pieces; ++j) {
        int splits = kMaxSplitsPerInterval;
        AddInterval(seg, static_cast<double>(j) / pieces, static_cast<double>(j + 1) / pieces, s, 0, &splits);
        s = intervals_.back().s1;
      }
    }
    length_ = s;
  }

  std::vector<Cubic> cubics_;
  std::vector<Interval> intervals_;
  std::vector<double> starts_;  // intervals_[k].s0, for the binary search
  double length_ = 0.0;
};

std::unique_ptr<Path> MakePath(const PathParams& p) {
  const double heading = p.heading_deg * kDegToRad;
  switch (p.kind) {
    case PathParams::Kind::kStraight: return std::make_unique<StraightPath>(p.start, heading);
    case PathParams::Kind::kArc: return std::make_unique<ArcPath>(p.start, heading, p.radius);
    case PathParams::Kind::kPolyline: return std::make_unique<PolylinePath>(p.waypoints, p.spline);
  }
  return nullptr;
}

// ---------------------------------------------------------------------------------------------
// Pad.

class PadMotion final : public CarrierMotion {
 public:
  explicit PadMotion(const PadMotionParams& p) : p_(p) {
    const double yaw = p.yaw_deg * kDegToRad;
    q_ = Eigen::Quaterniond(std::cos(0.5 * yaw), 0.0, 0.0, std::sin(0.5 * yaw));
  }
  CarrierPose At(double t) const override {
    t = std::max(t, 0.0);
    CarrierPose pose;
    pose.p_W = p_.position + Eigen::Vector3d(p_.velocity.x(), p_.velocity.y(), 0.0) * t;
    pose.q_WC = q_;
    pose.v_W = Eigen::Vector3d(p_.velocity.x(), p_.velocity.y(), 0.0);
    pose.w_W.setZero();
    return pose;
  }

 private:
  PadMotionParams p_;
  Eigen::Quaterniond q_;
};

// ---------------------------------------------------------------------------------------------
// Truck.

class TruckMotion final : public CarrierMotion {
 public:
  TruckMotion(const TruckParams& p, std::uint64_t seed)
      : profile_(p.speed),
        path_(MakePath(p.path)),
        length_(path_->Length()),
        deck_height_(p.deck_height),
        inv_reference_speed_(1.0 / p.vibration.reference_speed) {
    // Vibration: the same frequencies on the three axes (one per equal-width bin of
    // [frequency_min, frequency_max], drawn uniformly inside it), independent phases per axis, equal
    // amplitudes A sqrt(2 / n) so that each axis' RMS is its amplitude parameter at reference_speed.
    const VibrationParams& v = p.vibration;
    const int n = v.components;
    if (n <= 0) return;
    common::Random gen(seed);
    const double bin = (v.frequency_max - v.frequency_min) / n;
    const double scale = std::sqrt(2.0 / n);
    const Eigen::Vector3d amplitude =
        scale * Eigen::Vector3d(v.heave_amplitude, v.roll_amplitude_deg * kDegToRad, v.pitch_amplitude_deg * kDegToRad);
    for (int k = 0; k < n; ++k) {
      const double f = v.frequency_min + (k + gen.Uniform()) * bin;
      VibrationComponent c;
      c.omega = 2.0 * kPi * f;
      for (int axis = 0; axis < 3; ++axis) {
        const double phase = 2.0 * kPi * gen.Uniform();
        // A sin(w t + phase) = (A cos phase) sin(w t) + (A sin phase) cos(w t).
        c.sin_coef[axis] = amplitude[axis] * std::cos(phase);
        c.cos_coef[axis] = amplitude[axis] * std::sin(phase);
      }
      vibration_.push_back(c);
    }
  }

  CarrierPose At(double t) const override {
    t = std::max(t, 0.0);
    ProfileState st = EvaluateProfile(profile_, t);
    if (st.s >= length_) st = {length_, 0.0, 0.0};  // past the end of a polyline: standing there
    const PathPoint pp = path_->At(st.s);

    // Road vibration, scaled by the instantaneous speed ratio clamped to [0, 1.5]; the scale's own
    // rate of change (acceleration / reference_speed inside the clamp) is included in the rates.
    Eigen::Vector3d x = Eigen::Vector3d::Zero(), x_dot = Eigen::Vector3d::Zero();
    const double ratio = st.v * inv_reference_speed_;
    if (ratio > 0.0 || st.a > 0.0) {
      const double scale = std::min(ratio, kMaxVibrationScale);
      const bool unclamped = ratio < kMaxVibrationScale || st.a < 0.0;
      const double scale_dot = unclamped ? st.a * inv_reference_speed_ : 0.0;
      Eigen::Vector3d raw = Eigen::Vector3d::Zero(), raw_dot = Eigen::Vector3d::Zero();
      for (const VibrationComponent& c : vibration_) {
        const double sn = std::sin(c.omega * t), cs = std::cos(c.omega * t);
        raw += c.sin_coef * sn + c.cos_coef * cs;
        raw_dot += c.omega * (c.sin_coef * cs - c.cos_coef * sn);
      }
      x = scale * raw;
      x_dot = scale_dot * raw + scale * raw_dot;
    }

    CarrierPose pose;
    pose.p_W = Eigen::Vector3d(pp.p.x(), pp.p.y(), deck_height_ + x[0]);
    pose.v_W = Eigen::Vector3d(st.v * pp.tangent.x(), st.v * pp.tangent.y(), x_dot[0]);
    const double yaw = std::atan2(pp.tangent.y(), pp.tangent.x());
    SetAttitude(yaw, x[1], x[2], st.v * pp.curvature, x_dot[1], x_dot[2], &pose);
    return pose;
  }

 private:
  struct VibrationComponent {
    double omega = 0.0;                                  // [rad/s]
    Eigen::Vector3d sin_coef = Eigen::Vector3d::Zero();  // heave [m], roll, pitch [rad]
    Eigen::Vector3d cos_coef = Eigen::Vector3d::Zero();
  };

  SpeedProfileParams profile_;
  std::unique_ptr<Path> path_;
  double length_;
  double deck_height_;
  double inv_reference_speed_;
  std::vector<VibrationComponent> vibration_;
};

// ---------------------------------------------------------------------------------------------
// Boat.

// The JONSWAP normalisation: the integral of x^-5 exp(-1.25 x^-4) gamma^r(x) over x = omega/omega_p,
// divided by that of Pierson-Moskowitz (1/5). Only x within 10 sigma of 1 differs from PM.
double JonswapFactor(double gamma) {
  if (gamma == 1.0) return 1.0;
  thread_local double cached_gamma = -1.0, cached_factor = 1.0;
  if (gamma == cached_gamma) return cached_factor;
  const double log_gamma = std::log(gamma);
  auto excess = [log_gamma](double x, double sigma) {
    const double r = std::exp(-(x - 1.0) * (x - 1.0) / (2.0 * sigma * sigma));
    return std::pow(x, -5.0) * std::exp(-1.25 / (x * x * x * x)) * std::expm1(r * log_gamma);
  };
  const double below = Simpson([&](double x) { return excess(x, 0.07); }, 1.0 - 10.0 * 0.07, 1.0, 128);
  const double above = Simpson([&](double x) { return excess(x, 0.09); }, 1.0, 1.0 + 10.0 * 0.09, 128);
  cached_factor = 1.0 + 5.0 * (below + above);
  cached_gamma = gamma;
  return cached_factor;
}

class BoatMotion final : public CarrierMotion {
 public:
  BoatMotion(const BoatParams& p, std::uint64_t seed)
      : start_(p.start), speed_(p.speed), yaw_(p.heading_deg * kDegToRad), deck_height_(p.deck_height) {
    heading_ = Eigen::Vector2d(std::cos(yaw_), std::sin(yaw_));
    const SeaStateParams& sea = p.sea;
    const int n = sea.components;
    const double omega_p = 2.0 * kPi / sea.peak_period;
    const double lo = kBandLow * omega_p, bin = (kBandHigh - kBandLow) * omega_p / n;

    // Energy of each equal-width bin of [0.5, 3] omega_p, renormalised to a total of Hs^2 / 16.
    std::vector<double> energy(n);
    double total = 0.0;
    for (int i = 0; i < n; ++i) {
      energy[i] = Simpson([&](double w) { return WaveSpectrum(sea, w); }, lo + i * bin, lo + (i + 1) * bin, 32);
      total += energy[i];
    }
    const double target = sea.significant_wave_height * sea.significant_wave_height / 16.0;
    const double norm = total > 0.0 ? target / total : 0.0;

    // Long-crested waves toward d: eta(x, t) = sum a_i cos(w_i t - k_i d.x + eps_i), k_i = w_i^2 / g.
    // In hull axes (xi forward, zeta left) d = (cos beta, sin beta), beta = direction - heading.
    const double direction = sea.direction_deg * kDegToRad;
    const Eigen::Vector2d d(std::cos(direction), std::sin(direction));
    const double beta = direction - yaw_;
    const double cb = std::cos(beta), sb = std::sin(beta);
    common::Random gen(seed);
    std::vector<SeaSurface::Wave> waves;
    for (int i = 0; i < n; ++i) {
      const double w = lo + (i + gen.Uniform()) * bin;  // uniform inside its bin: no repeat period
      const double eps = 2.0 * kPi * gen.Uniform();
      const double a = std::sqrt(2.0 * energy[i] * norm);
      const double k = w * w / kGravity;
      waves.push_back({w, k, a, eps});
      WaveComponent c;
      // The hull centre moves at speed U along the heading: phase w_e t + eps - k d.start.
      c.omega_e = w - k * speed_ * cb;
      c.phase = eps - k * d.dot(start_);
      // Least-squares plane through the surface over the L x B waterplane: mean (heave) and slopes.
      const double along = 0.5 * k * cb * p.length, across = 0.5 * k * sb * p.beam;
      c.heave = a * Sinc(along) * Sinc(across);
      const double slope_fwd = a * k * cb * SlopeFactor(along) * Sinc(across);   // d eta / d xi per sin
      const double slope_left = a * k * sb * SlopeFactor(across) * Sinc(along);  // d eta / d zeta per sin
      // Roll about X_C lifts the left side; pitch about Y_C (Y left) lowers the bow.
      c.roll = p.roll_gain * slope_left;
      c.pitch = -p.pitch_gain * slope_fwd;
      components_.push_back(c);
    }
    sea_ = SeaSurface(sea.direction_deg, std::move(waves));
  }

  const SeaSurface* sea() const override { return &sea_; }

  CarrierPose At(double t) const override {
    t = std::max(t, 0.0);
    double heave = 0.0, heave_dot = 0.0, roll = 0.0, roll_dot = 0.0, pitch = 0.0, pitch_dot = 0.0;
    for (const WaveComponent& c : components_) {
      const double theta = c.omega_e * t + c.phase;
      const double cs = std::cos(theta), sn = std::sin(theta);
      heave += c.heave * cs;
      heave_dot -= c.heave * c.omega_e * sn;
      roll += c.roll * sn;
      roll_dot += c.roll * c.omega_e * cs;
      pitch += c.pitch * sn;
      pitch_dot += c.pitch * c.omega_e * cs;
    }
    CarrierPose pose;
    const Eigen::Vector2d xy = start_ + speed_ * t * heading_;
    pose.p_W = Eigen::Vector3d(xy.x(), xy.y(), deck_height_ + heave);
    pose.v_W = Eigen::Vector3d(speed_ * heading_.x(), speed_ * heading_.y(), heave_dot);
    SetAttitude(yaw_, roll, pitch, 0.0, roll_dot, pitch_dot, &pose);
    return pose;
  }

 private:
  // heave = H cos(theta), roll = R sin(theta), pitch = P sin(theta), theta = omega_e t + phase.
  struct WaveComponent {
    double omega_e = 0.0;  // [rad/s] encounter frequency (may be negative: the boat overtakes)
    double phase = 0.0;    // [rad]
    double heave = 0.0;    // [m]
    double roll = 0.0;     // [rad]
    double pitch = 0.0;    // [rad]
  };

  Eigen::Vector2d start_;
  Eigen::Vector2d heading_;
  double speed_, yaw_, deck_height_;
  std::vector<WaveComponent> components_;
  SeaSurface sea_;
};

}  // namespace

SeaSurface::SeaSurface(double direction_deg, std::vector<Wave> waves)
    : direction_(std::cos(direction_deg * kDegToRad), std::sin(direction_deg * kDegToRad)), waves_(std::move(waves)) {
  for (const Wave& w : waves_) max_height_ += std::abs(w.amplitude);
}

double SeaSurface::Height(const Eigen::Vector2d& xy_W, double t) const {
  t = std::max(t, 0.0);
  const double along = direction_.dot(xy_W);
  double eta = 0.0;
  for (const Wave& w : waves_) eta += w.amplitude * std::cos(w.omega * t - w.k * along + w.phase);
  return eta;
}

// ---------------------------------------------------------------------------------------------
// Validation.

std::optional<common::FieldError> Validate(const PadMotionParams& p) {
  if (auto e = Finite("position", p.position)) return e;
  if (auto e = Finite("yaw_deg", p.yaw_deg)) return e;
  if (auto e = Finite("velocity", p.velocity)) return e;
  return std::nullopt;
}

namespace {

std::optional<common::FieldError> ValidatePath(const PathParams& p) {
  switch (p.kind) {
    case PathParams::Kind::kArc:
      if (!std::isfinite(p.radius) || p.radius == 0.0) {
        return common::FieldError{"path.radius", common::FormatValue(p.radius),
                                  "must be finite and nonzero (> 0 turns left)"};
      }
      [[fallthrough]];
    case PathParams::Kind::kStraight:
      if (auto e = Finite("path.start", p.start)) return e;
      if (auto e = Finite("path.heading_deg", p.heading_deg)) return e;
      return std::nullopt;
    case PathParams::Kind::kPolyline: {
      const auto& w = p.waypoints;
      if (w.size() < 2)
        return common::FieldError{"path.waypoints", std::to_string(w.size()) + " points", "needs at least 2"};
      for (std::size_t i = 0; i < w.size(); ++i) {
        const std::string field = "path.waypoints[" + std::to_string(i) + "]";
        if (auto e = Finite(field, w[i])) return e;
        if (i > 0 && (w[i] - w[i - 1]).norm() < kMinWaypointSpacing) {
          return common::FieldError{field, common::FormatValue(w[i].x()) + ", " + common::FormatValue(w[i].y()),
                                    "must be at least " + common::FormatValue(kMinWaypointSpacing) +
                                        " m from path.waypoints[" + std::to_string(i - 1) + "]"};
        }
      }
      if (!p.spline) return std::nullopt;
      // A spline that turns straight back has p' = 0 at that waypoint: no heading there, and an
      // arc-length table that cannot converge around it.
      double chords = 0.0;
      for (std::size_t i = 1; i < w.size(); ++i) {
        chords += (w[i] - w[i - 1]).norm();
        if (i + 1 < w.size()) {
          const Eigen::Vector2d a = (w[i] - w[i - 1]).normalized(), b = (w[i + 1] - w[i]).normalized();
          if (a.dot(b) < std::cos(kMaxSplineTurnDeg * kDegToRad)) {
            return common::FieldError{"path.waypoints[" + std::to_string(i) + "]",
                                      common::FormatValue(w[i].x()) + ", " + common::FormatValue(w[i].y()),
                                      "turns the road back by more than " + common::FormatValue(kMaxSplineTurnDeg) +
                                          " deg (a spline cannot turn on the spot)"};
          }
        }
      }
      // The arc-length table costs about 64 bytes per 0.25 m.
      if (!(chords <= kMaxSplineLength)) {
        return common::FieldError{"path.waypoints", common::FormatValue(chords) + " m",
                                  "is longer than " + common::FormatValue(kMaxSplineLength / 1000.0) + " km (splines)"};
      }
      return std::nullopt;
    }
  }
  return common::FieldError{"path.kind", std::to_string(static_cast<int>(p.kind)), "is not a known path kind"};
}

std::optional<common::FieldError> ValidateProfile(const SpeedProfileParams& p) {
  using Kind = SpeedProfileParams::Kind;
  if (auto e = common::NonNegative("speed.speed", p.speed)) return e;
  switch (p.kind) {
    case Kind::kConstant: return std::nullopt;
    case Kind::kAccelerate:
    case Kind::kBrake:
      if (auto e = common::Positive("speed.accel", p.accel)) return e;
      if (auto e = common::NonNegative("speed.start_time", p.start_time)) return e;
      if (auto e = Finite("speed.target_speed", p.target_speed)) return e;
      if (p.kind == Kind::kAccelerate && p.target_speed < p.speed) {
        return common::FieldError{"speed.target_speed", common::FormatValue(p.target_speed),
                                  "must be >= speed.speed (" + common::FormatValue(p.speed) + ") to accelerate"};
      }
      if (p.kind == Kind::kBrake && p.target_speed > p.speed) {
        return common::FieldError{"speed.target_speed", common::FormatValue(p.target_speed),
                                  "must be <= speed.speed (" + common::FormatValue(p.speed) + ") to brake"};
      }
      return std::nullopt;
    case Kind::kStopAndGo:
      if (auto e = common::Positive("speed.accel", p.accel)) return e;
      if (auto e = common::NonNegative("speed.drive_time", p.drive_time)) return e;
      if (auto e = common::NonNegative("speed.stop_time", p.stop_time)) return e;
      return std::nullopt;
  }
  return common::FieldError{"speed.kind", std::to_string(static_cast<int>(p.kind)), "is not a known profile kind"};
}

std::optional<common::FieldError> ValidateVibration(const VibrationParams& v) {
  if (auto e = common::NonNegative("vibration.heave_amplitude", v.heave_amplitude)) return e;
  if (auto e = common::NonNegative("vibration.roll_amplitude_deg", v.roll_amplitude_deg)) return e;
  if (auto e = common::NonNegative("vibration.pitch_amplitude_deg", v.pitch_amplitude_deg)) return e;
  if (auto e = common::Positive("vibration.frequency_min", v.frequency_min)) return e;
  if (!std::isfinite(v.frequency_max) || v.frequency_max < v.frequency_min) {
    return common::FieldError{
        "vibration.frequency_max", common::FormatValue(v.frequency_max),
        "must be finite and >= vibration.frequency_min (" + common::FormatValue(v.frequency_min) + ")"};
  }
  if (auto e = IntInRange("vibration.components", v.components, 0, kMaxVibrationComponents)) return e;
  if (auto e = common::Positive("vibration.reference_speed", v.reference_speed)) return e;
  return std::nullopt;
}

}  // namespace

std::optional<common::FieldError> Validate(const TruckParams& p) {
  if (auto e = ValidatePath(p.path)) return e;
  if (auto e = ValidateProfile(p.speed)) return e;
  if (auto e = ValidateVibration(p.vibration)) return e;
  if (auto e = Finite("deck_height", p.deck_height)) return e;
  return std::nullopt;
}

std::optional<common::FieldError> Validate(const BoatParams& p) {
  if (auto e = Finite("start", p.start)) return e;
  if (auto e = Finite("heading_deg", p.heading_deg)) return e;
  if (auto e = common::NonNegative("speed", p.speed)) return e;
  const SeaStateParams& s = p.sea;
  if (auto e = common::NonNegative("sea.significant_wave_height", s.significant_wave_height)) return e;
  if (auto e = common::Positive("sea.peak_period", s.peak_period)) return e;
  if (!std::isfinite(s.gamma) || s.gamma < 1.0 || s.gamma > 10.0) {
    return common::FieldError{"sea.gamma", common::FormatValue(s.gamma), "must be in [1, 10] (1: Pierson-Moskowitz)"};
  }
  if (auto e = Finite("sea.direction_deg", s.direction_deg)) return e;
  if (auto e = IntInRange("sea.components", s.components, 1, kMaxWaveComponents)) return e;
  if (auto e = Finite("deck_height", p.deck_height)) return e;
  if (auto e = common::Positive("length", p.length)) return e;
  if (auto e = common::Positive("beam", p.beam)) return e;
  if (auto e = common::NonNegative("roll_gain", p.roll_gain)) return e;
  if (auto e = common::NonNegative("pitch_gain", p.pitch_gain)) return e;
  return std::nullopt;
}

// ---------------------------------------------------------------------------------------------
// Public entry points.

std::unique_ptr<CarrierMotion> MakePadMotion(const PadMotionParams& params) {
  ThrowIf(Validate(params));
  return std::make_unique<PadMotion>(params);
}

std::unique_ptr<CarrierMotion> MakeTruckMotion(const TruckParams& params, std::uint64_t seed) {
  ThrowIf(Validate(params));
  return std::make_unique<TruckMotion>(params, seed);
}

std::unique_ptr<CarrierMotion> MakeBoatMotion(const BoatParams& params, std::uint64_t seed) {
  ThrowIf(Validate(params));
  return std::make_unique<BoatMotion>(params, seed);
}

double PathDistance(const SpeedProfileParams& profile, double t) { return EvaluateProfile(profile, t).s; }

double PathSpeed(const SpeedProfileParams& profile, double t) { return EvaluateProfile(profile, t).v; }

// JONSWAP in omega: S(w) = C(gamma) (5/16) Hs^2 wp^4 w^-5 exp(-1.25 (wp/w)^4) gamma^r,
// r = exp(-(w - wp)^2 / (2 sigma^2 wp^2)), sigma = 0.07 (w <= wp) or 0.09; C(gamma) makes m0 = Hs^2/16.
double WaveSpectrum(const SeaStateParams& sea, double omega) {
  const double hs = sea.significant_wave_height, tp = sea.peak_period;
  if (!(omega > 0.0) || !(tp > 0.0) || !(hs > 0.0)) return 0.0;
  const double wp = 2.0 * kPi / tp;
  const double x = omega / wp;
  const double x4 = x * x * x * x;
  const double pm = (5.0 / 16.0) * hs * hs / wp / (x4 * x) * std::exp(-1.25 / x4);
  const double gamma = sea.gamma;
  if (!(gamma > 1.0)) return pm;
  const double sigma = x <= 1.0 ? 0.07 : 0.09;
  const double r = std::exp(-(x - 1.0) * (x - 1.0) / (2.0 * sigma * sigma));
  return pm * std::pow(gamma, r) / JonswapFactor(gamma);
}

}  // namespace alight::vehicles
