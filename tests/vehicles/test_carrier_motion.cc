// Carrier motion: pads, truck paths and speed profiles, road vibration, boats in a JONSWAP sea;
// velocities against finite differences, determinism and validation messages.
#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <complex>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <vector>

#include "vehicles/carrier_motion.h"
#include "vehicles/rigid_body.h"

using namespace alight::vehicles;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;
constexpr double kG = 9.81;

double Yaw(const Eigen::Quaterniond& q) { return EulerZXYFromRotation(q.toRotationMatrix())[2]; }

double WrapAngle(double a) { return std::remainder(a, 2.0 * kPi); }

// Largest errors of v_W and w_W against central differences of p_W and q_WC over a set of times.
struct FdErrors {
  double v = 0.0;  // [m/s]
  double w = 0.0;  // [rad/s]
};

FdErrors FiniteDifferenceErrors(const CarrierMotion& m, const std::vector<double>& times, double h = 1e-5) {
  FdErrors e;
  for (double t : times) {
    const CarrierPose a = m.At(t - h), b = m.At(t + h), c = m.At(t);
    const Eigen::Vector3d v_fd = (b.p_W - a.p_W) / (2 * h);
    const Eigen::Matrix3d R_dot = (b.q_WC.toRotationMatrix() - a.q_WC.toRotationMatrix()) / (2 * h);
    const Eigen::Matrix3d W = R_dot * c.q_WC.toRotationMatrix().transpose();  // [w_W]x
    const Eigen::Vector3d w_fd(0.5 * (W(2, 1) - W(1, 2)), 0.5 * (W(0, 2) - W(2, 0)), 0.5 * (W(1, 0) - W(0, 1)));
    e.v = std::max(e.v, (c.v_W - v_fd).norm());
    e.w = std::max(e.w, (c.w_W - w_fd).norm());
  }
  return e;
}

std::vector<double> Times(double t0, double t1, int n) {
  std::vector<double> t;
  for (int i = 0; i < n; ++i) t.push_back(t0 + (t1 - t0) * (i + 0.37) / n);
  return t;
}

// Simpson integral of PathSpeed over [0, t] with step ~h.
double IntegrateSpeed(const SpeedProfileParams& p, double t, double h = 1e-3) {
  int n = std::max(2, static_cast<int>(std::ceil(t / h)));
  if (n % 2) ++n;
  const double dt = t / n;
  double sum = PathSpeed(p, 0.0) + PathSpeed(p, t);
  for (int i = 1; i < n; ++i) sum += PathSpeed(p, i * dt) * (i % 2 ? 4.0 : 2.0);
  return sum * dt / 3.0;
}

TruckParams QuietTruck() {
  TruckParams p;
  p.vibration.heave_amplitude = 0.0;
  p.vibration.roll_amplitude_deg = 0.0;
  p.vibration.pitch_amplitude_deg = 0.0;
  return p;
}

double Rms(const std::vector<double>& x) {
  double mean = 0.0;
  for (double v : x) mean += v;
  mean /= x.size();
  double var = 0.0;
  for (double v : x) var += (v - mean) * (v - mean);
  return std::sqrt(var / x.size());
}

// The frequency [rad/s] of the largest line of the Hann-windowed periodogram of x (sampled every dt)
// in [w0, w1]: a 1e-3 rad/s scan (the window's main lobe is +-4 pi / T wide), then a 2e-5 refinement.
double PeakFrequency(const std::vector<double>& x, double dt, double w0, double w1) {
  const std::size_t n = x.size();
  std::vector<double> windowed(n);
  for (std::size_t i = 0; i < n; ++i) windowed[i] = x[i] * (0.5 - 0.5 * std::cos(2 * kPi * i / (n - 1)));
  auto power = [&](double w) {
    const std::complex<double> step = std::polar(1.0, -w * dt);
    std::complex<double> z = 1.0, sum = 0.0;
    for (double v : windowed) {
      sum += v * z;
      z *= step;
    }
    return std::norm(sum);
  };
  auto search = [&](double lo, double hi, double dw) {
    double best_w = lo, best = -1.0;
    for (double w = lo; w <= hi; w += dw) {
      const double pw = power(w);
      if (pw > best) best = pw, best_w = w;
    }
    return best_w;
  };
  const double coarse = search(w0, w1, 1e-3);
  return search(coarse - 2e-3, coarse + 2e-3, 2e-5);
}

// Every k-th sample.
std::vector<double> Decimate(const std::vector<double>& x, int k) {
  std::vector<double> y;
  for (std::size_t i = 0; i < x.size(); i += k) y.push_back(x[i]);
  return y;
}

BoatParams ShortHull(double hs, double tp) {
  BoatParams b;
  b.sea.significant_wave_height = hs;
  b.sea.peak_period = tp;
  b.length = 1.0;
  b.beam = 1.0;
  b.roll_gain = 1.0;
  b.pitch_gain = 1.0;
  return b;
}

struct BoatSeries {
  std::vector<double> heave, heave_dot, roll, pitch, normal_x, normal_y;
};

