// Each cost functor's automatic derivatives against numeric ones (ceres::GradientChecker), and its
// residual against a hand computation.
#include <memory>

#include <ceres/gradient_checker.h>

#include "calibration/cost_functors.h"
#include "calibration/rotor_drag_terms.h"
#include "tests/calibration/gradient_check.h"

// glog (through Ceres) defines CHECK too: Catch's must win in this file.
#undef CHECK
#include <catch2/catch.hpp>

using namespace alight;
using calibration::AngularAccelerationResidual;
using calibration::MotorWindowResidual;
using calibration::SpecificForceResidual;
using calibration::TiedMotorWindowResidual;

namespace {

// The checker's Ridders extrapolation starts at a 1 % step, too coarse for a 20-step motor window
// (central differences from 1e-3 to 1e-9 all agree with the Jets); start it small.
bool Check(ceres::CostFunction* cost, std::vector<double> x, std::string* why) {
  return alight_test::GradientCheck(cost, std::move(x), 1e-6, why);
}

}  // namespace

namespace {
// Rotor drag terms of a plus quad at 4 m/s forward, 0.5 rad/s of roll (through the vehicle's equations).
calibration::RotorDragTerms SomeRotorDrag() {
  const auto rb = vehicles::RigidBodyModel<double>::FromModel(vehicles::Compile(vehicles::MulticopterParams{}));
  Eigen::VectorXd rpm(4);
  rpm << 4000, 4600, 4300, 4100;
  return calibration::RotorDragTermsOf(rb, rpm, {4.0, -1.0, 0.3}, {0.5, -0.2, 0.1});
}
}  // namespace

TEST_CASE("the rotor drag terms rebuild the vehicle's rotor drag at any k_D and hub height", "[calibration]") {
  auto rb = vehicles::RigidBodyModel<double>::FromModel(vehicles::Compile(vehicles::MulticopterParams{}));
  Eigen::VectorXd rpm(4);
  rpm << 4000, 4600, 4300, 4100;
  const Eigen::Vector3d v(4.0, -1.0, 0.3), w(0.5, -0.2, 0.1);
  const calibration::RotorDragTerms t = calibration::RotorDragTermsOf(rb, rpm, v, w);
  for (const auto& [k, h] : {std::pair{3e-6, 0.02}, std::pair{1e-5, -0.04}, std::pair{5e-7, 0.0}}) {
    rb.rotor_drag = k;
    rb.hub_height = h;
    const vehicles::BodyWrench<double> direct = vehicles::RotorDragWrench<double>(rb, rpm, v, w);
    double f[3] = {0, 0, 0}, m[3] = {0, 0, 0};
    calibration::AddRotorDrag(t, k, h, f, m);
    CHECK((Eigen::Vector3d(f[0], f[1], f[2]) - direct.force_B).norm() < 1e-12 * direct.force_B.norm());
    CHECK((Eigen::Vector3d(m[0], m[1], m[2]) - direct.moment_B).norm() < 1e-12 * direct.moment_B.norm() + 1e-18);
  }
}

TEST_CASE("the specific-force functor's derivatives check", "[calibration]") {
  std::string why;
  const std::array<double, 7> scales = {6e-8, 0.5, 0.05, 0.05, 0.05, 3e-6, 0.02};
  auto* cost = SpecificForceResidual::Create(4 * 4500.0 * 4500.0, {1.0, -2.0, 0.5}, SomeRotorDrag(), {0.1, 0.2, 9.9},
                                             0.05, scales);
  double r[3];
  std::vector<double> x = {1.02, 1.0, 0.3, 0.7, 1.1, 0.0, 1.0};  // rotor drag 0: the residual of the hand formula
  std::vector<const double*> p;
  for (double& v : x) p.push_back(&v);
  cost->Evaluate(p.data(), r, nullptr);
  const double fz = (1.02 * 6e-8 * 4 * 4500.0 * 4500.0 - 1.1 * 0.05 * 0.5) / 0.5;
  CHECK(r[2] == Approx((9.9 - fz) / 0.05));
  x[5] = 0.8;  // and with rotor drag, for the derivatives
  const bool ok = Check(cost, x, &why);
  INFO(why);
  CHECK(ok);
}

