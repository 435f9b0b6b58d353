// Equations (1)-(4) and (7): rotation matrix, Euler kinematics, RK4 reference integration.
#include <catch2/catch.hpp>

#include <cmath>

#include "vehicles/motor.h"
#include "vehicles/reference_sim.h"
#include "vehicles/rigid_body.h"

using namespace alight::vehicles;

TEST_CASE("equation (2) is Rz(psi) Rx(phi) Ry(theta) and inverts", "[vehicles]") {
  for (const Eigen::Vector3d& e :
       {Eigen::Vector3d(0.3, -0.2, 1.1), Eigen::Vector3d(-0.7, 0.9, -2.5), Eigen::Vector3d(0.0, 0.0, 3.0)}) {
    const Eigen::Matrix3d R = RotationZXY<double>(e);
    const Eigen::Matrix3d expected =
        (Eigen::AngleAxisd(e[2], Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(e[0], Eigen::Vector3d::UnitX()) *
         Eigen::AngleAxisd(e[1], Eigen::Vector3d::UnitY()))
            .toRotationMatrix();
    CHECK((R - expected).norm() < 1e-14);
    CHECK((EulerZXYFromRotation(R) - e).norm() < 1e-12);
  }
}

TEST_CASE("equation (4) gives the body rates of R' = R [w]x, and its inverse undoes it", "[vehicles]") {
  // A smooth Euler-angle trajectory; w_B from finite differences of R against equation (4).
  auto euler_at = [](double t) { return Eigen::Vector3d(0.4 * std::sin(t), -0.3 * std::cos(1.3 * t), 0.8 * t); };
  auto euler_dot_at = [](double t) { return Eigen::Vector3d(0.4 * std::cos(t), 0.39 * std::sin(1.3 * t), 0.8); };
  for (double t : {0.1, 0.7, 1.9}) {
    const double h = 1e-6;
    const Eigen::Matrix3d R = RotationZXY<double>(euler_at(t));
    const Eigen::Matrix3d R_dot =
        (RotationZXY<double>(euler_at(t + h)) - RotationZXY<double>(euler_at(t - h))) / (2 * h);
    const Eigen::Matrix3d W = R.transpose() * R_dot;  // [w_B]x
    const Eigen::Vector3d w_fd(W(2, 1), W(0, 2), W(1, 0));
    const Eigen::Vector3d w = BodyRatesFromEulerRates<double>(euler_at(t), euler_dot_at(t));
    CHECK((w - w_fd).norm() < 1e-7);
    CHECK((EulerRatesFromBodyRates<double>(euler_at(t), w) - euler_dot_at(t)).norm() < 1e-12);
  }
}

TEST_CASE("RK4 free fall with motors off is exact", "[vehicles]") {
  const MulticopterModel m = Compile(MulticopterParams{});
  ReferenceSimulator sim(m, {1, 2, 10}, {0.5, 0, 0}, {0, 0, 0}, {0, 0, 0}, Eigen::VectorXd::Zero(4));
  for (int k = 0; k < 1000; ++k) sim.Step(Eigen::VectorXd::Zero(4), 0.001);
  CHECK(sim.p_W().z() == Approx(10.0 - 0.5 * 9.81).margin(1e-9));
  CHECK(sim.p_W().x() == Approx(1.5).margin(1e-12));
  CHECK(sim.v_W().z() == Approx(-9.81).margin(1e-9));
}

TEST_CASE("motor speeds follow equation (7): RK4 and the exact update agree", "[vehicles]") {
  const MulticopterModel m = Compile(MulticopterParams{});
  ReferenceSimulator sim(m, {0, 0, 10}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}, Eigen::VectorXd::Constant(4, 3000));
  const Eigen::VectorXd des = Eigen::VectorXd::Constant(4, 5000);
  double exact = 3000.0;
  const double decay = MotorDecay(20.0, 0.001);
  for (int k = 0; k < 200; ++k) {
    sim.Step(des, 0.001);
    exact = MotorStep(exact, 5000.0, decay);
  }
  CHECK(sim.rpm()[0] == Approx(exact).margin(1e-6));
  CHECK(exact == Approx(5000.0 - 2000.0 * std::exp(-20.0 * 0.2)).margin(1e-9));
  CHECK(ClampMotorCommand(m.params, 9000.0) == 7800.0);
  CHECK(ClampMotorCommand(m.params, -5.0) == 0.0);
}

TEST_CASE("linear drag acts against the air-relative velocity", "[vehicles]") {
  MulticopterParams p;
  p.drag_linear = {0.2, 0.2, 0.4};
  const MulticopterModel m = Compile(p);
  // Hovering thrust, no initial motion, wind of 3 m/s along +X_W: the vehicle is pushed along +X.
  ReferenceSimulator sim(m, {0, 0, 10}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {});
  for (int k = 0; k < 10000; ++k) sim.Step(Eigen::VectorXd::Constant(4, m.hover_rpm), 0.001, {3, 0, 0});
  // First-order approach to the wind speed with time constant m / d = 2.5 s.
  CHECK(sim.v_W().x() == Approx(3.0 * (1 - std::exp(-10.0 / 2.5))).margin(1e-3));
  CHECK(std::abs(sim.v_W().z()) < 1e-6);
}