BoatSeries Sample(const CarrierMotion& m, double duration, double dt, double deck_height) {
  BoatSeries s;
  for (int i = 0; i * dt < duration; ++i) {
    const CarrierPose pose = m.At(i * dt);
    const Eigen::Vector3d e = EulerZXYFromRotation(pose.q_WC.toRotationMatrix());
    const Eigen::Vector3d z = pose.q_WC * Eigen::Vector3d::UnitZ();
    s.heave.push_back(pose.p_W.z() - deck_height);
    s.heave_dot.push_back(pose.v_W.z());
    s.roll.push_back(e[0]);
    s.pitch.push_back(e[1]);
    s.normal_x.push_back(z.x());
    s.normal_y.push_back(z.y());
  }
  return s;
}

double Correlation(const std::vector<double>& a, const std::vector<double>& b) {
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) sab += a[i] * b[i], saa += a[i] * a[i], sbb += b[i] * b[i];
  return sab / std::sqrt(saa * sbb);
}

}  // namespace

TEST_CASE("a fixed pad stands still - the moving target moves at constant ground velocity", "[vehicles][carrier]") {
  PadMotionParams fixed;
  fixed.position = {3.0, -2.0, 0.1};
  fixed.yaw_deg = 30.0;
  const auto pad = MakePadMotion(fixed);
  for (double t : {0.0, 1.0, 100.0}) {
    const CarrierPose p = pad->At(t);
    CHECK(p.p_W == fixed.position);
    CHECK(p.v_W.norm() == 0.0);
    CHECK(p.w_W.norm() == 0.0);
    CHECK(Yaw(p.q_WC) == Approx(30.0 * kDeg).margin(1e-12));
  }

  PadMotionParams moving = fixed;
  moving.velocity = {1.5, -0.5};  // the paper's Fig. 14 target moves at constant velocity
  const auto target = MakePadMotion(moving);
  for (double t : {0.0, 2.5, 40.0}) {
    const CarrierPose p = target->At(t);
    CHECK((p.p_W - (fixed.position + Eigen::Vector3d(1.5, -0.5, 0.0) * t)).norm() < 1e-12);
    CHECK((p.v_W - Eigen::Vector3d(1.5, -0.5, 0.0)).norm() == 0.0);
    CHECK(p.w_W.norm() == 0.0);
    CHECK(Yaw(p.q_WC) == Approx(30.0 * kDeg).margin(1e-12));
  }
  const FdErrors e = FiniteDifferenceErrors(*target, Times(0.1, 50.0, 20));
  CHECK(e.v < 1e-8);
  CHECK(e.w < 1e-8);
}

TEST_CASE("PathDistance is the integral of PathSpeed for every profile, with the known closed forms",
          "[vehicles][carrier]") {
  using Kind = SpeedProfileParams::Kind;
  SpeedProfileParams constant;
  constant.kind = Kind::kConstant;
  constant.speed = 7.0;

  SpeedProfileParams accelerate;
  accelerate.kind = Kind::kAccelerate;
  accelerate.speed = 4.0;
  accelerate.target_speed = 10.0;
  accelerate.accel = 1.5;
  accelerate.start_time = 2.0;

  SpeedProfileParams brake;
  brake.kind = Kind::kBrake;
  brake.speed = 12.0;
  brake.target_speed = -3.0;  // clamped to 0
  brake.accel = 3.0;
  brake.start_time = 1.0;

  SpeedProfileParams stop_go;
  stop_go.kind = Kind::kStopAndGo;
  stop_go.speed = 6.0;
  stop_go.accel = 2.0;
  stop_go.drive_time = 5.0;
  stop_go.stop_time = 4.0;

  double worst = 0.0;
  for (const SpeedProfileParams* p : {&constant, &accelerate, &brake, &stop_go}) {
    for (double t : {0.0, 0.5, 1.7, 3.3, 6.0, 9.1, 14.0, 27.5, 60.0}) {
      const double err = std::abs(PathDistance(*p, t) - IntegrateSpeed(*p, t));
      worst = std::max(worst, err);
      CHECK(err < 1e-5);
    }
    CHECK(PathSpeed(*p, 1e6) >= 0.0);
  }
  std::printf("[carrier] PathDistance vs Simpson integral of PathSpeed: worst %.2e m\n", worst);

  CHECK(PathDistance(constant, 10.0) == Approx(70.0).epsilon(1e-15));
  // Accelerating: 4 m/s for 2 s, then (10^2 - 4^2) / (2 1.5) = 28 m over 4 s, then 10 m/s.
  CHECK(PathSpeed(accelerate, 4.0) == Approx(7.0));
  CHECK(PathDistance(accelerate, 6.0) == Approx(8.0 + 28.0).epsilon(1e-14));
  CHECK(PathDistance(accelerate, 10.0) == Approx(36.0 + 40.0).epsilon(1e-14));
  // Braking: 12 m for the first second, then the braking distance v^2 / (2a) = 24 m; then it stands.
  CHECK(PathSpeed(brake, 5.0) == 0.0);
  CHECK(PathDistance(brake, 5.0) == Approx(12.0 + 24.0).epsilon(1e-14));
  CHECK(PathDistance(brake, 500.0) == Approx(36.0).epsilon(1e-14));
  // Stop-and-go: a cycle of 5 + 3 + 4 + 3 = 15 s covers v Td + v^2 / a = 30 + 18 = 48 m.
  CHECK(PathDistance(stop_go, 15.0) == Approx(48.0).epsilon(1e-14));
  CHECK(PathDistance(stop_go, 150.0) == Approx(480.0).epsilon(1e-13));
  CHECK(PathSpeed(stop_go, 10.0) == 0.0);
  CHECK(PathSpeed(stop_go, 16.0) == 6.0);
}

