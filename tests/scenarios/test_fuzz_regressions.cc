// Inputs found by fuzz/scenario_fuzzer.cc (scripts/fuzz), and the hostile shapes it is meant to cover:
// each must end as one common::InputError "FILE:LINE: key (value) rule", quickly, and nothing else.
#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "common/input_error.h"
#include "engine/episode.h"
#include "scenarios/scenario_file.h"
#include "scenarios/scenario_spec.h"
#include "scenarios/vehicle_file.h"
#include "tests/common/temp_dir.h"
#include "vehicles/carrier_motion.h"

using namespace alight;
namespace fs = std::filesystem;

namespace {

const std::string kLibrary = std::string(ALIGHT_SOURCE_DIR) + "/scenarios/library";

const std::string kMinimal = R"(name: minimal
uavs:
  - vehicle: paper-quad
carrier:
  type: pad
)";

// What the fuzzer does with an input: load, check every corner, parse one draw. Only common::InputError is
// caught; any other exception fails the test.
std::string Error(const std::string& text, const std::string& base_dir = kLibrary) {
  try {
    const auto spec = scenarios::ParseScenarioSpec(text, "fz.yaml", base_dir);
    scenarios::CheckScenario(spec, 2);
    scenarios::ParseScenario(scenarios::Sample(spec, spec.seed, scenarios::SpecEpisode(spec)));
  } catch (const common::InputError& e) {
    return e.what();
  }
  return "(no error)";
}

Eigen::Vector3d ConcreteDrag(const scenarios::ConcreteScenario& c, int uav) {
  const YAML::Node p = c.tree["uavs"][uav]["drag"];
  return {std::stod(p[0].Scalar()), std::stod(p[1].Scalar()), std::stod(p[2].Scalar())};
}

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

using alight::testing::TempDir;

}  // namespace

// ---------------------------------------------------------------------------------------------
// Found by the fuzzer.

