// The fit: known-answer recovery from alight's own noisy excitation flights, and bad logs.
#include <catch2/catch.hpp>

#include <cstdio>

#include "calibration/excitation.h"
#include "calibration/fit.h"
#include "calibration/replay.h"
#include "common/input_error.h"
#include "engine/world.h"
#include "scenarios/vehicle_file.h"
#include "tests/calibration/fixtures.h"

using namespace alight;
using calibration::ParameterNames;

namespace {

using alight_test::Perturbed;
using alight_test::Truth;

using alight_test::Noisy;

double RelError(double fitted, double truth) { return std::abs(fitted - truth) / std::abs(truth); }

}  // namespace

TEST_CASE("the fit recovers a perturbed vehicle from a noisy excitation flight", "[calibration]") {
  const auto truth = Truth();
  const logs::FlightData log = calibration::SimulateExcitationFlight(truth, Noisy(20.0));
  const vehicles::MulticopterParams start = Perturbed(truth->params);
  const calibration::FitResult r = calibration::Fit(log, start, calibration::DefaultCalibrationConfig());
  INFO(r.why << " / " << r.termination);
  REQUIRE(r.usable);
  const auto& t = truth->params;
  const double e_kf = RelError(r.vehicle.k_thrust, t.k_thrust), e_km = RelError(r.vehicle.k_moment, t.k_moment);
  const double e_ix = RelError(r.vehicle.inertia[0], t.inertia[0]), e_iy = RelError(r.vehicle.inertia[1], t.inertia[1]);
  const double e_iz = RelError(r.vehicle.inertia[2], t.inertia[2]),
               e_km_gain = RelError(r.vehicle.motor_gain, t.motor_gain);
  std::printf(
      "known answer: k_thrust %.3f %%, k_moment %.3f %%, inertia %.3f %% %.3f %% %.3f %%, motor_gain %.3f %% "
      "(%d iterations, %.3f s solve, %.3f s total)\n",
      100 * e_kf, 100 * e_km, 100 * e_ix, 100 * e_iy, 100 * e_iz, 100 * e_km_gain, r.iterations, r.solve_seconds,
      r.total_seconds);
  for (const auto& s : r.residuals)
    std::printf("  rms %s: %.4g -> %.4g %s\n", s.name.c_str(), s.rms_before, s.rms_after, s.unit.c_str());
  for (const auto& w : r.warnings) std::printf("  warning: %s\n", w.c_str());
  CHECK(e_kf < 0.02);
  CHECK(e_km < 0.02);
  CHECK(e_ix < 0.05);
  CHECK(e_iy < 0.05);
  CHECK(e_iz < 0.05);
  CHECK(e_km_gain < 0.05);
  // The stated uncertainty covers the error (3 sigma).
  CHECK(std::abs(r.vehicle.k_thrust - t.k_thrust) < 3 * r.parameters[calibration::kKThrust].std + 1e-3 * t.k_thrust);
  for (const auto& s : r.residuals) CHECK(s.rms_after < s.rms_before);

  // Replay: the fitted vehicle predicts the log far better than the perturbed one.
  const auto before =
      calibration::Replay(log, std::make_shared<const vehicles::MulticopterModel>(vehicles::Compile(start)));
  const auto after =
      calibration::Replay(log, std::make_shared<const vehicles::MulticopterModel>(vehicles::Compile(r.vehicle)));
  const auto exact = calibration::Replay(log, truth);
  for (size_t h = 0; h < before.horizons.size(); ++h) {
    const auto &b = before.horizons[h], &a = after.horizons[h], &e = exact.horizons[h];
    std::printf(
        "replay %.2f s: position rms %.4f -> %.4f m (truth %.4f), velocity %.4f -> %.4f m/s, attitude %.3f -> %.3f "
        "deg\n",
        b.horizon, b.position_rms, a.position_rms, e.position_rms, b.velocity_rms, a.velocity_rms, b.attitude_rms_deg,
        a.attitude_rms_deg);
    // The gap to what the true vehicle achieves (sensor noise in the starting state) closes by 90 %.
    CHECK(a.position_rms - e.position_rms < 0.1 * (b.position_rms - e.position_rms) + 1e-4);
    CHECK(a.attitude_rms_deg - e.attitude_rms_deg < 0.1 * (b.attitude_rms_deg - e.attitude_rms_deg) + 1e-3);
  }
}

