// Vehicle parameters: layouts, the mixer of equation (8), moments of equation (3), validation.
#include <catch2/catch.hpp>

#include <cmath>

#include "vehicles/flight_controller.h"
#include "vehicles/multicopter.h"
#include "vehicles/rigid_body.h"

using namespace alight::vehicles;

namespace {
MulticopterParams WithFrame(FrameType frame) {
  MulticopterParams p;
  p.frame = frame;
  if (frame == FrameType::kHexaX) p.mass = 0.75;  // same hover speed per rotor as the quad
  return p;
}
}  // namespace

TEST_CASE("hover speed is sqrt(m g / (n k_F))", "[vehicles]") {
  const MulticopterModel m = Compile(MulticopterParams{});
  CHECK(m.hover_rpm == Approx(std::sqrt(0.5 * 9.81 / (4 * 6.11e-8))));
  CHECK(m.hover_rpm == Approx(4479.9).margin(0.1));
}

TEST_CASE("the plus mixer is exactly the paper's equation (8)", "[vehicles]") {
  const MulticopterModel m = Compile(MulticopterParams{});
  Eigen::Matrix4d eq8;
  eq8 << 1, 0, -1, 1, 1, 1, 0, -1, 1, 0, 1, 1, 1, -1, 0, -1;
  CHECK(m.mixer == eq8);
}

TEST_CASE("plus-frame rotor moments are the paper's equation (3)", "[vehicles]") {
  const MulticopterModel m = Compile(MulticopterParams{});
  const auto rb = RigidBodyModel<double>::FromModel(m);
  const Eigen::Vector4d rpm(4100, 4700, 5200, 3900);
  const auto w = RotorWrench<double>(rb, rpm);
  const Eigen::Vector4d F = 6.11e-8 * rpm.cwiseProduct(rpm);
  const Eigen::Vector4d M = 1.5e-9 * rpm.cwiseProduct(rpm);
  CHECK(w.force_B.z() == Approx(F.sum()));
  CHECK(w.moment_B.x() == Approx(0.1 * (F[1] - F[3])));
  CHECK(w.moment_B.y() == Approx(0.1 * (F[2] - F[0])));
  CHECK(w.moment_B.z() == Approx(M[0] - M[1] + M[2] - M[3]));
}

TEST_CASE("each delta omega gives the moment of its own axis, for every frame", "[vehicles]") {
  for (FrameType frame : {FrameType::kPlus, FrameType::kX, FrameType::kHexaX}) {
    CAPTURE(FrameTypeName(frame));
    const MulticopterModel m = Compile(WithFrame(frame));
    const auto rb = RigidBodyModel<double>::FromModel(m);
    Eigen::VectorXd hover;
    Mix(m, MotorDeltas{}, &hover);
    const auto w0 = RotorWrench<double>(rb, hover);
    CHECK(w0.moment_B.norm() < 1e-12);
    for (int axis = 0; axis < 4; ++axis) {
      CAPTURE(axis);
      MotorDeltas d;
      (axis == 0 ? d.force : axis == 1 ? d.roll : axis == 2 ? d.pitch : d.yaw) = 50.0;
      Eigen::VectorXd rpm;
      Mix(m, d, &rpm);
      const auto w = RotorWrench<double>(rb, rpm);
      if (axis == 0) {
        CHECK(w.force_B.z() > w0.force_B.z());
        CHECK(w.moment_B.norm() < 1e-9);
        continue;
      }
      const int k = axis - 1;  // roll -> x, pitch -> y, yaw -> z
      CHECK(w.moment_B[k] > 0.0);
      // Thrust goes with w^2, so a delta leaks into the other axes at second order only.
      for (int j = 0; j < 3; ++j)
        if (j != k) CHECK(std::abs(w.moment_B[j]) < 0.01 * std::abs(w.moment_B[k]));
    }
  }
}

TEST_CASE("named layouts put rotors at arm length with alternating spin", "[vehicles]") {
  for (FrameType frame : {FrameType::kPlus, FrameType::kX, FrameType::kHexaX}) {
    const auto rotors = RotorLayout(WithFrame(frame));
    int spin_sum = 0;
    for (const auto& r : rotors) {
      CHECK(r.p_B.norm() == Approx(0.1));
      spin_sum += r.spin;
    }
    CHECK(spin_sum == 0);
  }
  const auto x = RotorLayout(WithFrame(FrameType::kX));
  CHECK(x[0].p_B.x() == Approx(0.1 / std::sqrt(2.0)));
  CHECK(x[0].p_B.y() == Approx(0.1 / std::sqrt(2.0)));
  CHECK(RotorLayout(WithFrame(FrameType::kHexaX)).size() == 6);
}

TEST_CASE("validation names the field, the value and the rule", "[vehicles]") {
  MulticopterParams p;
  CHECK_FALSE(Validate(p).has_value());

  p.inertia[2] = -0.001;
  REQUIRE(Validate(p).has_value());
  CHECK(Validate(p)->Message() == "inertia[2] (-0.001) must be a finite value > 0");

  p = {};
  p.inertia = {3e-4, 3e-4, 9e-4};
  CHECK(Validate(p)->field == "inertia[2]");
  CHECK_THAT(Validate(p)->rule, Catch::Contains("sum of the other two"));

  p = {};
  p.mass = 20.0;
  CHECK_THAT(Validate(p)->Message(), Catch::StartsWith("mass (20) needs a hover speed of"));

  p = {};
  p.rpm_min = 9000;
  CHECK(Validate(p)->Message() == "rpm_min (9000) must be < rpm_max (7800)");

  p = {};
  p.controller.roll.kd = std::nan("");
  CHECK(Validate(p)->field == "controller.roll.kd");

  p = {};
  p.frame = FrameType::kCustom;
  CHECK(Validate(p)->field == "rotors");
  CHECK_THROWS_WITH(Compile(p), Catch::Contains("custom frame needs at least 3"));
}