TEST_CASE("fuzz: a truck profile its carrier model rejects is an common::InputError, not std::invalid_argument",
          "[scenarios][fuzz]") {
  // Was: ParseScenario accepted it and Episode threw std::invalid_argument from MakeTruckMotion.
  CHECK(Error(R"(extends: truck_straight.yaml
carrier:
  truck:
    speed: {profile: accelerate, speed: 50}
)") == "fz.yaml:4: carrier.truck.speed.target_speed (10) must be >= speed.speed (50) to accelerate");
  CHECK(Error(R"(extends: truck_straight.yaml
carrier:
  truck:
    speed: {profile: brake, speed: 2, target_speed: 3}
)") == "fz.yaml:4: carrier.truck.speed.target_speed (3) must be <= speed.speed (2) to brake");
}

TEST_CASE("fuzz: a vehicle name the OS rejects is an common::InputError, not std::filesystem::filesystem_error",
          "[scenarios][fuzz]") {
  const std::string name(5000, 'a');  // longer than NAME_MAX: stat() fails with ENAMETOOLONG
  CHECK_THAT(Error("name: x\nuavs: [{vehicle: " + name + "}]\ncarrier: {type: pad}\n"),
             Catch::StartsWith("fz.yaml:2: uavs[0].vehicle (aaaa") &&
                 Catch::EndsWith(") is neither a vehicle file nor a shipped vehicle (paper-quad, t810-hexa)"));
  CHECK_THROWS_AS(scenarios::LoadVehicle(name), common::InputError);
}

TEST_CASE("fuzz: a spline road that turns straight back is rejected, and its table is bounded anyway",
          "[scenarios][fuzz]") {
  // Was: building the arc-length table halved intervals forever around the cusp (a hang in Episode).
  CHECK(Error(R"(extends: truck_straight.yaml
carrier:
  truck:
    path: {type: polyline, spline: true, waypoints: [[0, 0], [1, 0], [0, 0], [1, 0]]}
)") == "fz.yaml:4: carrier.truck.path.waypoints[1] (1, 0) turns the road back by more than 179 deg "
       "(a spline cannot turn on the spot)");
  // Just inside the limit: builds fast, and every pose along it is finite.
  vehicles::TruckParams t;
  t.path.kind = vehicles::PathParams::Kind::kPolyline;
  t.path.spline = true;
  t.path.waypoints = {{0, 0}, {10, 0}, {0, 0.18}};  // a 179 deg hairpin
  const auto start = std::chrono::steady_clock::now();
  const auto truck = vehicles::MakeTruckMotion(t, 1);
  CHECK(Seconds(start) < 2.0);
  bool finite = true;
  for (double time = 0; time < 6; time += 0.001)
    finite = finite && truck->At(time).p_W.allFinite() && truck->At(time).q_WC.coeffs().allFinite();
  CHECK(finite);
  // Long roads far from the origin: the table's test works in each interval's own coordinates.
  t.path.waypoints = {{-4e4, 0}, {4e4, 0}, {4e4, 100}};
  const auto start_long = std::chrono::steady_clock::now();
  vehicles::MakeTruckMotion(t, 1);
  CHECK(Seconds(start_long) < 5.0);
}

TEST_CASE("fuzz: waypoints far away or a spline road too long are rejected before any table is built",
          "[scenarios][fuzz]") {
  // Was: 1e300 passed (no range), and the spline table then never finished.
  CHECK(Error(R"(extends: truck_straight.yaml
carrier:
  truck:
    path: {type: polyline, spline: true, waypoints: [[0, 0], [1e300, 0], [0, 1]]}
)") == "fz.yaml:4: carrier.truck.path.waypoints[1][0] (1e300) must be in [-100000, 100000]");
  CHECK(Error(R"(extends: truck_straight.yaml
carrier:
  truck:
    path: {type: polyline, spline: true, waypoints: [[-100000, 0], [100000, 0], [100000, 100000]]}
)") == "fz.yaml:4: carrier.truck.path.waypoints (300000 m) is longer than 100 km (splines)");
}

TEST_CASE("fuzz: a choice of very many options is refused instead of checked one by one", "[scenarios][fuzz]") {
  // Was: `check` parsed the whole scenario once per option (minutes for 10^4 options).
  std::string options;
  for (int i = 0; i < 10000; ++i) options += (i ? ", " : "") + std::to_string(i);
  const auto start = std::chrono::steady_clock::now();
  CHECK(Error("extends: base.yaml\nname: {choice: [" + options + "]}\n") ==
        "fz.yaml:2: name (a list of 10000) choice has more than 256 options");
  CHECK(Seconds(start) < 5.0);
  // 64 UAVs and 256 options: each vehicle file is loaded once per parse, so this stays quick.
  std::string uavs;
  for (int i = 0; i < 64; ++i) uavs += "  - {vehicle: paper-quad, position: [" + std::to_string(i) + ", 0, 10]}\n";
  options.clear();
  for (int i = 0; i < 256; ++i) options += (i ? ", " : "") + std::string("n") + std::to_string(i);
  const auto start64 = std::chrono::steady_clock::now();
  CHECK(Error("extends: base.yaml\nname: {choice: [" + options + "]}\nuavs:\n" + uavs) == "(no error)");
  CHECK(Seconds(start64) < 20.0);
}

TEST_CASE("fuzz: weights that overflow and uniform ranges too wide to draw from are rejected", "[scenarios][fuzz]") {
  CHECK(Error(kMinimal + "  position: [0, 0, {choice: [1, 2], weights: [1e308, 1e308]}]\n") ==
        "fz.yaml:6: carrier.position[2] (a list of 2) weights need a finite sum");
  CHECK(Error(kMinimal + "  position: [{uniform: [-1e308, 1e308]}, 0, 0]\n") ==
        "fz.yaml:6: carrier.position[0] (uniform [-1e+308, 1e+308]) needs high - low to be a finite number");
}

TEST_CASE("fuzz: a carriage return in a string survives the concrete scenario's round trip", "[scenarios][fuzz]") {
  // Was: yaml-cpp wrote "a\r" as a plain scalar, which reads back as "a" and a line break.
  const auto spec = scenarios::ParseScenarioSpec(
      "name: \"a\\rb\"\ndescription: \"\\r\"\n" + kMinimal.substr(kMinimal.find('\n') + 1), "fz.yaml", kLibrary);
  const auto concrete = scenarios::Sample(spec, 1, 0);
  const std::string emitted = scenarios::EmitConcrete(concrete);
  CHECK_THAT(emitted, Catch::Contains("name: \"a\\rb\""));
  const auto again = scenarios::ParseScenarioSpec(emitted, "fz.yaml", kLibrary);
  CHECK(scenarios::ParseScenario(scenarios::Sample(again, again.seed, 0)).name == "a\rb");
  CHECK(scenarios::EmitConcrete(scenarios::Sample(again, again.seed, 0)) == emitted);
}

TEST_CASE("fuzz: keys and values with line breaks still give a one-line message", "[scenarios][fuzz]") {
  // Was: the quoted key or value carried its line break (or a CR, or a NUL) into what().
  CHECK(Error(kMinimal + "  yaw_deg: \"1\\n2\"\n") == "fz.yaml:6: carrier.yaw_deg (1\\n2) must be a finite number");
  CHECK(Error(kMinimal + "  \"a\\r\\x01b\": 1\n") ==
        "fz.yaml:6: carrier.a\\r\\x01b (1) is not a known key (known: type, deck, pad, position, yaw_deg, velocity, "
        "truck, boat)");
  CHECK(Error("name: \"a\\0b\"\nuavs: [{vehicle: \"x\\ny\"}]\ncarrier: {type: pad}\n") ==
        "fz.yaml:2: uavs[0].vehicle (x\\ny) is neither a vehicle file nor a shipped vehicle (paper-quad, t810-hexa)");
}

TEST_CASE("fuzz: a key given twice in one map is rejected", "[scenarios][fuzz]") {
  // Was: both were kept; the seed was read from the first and the scenario from the last.
  CHECK(Error("seed: 1\nseed: 2\n" + kMinimal) == "fz.yaml:2: seed (2) is given twice");
  CHECK(Error(kMinimal + "  type: truck\n") == "fz.yaml:6: carrier.type (truck) is given twice");
  CHECK(Error("name: x\nuavs: [{vehicle: paper-quad, vehicle: t810-hexa}]\ncarrier: {type: pad}\n") ==
        "fz.yaml:2: uavs[0].vehicle (t810-hexa) is given twice");
}

// ---------------------------------------------------------------------------------------------
// Hostile shapes.

TEST_CASE("fuzz: deeply nested YAML is an common::InputError, not a stack overflow", "[scenarios][fuzz]") {
  // Past yaml-cpp's own depth limit: its DeepRecursion becomes a syntax error.
  CHECK_THAT(Error("name: x\nuavs: " + std::string(20000, '[') + std::string(20000, ']') + "\n"),
             Catch::StartsWith("fz.yaml:2: YAML syntax error"));
  // Within yaml-cpp's limit but past ours (64).
  CHECK_THAT(Error("name: x\nuavs: " + std::string(100, '[') + std::string(100, ']') + "\n"),
             Catch::StartsWith("fz.yaml:2: uavs[0]") && Catch::EndsWith("(nested deeper than 64) is too deep"));
  std::string maps = "name: x\nuavs: ";
  for (int i = 0; i < 100; ++i) maps += "{a: ";
  maps += std::string("1") + std::string(100, '}') + "\n";
  CHECK_THAT(Error(maps), Catch::EndsWith("(nested deeper than 64) is too deep"));
}

TEST_CASE("fuzz: huge lists and files fail fast", "[scenarios][fuzz]") {
  // 10^5 UAVs in block style: 2.6 MB, over the 1 MiB limit on a YAML text.
  std::string block = "name: x\ncarrier: {type: pad}\nuavs:\n";
  for (int i = 0; i < 100000; ++i) block += "  - {vehicle: paper-quad}\n";
  auto start = std::chrono::steady_clock::now();
  CHECK(Error(block) == "fz.yaml: document (2600035 bytes) is larger than 1 MiB");
  CHECK(Seconds(start) < 2.0);
  // 10^5 in flow style (300 kB): past the node limit before anything else is done with it.
  std::string flow = "name: x\ncarrier: {type: pad}\nuavs: [";
  for (int i = 0; i < 100000; ++i) flow += i ? ", a" : "a";
  flow += "]\n";
  start = std::chrono::steady_clock::now();
  CHECK(Error(flow) == "fz.yaml:3: uavs[49995] (more than 50000 nodes, aliases expanded) is too large");
  CHECK(Seconds(start) < 5.0);
  // And the parser's own cap.
  std::string many = "name: x\ncarrier: {type: pad}\nuavs:\n";
  for (int i = 0; i < 65; ++i) many += "  - {vehicle: paper-quad}\n";
  CHECK(Error(many) == "fz.yaml:4: uavs (a list of 65) must be a list of 1 to 64 UAVs");
  // A file over the limit, through the file loaders.
  const TempDir dir("fuzz_big");
  const std::string big = dir.Write("big.yaml", block);
  CHECK_THROWS_WITH(scenarios::LoadScenarioSpec(big),
                    big + ": cannot open the scenario file (it is larger than 1 MiB)");
  CHECK_THROWS_WITH(scenarios::LoadVehicle(big),
                    Catch::StartsWith(big + ": cannot open the vehicle file (it is larger than 1 MiB"));
}

TEST_CASE("fuzz: aliases that expand exponentially or contain themselves are bounded", "[scenarios][fuzz]") {
  // A billion laughs: 10^8 nodes once every alias is expanded.
  std::string laughs = "a0: &a0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i < 9; ++i) {
    const std::string n = std::to_string(i);
    laughs += "a" + n + ": &a" + n + " [";
    for (int k = 0; k < 10; ++k) laughs += (k ? ", *a" : "*a") + std::to_string(i - 1);
    laughs += "]\n";
  }
  const auto start = std::chrono::steady_clock::now();
  CHECK_THAT(Error(laughs), Catch::EndsWith("(more than 50000 nodes, aliases expanded) is too large"));
  CHECK(Seconds(start) < 5.0);
  // yaml-cpp registers an anchor before its node's children: `&a [*a]` is a list holding itself.
  CHECK_THAT(Error("name: x\nuavs: &a [*a]\ncarrier: {type: pad}\n"),
             Catch::StartsWith("fz.yaml:2: uavs[0][0]") && Catch::EndsWith("(nested deeper than 64) is too deep"));
  CHECK_THAT(Error("name: x\nuavs: [&m {vehicle: paper-quad, x: *m}]\ncarrier: {type: pad}\n"),
             Catch::EndsWith("(nested deeper than 64) is too deep"));
  // Ordinary sharing is fine, and the concrete scenario round-trips.
  const std::string shared = R"(name: shared
uavs:
  - {vehicle: paper-quad, position: [0, 0, 10], drag: &d [0.1, {uniform: [0.1, 0.2]}, 0.15]}
  - {vehicle: paper-quad, position: [2, 0, 10], drag: *d}
carrier: {type: pad}
)";
  CHECK(Error(shared) == "(no error)");
  const auto spec = scenarios::ParseScenarioSpec(shared, "fz.yaml", kLibrary);
  const auto concrete = scenarios::Sample(spec, 2, 0);
  const std::string emitted = scenarios::EmitConcrete(concrete);
  const auto again = scenarios::ParseScenarioSpec(emitted, "fz.yaml", kLibrary);
  const auto s = scenarios::ParseScenario(scenarios::Sample(again, again.seed, scenarios::SpecEpisode(again)));
  REQUIRE(s.uavs.size() == 2);
  // An alias is a copy of the spec it names: each use is drawn on its own.
  CHECK(s.uavs[0].model->params.drag_linear == ConcreteDrag(concrete, 0));
  CHECK(s.uavs[1].model->params.drag_linear == ConcreteDrag(concrete, 1));
  CHECK(s.uavs[0].model->params.drag_linear != s.uavs[1].model->params.drag_linear);
}

TEST_CASE("fuzz: extends cycles, devices and missing files end as InputError", "[scenarios][fuzz]") {
  const TempDir dir("fuzz_extends");
  const std::string self = dir.Write("self.yaml", "extends: self.yaml\nname: x\n");
  CHECK_THROWS_WITH(scenarios::LoadScenarioSpec(self),
                    self + ":1: extends (self.yaml) makes a cycle of extends (or more than 16 levels)");
  dir.Write("a.yaml", "extends: b.yaml\nname: a\n");
  dir.Write("b.yaml", "name: b\nextends: a.yaml\n");
  CHECK_THROWS_WITH(scenarios::LoadScenarioSpec((dir.path() / "a.yaml").string()),
                    Catch::Contains("makes a cycle of extends"));
  // The same file through another spelling of its path is still a cycle.
  CHECK_THROWS_WITH(
      scenarios::ParseScenarioSpec("extends: ./self.yaml\n", (dir.path() / "self.yaml").string(), dir.path().string()),
      Catch::Contains("makes a cycle of extends"));
  // 20 files in a chain: more than 16 levels.
  for (int i = 0; i < 20; ++i) {
    const std::string n = std::to_string(i), next = std::to_string(i + 1);
    dir.Write("c" + n + ".yaml", "extends: c" + next + ".yaml\n");
  }
  CHECK_THROWS_WITH(scenarios::LoadScenarioSpec((dir.path() / "c0.yaml").string()),
                    Catch::Contains("or more than 16 levels"));
  // Was: /dev/zero was read until memory ran out; a FIFO or /dev/stdin would block.
  CHECK(Error("extends: /dev/zero\nname: x\n") ==
        "fz.yaml:1: extends (/dev/zero) cannot be opened (/dev/zero is not a regular file)");
  CHECK_THAT(Error("extends: ''\nname: x\n"), Catch::Contains("is not a regular file"));
  CHECK_THROWS_WITH(scenarios::LoadScenarioSpec("/dev/zero"),
                    "/dev/zero: cannot open the scenario file (it is not a regular file)");
  CHECK_THROWS_WITH(scenarios::LoadVehicle("/dev/zero"),
                    Catch::StartsWith("/dev/zero: cannot open the vehicle file (it is not a regular file"));
  CHECK(
      Error("name: x\nuavs: [{vehicle: /dev/zero}]\ncarrier: {type: pad}\n") ==
      "fz.yaml:2: uavs[0].vehicle (/dev/zero) is neither a vehicle file nor a shipped vehicle (paper-quad, t810-hexa)");
  CHECK_THAT(Error("extends: " + std::string(5000, 'b') + "\n"), Catch::Contains("cannot be opened"));
}

TEST_CASE("fuzz: keys that are lists or maps are rejected, in the file and in what it extends", "[scenarios][fuzz]") {
  CHECK(Error("name: x\n? [a, b]\n: 1\n") == "fz.yaml:2: document (a non-scalar key) keys must be plain names");
  CHECK(Error(kMinimal + "  {a: 1}: 2\n") == "fz.yaml:6: carrier (a non-scalar key) keys must be plain names");
  CHECK(Error("name: x\nuavs: [{? [1]: 2}]\n") == "fz.yaml:2: uavs[0] (a non-scalar key) keys must be plain names");
  const TempDir dir("fuzz_keys");
  dir.Write("base.yaml", "name: b\n[1, 2]: x\n");
  CHECK(Error("extends: base.yaml\n", dir.path().string()) ==
        (dir.path() / "base.yaml").string() + ":2: document (a non-scalar key) keys must be plain names");
}

TEST_CASE("fuzz: NaN and infinity are not numbers here", "[scenarios][fuzz]") {
  CHECK(Error(kMinimal + "  position: [.nan, 0, 0]\n") ==
        "fz.yaml:6: carrier.position[0] (.nan) must be a finite number");
  CHECK(Error(kMinimal + "  position: [0, .inf, 0]\n") ==
        "fz.yaml:6: carrier.position[1] (.inf) must be a finite number");
  CHECK(Error(kMinimal + "  position: [0, 0, -inf]\n") ==
        "fz.yaml:6: carrier.position[2] (-inf) must be a finite number");
  CHECK(Error(kMinimal + "  position: [0, 0, nan]\n") ==
        "fz.yaml:6: carrier.position[2] (nan) must be a finite number");
  CHECK(Error(kMinimal + "  position: [0, 0, 1e999]\n") ==
        "fz.yaml:6: carrier.position[2] (1e999) must be a finite number");
  CHECK(Error("seed: .nan\n" + kMinimal) == "fz.yaml:1: seed (.nan) must be an integer in [0, 9e15]");
  CHECK(Error("episode: .inf\n" + kMinimal) == "fz.yaml:1: episode (.inf) must be an integer >= 0");
  CHECK(Error(kMinimal + "  position: [{uniform: [.nan, 1]}, 0, 0]\n") ==
        "fz.yaml:6: carrier.position[0] (a list of 2) uniform needs [a, b] of two finite numbers");
  CHECK(Error(kMinimal + "  position: [{normal: [0, .inf]}, 0, 0]\n") ==
        "fz.yaml:6: carrier.position[0] (a list of 2) normal needs [a, b] of two finite numbers");
  CHECK(Error(kMinimal + "  position: [0, {choice: [1, 2], weights: [1, .nan]}, 0]\n") ==
        "fz.yaml:6: carrier.position[1] (.nan) weights must be finite numbers >= 0");
}

TEST_CASE("fuzz: distributions with bad parameters name the key and the rule", "[scenarios][fuzz]") {
  auto at = [](const std::string& d) { return Error(kMinimal + "  yaw_deg: " + d + "\n"); };
  CHECK(at("{uniform: [2, 1]}") == "fz.yaml:6: carrier.yaw_deg (uniform [2, 1]) needs low < high");
  CHECK(at("{uniform: [1, 1]}") == "fz.yaml:6: carrier.yaw_deg (uniform [1, 1]) needs low < high");
  CHECK(at("{uniform: [1, 2, 3]}") ==
        "fz.yaml:6: carrier.yaw_deg (a list of 3) uniform needs [a, b] of two finite numbers");
  CHECK(at("{uniform: 3}") == "fz.yaml:6: carrier.yaw_deg (3) uniform needs [a, b] of two finite numbers");
  CHECK(at("{uniform: [[1], 2]}") ==
        "fz.yaml:6: carrier.yaw_deg (a list of 2) uniform needs [a, b] of two finite numbers");
  CHECK(at("{log_uniform: [0, 1]}") == "fz.yaml:6: carrier.yaw_deg (log_uniform [0, 1]) needs 0 < low");
  CHECK(at("{normal: [0, -1]}") == "fz.yaml:6: carrier.yaw_deg (normal [0, -1]) needs std > 0");
  CHECK(at("{normal: [0, 1], clip: [1, 0]}") ==
        "fz.yaml:6: carrier.yaw_deg (normal [0, 1] clip [1, 0]) needs clip low < high");
  CHECK(at("{choice: []}") == "fz.yaml:6: carrier.yaw_deg (a list of 0) choice needs a non-empty list of options");
  CHECK(at("{choice: 5}") == "fz.yaml:6: carrier.yaw_deg (5) choice needs a non-empty list of options");
  CHECK(at("{choice: [1, 2], weights: [1]}") ==
        "fz.yaml:6: carrier.yaw_deg (a list of 1) weights needs one number per option (2)");
  CHECK(at("{choice: [1, 2], weights: [0, 0]}") == "fz.yaml:6: carrier.yaw_deg (all 0) weights need a positive sum");
  CHECK(at("{choice: [1, 2], weights: [-1, 2]}") ==
        "fz.yaml:6: carrier.yaw_deg (-1) weights must be finite numbers >= 0");
  CHECK(at("{uniform: [0, 1], normal: [0, 1]}") ==
        "fz.yaml:6: carrier.yaw_deg (uniform and normal) a distribution has one kind");
  CHECK(at("{uniform: [0, 1], clip: [0, 1]}") ==
        "fz.yaml:6: carrier.yaw_deg (clip) is not a key of a uniform distribution (known: uniform, easy)");
  // A drawn value out of range names what it was drawn from.
  CHECK(at("{uniform: [400, 500]}") ==
        "fz.yaml:6: carrier.yaw_deg (400, drawn from uniform [400, 500]) must be in [-360, 360]");
  // Nested choices: the inner one is checked too.
  CHECK(at("{choice: [1, {choice: []}]}") ==
        "fz.yaml:6: carrier.yaw_deg (a list of 0) choice needs a non-empty list of options");
}

TEST_CASE("fuzz: valid scenarios fly a few hundred steps with finite state", "[scenarios][fuzz]") {
  auto fly = [](const std::string& text) {
    const auto spec = scenarios::ParseScenarioSpec(text, "fz.yaml", kLibrary);
    engine::Scenario s = scenarios::ParseScenario(scenarios::Sample(spec, spec.seed, 0));
    s.episode_spec.time_limit = 0.2;
    engine::Episode ep(s);
    for (int k = 0; k < 200 && !ep.Done(); ++k) ep.StepPhysics();
    std::string why;
    for (int i = 0; i < ep.UavCount(); ++i)
      if (ep.outcome(i).reason == engine::EndReason::kNonFinite) why += ep.outcome(i).detail + "; ";
    return why;
  };
  CHECK(fly("extends: truck_stop_and_go.yaml\n") == "");
  // Was: the world called anything beyond 1e5 m a runaway, and a pad may lie 1e5 m out with its UAV
  // 1e4 m beyond it: this valid scenario ended non-finite on its first step.
  CHECK(fly(R"(extends: base.yaml
carrier: {type: pad, position: [100000, -100000, 0]}
uavs: [{vehicle: paper-quad, position: [10000, -10000, 10]}]
)") == "");
}

TEST_CASE("fuzz: UAVs that would start inside each other are rejected", "[scenarios][fuzz]") {
  // Was: accepted, and the contact solver threw them apart into a runaway state.
  CHECK(Error(R"(extends: base.yaml
uavs:
  - {vehicle: paper-quad, position: [0, 0, 10]}
  - {vehicle: t810-hexa, position: [0.5, 0, 10]}
)") == "fz.yaml:4: uavs[1].position (0.5, 0, 10) is within 0.73225 m of uavs[0].position (the two would start inside "
       "each other)");
  CHECK(Error(R"(extends: base.yaml
uavs:
  - {vehicle: paper-quad, position: [0, 0, 10]}
  - {vehicle: paper-quad, position: [1, 0, 10]}
  - {vehicle: paper-quad}
)") == "fz.yaml:5: uavs[2].position (0, 0, 10) is within 0.29 m of uavs[0].position (the two would start inside each "
       "other)");
  CHECK(Error(R"(extends: base.yaml
uavs:
  - {vehicle: paper-quad, position: [0, 0, 10]}
  - {vehicle: paper-quad, position: [0.3, 0, 10]}
)") == "(no error)");
}
