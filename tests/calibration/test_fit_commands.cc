// Logs with motor commands but no measured rotor speeds: the command-window functor's derivatives
// (ceres::GradientChecker) and a hand computation, and known-answer recovery from alight's own noisy
// excitation flight with the rpm channel dropped.
#include <cmath>
#include <cstdio>
#include <memory>

#include <ceres/gradient_checker.h>

#include "calibration/cost_functors.h"
#include "calibration/excitation.h"
#include "calibration/fit.h"
#include "calibration/fit_report.h"
#include "calibration/fit_samples.h"
#include "calibration/replay.h"
#include "logs/csv_log.h"
#include "tests/calibration/fixtures.h"
#include "tests/calibration/gradient_check.h"

// glog (through Ceres) defines CHECK too: Catch's must win in this file.
#undef CHECK
#include <catch2/catch.hpp>

using namespace alight;
using calibration::CommandSpan;
using calibration::CommandWindowResidual;
using calibration::TiedCommandWindowResidual;

namespace {

// A short window: a first step smaller than Ceres' 1 %, larger than round-off.
bool Check(ceres::CostFunction* cost, std::vector<double> x, std::string* why) {
  return alight_test::GradientCheck(cost, std::move(x), 1e-4, why);
}

// Two rotors of an arbitrary layout: moments per unit k_F and k_M per rpm^2.
Eigen::Matrix<double, 3, Eigen::Dynamic> UnitF() {
  Eigen::Matrix<double, 3, Eigen::Dynamic> a(3, 2);
  a << 0.1, -0.1, -0.08, 0.12, 0.0, 0.0;
  return a;
}
Eigen::Matrix<double, 3, Eigen::Dynamic> UnitM() {
  Eigen::Matrix<double, 3, Eigen::Dynamic> a(3, 2);
  a << 0.0, 0.0, 0.0, 0.0, 1.0, -1.0;
  return a;
}

std::array<double, calibration::kParameterCount> Scales() {
  // k_F, k_M, m, I x3, D x3, k_D, hub height, k_up, k_down, delay, a0, a1, a2
  return {6e-8, 1.5e-9, 0.5, 3e-4, 3e-4, 6e-4, 0.05, 0.05, 0.05, 3e-6, 0.02, 20.0, 20.0, 0.01, 100.0, 8000.0, 500.0};
}

// `rotor_drag_samples`: with rotor drag terms for that many samples a span (2h), else none.
std::vector<CommandSpan> Spans(int count, int rotor_drag_samples = 0) {
  std::vector<CommandSpan> s;
  for (int q = 0; q < count; ++q) {
    s.push_back({Eigen::Vector3d(0.1, -0.2, 9.5 + 0.1 * q),
                 Eigen::Vector3d(2.0, -3.0, 1.0 * q),
                 Eigen::Vector3d(1.0, -0.5, 0.3),
                 Eigen::Vector3d(0.4, -0.3, 0.2),
                 {}});
    for (int j = 0; j < rotor_drag_samples; ++j)
      for (int i = 0; i < 2; ++i) {
        calibration::RotorDragTerms t;
        t.f0 = Eigen::Vector3d(-1.0 - 0.1 * j, 0.5 * i, 0.0);
        t.f1 = Eigen::Vector3d(0.2, -0.3 + j * 0.01, 0.0);
        t.m0 = Eigen::Vector3d(0.0, 0.0, 0.1 * (i ? 1 : -1));
        t.m1 = Eigen::Vector3d(0.3, -1.0, 0.05);
        t.m2 = Eigen::Vector3d(0.2, 0.1, 0.0);
        s.back().rotor_drag.push_back(t);
      }
  }
  return s;
}

}  // namespace