TEST_CASE("a truck on a straight road: position, heading and deck height", "[vehicles][carrier]") {
  TruckParams p = QuietTruck();
  p.path.start = {10.0, 5.0};
  p.path.heading_deg = 120.0;
  p.speed.kind = SpeedProfileParams::Kind::kBrake;
  p.speed.speed = 10.0;
  p.speed.target_speed = 0.0;
  p.speed.accel = 2.0;
  p.speed.start_time = 3.0;
  const auto truck = MakeTruckMotion(p, 1);
  const Eigen::Vector2d dir(std::cos(120.0 * kDeg), std::sin(120.0 * kDeg));
  for (double t : {0.0, 1.0, 4.0, 7.5, 20.0}) {
    const CarrierPose pose = truck->At(t);
    const Eigen::Vector2d xy = p.path.start + PathDistance(p.speed, t) * dir;
    CHECK((pose.p_W.head<2>() - xy).norm() < 1e-12);
    CHECK(pose.p_W.z() == Approx(1.4));
    CHECK(WrapAngle(Yaw(pose.q_WC) - 120.0 * kDeg) == Approx(0.0).margin(1e-12));
    CHECK((pose.v_W.head<2>() - PathSpeed(p.speed, t) * dir).norm() < 1e-12);
  }
  // Stopped after 3 + 5 s, 30 + 25 m from the start.
  CHECK((truck->At(30.0).p_W.head<2>() - (p.path.start + 55.0 * dir)).norm() < 1e-12);
  CHECK(truck->At(30.0).v_W.norm() == 0.0);
}

TEST_CASE("a truck on an arc keeps its radius, heads along the tangent and yaws at v / R", "[vehicles][carrier]") {
  for (double radius : {40.0, -25.0}) {
    TruckParams p = QuietTruck();
    p.path.kind = PathParams::Kind::kArc;
    p.path.start = {-3.0, 8.0};
    p.path.heading_deg = 45.0;
    p.path.radius = radius;
    p.speed.speed = 6.0;
    const auto truck = MakeTruckMotion(p, 2);
    const double h0 = 45.0 * kDeg;
    const Eigen::Vector2d centre = p.path.start + radius * Eigen::Vector2d(-std::sin(h0), std::cos(h0));
    for (double t = 0.0; t < 60.0; t += 0.7) {
      const CarrierPose pose = truck->At(t);
      const Eigen::Vector2d r = pose.p_W.head<2>() - centre;
      CHECK(r.norm() == Approx(std::abs(radius)).epsilon(1e-12));
      const Eigen::Vector2d tangent(std::cos(Yaw(pose.q_WC)), std::sin(Yaw(pose.q_WC)));
      CHECK(std::abs(r.dot(tangent)) < 1e-9 * std::abs(radius));  // heading is tangent
      CHECK((pose.v_W.head<2>() - 6.0 * tangent).norm() < 1e-12);
      CHECK(pose.w_W.z() == Approx(6.0 / radius).epsilon(1e-14));  // yaw rate v / R
      CHECK(WrapAngle(Yaw(pose.q_WC) - (h0 + 6.0 * t / radius)) == Approx(0.0).margin(1e-9));
    }
  }
}