TEST_CASE("the angular-acceleration functor's derivatives check", "[calibration]") {
  std::string why;
  const std::array<double, 7> scales = {6e-8, 1.5e-9, 3e-4, 3e-4, 6e-4, 3e-6, 0.02};
  auto* cost = AngularAccelerationResidual::Create({1e4, -2e4, 0.0}, {0.0, 0.0, 3e5}, SomeRotorDrag(), {0.4, -0.3, 0.2},
                                                   {2.0, -3.0, 1.0}, 0.5, scales);
  const bool ok = Check(cost, {1.1, 0.9, 1.05, 0.95, 1.2, 0.8, 1.3}, &why);
  INFO(why);
  CHECK(ok);
}

TEST_CASE("the motor-window functors' derivatives check, with the delay between samples", "[calibration]") {
  std::vector<Eigen::VectorXd> u, w;
  for (int j = 0; j < 30; ++j)
    u.push_back(Eigen::Vector2d(0.6 + 0.05 * std::sin(0.3 * j),
                                0.3 + 0.03 * std::cos(0.2 * j)));  // no crossing of command and speed: one gain each
  for (int j = 0; j < 21; ++j) w.push_back(Eigen::Vector2d(4000.0 + 10.0 * j, 3500.0 - 5.0 * j));
  const std::array<double, 6> scales = {20.0, 20.0, 0.01, 100.0, 8000.0, 500.0};
  std::string why;
  // delay 3.4 ms at 1 ms samples: m = 3, f = 0.4 (away from the kinks at whole samples)
  bool ok = Check(MotorWindowResidual::Create(u, w, 9, 0.001, 10.0, scales), {1.0, 0.7, 0.34, 1.0, 1.0, 0.5}, &why);
  INFO(why);
  CHECK(ok);
  ok = Check(TiedMotorWindowResidual::Create(u, w, 9, 0.001, 10.0, scales), {1.0, 0.34, 1.0, 1.0, 0.5}, &why);
  INFO(why);
  CHECK(ok);
}

TEST_CASE("a motor window with no delay is the exact motor step", "[calibration]") {
  std::vector<Eigen::VectorXd> u(5, Eigen::VectorXd::Constant(1, 5000.0)), w;
  double rpm = 4000.0;
  for (int j = 0; j < 3; ++j) {
    w.push_back(Eigen::VectorXd::Constant(1, rpm));
    rpm = vehicles::MotorStep(rpm, 5000.0, std::exp(-20.0 * 0.001));
  }
  std::unique_ptr<ceres::CostFunction> cost(
      TiedMotorWindowResidual::Create(u, w, 2, 0.001, 1.0, {20.0, 20.0, 0.01, 1.0, 1.0, 1.0}));
  double x[5] = {1.0, 0.0, 0.0, 1.0, 0.0};
  const double* p[5] = {&x[0], &x[1], &x[2], &x[3], &x[4]};
  double r[2];
  cost->Evaluate(p, r, nullptr);
  CHECK(r[0] == Approx(0.0).margin(1e-9));
  CHECK(r[1] == Approx(0.0).margin(1e-9));
}

TEST_CASE("a functor whose residual is not finite says so instead of handing it to Ceres", "[calibration]") {
  const std::array<double, 7> scales = {6e-8, 1.5e-9, 3e-4, 3e-4, 6e-4, 3e-6, 0.02};
  std::unique_ptr<ceres::CostFunction> cost(AngularAccelerationResidual::Create(
      {1e4, -2e4, 0.0}, {0.0, 0.0, 3e5}, SomeRotorDrag(), {0.4, -0.3, 0.2}, {2.0, -3.0, 1.0}, 0.5, scales));
  std::vector<double> x = {1.1, 0.9, 0.0, 0.95, 1.2, 0.8, 1.3};  // inertia_x 0: a division by zero
  std::vector<const double*> p;
  for (double& v : x) p.push_back(&v);
  double r[3], j[3 * 7];
  double* jac[7];
  for (int b = 0; b < 7; ++b) jac[b] = j + 3 * b;
  CHECK_FALSE(cost->Evaluate(p.data(), r, nullptr));
  CHECK_FALSE(cost->Evaluate(p.data(), r, jac));
  x[2] = 1.05;
  CHECK(cost->Evaluate(p.data(), r, jac));
}
