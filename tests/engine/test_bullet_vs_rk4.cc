// Bullet's trajectory against the paper's RK4 of equations (1)-(7), for the same motor-speed script.
#include <catch2/catch.hpp>

#include <cmath>
#include <functional>
#include <numbers>
#include <vector>

#include "engine/world.h"
#include "vehicles/reference_sim.h"

using namespace alight;

namespace {

struct Agreement {
  double max_position_error = 0.0;       // [m]
  double max_attitude_error = 0.0;       // [deg] angle of R_bullet^T R_rk4
  double max_rate_error = 0.0;           // [rad/s] of the angular velocity in W
  Eigen::Vector3d final_euler_deg;       // of the reference, to show the manoeuvre happened
  std::vector<Eigen::Vector3d> w_W_ref;  // the reference's angular velocity in W, every step
};

// A flight of the paper quad (by default still air, from rest; rotor drag off).
struct Flight {
  vehicles::MulticopterParams vehicle;
  Eigen::Vector3d v0 = Eigen::Vector3d::Zero();    // [m/s] initial velocity in W
  Eigen::Vector3d wind = Eigen::Vector3d::Zero();  // [m/s] in W
};

// Flies `script(t) -> rpm` for `seconds` in both and compares them every step.
Agreement Compare(const std::function<Eigen::VectorXd(double)>& script, double seconds, const Flight& flight = {}) {
  const auto model = std::make_shared<const vehicles::MulticopterModel>(vehicles::Compile(flight.vehicle));
  const Eigen::Vector3d p0(0, 0, 20);
  engine::World world(engine::WorldConfig{0.001, false});
  engine::UavInitialState init;
  init.p_W = p0;
  init.v_W = flight.v0;
  init.rpm = script(0.0);
  world.AddUav(model, init);
  world.SetAirVelocity(0, flight.wind);
  vehicles::ReferenceSimulator ref(*model, p0, flight.v0, {0, 0, 0}, {0, 0, 0}, init.rpm);
  Agreement a;
  const int steps = static_cast<int>(std::lround(seconds / 0.001));
  for (int k = 0; k < steps; ++k) {
    const Eigen::VectorXd rpm = script(k * 0.001);
    world.SetCommand(0, engine::UavCommand::MotorSpeeds(rpm));
    REQUIRE(world.Step());
    ref.Step(rpm, 0.001, flight.wind);
    const auto s = world.Uav(0);
    a.max_position_error = std::max(a.max_position_error, (s.p_W - ref.p_W()).norm());
    const Eigen::AngleAxisd diff(s.q_WB.toRotationMatrix().transpose() * ref.R_WB());
    a.max_attitude_error = std::max(a.max_attitude_error, std::abs(diff.angle()) * 180.0 / std::numbers::pi);
    const Eigen::Vector3d w_ref = ref.R_WB() * ref.w_B();
    a.max_rate_error = std::max(a.max_rate_error, (s.q_WB * s.w_B - w_ref).norm());
    a.w_W_ref.push_back(w_ref);
  }
  a.final_euler_deg = ref.euler() * 180.0 / std::numbers::pi;
  return a;
}

const double kHover = std::sqrt(0.5 * 9.81 / (4 * 6.11e-8));

Eigen::VectorXd Plus(double dF, double dPhi, double dTheta, double dPsi) {
  // Equation (8).
  Eigen::VectorXd w(4);
  w << kHover + dF - dTheta + dPsi, kHover + dF + dPhi - dPsi, kHover + dF + dTheta + dPsi, kHover + dF - dPhi - dPsi;
  return w;
}

}  // namespace

TEST_CASE("Bullet matches RK4 in hover over 3 s", "[engine][rk4]") {
  const Agreement a = Compare([](double) { return Plus(0, 0, 0, 0); }, 3.0);
  CHECK(a.max_position_error < 0.02);
  CHECK(a.max_attitude_error < 0.5);
}