TEST_CASE("rotor drag: the in-plane H-force at each hub and its moment, by hand for the plus frame", "[vehicles]") {
  MulticopterParams p;
  p.rotor_drag = 2.0e-6;
  p.hub_height = 0.03;
  const MulticopterModel m = Compile(p);
  const RigidBodyModel<double> rb = RigidBodyModel<double>::FromModel(m);
  Eigen::VectorXd rpm(4);
  rpm << 4000, 4500, 5000, 4200;
  const double k = p.rotor_drag, h = p.hub_height, l = p.arm_length;
  SECTION("translation along X_B: force against it, pitch moment h F_x, yaw moment from the rotor speeds") {
    const double vx = 3.0;
    const BodyWrench<double> w = RotorDragWrench<double>(rb, rpm, {vx, 0, 0}, {0, 0, 0});
    const double fx = -k * rpm.sum() * vx;
    CHECK(w.force_B.x() == Approx(fx));
    CHECK(w.force_B.y() == 0.0);
    CHECK(w.force_B.z() == 0.0);  // in the rotor plane
    CHECK(w.moment_B.x() == Approx(0.0).margin(1e-15));
    CHECK(w.moment_B.y() == Approx(h * fx));  // Z_B x F_x X_B = F_x Y_B, at height h
    // Rotors 2 (+Y) and 4 (-Y): p x F = (0, 0, -y F_x).
    CHECK(w.moment_B.z() == Approx(k * l * vx * (rpm[1] - rpm[3])));
  }
  SECTION("vertical air speed is along the rotor axis: no force") {
    const BodyWrench<double> w = RotorDragWrench<double>(rb, rpm, {0, 0, -4.0}, {0, 0, 0});
    CHECK(w.force_B.norm() == 0.0);
    CHECK(w.moment_B.norm() == 0.0);
  }
  SECTION("roll rate: the hubs move by w x h, damping the roll") {
    const double rate = 2.0;
    const BodyWrench<double> w = RotorDragWrench<double>(rb, rpm, {0, 0, 0}, {rate, 0, 0});
    // w x (x, y, h) = (0, -h p, y p): in plane (0, -h p, 0), so F_y = k w_i h p per rotor.
    CHECK(w.force_B.y() == Approx(k * rpm.sum() * h * rate));
    CHECK(w.moment_B.x() == Approx(-k * rpm.sum() * h * h * rate));  // (h Z_B) x F_y Y_B = -h F_y X_B
  }
  SECTION("without k_D the airframe wrench is exactly the rotor wrench plus linear drag") {
    RigidBodyModel<double> none = rb;
    none.rotor_drag = 0.0;
    none.drag_linear = {0.1, 0.2, 0.3};
    const Eigen::Vector3d v(1.0, -2.0, 0.5), w_B(0.3, -0.1, 0.7);
    const BodyWrench<double> a = AirframeWrench<double>(none, rpm, v, w_B);
    BodyWrench<double> b = RotorWrench<double>(none, rpm);
    b.force_B += DragForce<double>(none, v);
    CHECK(a.force_B == b.force_B);
    CHECK(a.moment_B == b.moment_B);
  }
}

TEST_CASE("rotor drag slows forward flight and pitches the vehicle up against it", "[vehicles]") {
  MulticopterParams p;
  p.rotor_drag = 5.0e-6;
  p.hub_height = 0.02;
  const MulticopterModel m = Compile(p);
  // Hover speeds, starting at 5 m/s along +X: the H-force decelerates at k_D sum(w) v / m.
  ReferenceSimulator sim(m, {0, 0, 10}, {5, 0, 0}, {0, 0, 0}, {0, 0, 0}, {});
  sim.Step(Eigen::VectorXd::Constant(4, m.hover_rpm), 0.001);
  const double decel = p.rotor_drag * 4 * m.hover_rpm * 5.0 / p.mass;
  CHECK((5.0 - sim.v_W().x()) / 0.001 == Approx(decel).epsilon(1e-3));
  for (int k = 0; k < 100; ++k) sim.Step(Eigen::VectorXd::Constant(4, m.hover_rpm), 0.001);
  CHECK(sim.w_B().y() < 0.0);  // moment h F_x with F_x < 0: nose up (negative pitch rate)
  // Wind equal to the flight velocity: no air speed, no rotor drag.
  ReferenceSimulator still(m, {0, 0, 10}, {5, 0, 0}, {0, 0, 0}, {0, 0, 0}, {});
  still.Step(Eigen::VectorXd::Constant(4, m.hover_rpm), 0.001, {5, 0, 0});
  CHECK(still.v_W().x() == Approx(5.0).margin(1e-12));
}
