// The calibration config file (keys, messages) and the fitted vehicle writer's round trip.
#include <catch2/catch.hpp>

#include "calibration/config_file.h"
#include "common/input_error.h"
#include "scenarios/vehicle_file.h"
#include "tests/common/enum_round_trip.h"

using namespace alight;
using calibration::kDelay;
using calibration::kKThrust;
using calibration::kMass;

TEST_CASE("a calibration config reads every section", "[calibration]") {
  const auto c = calibration::ParseCalibrationConfig(R"(
log:
  format: columns
  columns:
    t: timestamp
    quaternion: [q0, q1, q2, q3]
    rates: [gx, gy, gz]
    command: [m1, m2, m3, m4]
  units: {time: us, angles: deg, rotor_speed: rad/s}
  frame: ned_frd
  command: {kind: normalised, map: [1000, 6000, 0]}
  rotor_order: [1, 3, 4, 2]
parameters:
  k_thrust: {fit: true, lower: 1.0e-8, upper: 1.0e-6}
  mass: true
  delay: {fit: true, initial: 0.02, upper: 0.1}
  command_a1: true
weights: {specific_force: 0.1, angular_acceleration: 2, rpm: 20}
loss: {type: cauchy, scale: 2}
segments: {time_range: [5, 60], min_thrust_to_weight: 0.5, saturation_margin: 0.02}
derivative_half_span: 0.005
motor_window: 0.2
solver: {max_iterations: 30, threads: 2}
identifiability: {max_relative_std: 0.2}
report: {plots: false}
)",
                                                     "c.yaml");
  CHECK(c.log.columns.t == "timestamp");
  CHECK_FALSE(c.log.columns.defaults);
  CHECK(c.log.columns.position[0].empty());
  CHECK(c.log.units.time_scale == 1e-6);
  CHECK(c.log.units.frame == logs::LogFrame::kNedFrd);
  CHECK(c.log.command.kind == logs::CommandKind::kNormalised);
  CHECK(c.log.command.coefficients[1] == 6000);
  CHECK_FALSE(c.log.command.issued_previous_row);
  CHECK(c.log.rotor_order == std::vector<int>{1, 3, 4, 2});
  CHECK(c.parameters[kKThrust].upper == 1.0e-6);
  CHECK(c.parameters[kMass].fit);
  CHECK(c.parameters[kDelay].initial == 0.02);
  CHECK(c.sigma_angular_acceleration == 2);
  CHECK(c.loss.kind == calibration::RobustLoss::Kind::kCauchy);
  CHECK((*c.time_range)[1] == 60);
  CHECK(c.threads == 2);
  CHECK_FALSE(c.plots);
}

TEST_CASE("calibration config errors name file, line, key, value and rule", "[calibration]") {
  CHECK_THROWS_WITH(calibration::ParseCalibrationConfig("parameters:\n  k_thrust: {fit: maybe}\n", "c.yaml"),
                    Catch::Contains("c.yaml:2: parameters.k_thrust.fit (maybe) must be true or false"));
  CHECK_THROWS_WITH(calibration::ParseCalibrationConfig("parameters:\n  k_thrst: true\n", "c.yaml"),
                    Catch::Contains("c.yaml:2: parameters.k_thrst (true) is not a known parameter"));
  CHECK_THROWS_WITH(calibration::ParseCalibrationConfig("weights:\n  rpm: -1\n", "c.yaml"),
                    Catch::Contains("c.yaml:2: weights.rpm (-1) must be a finite value > 0"));
  CHECK_THROWS_WITH(calibration::ParseCalibrationConfig("log:\n  format: columns\n", "c.yaml"),
                    Catch::Contains("log.columns (missing) is required with format: columns"));
  // rpm commands go through the map too (the identity by default), so fitting it is allowed for every kind.
  CHECK(calibration::ParseCalibrationConfig("parameters:\n  command_a1: true\n", "c.yaml")
            .parameters[calibration::kCommandA1]
            .fit);
  CHECK_THROWS_WITH(
      calibration::ParseCalibrationConfig("log:\n  command: {kind: pwm, pwm_range: [2000, 1000]}\n", "c.yaml"),
      Catch::Contains("c.yaml:") && Catch::Contains("log.command.pwm_range (2000, 1000) must be [min, max] in us"));
  CHECK_THROWS_WITH(calibration::ParseCalibrationConfig("uncertainty:\n  window: 0\n", "c.yaml"),
                    Catch::Contains("uncertainty.window (0) must be a finite value > 0"));
  const auto pwm =
      calibration::ParseCalibrationConfig("log:\n  command: {kind: pwm, pwm_range: [1100, 1900]}\n", "c.yaml");
  CHECK(pwm.log.command.kind == logs::CommandKind::kPwm);
  CHECK(pwm.log.command.pwm_range == std::array<double, 2>{1100, 1900});
  CHECK_THROWS_WITH(calibration::ParseCalibrationConfig("colour: red\n", "c.yaml"),
                    Catch::Contains("c.yaml:1: colour (red) is not a known key"));
}