TEST_CASE("Bullet matches RK4 through a roll doublet over 3 s", "[engine][rk4]") {
  auto doublet = [](double t) {
    const double d = (t >= 0.5 && t < 0.7) ? 40.0 : (t >= 0.7 && t < 0.9) ? -40.0 : 0.0;
    return Plus(0, d, 0, 0);
  };
  const Agreement a = Compare(doublet, 3.0);
  INFO("final roll " << a.final_euler_deg[0] << " deg");
  CHECK(std::abs(a.final_euler_deg[0]) > 2.0);  // the doublet really rolled the vehicle
  CHECK(a.max_position_error < 0.02);
  CHECK(a.max_attitude_error < 0.5);
}

TEST_CASE("Bullet matches RK4 through a yaw turn over 3 s", "[engine][rk4]") {
  auto turn = [](double t) { return Plus(0, 0, 0, t < 1.0 ? 30.0 : (t < 2.0 ? -30.0 : 0.0)); };
  const Agreement a = Compare(turn, 3.0);
  INFO("final yaw " << a.final_euler_deg[2] << " deg");
  CHECK(std::abs(a.final_euler_deg[2]) > 20.0);
  CHECK(a.max_position_error < 0.02);
  CHECK(a.max_attitude_error < 0.5);
}

TEST_CASE("gyroscopic term: a spinning, tilted-rate vehicle precesses as equation (3) says", "[engine][rk4]") {
  // Spin up in yaw, give a short roll impulse, then no torque at all for 1.5 s. With Ixx = Iyy != Izz
  // the angular velocity in W precesses (only the angular momentum is conserved): a world without
  // the w x I w term would keep w_W constant instead.
  auto script = [](double t) {
    const double yaw = t < 1.0 ? 60.0 : 0.0;
    const double roll = (t >= 1.0 && t < 1.1) ? 30.0 : 0.0;
    return Plus(0, roll, 0, yaw);
  };
  const Agreement a = Compare(script, 2.6);
  const Eigen::Vector3d w_start = a.w_W_ref[1150], w_end = a.w_W_ref.back();  // torque-free phase
  const double turn_deg = std::acos(w_start.normalized().dot(w_end.normalized())) * 180.0 / std::numbers::pi;
  INFO("w_W turns by " << turn_deg << " deg while torque-free; |w| " << w_end.norm() << " rad/s");
  CHECK(turn_deg > 5.0);  // so a missing term would miss w_W by ~0.8 rad/s, 7x the bound below
  CHECK(a.max_rate_error < 0.02 * w_end.norm());
  CHECK(a.max_position_error < 0.02);
  CHECK(a.max_attitude_error < 0.5);
}

TEST_CASE("Bullet matches RK4 with rotor drag at hubs above the centre of mass, in wind, over 3 s", "[engine][rk4]") {
  // 4 m/s forward, a 2 m/s crosswind, a roll doublet and a yaw turn: the H-force at 1 cm above the
  // centre of mass pitches and rolls the vehicle (open loop, it swings like a pendulum under its
  // hubs), so both must apply it at the hub alike.
  Flight flight;
  flight.vehicle.rotor_drag = 1.0e-6;
  flight.vehicle.hub_height = 0.01;
  flight.vehicle.drag_linear = {0.02, 0.02, 0.05};
  flight.v0 = {4.0, 0.0, 0.0};
  flight.wind = {0.0, 2.0, 0.0};
  auto script = [](double t) {
    const double d = (t >= 0.5 && t < 0.7) ? 40.0 : (t >= 0.7 && t < 0.9) ? -40.0 : 0.0;
    return Plus(0, d, 0, t < 1.5 ? 20.0 : 0.0);
  };
  const Agreement with = Compare(script, 3.0, flight);
  Flight without = flight;
  without.vehicle.rotor_drag = 0.0;
  const Agreement none = Compare(script, 3.0, without);
  INFO("final euler with rotor drag " << with.final_euler_deg.transpose() << " deg, without "
                                      << none.final_euler_deg.transpose());
  // The rotor drag really turned the vehicle (tens of degrees here), and both integrators agree on it.
  CHECK((with.final_euler_deg - none.final_euler_deg).norm() > 5.0);
  CHECK(with.max_position_error < 0.02);
  CHECK(with.max_attitude_error < 0.5);
}