TEST_CASE("a spline road passes through its waypoints at unit speed in arc length - the truck stops at its end",
          "[vehicles][carrier]") {
  TruckParams p = QuietTruck();
  p.path.kind = PathParams::Kind::kPolyline;
  p.path.waypoints = {{0, 0}, {40, 0}, {70, 25}, {75, 60}, {40, 90}, {42, 91}, {100, 90}};
  p.speed.speed = 5.0;
  const double dt = 1e-3;
  const auto truck = MakeTruckMotion(p, 3);

  std::vector<double> closest(p.path.waypoints.size(), 1e9), closest_t(p.path.waypoints.size(), 0.0);
  double worst_unit = 0.0, length = 0.0;
  Eigen::Vector3d prev = truck->At(0.0).p_W;
  double t_end = 0.0;
  for (double t = 0.0; t < 200.0; t += dt) {
    const CarrierPose pose = truck->At(t);
    for (std::size_t i = 0; i < closest.size(); ++i) {
      const double d = (pose.p_W.head<2>() - p.path.waypoints[i]).norm();
      if (d < closest[i]) closest[i] = d, closest_t[i] = t;
    }
    if (pose.v_W.norm() > 0.0 && t > 0.0) {
      // |dp/ds| by a central difference over 10 um of road (short enough for the 2 cm turn radius
      // near waypoint 4; a chord over 5 mm there would read 0.2 % short).
      const double h = 1e-6;
      const double dp_ds = (truck->At(t + h).p_W - truck->At(t - h).p_W).norm() / (2 * h * 5.0);
      worst_unit = std::max(worst_unit, std::abs(dp_ds - 1.0));
      length += (pose.p_W - prev).norm();
      t_end = t;
    }
    prev = pose.p_W;
  }
  // Refine each closest approach by a ternary search over +-1 sample.
  double worst_closest = 0.0;
  for (std::size_t i = 0; i < closest.size(); ++i) {
    auto dist = [&](double t) { return (truck->At(t).p_W.head<2>() - p.path.waypoints[i]).norm(); };
    double lo = std::max(0.0, closest_t[i] - dt), hi = closest_t[i] + dt;
    for (int k = 0; k < 100; ++k) {
      const double a = lo + (hi - lo) / 3, b = hi - (hi - lo) / 3;
      if (dist(a) < dist(b)) {
        hi = b;
      } else {
        lo = a;
      }
    }
    worst_closest = std::max(worst_closest, dist(0.5 * (lo + hi)));
  }
  std::printf("[carrier] spline: farthest waypoint miss %.2e m, worst | |dp/ds| - 1 | %.2e, length %.3f m\n",
              worst_closest, worst_unit, length);
  CHECK(worst_closest < 1e-6);  // the brief asks for 1 cm; the table gives micrometres
  CHECK(worst_unit < 1e-6);
  // Past the end the truck stands at the last waypoint, speed 0, no rotation.
  for (double t : {t_end + 0.01, 250.0, 1e4}) {
    const CarrierPose pose = truck->At(t);
    CHECK((pose.p_W.head<2>() - p.path.waypoints.back()).norm() < 1e-9);
    CHECK(pose.v_W.norm() == 0.0);
    CHECK(pose.w_W.norm() == 0.0);
  }
  CHECK(length == Approx(5.0 * t_end).epsilon(1e-4));

  // Straight segments: the corners are the waypoints, the end is the last one.
  p.path.spline = false;
  p.path.waypoints = {{0, 0}, {30, 0}, {30, 40}};
  const auto segments = MakeTruckMotion(p, 3);
  CHECK((segments->At(6.0).p_W.head<2>() - Eigen::Vector2d(30, 0)).norm() < 1e-12);
  CHECK((segments->At(10.0).p_W.head<2>() - Eigen::Vector2d(30, 20)).norm() < 1e-12);
  CHECK(Yaw(segments->At(10.0).q_WC) == Approx(90.0 * kDeg).epsilon(1e-12));
  CHECK((segments->At(100.0).p_W.head<2>() - Eigen::Vector2d(30, 40)).norm() < 1e-12);
  CHECK(segments->At(100.0).v_W.norm() == 0.0);
}

TEST_CASE("a stop-and-go truck stands still, vibration included, while stopped", "[vehicles][carrier]") {
  TruckParams p;  // default vibration on
  p.speed.kind = SpeedProfileParams::Kind::kStopAndGo;
  p.speed.speed = 8.0;
  p.speed.accel = 2.0;
  p.speed.drive_time = 6.0;
  p.speed.stop_time = 3.0;
  const auto truck = MakeTruckMotion(p, 4);
  const double period = 6.0 + 2 * 4.0 + 3.0;
  for (int cycle = 0; cycle < 3; ++cycle) {
    const double t0 = cycle * period + 6.0 + 4.0;  // stop begins
    const CarrierPose first = truck->At(t0);
    for (double t = t0; t <= t0 + 3.0; t += 0.05) {
      const CarrierPose pose = truck->At(t);
      CHECK((pose.p_W - first.p_W).norm() == 0.0);
      CHECK(pose.q_WC.coeffs() == first.q_WC.coeffs());
      CHECK(pose.v_W.norm() == 0.0);
      CHECK(pose.w_W.norm() == 0.0);
    }
    CHECK(first.p_W.z() == p.deck_height);  // no vibration while standing
    CHECK(truck->At(t0 - 1.0).v_W.norm() > 1.0);
    CHECK(truck->At(t0 + 4.0).v_W.norm() > 1.0);
  }
}

TEST_CASE("road vibration: RMS at the reference speed, scaled with speed, smooth", "[vehicles][carrier]") {
  TruckParams p;
  p.vibration.heave_amplitude = 0.02;
  p.vibration.roll_amplitude_deg = 0.5;
  p.vibration.pitch_amplitude_deg = 0.4;
  auto measure = [&](double speed) {
    p.speed.speed = speed;
    const auto truck = MakeTruckMotion(p, 5);
    std::vector<double> heave, roll, pitch;
    for (double t = 0.0; t < 200.0; t += 0.005) {
      const CarrierPose pose = truck->At(t);
      const Eigen::Vector3d e = EulerZXYFromRotation(pose.q_WC.toRotationMatrix());
      heave.push_back(pose.p_W.z() - p.deck_height);
      roll.push_back(e[0]);
      pitch.push_back(e[1]);
    }
    return Eigen::Vector3d(Rms(heave), Rms(roll) / kDeg, Rms(pitch) / kDeg);
  };
  const Eigen::Vector3d at_ref = measure(10.0), half = measure(5.0), fast = measure(30.0);
  std::printf(
      "[carrier] vibration RMS heave %.4f m, roll %.3f deg, pitch %.3f deg at 10 m/s; "
      "heave %.4f at 5 m/s, %.4f at 30 m/s\n",
      at_ref[0], at_ref[1], at_ref[2], half[0], fast[0]);
  CHECK(at_ref[0] == Approx(0.02).epsilon(0.05));
  CHECK(at_ref[1] == Approx(0.5).epsilon(0.05));
  CHECK(at_ref[2] == Approx(0.4).epsilon(0.05));
  CHECK(half[0] == Approx(0.5 * at_ref[0]).epsilon(1e-9));
  CHECK(fast[0] == Approx(1.5 * at_ref[0]).epsilon(1e-9));  // clamped at 1.5 x
}