TEST_CASE("the command-window functors' derivatives check, with the delay between samples", "[calibration]") {
  // Rotor 1's commands rise, rotor 2's fall: each follows one gain (k_up, k_down) after the first
  // step, away from the kink where command and speed cross.
  const int lead = 9, warmup = 6, h = 2, spans = 2;
  std::vector<Eigen::VectorXd> u;
  for (int j = 0; j < lead + warmup + 2 * h * spans; ++j)
    u.push_back(Eigen::Vector2d(0.5 + 0.004 * j, 0.6 - 0.003 * j));
  std::string why;
  // delay 3.4 ms at 1 ms samples: m = 3, f = 0.4 (away from the kinks at whole samples)
  const std::vector<double> x0 = {1.02, 0.9, 1.0, 1.05, 0.95, 1.1, 0.3, 0.7, 1.1,
                                  0.8,  1.3, 1.0, 0.7,  0.34, 1.0, 1.0, 0.5};
  for (const int drag_samples : {0, 2 * h}) {  // without and with rotor drag terms
    INFO("rotor drag terms for " << drag_samples << " samples a span");
    std::vector<double> x = x0;
    bool ok = Check(CommandWindowResidual::Create(u, Spans(spans, drag_samples), UnitF(), UnitM(), lead, warmup, h,
                                                  0.001, 0.05, 0.5, Scales()),
                    x, &why);
    INFO(why);
    CHECK(ok);
    x.erase(x.begin() + calibration::kMotorGainDown);
    ok = Check(TiedCommandWindowResidual::Create(u, Spans(spans, drag_samples), UnitF(), UnitM(), lead, warmup, h,
                                                 0.001, 0.05, 0.5, Scales()),
               x, &why);
    INFO(why);
    CHECK(ok);
  }
}

TEST_CASE("a command window under constant commands predicts the steady-state wrench", "[calibration]") {
  const int lead = 3, warmup = 4, h = 2;
  std::vector<Eigen::VectorXd> u(lead + warmup + 2 * h, Eigen::Vector2d(0.5, 0.6));
  std::array<double, calibration::kParameterCount> x{};
  x.fill(1.0);
  x[calibration::kDelay] = 0.0;
  const auto sc = Scales();
  std::unique_ptr<ceres::CostFunction> cost(
      CommandWindowResidual::Create(u, Spans(1), UnitF(), UnitM(), lead, warmup, h, 0.001, 0.05, 0.5, sc));
  std::vector<const double*> p;
  for (double& v : x) p.push_back(&v);
  double r[6];
  REQUIRE(cost->Evaluate(p.data(), r, nullptr));
  auto map = [&](double v) {
    return sc[calibration::kCommandA0] + sc[calibration::kCommandA1] * v + sc[calibration::kCommandA2] * v * v;
  };
  const double w1 = map(0.5), w2 = map(0.6);
  const CommandSpan sp = Spans(1)[0];
  const double fz = (sc[0] * (w1 * w1 + w2 * w2) - sc[8] * sp.v_B[2]) / sc[2];
  CHECK(r[2] == Approx((sp.f_meas[2] - fz) / 0.05));
  // yaw: k_M (w1^2 - w2^2) - (Iy - Ix) pq, over Iz
  const double wz = (sc[1] * (w1 * w1 - w2 * w2) - (sc[4] - sc[3]) * sp.products[2]) / sc[5];
  CHECK(r[5] == Approx((sp.w_dot_meas[2] - wz) / 0.5));
}

namespace {

using alight_test::Perturbed;
using alight_test::Truth;

// The noisy excitation flight of test_fit.cc without its rpm channel.
logs::FlightData CommandsOnly(const std::shared_ptr<const vehicles::MulticopterModel>& truth, double duration) {
  logs::FlightData d = calibration::SimulateExcitationFlight(truth, alight_test::Noisy(duration));
  d.rpm.clear();
  return d;
}

double RelError(double fitted, double truth) { return std::abs(fitted - truth) / std::abs(truth); }

void CheckRecovery(const calibration::FitResult& r, const vehicles::MulticopterParams& t, const char* what) {
  INFO(r.why << " / " << r.termination);
  REQUIRE(r.usable);
  const double e_kf = RelError(r.vehicle.k_thrust, t.k_thrust), e_km = RelError(r.vehicle.k_moment, t.k_moment);
  const double e_ix = RelError(r.vehicle.inertia[0], t.inertia[0]), e_iy = RelError(r.vehicle.inertia[1], t.inertia[1]);
  const double e_iz = RelError(r.vehicle.inertia[2], t.inertia[2]),
               e_gain = RelError(r.vehicle.motor_gain, t.motor_gain);
  std::printf(
      "commands only (%s): k_thrust %.3f %%, k_moment %.3f %%, inertia %.3f %% %.3f %% %.3f %%, motor_gain %.3f %% "
      "(%d windows, %d iterations, %.3f s solve, %.3f s total)\n",
      what, 100 * e_kf, 100 * e_km, 100 * e_ix, 100 * e_iy, 100 * e_iz, 100 * e_gain, r.samples.motor_windows,
      r.iterations, r.solve_seconds, r.total_seconds);
  for (const auto& s : r.residuals)
    std::printf("  rms %s: %.4g -> %.4g %s\n", s.name.c_str(), s.rms_before, s.rms_after, s.unit.c_str());
  for (const auto& w : r.warnings) std::printf("  warning: %s\n", w.c_str());
  CHECK(e_kf < 0.02);
  CHECK(e_km < 0.02);
  CHECK(e_ix < 0.05);
  CHECK(e_iy < 0.05);
  CHECK(e_iz < 0.05);
  CHECK(e_gain < 0.05);
  CHECK(std::abs(r.vehicle.k_thrust - t.k_thrust) < 3 * r.parameters[calibration::kKThrust].std + 1e-3 * t.k_thrust);
  for (const auto& s : r.residuals) CHECK(s.rms_after < s.rms_before);
  REQUIRE(r.residual_families == std::vector<std::string>{"command_windows"});
  REQUIRE(r.residuals.size() == 2);
  CHECK(r.residuals[0].name == "command_specific_force");
  CHECK(r.residuals[1].name == "command_angular_acceleration");
  CHECK(r.samples.rotor_speed_source == "commands through the motor model");
}

}  // namespace