TEST_CASE("an emitted vehicle parses back to the same parameters", "[calibration]") {
  for (const char* name : {"paper-quad", "t810-hexa"}) {
    vehicles::MulticopterParams p = scenarios::LoadVehicle(name);
    p.k_thrust *= 1.0 + 1.0 / 3.0;  // a number with no short decimal form
    p.drag_linear = {0.01, 0.02, 0.1};
    p.name = "fitted \"" + p.name + "\"";
    const vehicles::MulticopterParams q =
        scenarios::ParseVehicle(scenarios::EmitVehicle(p, "a comment\nover two lines"), "e.yaml");
    CHECK(q.name == p.name);
    CHECK(q.frame == p.frame);
    CHECK(q.mass == p.mass);
    CHECK(q.arm_length == p.arm_length);
    CHECK(q.inertia == p.inertia);
    CHECK(q.k_thrust == p.k_thrust);
    CHECK(q.k_moment == p.k_moment);
    CHECK(q.motor_gain == p.motor_gain);
    CHECK(q.rpm_min == p.rpm_min);
    CHECK(q.rpm_max == p.rpm_max);
    CHECK(q.drag_linear == p.drag_linear);
    CHECK(q.controller.roll.kp == p.controller.roll.kp);
    CHECK(q.controller.yaw.out_limit == p.controller.yaw.out_limit);
    CHECK(q.controller.max_tilt_deg == p.controller.max_tilt_deg);
  }
  vehicles::MulticopterParams c;
  c.frame = vehicles::FrameType::kCustom;
  c.rotors = vehicles::RotorLayout(vehicles::MulticopterParams{});
  const auto q = scenarios::ParseVehicle(scenarios::EmitVehicle(c), "c.yaml");
  REQUIRE(q.rotors.size() == 4);
  CHECK(q.rotors[1].p_B == c.rotors[1].p_B);
  CHECK(q.rotors[1].spin == c.rotors[1].spin);
}

TEST_CASE("the log frame, command kind and loss names parse back, an alias included", "[calibration][enum_names]") {
  testing::CheckRoundTrip(logs::kLogFrameNames);
  testing::CheckRoundTrip(logs::kCommandKindNames);
  testing::CheckRoundTrip(calibration::kRobustLossNames);
  CHECK(common::FromName(logs::kCommandKindNames, "normalized") == logs::CommandKind::kNormalised);
  CHECK(common::NameOf(logs::kCommandKindNames, logs::CommandKind::kNormalised) == "normalised");
  CHECK_THROWS_WITH(calibration::ParseCalibrationConfig("log:\n  frame: nwu\n", "c.yaml"),
                    "c.yaml:2: log.frame (nwu) must be enu_flu (alight's) or ned_frd (PX4's)");
  CHECK_THROWS_WITH(calibration::ParseCalibrationConfig("log:\n  command: {kind: dshot}\n", "c.yaml"),
                    "c.yaml:2: log.command.kind (dshot) must be rpm, normalised or pwm");
  CHECK_THROWS_WITH(calibration::ParseCalibrationConfig("loss: {type: l1}\n", "c.yaml"),
                    "c.yaml:1: loss.type (l1) must be huber, cauchy or none");
  CHECK(calibration::ParseCalibrationConfig("log:\n  command: {kind: normalized}\n", "c.yaml").log.command.kind ==
        logs::CommandKind::kNormalised);
}