TEST_CASE("truck velocities and angular velocities match finite differences of the pose", "[vehicles][carrier]") {
  // Tolerances: central differences with h = 1e-5 s; the 8 Hz vibration's third derivative bounds the
  // truncation error near 1e-8, rounding near 1e-9. Joints of spline segments (curvature steps) and the
  // kinks of the speed profile are avoided by the sample times.
  TruckParams straight;
  straight.path.heading_deg = -30.0;
  straight.speed.kind = SpeedProfileParams::Kind::kAccelerate;
  straight.speed.speed = 3.0;
  straight.speed.target_speed = 20.0;
  straight.speed.accel = 2.0;
  straight.speed.start_time = 2.0;
  straight.vibration.roll_amplitude_deg = 2.0;
  straight.vibration.pitch_amplitude_deg = 2.0;

  TruckParams arc = straight;
  arc.path.kind = PathParams::Kind::kArc;
  arc.path.radius = -30.0;
  arc.speed.kind = SpeedProfileParams::Kind::kStopAndGo;
  arc.speed.speed = 9.0;

  TruckParams spline = straight;
  spline.path.kind = PathParams::Kind::kPolyline;
  spline.path.waypoints = {{0, 0}, {50, 10}, {80, 60}, {60, 100}, {10, 120}};
  spline.speed.kind = SpeedProfileParams::Kind::kConstant;
  spline.speed.speed = 7.0;

  const std::vector<double> times = {0.37, 1.13, 2.71, 4.44, 7.9, 11.3, 13.3, 16.1, 19.05, 23.3, 27.7, 31.9};
  for (const TruckParams* p : {&straight, &arc, &spline}) {
    const auto truck = MakeTruckMotion(*p, 6);
    const FdErrors e = FiniteDifferenceErrors(*truck, times);
    std::printf("[carrier] truck (path kind %d) finite differences: |dv| %.2e m/s, |dw| %.2e rad/s\n",
                static_cast<int>(p->path.kind), e.v, e.w);
    CHECK(e.v < 1e-6);
    CHECK(e.w < 1e-6);
  }
}

TEST_CASE("WaveSpectrum integrates to Hs^2 / 16 and peaks at the peak period", "[vehicles][carrier]") {
  for (double gamma : {1.0, 3.3, 7.0}) {
    SeaStateParams sea;
    sea.significant_wave_height = 3.25;
    sea.peak_period = 9.7;
    sea.gamma = gamma;
    const double wp = 2 * kPi / sea.peak_period;
    // Simpson over (0, 40 wp]: what lies beyond is ~1.25 / 40^4 of m0.
    auto S = [&](double w) { return WaveSpectrum(sea, w); };
    const int n = 40000;
    const double b = 40 * wp, h = b / n;
    double sum = S(0.0) + S(b);
    for (int i = 1; i < n; ++i) sum += S(i * h) * (i % 2 ? 4.0 : 2.0);
    const double m0 = sum * h / 3.0;
    const double expected = 3.25 * 3.25 / 16.0;
    std::printf("[carrier] JONSWAP gamma %.1f: m0 / (Hs^2/16) - 1 = %.2e\n", gamma, m0 / expected - 1.0);
    CHECK(m0 == Approx(expected).epsilon(0.01));
    CHECK(S(wp) > S(0.97 * wp));
    CHECK(S(wp) > S(1.03 * wp));
  }
}

