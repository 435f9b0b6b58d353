// Vehicle files: the shipped ones load; bad ones get "file:line: key (value) rule".
#include <catch2/catch.hpp>

#include "common/input_error.h"
#include "scenarios/vehicle_file.h"

using namespace alight;

namespace {
const char* kGood = R"(name: test-quad
frame: plus
mass: 0.5
arm_length: 0.1
inertia: [3.0e-4, 3.0e-4, 6.0e-4]
k_thrust: 6.11e-8
k_moment: 1.5e-9
motor_gain: 20
rpm_min: 1200
rpm_max: 7800
)";

std::string Error(const std::string& text) {
  try {
    scenarios::ParseVehicle(text, "v.yaml");
  } catch (const common::InputError& e) {
    return e.what();
  }
  return "(no error)";
}

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  REQUIRE(at != std::string::npos);
  return s.replace(at, from.size(), to);
}
}  // namespace

TEST_CASE("the shipped vehicles load by name and by path", "[scenarios]") {
  const auto quad = scenarios::LoadVehicle("paper-quad");
  CHECK(quad.name == "paper-quad");
  CHECK(quad.frame == vehicles::FrameType::kPlus);
  CHECK(quad.k_thrust == 6.11e-8);
  CHECK(quad.k_moment == 1.5e-9);
  CHECK(quad.motor_gain == 20.0);
  CHECK(quad.arm_length == 0.1);
  CHECK(quad.inertia[0] == 3.0e-4);
  CHECK(quad.inertia[1] == 3.0e-4);
  const auto hexa = scenarios::LoadVehicleModel(std::string(ALIGHT_SOURCE_DIR) + "/vehicles/t810-hexa.yaml");
  CHECK(hexa->RotorCount() == 6);
  CHECK(hexa->params.mass > 3.5);
  CHECK(hexa->params.mass < 12.9);  // between Table I's empty and maximum take-off weights
}

TEST_CASE("a minimal vehicle file parses with controller defaults", "[scenarios]") {
  const auto p = scenarios::ParseVehicle(kGood, "v.yaml");
  CHECK(p.name == "test-quad");
  CHECK(p.drag_linear.isZero());
  CHECK(p.controller.roll.kp == vehicles::ControllerParams{}.roll.kp);
}

TEST_CASE("bad vehicle files name the file, the line, the key, the value and the rule", "[scenarios]") {
  CHECK(Error(Replace(kGood, "6.0e-4]", "-0.001]")) == "v.yaml:5: inertia[2] (-0.001) must be a finite value > 0");
  CHECK(Error(Replace(kGood, "mass: 0.5", "mass: heavy")) == "v.yaml:3: mass (heavy) must be a finite number");
  CHECK(Error(Replace(kGood, "mass: 0.5", "mass: 20")) ==
        "v.yaml:3: mass (20) needs a hover speed of 28333 rpm, not below rpm_max (7800)");
  CHECK(Error(Replace(kGood, "frame: plus", "frame: octo")) ==
        "v.yaml:2: frame (octo) must be one of plus, x, hexa_x, custom");
  CHECK(Error(Replace(kGood, "inertia: [3.0e-4, 3.0e-4, 6.0e-4]", "inertia: [3.0e-4, 3.0e-4]")) ==
        "v.yaml:5: inertia (a list of 2) must be a list of 3 numbers");
  CHECK_THAT(Error(std::string(kGood) + "colour: red\n"),
             Catch::StartsWith("v.yaml:11: colour (red) is not a known key (known: name, frame, mass"));
  CHECK(Error(Replace(kGood, "k_moment: 1.5e-9\n", "")) == "v.yaml:1: k_moment (missing) is required");
  CHECK_THAT(Error(std::string(kGood) + "drag: {linear: [0, 0, 0], quadratic: 1}\n"),
             Catch::StartsWith("v.yaml:11: drag.quadratic (1) is not a known key (known: linear)"));
  CHECK(Error(std::string(kGood) + "controller:\n  roll: {kp: -3}\n") ==
        "v.yaml:12: controller.roll.kp (-3) must be a finite value >= 0");
  CHECK_THAT(Error("name: [unclosed\n"), Catch::StartsWith("v.yaml:") && Catch::Contains("YAML syntax error"));
  CHECK(Error("- just\n- a list\n") == "v.yaml:1: document (a list of 2) must be a map of keys");
  CHECK(Error(Replace(kGood, "frame: plus", "frame: custom")) ==
        "v.yaml:2: rotors (missing) is required with frame: custom");
}

TEST_CASE("rotor drag and hub height are optional keys, written back only when set", "[scenarios]") {
  const auto plain = scenarios::ParseVehicle(kGood, "v.yaml");
  CHECK(plain.rotor_drag == 0.0);
  CHECK(plain.hub_height == 0.0);
  CHECK(scenarios::EmitVehicle(plain, "").find("rotor_drag") == std::string::npos);
  const auto with = scenarios::ParseVehicle(std::string(kGood) + "rotor_drag: 3.5e-6\nhub_height: 0.015\n", "v.yaml");
  CHECK(with.rotor_drag == 3.5e-6);
  CHECK(with.hub_height == 0.015);
  const auto again = scenarios::ParseVehicle(scenarios::EmitVehicle(with, ""), "again.yaml");
  CHECK(again.rotor_drag == with.rotor_drag);
  CHECK(again.hub_height == with.hub_height);
  CHECK(Error(std::string(kGood) + "rotor_drag: -1e-6\n") ==
        "v.yaml:11: rotor_drag (-1e-06) must be a finite value >= 0");
  CHECK(Error(std::string(kGood) + "hub_height: 0.5\n") ==
        "v.yaml:11: hub_height (0.5) must be a finite value within +-arm_length (0.1)");
}

TEST_CASE("a custom frame describes any rotor layout", "[scenarios]") {
  const std::string tri = Replace(kGood, "frame: plus", "frame: custom") +
                          "rotors:\n"
                          "  - {position: [0.1, 0.0, 0.0], spin: 1}\n"
                          "  - {position: [-0.05, 0.0866, 0.0], spin: -1}\n"
                          "  - {position: [-0.05, -0.0866, 0.0], spin: 1}\n";
  const auto p = scenarios::ParseVehicle(tri, "tri.yaml");
  CHECK(vehicles::Compile(p).RotorCount() == 3);
  CHECK(Error(Replace(tri, "spin: -1", "spin: 2")) == "v.yaml:13: rotors[1].spin (2) must be +1 or -1");
}

TEST_CASE("a missing vehicle file is named", "[scenarios]") {
  CHECK_THROWS_WITH(scenarios::LoadVehicle("no-such-vehicle"), Catch::StartsWith("no-such-vehicle: cannot open"));
}
