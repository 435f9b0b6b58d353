// The scenario file's keys: values into engine::Scenario, and messages for every kind of mistake.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "common/input_error.h"
#include "scenarios/scenario_file.h"

using namespace alight;

namespace {

const std::string kMinimal = R"(name: minimal
uavs:
  - vehicle: paper-quad
carrier:
  type: pad
)";

engine::Scenario Parse(const std::string& text, std::uint64_t episode = 0) {
  const auto spec = scenarios::ParseScenarioSpec(text, "s.yaml", ".");
  return scenarios::ParseScenario(scenarios::Sample(spec, spec.seed, episode));
}

std::string Error(const std::string& text) {
  try {
    const auto spec = scenarios::ParseScenarioSpec(text, "s.yaml", ".");
    scenarios::CheckScenario(spec, 4);
  } catch (const common::InputError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST_CASE("a minimal scenario takes the documented defaults", "[scenarios][file]") {
  const engine::Scenario s = Parse(kMinimal);
  CHECK(s.name == "minimal");
  REQUIRE(s.uavs.size() == 1);
  CHECK(s.uavs[0].model->params.name == "paper-quad");
  CHECK(s.uavs[0].position == Eigen::Vector3d(0, 0, 10));
  CHECK(s.carrier.kind == engine::CarrierSpec::Kind::kPad);
  CHECK(s.carrier.deck_thickness == 0.02);
  CHECK(s.camera.width == 640);
  CHECK(s.camera.fx == Approx(320.0 / std::tan(39.0 * std::numbers::pi / 180.0)));
  CHECK(s.camera.cx == 319.5);
  CHECK(s.episode_spec.pilot_rate == 20.0);
  CHECK(s.episode_spec.descent_rate == 0.5);
  CHECK(s.wind.turbulence.severity == engine::TurbulenceSeverity::kNone);
}

TEST_CASE("every section reaches its engine struct", "[scenarios][file]") {
  const engine::Scenario s = Parse(kMinimal + R"(  deck: {size: [3, 2], thickness: 0.05}
  pad: {size: 1.2, offset: [0.5, 0], marker: {dictionary: DICT_5X5_100, id: 42, size: 1.0}}
  position: [1, 2, 0]
  yaw_deg: 30
wind:
  mean: {speed: 6, direction_deg: 45, profile: power_law, reference_height: 10, exponent: 0.2}
  turbulence: {severity: custom, w20: 9.5, airspeed_floor: 2}
  gusts: [{start: 3, duration: 1.5, amplitude: [1, 2, -0.5]}]
  random_gusts: {rate: 0.2, amplitude: [0.5, 2], duration: [1, 3], vertical_fraction: 0.1}
appearance: {ground: water, light: 0.6, sun_direction: [0.2, 0.1, 1], haze: 0.2, glare: 0.1, image_noise: 3, blur: 0.8}
camera:
  resolution: [320, 240]
  intrinsics: {fx: 300, fy: 310, cx: 160, cy: 120}
  distortion: [-0.1, 0.01, 0, 0, 0]
  rate: 60
  latency: 0.12
  pixel_noise: 1.5
  dropout: 0.05
sensors:
  rangefinder: {min_range: 0.1, max_range: 30, noise: 0.03}
  velocity_noise: 0.1
  rate_noise: 0.02
task:
  time_limit: 25
  descent_rate: 0.8
  pilot_rate: 10
  max_tilt_deg: 15
  end_on_target_lost: false
  blind_height: 1.5
  observation: extended
  success: {radius: 0.3, max_vertical_speed: 0.8, max_horizontal_speed: 0.6, max_tilt_deg: 10}
)");
  CHECK(s.carrier.deck_size == Eigen::Vector2d(3, 2));
  CHECK(s.carrier.pad.markers.at(0).id == 42);
  CHECK(s.carrier.pad.dictionary == "DICT_5X5_100");
  CHECK(s.carrier.pad_motion.yaw_deg == 30);
  CHECK(s.wind.mean.profile == engine::MeanWindParams::Profile::kPowerLaw);
  CHECK(s.wind.turbulence.w20 == 9.5);
  REQUIRE(s.wind.gusts.size() == 1);
  CHECK(s.wind.gusts[0].amplitude_W == Eigen::Vector3d(1, 2, -0.5));
  CHECK(s.wind.random_gusts.duration_max == 3);
  CHECK(s.camera.fy == 310);
  CHECK(s.appearance.ground == "water");
  CHECK(s.appearance.light == 0.6);
  CHECK(s.appearance.blur == 0.8);
  CHECK(s.camera.distortion[0] == -0.1);
  CHECK(s.camera.latency == 0.12);
  CHECK(s.sensors.rangefinder.max_range == 30);
  CHECK(s.episode_spec.observation == engine::TaskObservation::kExtended);
  CHECK_FALSE(s.episode_spec.end_on_target_lost);
  CHECK(s.episode_spec.success_radius == 0.3);
}

TEST_CASE("scenario mistakes name file, line, key, value and rule", "[scenarios][file]") {
  CHECK(Error(kMinimal + "  colour: red\n") ==
        "s.yaml:6: carrier.colour (red) is not a known key (known: type, deck, pad, position, yaw_deg, velocity, "
        "truck, boat)");
  CHECK(Error(kMinimal + "  velocity: [1, 0]\n") ==
        "s.yaml:6: carrier.velocity (a list of 2) is not used by carrier type pad");
  CHECK(Error("name: x\nuavs: []\ncarrier: {type: pad}\n") ==
        "s.yaml:2: uavs (a list of 0) must be a list of 1 to 64 UAVs");
  CHECK(Error("name: x\nuavs:\n  - vehicle: nope-copter\ncarrier: {type: pad}\n") ==
        "s.yaml:3: uavs[0].vehicle (nope-copter) is neither a vehicle file nor a shipped vehicle (paper-quad, "
        "t810-hexa)");
  CHECK(Error("name: x\nuavs:\n  - {vehicle: paper-quad, position: [0, 0, -1]}\ncarrier: {type: pad}\n") ==
        "s.yaml:3: uavs[0].position[2] (-1) must be > 0 (height above the pad)");
  CHECK(Error(kMinimal + "appearance: {ground: lava}\n") ==
        "s.yaml:6: appearance.ground (lava) must be one of grass, asphalt, water");
  CHECK(Error(kMinimal + "camera: {rate: fast}\n") == "s.yaml:6: camera.rate (fast) must be a finite number");
  CHECK(Error(kMinimal + "camera: {dropout: 1.5}\n") == "s.yaml:6: camera.dropout (1.5) must be in [0, 1]");
  CHECK(Error(kMinimal + "task: {end_on_target_lost: maybe}\n") ==
        "s.yaml:6: task.end_on_target_lost (maybe) must be true or false");
  CHECK(Error(kMinimal + "wind: {turbulence: {severity: hurricane}}\n") ==
        "s.yaml:6: wind.turbulence.severity (hurricane) must be one of none, light, moderate, severe, custom");
  CHECK(Error(kMinimal + "wind: {turbulence: {severity: light, w20: 3}}\n") ==
        "s.yaml:6: wind.turbulence.w20 (3) needs severity: custom");
  CHECK(Error("name: x\nuavs: [{vehicle: paper-quad}]\ncarrier: {type: truck, truck: {path: {type: polyline, "
              "waypoints: [[0, 0]]}}}\n") ==
        "s.yaml:3: carrier.truck.path.waypoints (1 points) a polyline needs at least 2");
  CHECK(Error("name: x\nuavs: [{vehicle: paper-quad}]\ncarrier: {type: boat, boat: {sea: {state: 9}}}\n") ==
        "s.yaml:3: carrier.boat.sea.state (9) must be a WMO sea state code in [1, 7]");
  CHECK(Error(kMinimal + "  pad: {size: 3}\n") == "s.yaml:6: carrier.pad (size 3) must fit on the deck (2 x 2 m)");
  CHECK(Error("uavs: [{vehicle: paper-quad}]\ncarrier: {type: pad}\n") == "s.yaml:1: name (missing) is required");
}

TEST_CASE("a pad of several markers: nested or apart, one line for a bad layout", "[scenarios][file]") {
  const engine::Scenario s = Parse(kMinimal +
                                   "  pad: {size: 1, dictionary: DICT_4X4_50, markers: [{id: 10, size: 0.8}, "
                                   "{id: 20, size: 0.08, offset: [0, 0]}]}\n");
  REQUIRE(s.carrier.pad.markers.size() == 2);
  CHECK(s.carrier.pad.markers[1].id == 20);
  CHECK(s.carrier.pad.SmallestMarker() == 0.08);
  CHECK(s.carrier.pad.MarkerCorners(0)[0] == Eigen::Vector2d(-0.4, 0.4));
  // A single `marker:` keeps loading as before: one centred marker.
  const engine::Scenario one = Parse(kMinimal + "  pad: {size: 1, marker: {id: 3, size: 0.7}}\n");
  REQUIRE(one.carrier.pad.markers.size() == 1);
  CHECK(one.carrier.pad.markers[0].size == 0.7);
  CHECK(Error(kMinimal + "  pad: {size: 1, markers: [{id: 1, size: 0.4, offset: [0.1, 0]}, {id: 2, size: 0.3, "
                         "offset: [-0.1, 0]}]}\n") ==
        "s.yaml:6: carrier.pad.markers[1] (size 0.3 at [-0.1, 0]) overlaps marker 1: markers must lie apart (with a "
        "one-cell quiet zone each) or nested, the smaller with its quiet zone inside the larger's black border");
  CHECK(Error(kMinimal + "  pad: {size: 1, markers: [{id: 1, size: 0.3}, {id: 1, size: 0.03}]}\n") ==
        "s.yaml:6: carrier.pad.markers[1].id (1) must differ from the other markers' ids");
  CHECK(Error(kMinimal + "  pad: {size: 1, markers: [{id: 1, size: 0.3, offset: [0.4, 0]}]}\n") ==
        "s.yaml:6: carrier.pad.marker (size 0.3 at [0.4, 0]) must lie inside the pad's white field (0.58 m square "
        "inside the ring)");
  CHECK_THAT(Error(kMinimal + "  pad: {size: 1, marker: {id: 1}, markers: [{id: 2, size: 0.3}]}\n"),
             Catch::Contains("give either marker (one) or dictionary and markers (a layout), not both"));
  CHECK(Error(kMinimal + "  pad: {size: 1, markers: [{size: 0.3}]}\n") ==
        "s.yaml:6: carrier.pad.markers[0].id (missing) every marker needs its id");
}

TEST_CASE("an extending file switches its parent's alternatives: intrinsics, one marker, the carrier type",
          "[scenarios][file][extends]") {
  // Over a shipped file (a truck with a nested pad, a camera from its field of view), a file that gives
  // the other alternative means to switch, not to give both (docs/scenario-format.md, "Extends").
  const std::string library = std::string(ALIGHT_SOURCE_DIR) + "/scenarios/library";
  auto load = [&](const std::string& body) {
    const auto spec = scenarios::ParseScenarioSpec("extends: truck_straight.yaml\nname: x\n" + body, "x.yaml", library);
    return scenarios::ParseScenario(scenarios::Sample(spec, spec.seed, 0));
  };
  const engine::Scenario truck = load("");
  REQUIRE(truck.carrier.pad.markers.size() == 2);
  const engine::Scenario k = load("camera: {intrinsics: {fx: 400, fy: 410, cx: 320, cy: 240}}\n");
  CHECK(k.camera.fx == 400);
  CHECK(k.camera.fy == 410);
  CHECK(load("camera: {fov_deg: 60}\n").camera.fx == Approx(320 / std::tan(std::numbers::pi / 6)));
  const engine::Scenario one = load("carrier: {pad: {marker: {id: 3, size: 1.0}}}\n");
  REQUIRE(one.carrier.pad.markers.size() == 1);
  CHECK(one.carrier.pad.markers[0].id == 3);
  CHECK(one.carrier.pad.size == 1.5);  // the parent's pad size stays
  // Another carrier type drops the parent's deck, motion and type blocks; the pad stays.
  const engine::Scenario boat =
      load("carrier: {type: boat, boat: {speed: 1, heading_deg: 0, deck_height: 2, sea: {state: 3}}}\n");
  CHECK(boat.carrier.kind == engine::CarrierSpec::Kind::kBoat);
  CHECK(boat.carrier.deck_size == Eigen::Vector2d(8.0, 6.0));
  CHECK(boat.carrier.pad.markers.size() == 2);
  const engine::Scenario pad = load("carrier: {type: moving_pad, velocity: [1, 0]}\n");
  CHECK(pad.carrier.kind == engine::CarrierSpec::Kind::kPad);
  CHECK(pad.carrier.pad_motion.velocity == Eigen::Vector2d(1, 0));
  // The same type keeps merging key by key; both alternatives in one file are still refused.
  const engine::Scenario faster = load("carrier: {type: truck, truck: {speed: {speed: 7}}}\n");
  CHECK(faster.carrier.truck.speed.speed == 7);
  CHECK(faster.carrier.truck.vibration.heave_amplitude == truck.carrier.truck.vibration.heave_amplitude);
  CHECK(faster.carrier.deck_size == truck.carrier.deck_size);
  CHECK_THROWS_WITH(load("carrier: {pad: {marker: {id: 3}, markers: [{id: 4, size: 0.5}]}}\n"),
                    Catch::Contains("give either marker (one) or dictionary and markers (a layout), not both"));
  // A deck given with the new type replaces the parent's whole: the boat's default thickness, not the truck's.
  const engine::Scenario decked = load(
      "carrier: {type: boat, deck: {size: [9, 7]}, boat: {speed: 1, heading_deg: 0, deck_height: 2, sea: {state: "
      "3}}}\n");
  CHECK(decked.carrier.deck_size == Eigen::Vector2d(9.0, 7.0));
  CHECK(decked.carrier.deck_thickness == boat.carrier.deck_thickness);
  CHECK(decked.carrier.deck_thickness != truck.carrier.deck_thickness);
  // The origins of what was replaced go with it: a mistake in the new list names this file's line, not
  // the parent's entry it replaced (truck_straight.yaml's markers[0]).
  CHECK_THROWS_WITH(load("carrier: {pad: {markers: [{size: 0.5}]}}\n"),
                    Catch::StartsWith("x.yaml:3: carrier.pad.markers[0].id (missing)"));
}

TEST_CASE("the camera's tracker error model: the shipped fit, none, or given", "[scenarios][file]") {
  CHECK(Parse(kMinimal).camera.tracker_error.base_px == engine::ShippedTrackerError().base_px);
  CHECK_FALSE(Parse(kMinimal + "camera: {tracker_error: none}\n").camera.tracker_error.enabled);
  const engine::Scenario s = Parse(kMinimal + "camera: {tracker_error: {base_px: 0.3, miss_rate: [0.5, 0.1, 0, 0]}}\n");
  CHECK(s.camera.tracker_error.base_px == 0.3);
  CHECK(s.camera.tracker_error.MissRate(12.5) == 0.5);
  CHECK(Error(kMinimal + "camera: {tracker_error: {miss_rate: [2, 0, 0, 0]}}\n") ==
        "s.yaml:6: camera.tracker_error.miss_rate[0] (2) must be in [0, 1]");
}

TEST_CASE("a drawn value that breaks a rule says what it was drawn from", "[scenarios][file]") {
  // The high corner of the range breaks camera.dropout's [0, 1]: check finds it.
  CHECK(Error(kMinimal + "camera:\n  dropout: {uniform: [0.5, 1.5]}\n") ==
        "s.yaml:7: camera.dropout (1.5, drawn from uniform [0.5, 1.5]) must be in [0, 1]");
  // A choice that holds a bad option is found by the per-option corners.
  CHECK_THAT(
      Error(kMinimal + "task:\n  observation: {choice: [paper, pixels]}\n"),
      Catch::StartsWith("s.yaml:7: task.observation (pixels, drawn from choice of 2) must be one of paper, extended"));
}

TEST_CASE("check reports its counts for a valid spec", "[scenarios][file]") {
  const auto spec = scenarios::ParseScenarioSpec(
      kMinimal + "camera: {latency: {uniform: [0, 0.2]}, dropout: {choice: [0, 0.1, 0.2]}}\n", "s.yaml", ".");
  const auto r = scenarios::CheckScenario(spec, 5);
  CHECK(r.distributions == 2);
  CHECK(r.corners == 2 + 3);
  CHECK(r.random == 5);
}