TEST_CASE("a fitted vehicle file loads and flies", "[calibration]") {
  const auto truth = Truth();
  const logs::FlightData log = calibration::SimulateExcitationFlight(truth, Noisy(6.0));
  const calibration::FitResult r =
      calibration::Fit(log, Perturbed(truth->params), calibration::DefaultCalibrationConfig());
  REQUIRE(r.usable);
  const auto model = std::make_shared<const vehicles::MulticopterModel>(
      vehicles::Compile(scenarios::ParseVehicle(scenarios::EmitVehicle(r.vehicle), "fitted.yaml")));
  engine::World world;
  world.AddUav(model, {});
  for (int k = 0; k < 2000; ++k) REQUIRE(world.Step());
  CHECK(world.Uav(0).p_W.z() == Approx(10.0).margin(0.05));
}

TEST_CASE("bad logs get a clear error", "[calibration]") {
  const auto truth = Truth();
  const auto cfg = calibration::DefaultCalibrationConfig();
  logs::FlightData log = calibration::SimulateExcitationFlight(truth, Noisy(3.0));
  log.source = "flight.csv";
  SECTION("too short") {
    calibration::ExcitationOptions o = Noisy(0.5);
    logs::FlightData s = calibration::SimulateExcitationFlight(truth, o);
    s.source = "short.csv";
    CHECK_THROWS_WITH(calibration::Fit(s, truth->params, cfg),
                      Catch::Contains("short.csv: usable flight") && Catch::Contains("must be at least 1 s"));
  }
  SECTION("missing channels") {
    logs::FlightData a = log;
    a.rpm.clear();  // commands alone are fitted (test_fit_commands.cc); neither is an error
    a.command.clear();
    CHECK_THROWS_WITH(calibration::Fit(a, truth->params, cfg),
                      Catch::Contains("flight.csv: measured rotor speeds (rpm) and motor commands are missing"));
    logs::FlightData b = log;
    b.q_WB.clear();
    CHECK_THROWS_WITH(calibration::Fit(b, truth->params, cfg), Catch::Contains("attitude"));
    logs::FlightData c = log;
    c.acc_B.clear();
    c.v_W.clear();
    CHECK_THROWS_WITH(calibration::Fit(c, truth->params, cfg), Catch::Contains("specific force is missing"));
  }
  SECTION("the wrong vehicle") {
    CHECK_THROWS_WITH(calibration::Fit(log, scenarios::LoadVehicle("t810-hexa"), cfg),
                      Catch::Contains("motors (4 in the log) must match the vehicle's rotors (6"));
  }
  SECTION("no excitation: a hover") {
    calibration::ExcitationOptions o = Noisy(4.0);
    o.tilt_deg = 0.0;
    o.yaw_deg = 0.0;
    o.climb_rate = 0.0;
    const calibration::FitResult r =
        calibration::Fit(calibration::SimulateExcitationFlight(truth, o), truth->params, cfg);
    CHECK_FALSE(r.usable);
    CHECK_THAT(r.why, Catch::Contains("the log does not excite") && Catch::Contains("inertia_z"));
    // Ceres' complaint about the rank-deficient covariance is one warning of the fit's, not stderr.
    bool routed = false;
    for (const auto& w : r.warnings)
      routed = routed || (w.rfind("Ceres logged ", 0) == 0 && w.find("rank deficient") != std::string::npos);
    CHECK(routed);
  }
}