TEST_CASE("the fit recovers a perturbed vehicle from rpm commands alone", "[calibration]") {
  const auto truth = Truth();
  const logs::FlightData log = CommandsOnly(truth, 20.0);
  const calibration::FitResult r =
      calibration::Fit(log, Perturbed(truth->params), calibration::DefaultCalibrationConfig());
  CheckRecovery(r, truth->params, "rpm commands");
}

TEST_CASE("a PWM CSV round trip: commands in us through the PWM range and a known map fit as the rpm ones",
          "[calibration]") {
  const auto truth = Truth();
  const logs::FlightData flown = CommandsOnly(truth, 20.0);
  // rpm = a0 + a1 u with u = (pwm - 1100) / 800: write the commands as PWM (whole us, as PX4 logs them)
  // into a CSV with the PX4 names, and read it back through the column map.
  const double a0 = 600.0, a1 = 7600.0, pwm_min = 1100.0, pwm_max = 1900.0;
  std::string csv = "timestamp,vx,vy,vz,qw,qx,qy,qz,gx,gy,gz,ax,ay,az,m1,m2,m3,m4\n";
  char buf[64];
  for (size_t k = 0; k < flown.size(); ++k) {
    auto num = [&](double v) {
      std::snprintf(buf, sizeof buf, "%.17g,", v);
      csv += buf;
    };
    num(std::round(flown.t[k] * 1e6));
    for (int a = 0; a < 3; ++a) num(flown.v_W[k][a]);
    num(flown.q_WB[k].w());
    num(flown.q_WB[k].x());
    num(flown.q_WB[k].y());
    num(flown.q_WB[k].z());
    for (int a = 0; a < 3; ++a) num(flown.w_B[k][a]);
    for (int a = 0; a < 3; ++a) num(flown.acc_B[k][a]);
    for (int i = 0; i < 4; ++i) {
      const double u = (flown.command[k][i] - a0) / a1;
      std::snprintf(buf, sizeof buf, "%.6f%s", std::isfinite(u) ? pwm_min + u * (pwm_max - pwm_min) : u,
                    i < 3 ? "," : "\n");
      csv += buf;
    }
  }
  calibration::CalibrationConfig cfg = calibration::DefaultCalibrationConfig();
  logs::ColumnMap& m = cfg.log.columns;
  m.defaults = false;
  m.t = "timestamp";
  m.position = {"", "", ""};
  m.velocity = {"vx", "vy", "vz"};
  m.quaternion = {"qw", "qx", "qy", "qz"};
  m.rates = {"gx", "gy", "gz"};
  m.acc = {"ax", "ay", "az"};
  m.command = {"m1", "m2", "m3", "m4"};
  cfg.log.units.time_scale = 1e-6;
  cfg.log.command.kind = logs::CommandKind::kPwm;
  cfg.log.command.pwm_range = {pwm_min, pwm_max};
  cfg.log.command.coefficients = {a0, a1, 0.0};
  cfg.log.command.issued_previous_row = false;
  const logs::FlightData read = logs::ParseCsvLog(csv, "pwm.csv", cfg.log);
  REQUIRE(read.size() == flown.size());
  CHECK(read.command_kind == logs::CommandKind::kNormalised);
  CHECK(read.command[500][2] == Approx((flown.command[500][2] - a0) / a1).margin(1e-8));
  const calibration::FitResult r = calibration::Fit(read, Perturbed(truth->params), cfg);
  CheckRecovery(r, truth->params, "PWM commands");
}