TEST_CASE("a boat's heave has the sea's significant height and the encounter period", "[vehicles][carrier]") {
  // Sea state 5 (Hs 3.25 m, Tp 9.7 s). A 1 m x 1 m hull attenuates no wave in the band [0.5, 3] wp by
  // more than 1 % (k L / 2 <= 0.19), so 4 std(heave) should be Hs: tolerance 10 %.
  const double hs = 3.25, tp = 9.7, wp = 2 * kPi / tp;
  BoatParams still = ShortHull(hs, tp);
  still.speed = 0.0;
  const auto boat = MakeBoatMotion(still, 7);
  const double dt = 0.1;
  const BoatSeries s = Sample(*boat, 3600.0, dt, still.deck_height);
  const double hs_measured = 4.0 * Rms(s.heave);
  // Periodograms on 0.5 s samples (Nyquist 6.3 rad/s, above every encounter frequency here).
  const double w0 = PeakFrequency(Decimate(s.heave, 5), 5 * dt, 0.3 * wp, 3.5 * wp);

  // Head seas at 5 m/s: each wave meets the boat at w + w^2 U / g, the dominant one included. Following
  // seas at 2 m/s: w - w^2 U / g (below g / (2U) = 2.45 rad/s, above the band, so the map is monotonic).
  BoatParams head = still;
  head.speed = 5.0;
  head.sea.direction_deg = 180.0;
  const BoatSeries sh = Sample(*MakeBoatMotion(head, 7), 3600.0, dt, head.deck_height);
  const double w_head = PeakFrequency(Decimate(sh.heave, 5), 5 * dt, 0.3 * wp, 6.0 * wp);
  BoatParams follow = still;
  follow.speed = 2.0;
  const BoatSeries sf = Sample(*MakeBoatMotion(follow, 7), 3600.0, dt, follow.deck_height);
  const double w_follow = PeakFrequency(Decimate(sf.heave, 5), 5 * dt, 0.1 * wp, 3.5 * wp);
  const double w_head_expected = w0 + w0 * w0 * 5.0 / kG, w_follow_expected = w0 - w0 * w0 * 2.0 / kG;

  std::printf(
      "[carrier] boat: 4 std(heave) %.3f m (Hs %.2f); heave peak period %.2f s (Tp %.2f); "
      "head seas 5 m/s %.3f s (expected %.3f); following 2 m/s %.3f s (expected %.3f)\n",
      hs_measured, hs, 2 * kPi / w0, tp, 2 * kPi / w_head, 2 * kPi / w_head_expected, 2 * kPi / w_follow,
      2 * kPi / w_follow_expected);
  CHECK(hs_measured == Approx(hs).epsilon(0.10));
  CHECK(w0 == Approx(wp).epsilon(0.10));
  CHECK(w_head == Approx(w_head_expected).epsilon(0.005));
  CHECK(w_follow == Approx(w_follow_expected).epsilon(0.005));

  // The boat moves at its speed along its heading; heave is the same sea seen at the moving hull.
  const CarrierPose end = MakeBoatMotion(head, 7)->At(100.0);
  CHECK((end.p_W.head<2>() - Eigen::Vector2d(500.0, 0.0)).norm() < 1e-9);
  CHECK(end.v_W.x() == 5.0);
}

TEST_CASE("a boat rolls in beam seas, pitches in head seas, and its deck leans with the surface",
          "[vehicles][carrier]") {
  const double dt = 0.1;
  BoatParams boat;  // default 20 m x 6 m hull, gains 1
  boat.sea.significant_wave_height = 3.25;
  boat.sea.peak_period = 9.7;
  boat.speed = 0.0;

  boat.sea.direction_deg = 45.0;
  const BoatSeries quarter = Sample(*MakeBoatMotion(boat, 8), 3600.0, dt, boat.deck_height);
  boat.sea.direction_deg = 0.0;  // waves toward +X along the heading
  const BoatSeries along = Sample(*MakeBoatMotion(boat, 8), 3600.0, dt, boat.deck_height);
  boat.sea.direction_deg = 90.0;  // waves toward +Y, across
  const BoatSeries beam = Sample(*MakeBoatMotion(boat, 8), 3600.0, dt, boat.deck_height);
  std::printf(
      "[carrier] boat 20 x 6 m, Hs 3.25 Tp 9.7: waves at 45 deg: roll RMS %.2f deg, pitch RMS %.2f deg, "
      "4 std(heave) %.2f m; along: pitch %.2f deg roll %.1e; beam: roll %.2f deg pitch %.1e\n",
      Rms(quarter.roll) / kDeg, Rms(quarter.pitch) / kDeg, 4 * Rms(quarter.heave), Rms(along.pitch) / kDeg,
      Rms(along.roll) / kDeg, Rms(beam.roll) / kDeg, Rms(beam.pitch) / kDeg);
  CHECK(Rms(quarter.roll) / kDeg > 0.5);
  CHECK(Rms(quarter.roll) / kDeg < 10.0);
  CHECK(Rms(quarter.pitch) / kDeg > 0.5);
  CHECK(Rms(quarter.pitch) / kDeg < 10.0);
  CHECK(4 * Rms(quarter.heave) < 3.25);
  CHECK(4 * Rms(quarter.heave) > 0.6 * 3.25);
  CHECK(Rms(along.roll) < 1e-9);
  CHECK(Rms(beam.pitch) < 1e-9);
  // A wave travelling toward +X rises at the centre (heave' > 0) while its front slope passes: the
  // surface falls toward +X, so the deck normal leans toward +X. Likewise for +Y.
  CHECK(Correlation(along.normal_x, along.heave_dot) > 0.8);
  CHECK(Correlation(beam.normal_y, beam.heave_dot) > 0.8);
}

