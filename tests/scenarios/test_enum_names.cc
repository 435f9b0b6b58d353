// Enum-name tables: the facility itself, and every table of the engine, vehicles and the scenario file
// read both ways, through the file as well.
#include <catch2/catch.hpp>

#include "common/input_error.h"
#include "engine/episode.h"
#include "scenarios/scenario_file.h"
#include "scenarios/scenario_names.h"
#include "tests/common/enum_round_trip.h"
#include "vehicles/multicopter.h"

using namespace alight;

namespace {

enum class Colour { kRed, kGreen, kBlue };
constexpr auto kColourNames =
    std::to_array<common::EnumName<Colour>>({{Colour::kRed, "red", "warm"},
                                             {Colour::kGreen, "green"},
                                             {.value = Colour::kGreen, .name = "verde", .alias = true},
                                             {Colour::kBlue, "blue"}});

engine::Scenario Parse(const std::string& text) {
  const auto spec = scenarios::ParseScenarioSpec(text, "s.yaml", ".");
  return scenarios::ParseScenario(scenarios::Sample(spec, spec.seed, 0));
}

const std::string kMinimal = "name: n\nuavs: [{vehicle: paper-quad}]\n";

}  // namespace

TEST_CASE("an enum-name table reads both ways and lists its names for messages", "[common][enum_names]") {
  static_assert(common::NameOf(kColourNames, Colour::kBlue) == "blue");
  static_assert(*common::FromName(kColourNames, "red") == Colour::kRed);
  CHECK(common::NameOf(kColourNames, Colour::kGreen) == "green");  // not its alias
  CHECK(common::FromName(kColourNames, "verde") == Colour::kGreen);
  CHECK_FALSE(common::FromName(kColourNames, "Red").has_value());
  CHECK_FALSE(common::FromName(kColourNames, "").has_value());
  CHECK(common::NameOf(kColourNames, static_cast<Colour>(7)) == "?");
  CHECK(common::AllowedNames(kColourNames) == "red (warm), green or blue");
  CHECK(common::ListedNames(kColourNames) == "red (warm), green, blue");
  constexpr std::array<std::string_view, 3> kPlain{"a", "b", "c"};
  CHECK(common::AllowedNames(kPlain) == "a, b or c");
  CHECK(common::ListedNames(kPlain) == "a, b, c");
  constexpr std::array<std::string_view, 1> kOne{"only"};
  CHECK(common::AllowedNames(kOne) == "only");
  testing::CheckRoundTrip(kColourNames);
}

TEST_CASE("every engine, vehicle and scenario-file enum name parses back to its value", "[scenarios][enum_names]") {
  testing::CheckRoundTrip(engine::kEndReasonNames);
  testing::CheckRoundTrip(engine::kTaskObservationNames);
  testing::CheckRoundTrip(vehicles::kFrameTypeNames);
  testing::CheckRoundTrip(scenarios::kCarrierTypeNames);
  testing::CheckRoundTrip(scenarios::kPathKindNames);
  testing::CheckRoundTrip(scenarios::kSpeedProfileNames);
  testing::CheckRoundTrip(scenarios::kWindProfileNames);
  testing::CheckRoundTrip(scenarios::kTurbulenceSeverityNames);
  CHECK(engine::EndReasonName(engine::EndReason::kTargetLost) == "target_lost");
  CHECK(vehicles::ParseFrameType("hexa_x") == vehicles::FrameType::kHexaX);
  CHECK(vehicles::FrameTypeName(vehicles::FrameType::kX) == "x");
  for (const auto& d : engine::kMarkerDictionaries) CHECK(engine::MaxMarkerId(d) > 0);
  CHECK(engine::MaxMarkerId("DICT_6X6_250") == 249);
  CHECK(engine::MaxMarkerId("DICT_4X4_1000") == -1);
}

