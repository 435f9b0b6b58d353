// The inner attitude loop and the outer altitude loop as pure functions.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "vehicles/flight_controller.h"
#include "vehicles/reference_sim.h"

using namespace alight::vehicles;

TEST_CASE("the controller holds a level hover at the hover speed", "[vehicles]") {
  const MulticopterModel m = Compile(MulticopterParams{});
  ControllerState s = InitialControllerState(10.0);
  ControllerMeasurement me;
  me.z = 10.0;
  const MotorDeltas d = ControllerStep(m, AttitudeCommand{}, me, 0.001, &s);
  Eigen::VectorXd rpm;
  Mix(m, d, &rpm);
  CHECK((rpm.array() - m.hover_rpm).abs().maxCoeff() < 1e-9);
}

TEST_CASE("attitude errors give deltas of the right sign - the tilt is clipped", "[vehicles]") {
  const MulticopterModel m = Compile(MulticopterParams{});
  ControllerState s = InitialControllerState(10.0);
  ControllerMeasurement me;
  me.z = 10.0;
  AttitudeCommand c;
  c.roll = 0.1;
  c.pitch = -0.1;
  c.yaw = 0.2;
  MotorDeltas d = ControllerStep(m, c, me, 0.001, &s);
  CHECK(d.roll > 0);
  CHECK(d.pitch < 0);
  CHECK(d.yaw > 0);
  // Commands beyond max_tilt act like max_tilt.
  ControllerState a = InitialControllerState(10.0), b = InitialControllerState(10.0);
  c = {};
  c.roll = 1.2;
  const double d_big = ControllerStep(m, c, me, 0.001, &a).roll;
  c.roll = 30.0 * std::numbers::pi / 180.0;
  CHECK(ControllerStep(m, c, me, 0.001, &b).roll == Approx(d_big));
}

TEST_CASE("yaw error wraps the short way round", "[vehicles]") {
  CHECK(WrapAngle(3.5 * std::numbers::pi) == Approx(-0.5 * std::numbers::pi));
  CHECK(WrapAngle(std::numbers::pi) == Approx(std::numbers::pi));
  const MulticopterModel m = Compile(MulticopterParams{});
  ControllerState s = InitialControllerState(0.0);
  ControllerMeasurement me;
  me.euler[2] = 3.0;
  AttitudeCommand c;
  c.yaw = -3.0;  // 0.28 rad ahead, across +-pi
  CHECK(ControllerStep(m, c, me, 0.001, &s).yaw > 0);
}

TEST_CASE("a commanded descent rate is flown - zero rate then holds that altitude", "[vehicles]") {
  const MulticopterModel m = Compile(MulticopterParams{});
  ReferenceSimulator sim(m, {0, 0, 10}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {});
  ControllerState s = InitialControllerState(10.0);
  Eigen::VectorXd rpm;
  auto fly = [&](const AttitudeCommand& c, double seconds) {
    for (int k = 0; k < seconds * 1000; ++k) {
      ControllerMeasurement me{sim.euler(), sim.w_B(), sim.p_W().z(), sim.v_W().z()};
      Mix(m, ControllerStep(m, c, me, 0.001, &s), &rpm);
      sim.Step(rpm, 0.001);
    }
  };
  AttitudeCommand descend;
  descend.climb_rate = -0.5;
  fly(descend, 4.0);
  CHECK(sim.v_W().z() == Approx(-0.5).margin(0.02));
  const double z_at_stop = sim.p_W().z();
  fly(AttitudeCommand{}, 6.0);
  CHECK(sim.p_W().z() == Approx(z_at_stop).margin(0.1));
  CHECK(std::abs(sim.v_W().z()) < 0.01);
}