TEST_CASE("the sea under a boat: its height at a point-like hull is the heave, its Hs the spectrum's",
          "[vehicles][carrier]") {
  // A hull of 1 cm filters nothing (Sinc(k L / 2) = 1 - 1e-9): the deck rises and falls with the
  // surface under its centre, wherever the boat steers, so the sea's height field and the encounter
  // frequencies of the heave must agree to rounding.
  BoatParams boat = ShortHull(3.25, 9.7);
  boat.length = boat.beam = 0.01;
  boat.speed = 5.0;
  boat.heading_deg = 30.0;
  boat.sea.direction_deg = 200.0;
  boat.start = {12.0, -7.0};
  const auto motion = MakeBoatMotion(boat, 9);
  const SeaSurface* sea = motion->sea();
  REQUIRE(sea != nullptr);
  double worst = 0.0;
  for (double t = 0.0; t < 600.0; t += 0.37) {
    const CarrierPose pose = motion->At(t);
    worst = std::max(worst, std::abs(pose.p_W.z() - boat.deck_height - sea->Height(pose.p_W.head<2>(), t)));
  }
  CHECK(worst < 1e-6);

  // At a fixed point: 4 std of the height is Hs (10 %, as the heave above), never above MaxHeight(), and
  // a crest moves toward direction_deg: the height at x + d dx, t + dx / c is the height at x, t for a
  // single wave of phase speed c = w / k = g / w.
  std::vector<double> eta;
  for (double t = 0.0; t < 3600.0; t += 0.1) {
    eta.push_back(sea->Height({3.0, 4.0}, t));
    CHECK(std::abs(eta.back()) <= sea->MaxHeight());
  }
  CHECK(4.0 * Rms(eta) == Approx(3.25).epsilon(0.10));
  const double w = 2 * kPi / 9.7, c = kG / w, dx = 15.0, d = 200.0 * kDeg;
  const SeaSurface one(200.0, {SeaSurface::Wave{w, w * w / kG, 1.0, 0.3}});
  for (double t : {0.0, 2.0, 5.5}) {
    const Eigen::Vector2d x(1.0, 2.0), moved = x + dx * Eigen::Vector2d(std::cos(d), std::sin(d));
    CHECK(one.Height(moved, t + dx / c) == Approx(one.Height(x, t)).margin(1e-12));
  }
  CHECK(one.MaxHeight() == 1.0);

  // Land carriers have no sea.
  CHECK(MakePadMotion(PadMotionParams{})->sea() == nullptr);
  CHECK(MakeTruckMotion(TruckParams{}, 1)->sea() == nullptr);
}

TEST_CASE("boat velocities and angular velocities match finite differences of the pose", "[vehicles][carrier]") {
  BoatParams boat;
  boat.sea.significant_wave_height = 3.25;
  boat.sea.peak_period = 9.7;
  boat.sea.direction_deg = 200.0;
  boat.heading_deg = 70.0;
  boat.start = {100.0, -50.0};
  boat.speed = 4.0;
  const auto m = MakeBoatMotion(boat, 9);
  const FdErrors e = FiniteDifferenceErrors(*m, Times(0.5, 300.0, 40));
  std::printf("[carrier] boat finite differences: |dv| %.2e m/s, |dw| %.2e rad/s\n", e.v, e.w);
  CHECK(e.v < 1e-6);
  CHECK(e.w < 1e-6);
  CHECK(WrapAngle(Yaw(m->At(10.0).q_WC) - 70.0 * kDeg) == Approx(0.0).margin(0.2));
}

TEST_CASE("carriers are deterministic in the seed", "[vehicles][carrier]") {
  TruckParams truck;
  truck.path.kind = PathParams::Kind::kPolyline;
  truck.path.waypoints = {{0, 0}, {30, 5}, {60, -5}};
  BoatParams boat;
  auto same = [](const CarrierPose& a, const CarrierPose& b) {
    return std::memcmp(a.p_W.data(), b.p_W.data(), sizeof(double) * 3) == 0 &&
           std::memcmp(a.q_WC.coeffs().data(), b.q_WC.coeffs().data(), sizeof(double) * 4) == 0 &&
           std::memcmp(a.v_W.data(), b.v_W.data(), sizeof(double) * 3) == 0 &&
           std::memcmp(a.w_W.data(), b.w_W.data(), sizeof(double) * 3) == 0;
  };
  const auto t1 = MakeTruckMotion(truck, 42), t2 = MakeTruckMotion(truck, 42), t3 = MakeTruckMotion(truck, 43);
  const auto b1 = MakeBoatMotion(boat, 42), b2 = MakeBoatMotion(boat, 42), b3 = MakeBoatMotion(boat, 43);
  for (double t : {0.0, 0.001, 1.234, 9.9}) {
    CHECK(same(t1->At(t), t2->At(t)));
    CHECK(same(b1->At(t), b2->At(t)));
    CHECK(same(t1->At(t), t1->At(t)));
  }
  CHECK_FALSE(same(t1->At(1.234), t3->At(1.234)));
  CHECK_FALSE(same(b1->At(1.234), b3->At(1.234)));
}