TEST_CASE("each name the scenario file offers reaches its engine value", "[scenarios][enum_names]") {
  for (const auto& [value, name, note, alias] : engine::kTaskObservationNames)
    CHECK(Parse(kMinimal + "carrier: {type: pad}\ntask: {observation: " + std::string(name) + "}\n")
              .episode_spec.observation == value);
  for (const auto& [value, name, note, alias] : scenarios::kTurbulenceSeverityNames) {
    const std::string w20 = value == engine::TurbulenceSeverity::kCustom ? ", w20: 5" : "";
    CHECK(Parse(kMinimal + "carrier: {type: pad}\nwind: {turbulence: {severity: " + std::string(name) + w20 + "}}\n")
              .wind.turbulence.severity == value);
  }
  for (const auto& [value, name, note, alias] : scenarios::kWindProfileNames)
    CHECK(Parse(kMinimal + "carrier: {type: pad}\nwind: {mean: {profile: " + std::string(name) + "}}\n")
              .wind.mean.profile == value);
  for (const auto& [value, name, note, alias] : scenarios::kSpeedProfileNames) {
    const std::string speed = "{profile: " + std::string(name) + ", speed: 5, target_speed: 5}";
    CHECK(Parse(kMinimal + "carrier: {type: truck, truck: {speed: " + speed + "}}\n").carrier.truck.speed.kind ==
          value);
  }
  const std::string arc = "carrier: {type: truck, truck: {path: {type: arc}}}\n";
  CHECK(Parse(kMinimal + arc).carrier.truck.path.kind == vehicles::PathParams::Kind::kArc);
  CHECK(Parse(kMinimal + "carrier: {type: moving_pad, velocity: [1, 0]}\n").carrier.kind ==
        engine::CarrierSpec::Kind::kPad);
  CHECK(Parse(kMinimal + "carrier: {type: boat}\n").carrier.kind == engine::CarrierSpec::Kind::kBoat);
}

TEST_CASE("a scenario built in C++ is checked by the rules of the file", "[scenarios][validate]") {
  engine::Scenario s = Parse(kMinimal + "carrier: {type: pad}\n");
  REQUIRE_FALSE(engine::Validate(s).has_value());
  s.wind.mean.speed = -2.0;
  REQUIRE(engine::Validate(s).has_value());
  CHECK(engine::Validate(s)->field == "wind.mean.speed");
  CHECK(engine::Validate(s)->Message() == "wind.mean.speed (-2) must be in [0, 40]");
  CHECK_THROWS_WITH(engine::Episode(s), "wind.mean.speed (-2) must be in [0, 40]");
  s.wind.mean.speed = 3.0;
  s.episode_spec.success_radius = 0.0;
  CHECK(engine::Validate(s)->Message() == "task.success.radius (0) must be in (0.01, 100]");
  s.episode_spec.success_radius = 0.5;
  s.camera.cx = 1e4;
  CHECK(engine::Validate(s)->field == "camera.intrinsics.cx");
  s.camera.cx = 319.5;
  s.carrier.pad.markers[0].id = 50;
  CHECK(engine::Validate(s)->Message() == "carrier.pad.marker.id (50) must be an integer in [0, 49]");
  s.carrier.pad.markers[0].id = 0;
  s.uavs.push_back(s.uavs[0]);
  CHECK_THAT(engine::Validate(s)->Message(), Catch::StartsWith("uavs[1].position (0, 0, 10) is within"));
  s.uavs[1].position.x() = 5.0;
  s.sensors.rangefinder.min_range = 50.0;
  CHECK(engine::Validate(s)->field == "sensors.rangefinder.min_range");
  s.sensors.rangefinder.min_range = 0.1;
  s.carrier.kind = engine::CarrierSpec::Kind::kTruck;
  s.carrier.truck.speed.accel = 0.0;
  CHECK(engine::Validate(s)->Message() == "carrier.truck.speed.accel (0) must be in (0, 20]");
}

TEST_CASE("a rule moved into the engine still shows the value as the file wrote it", "[scenarios][validate]") {
  auto error = [](const std::string& text) {
    try {
      Parse(text);
    } catch (const common::InputError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  CHECK(error(kMinimal + "carrier: {type: pad}\nwind: {mean: {speed: -1.50}}\n") ==
        "s.yaml:4: wind.mean.speed (-1.50) must be in [0, 40]");
  CHECK(error(kMinimal + "carrier: {type: pad}\ncamera: {resolution: [1e12, 480]}\n") ==
        "s.yaml:4: camera.resolution[0] (1e12) must be in [16, 8192]");
  CHECK(error(kMinimal + "carrier: {type: pad}\ncamera: {resolution: [16.5, 480]}\n") ==
        "s.yaml:4: camera.resolution (a list of 2) must be whole pixels");
  CHECK(error(kMinimal + "carrier: {type: pad}\nwind: {random_gusts: {amplitude: [3, 1]}}\n") ==
        "s.yaml:4: wind.random_gusts.amplitude (a list of 2) needs low <= high");
  // A rule on how values relate shows the number as formatted, as it always did.
  CHECK(error(kMinimal + "carrier: {type: pad}\nsensors: {rangefinder: {min_range: 5.0, max_range: 5}}\n") ==
        "s.yaml:4: sensors.rangefinder.min_range (5) must be < max_range");
  CHECK(error(kMinimal + "carrier: {type: zeppelin}\n") ==
        "s.yaml:3: carrier.type (zeppelin) must be one of pad, moving_pad, truck, boat");
  CHECK(error(kMinimal + "carrier: {deck: {size: [3, 3]}}\n") ==
        "s.yaml:3: carrier.type (missing) is required (pad, moving_pad, truck or boat)");
}