TEST_CASE("the fit recovers a perturbed vehicle from normalised commands through a known map", "[calibration]") {
  const auto truth = Truth();
  logs::FlightData log = CommandsOnly(truth, 20.0);
  // rpm = a0 + a1 u + a2 u^2 with u = 1 at rpm_max 7800: invert it for u.
  const double a0 = 800.0, a1 = 6000.0, a2 = 1000.0;
  for (auto& c : log.command)
    for (int i = 0; i < c.size(); ++i) c[i] = (-a1 + std::sqrt(a1 * a1 + 4.0 * a2 * (c[i] - a0))) / (2.0 * a2);
  log.command_kind = logs::CommandKind::kNormalised;
  calibration::CalibrationConfig cfg = calibration::DefaultCalibrationConfig();
  cfg.log.command.kind = logs::CommandKind::kNormalised;
  cfg.log.command.coefficients = {a0, a1, a2};
  const calibration::FitResult r = calibration::Fit(log, Perturbed(truth->params), cfg);
  CheckRecovery(r, truth->params, "normalised commands");

  SECTION("fitting the whole map with k_thrust is refused: they are confounded") {
    calibration::CalibrationConfig c2 = cfg;
    for (int id : {calibration::kCommandA0, calibration::kCommandA1, calibration::kCommandA2})
      c2.parameters[id].fit = true;
    const calibration::FitResult bad = calibration::Fit(log, Perturbed(truth->params), c2);
    CHECK_FALSE(bad.usable);
    CHECK_THAT(bad.why, Catch::Contains("k_thrust and the command map are confounded"));
  }
}

TEST_CASE("commands alone also give drag and a command delay", "[calibration]") {
  vehicles::MulticopterParams tp;  // the benchmark's truth (calibration_bench.cc): with drag
  tp.name = "truth";
  tp.inertia[2] = 5.4e-4;
  tp.drag_linear = {0.05, 0.05, 0.1};
  const auto truth = std::make_shared<const vehicles::MulticopterModel>(vehicles::Compile(tp));
  logs::FlightData log = CommandsOnly(truth, 20.0);
  // The logged command at t_k is the one the motors see 15 ms later.
  const size_t lag = 15;
  for (size_t k = 0; k < log.command.size(); ++k)
    log.command[k] =
        k + lag < log.command.size() ? log.command[k + lag] : Eigen::VectorXd::Constant(log.rotors, std::nan(""));
  vehicles::MulticopterParams start = Perturbed(tp);
  start.drag_linear = {0.03, 0.07, 0.06};
  calibration::CalibrationConfig c = calibration::DefaultCalibrationConfig();
  for (int id : {calibration::kDragX, calibration::kDragY, calibration::kDragZ, calibration::kDelay})
    c.parameters[id].fit = true;
  c.parameters[calibration::kDelay].initial = 0.005;
  c.parameters[calibration::kDelay].upper = 0.05;
  const calibration::FitResult r = calibration::Fit(log, start, c);
  CheckRecovery(r, tp, "drag and delay");
  const double e_delay = RelError(r.parameters[calibration::kDelay].value, 0.015);
  std::printf("  drag %.3f %% %.3f %% %.3f %%, delay %.3f %%\n", 100 * RelError(r.vehicle.drag_linear[0], 0.05),
              100 * RelError(r.vehicle.drag_linear[1], 0.05), 100 * RelError(r.vehicle.drag_linear[2], 0.1),
              100 * e_delay);
  CHECK(e_delay < 0.05);
  for (int a = 0; a < 3; ++a) CHECK(RelError(r.vehicle.drag_linear[a], tp.drag_linear[a]) < 0.05);
}

TEST_CASE("replay takes the fitted delay and command map from the fit's report", "[calibration]") {
  calibration::FitResult r;
  r.parameters[calibration::kDelay].value = 0.015;
  r.parameters[calibration::kCommandA0].value = 800.0;
  r.parameters[calibration::kCommandA1].value = 6000.0;
  r.parameters[calibration::kCommandA2].value = 1000.0;
  const std::string json = calibration::ReportJson(r, {"log.csv", "v.yaml", "", ""}, {});
  calibration::ReplayOptions o;
  calibration::ApplyFitReport(json, "fitted.report.json", &o);
  CHECK(o.delay == 0.015);
  CHECK(o.command_map == std::array<double, 3>{800.0, 6000.0, 1000.0});
  CHECK_THROWS_WITH(calibration::ApplyFitReport("{}", "x.json", &o),
                    Catch::Contains("x.json: parameters.delay (missing) must be in the fit's report"));
}