TEST_CASE("ground contact before take-off is dropped and counted", "[calibration]") {
  // 1 s standing on the ground with the rotors at 80 % of the weight (the accelerometer reads g: the
  // ground carries the rest; above min_thrust_to_weight, so not "landed"), then the flight.
  const auto truth = Truth();
  const logs::FlightData flight = calibration::SimulateExcitationFlight(truth, Noisy(6.0));
  logs::FlightData d;
  d.source = "ground.csv";
  d.rotors = flight.rotors;
  d.command_kind = flight.command_kind;
  const double dt = flight.t[1] - flight.t[0];
  const int ground = 1000;
  double z_min = flight.p_W[0].z();
  for (const auto& p : flight.p_W) z_min = std::min(z_min, p.z());
  const double idle = std::sqrt(0.8 * truth->params.mass * 9.81 / (4 * truth->params.k_thrust));
  for (int k = 0; k < ground; ++k) {
    d.t.push_back(k * dt);
    d.p_W.emplace_back(0.0, 0.0, z_min - 2.0);  // a take-off from 2 m below the excitation
    d.v_W.emplace_back(Eigen::Vector3d::Zero());
    d.q_WB.push_back(Eigen::Quaterniond::Identity());
    d.w_B.emplace_back(Eigen::Vector3d::Zero());
    d.acc_B.emplace_back(0.0, 0.0, 9.81);
    d.rpm.push_back(Eigen::VectorXd::Constant(4, idle));
    d.command.push_back(Eigen::VectorXd::Constant(4, idle));
  }
  for (size_t k = 0; k < flight.size(); ++k) {
    d.t.push_back((ground + double(k)) * dt);
    d.p_W.push_back(flight.p_W[k]);
    d.v_W.push_back(flight.v_W[k]);
    d.q_WB.push_back(flight.q_WB[k]);
    d.w_B.push_back(flight.w_B[k]);
    d.acc_B.push_back(flight.acc_B[k]);
    d.rpm.push_back(flight.rpm[k]);
    d.command.push_back(flight.command[k]);
  }
  const calibration::FitResult r =
      calibration::Fit(d, Perturbed(truth->params), calibration::DefaultCalibrationConfig());
  INFO(r.why);
  CHECK(r.samples.ground_contact >= ground - 1);
  CHECK(r.samples.ground_contact <= ground);
  CHECK(RelError(r.vehicle.k_thrust, truth->params.k_thrust) < 0.02);
}

TEST_CASE("replay without position integrates the logged velocity and says so", "[calibration]") {
  const auto truth = Truth();
  const logs::FlightData log = calibration::SimulateExcitationFlight(truth, Noisy(4.0));
  logs::FlightData no_position = log;
  no_position.p_W.clear();
  const auto logged = calibration::Replay(log, truth), integrated = calibration::Replay(no_position, truth);
  CHECK(logged.position_source == "logged");
  CHECK_THAT(integrated.position_source, Catch::StartsWith("integrated from the logged velocity"));
  REQUIRE(integrated.windows == logged.windows);
  const auto perturbed = calibration::Replay(
      no_position, std::make_shared<const vehicles::MulticopterModel>(vehicles::Compile(Perturbed(truth->params))));
  for (size_t h = 0; h < logged.horizons.size(); ++h) {
    const auto &a = logged.horizons[h], &b = integrated.horizons[h];
    INFO("horizon " << a.horizon << ": position rms " << a.position_rms << " logged, " << b.position_rms
                    << " integrated, " << perturbed.horizons[h].position_rms
                    << " integrated with the perturbed vehicle");
    // The same velocity and attitude errors; the position error against the integrated track is of the
    // size of the logged one (both see the velocity noise), far below a wrong vehicle's.
    CHECK(b.velocity_rms == Approx(a.velocity_rms));
    CHECK(b.attitude_rms_deg == Approx(a.attitude_rms_deg));
    CHECK(b.position_rms < 2.0 * a.position_rms + 0.01);
    if (a.horizon >= 0.5) CHECK(perturbed.horizons[h].position_rms > 3.0 * b.position_rms);
  }
}