TEST_CASE("bad carrier parameters are rejected with the field, the value and the rule", "[vehicles][carrier]") {
  TruckParams t;
  t.path.kind = PathParams::Kind::kPolyline;
  t.path.waypoints = {{1, 2}};
  REQUIRE_THROWS_WITH(MakeTruckMotion(t, 1), Catch::Contains("path.waypoints (1 points) needs at least 2"));
  t.path.waypoints = {{1, 2}, {1, 2}};
  REQUIRE_THROWS_WITH(MakeTruckMotion(t, 1), Catch::Contains("path.waypoints[1] (1, 2) must be at least"));
  t.path.waypoints = {{1, 2}, {3, NAN}};
  REQUIRE_THROWS_WITH(MakeTruckMotion(t, 1), Catch::Contains("path.waypoints[1] (3, nan) must be finite"));

  TruckParams arc;
  arc.path.kind = PathParams::Kind::kArc;
  arc.path.radius = 0.0;
  REQUIRE_THROWS_WITH(MakeTruckMotion(arc, 1), Catch::Contains("path.radius (0) must be"));

  TruckParams s;
  s.speed.kind = SpeedProfileParams::Kind::kBrake;
  s.speed.accel = 0.0;
  REQUIRE_THROWS_WITH(MakeTruckMotion(s, 1), Catch::Contains("speed.accel (0) must be a finite value > 0"));
  s.speed.accel = 1.0;
  s.speed.speed = 5.0;
  s.speed.target_speed = 10.0;
  REQUIRE_THROWS_WITH(MakeTruckMotion(s, 1), Catch::Contains("speed.target_speed (10) must be <= speed.speed (5)"));
  s.speed.kind = SpeedProfileParams::Kind::kAccelerate;
  s.speed.target_speed = 2.0;
  REQUIRE_THROWS_WITH(MakeTruckMotion(s, 1), Catch::Contains("speed.target_speed (2) must be >= speed.speed (5)"));
  s.speed.kind = SpeedProfileParams::Kind::kConstant;
  s.speed.speed = -1.0;
  REQUIRE_THROWS_WITH(MakeTruckMotion(s, 1), Catch::Contains("speed.speed (-1) must be a finite value >= 0"));

  TruckParams v;
  v.vibration.components = -2;
  REQUIRE_THROWS_WITH(MakeTruckMotion(v, 1), Catch::Contains("vibration.components (-2) must be in [0, 256]"));
  v.vibration.components = 6;
  v.vibration.frequency_max = 1.0;
  REQUIRE_THROWS_WITH(MakeTruckMotion(v, 1), Catch::Contains("vibration.frequency_max (1) must be"));
  v.vibration.frequency_max = 8.0;
  v.vibration.reference_speed = 0.0;
  REQUIRE_THROWS_WITH(MakeTruckMotion(v, 1), Catch::Contains("vibration.reference_speed (0) must be"));

  BoatParams b;
  b.sea.peak_period = -1.0;
  REQUIRE_THROWS_WITH(MakeBoatMotion(b, 1), Catch::Contains("sea.peak_period (-1) must be a finite value > 0"));
  b.sea.peak_period = 8.0;
  b.sea.gamma = 0.5;
  REQUIRE_THROWS_WITH(MakeBoatMotion(b, 1), Catch::Contains("sea.gamma (0.5) must be in [1, 10]"));
  b.sea.gamma = 3.3;
  b.sea.components = 0;
  REQUIRE_THROWS_WITH(MakeBoatMotion(b, 1), Catch::Contains("sea.components (0) must be in [1, 1024]"));
  b.sea.components = 24;
  b.speed = -2.0;
  REQUIRE_THROWS_WITH(MakeBoatMotion(b, 1), Catch::Contains("speed (-2) must be a finite value >= 0"));
  b.speed = 3.0;
  b.length = 0.0;
  REQUIRE_THROWS_WITH(MakeBoatMotion(b, 1), Catch::Contains("length (0) must be a finite value > 0"));
  b.length = 20.0;
  b.sea.significant_wave_height = -1.0;
  REQUIRE_THROWS_WITH(MakeBoatMotion(b, 1),
                      Catch::Contains("sea.significant_wave_height (-1) must be a finite value >= 0"));
  b.sea.significant_wave_height = 0.0;  // a calm sea is fine: the deck stays level
  CHECK(MakeBoatMotion(b, 1)->At(5.0).p_W.z() == b.deck_height);

  PadMotionParams pad;
  pad.velocity = {INFINITY, 0.0};
  REQUIRE_THROWS_WITH(MakePadMotion(pad), Catch::Contains("velocity (inf, 0) must be finite"));

  CHECK_FALSE(Validate(TruckParams{}).has_value());
  CHECK_FALSE(Validate(BoatParams{}).has_value());
  CHECK_FALSE(Validate(PadMotionParams{}).has_value());
}

TEST_CASE("cost of CarrierMotion::At", "[.][carrier_bench]") {
  TruckParams spline;
  spline.path.kind = PathParams::Kind::kPolyline;
  spline.path.waypoints = {{0, 0}, {50, 10}, {80, 60}, {60, 100}, {10, 120}};
  const auto pad = MakePadMotion(PadMotionParams{});
  const auto straight = MakeTruckMotion(TruckParams{}, 1);
  const auto curvy = MakeTruckMotion(spline, 1);
  const auto boat = MakeBoatMotion(BoatParams{}, 1);
  for (const auto& [name, m] : {std::pair{"pad", pad.get()}, std::pair{"truck straight", straight.get()},
                                std::pair{"truck spline", curvy.get()}, std::pair{"boat 24", boat.get()}}) {
    const int n = 1000000;
    double sink = 0.0;
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < n; ++i) sink += m->At(i * 1e-4).p_W.z();
    const double ns = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count() / n;
    std::printf("[carrier] At(t) %s: %.0f ns (%g)\n", name, ns, sink);
  }
}
