// Scenario specs: distributions, extends, sampling, and the concrete scenario's round trip.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "common/input_error.h"
#include "scenarios/scenario_spec.h"

using namespace alight;
namespace fs = std::filesystem;

namespace {

scenarios::ScenarioSpec Spec(const std::string& text, const std::string& dir = ".") {
  return scenarios::ParseScenarioSpec(text, "s.yaml", dir);
}

double Number(const YAML::Node& n) { return std::stod(n.Scalar()); }

std::string SampleError(const std::string& text) {
  try {
    scenarios::Sample(Spec(text), 1, 0);
  } catch (const common::InputError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST_CASE("uniform, log-uniform, normal with clip and choice draw within their supports", "[scenarios][spec]") {
  const auto spec = Spec(R"(
a: {uniform: [2, 5]}
b: {log_uniform: [0.01, 100]}
c: {normal: [1, 2], clip: [0, 1.5]}
d: {choice: [x, y, z], weights: [1, 0, 3]}
e: [{uniform: [-1, 1]}, 7, {normal: [0, 1]}]
)");
  double sum_a = 0, sum_log_b = 0, clipped = 0;
  int y = 0, z = 0;
  const int n = 4000;
  for (int ep = 0; ep < n; ++ep) {
    const auto c = scenarios::Sample(spec, 42, ep);
    const double a = Number(c.tree["a"]), b = Number(c.tree["b"]), cc = Number(c.tree["c"]);
    REQUIRE(a >= 2);
    REQUIRE(a <= 5);
    REQUIRE(b >= 0.01);
    REQUIRE(b <= 100);
    REQUIRE(cc >= 0);
    REQUIRE(cc <= 1.5);
    sum_a += a;
    sum_log_b += std::log10(b);
    clipped += (cc == 0.0 || cc == 1.5);
    y += c.tree["d"].Scalar() == "y";
    z += c.tree["d"].Scalar() == "z";
    CHECK(Number(c.tree["e"][1]) == 7);
  }
  CHECK(sum_a / n == Approx(3.5).margin(0.06));
  CHECK(sum_log_b / n == Approx(0.0).margin(0.1));  // log-uniform: uniform in log10 over [-2, 2]
  // P(c < 0) + P(c > 1.5) for N(1, 2): 0.309 + 0.401
  CHECK(clipped / n == Approx(0.71).margin(0.03));
  CHECK(y == 0);  // weight 0
  CHECK(double(z) / n == Approx(0.75).margin(0.03));
}

TEST_CASE("the same seed and episode draw the same scenario - others differ", "[scenarios][spec]") {
  const auto spec = Spec("a: {uniform: [0, 1]}\nb: {choice: [{x: {normal: [0, 1]}}, {y: 2}]}\n");
  const auto one = scenarios::EmitConcrete(scenarios::Sample(spec, 7, 3));
  CHECK(one == scenarios::EmitConcrete(scenarios::Sample(spec, 7, 3)));
  CHECK(one != scenarios::EmitConcrete(scenarios::Sample(spec, 7, 4)));
  CHECK(one != scenarios::EmitConcrete(scenarios::Sample(spec, 8, 3)));
}

TEST_CASE("a concrete scenario emitted as YAML loads back to the same values", "[scenarios][spec]") {
  const auto spec =
      Spec("seed: 5\na: {uniform: [0, 1]}\nv: [{normal: [0, 3]}, 2]\nm: {choice: [{k: {log_uniform: [1, 9]}}]}\n");
  const auto c = scenarios::Sample(spec, 5, 11);
  const std::string text = scenarios::EmitConcrete(c);
  const auto again = Spec(text);
  CHECK(again.seed == 5);
  CHECK(again.tree["episode"].Scalar() == "11");
  const auto c2 = scenarios::Sample(again, 5, 11);
  CHECK(c2.tree["a"].Scalar() == c.tree["a"].Scalar());  // shortest round-trip text: exact
  CHECK(c2.tree["v"][0].Scalar() == c.tree["v"][0].Scalar());
  CHECK(c2.tree["m"]["k"].Scalar() == c.tree["m"]["k"].Scalar());
  CHECK(scenarios::EmitConcrete(c2) == text);
}

TEST_CASE("fixed corners: low, high and each choice", "[scenarios][spec]") {
  const auto spec = Spec("a: {uniform: [2, 5]}\nb: {normal: [0, 1]}\nc: {choice: [p, q, r]}\n");
  const auto lo = scenarios::Sample(spec, 0, 0, scenarios::SampleMode::kLow);
  const auto hi = scenarios::Sample(spec, 0, 0, scenarios::SampleMode::kHigh);
  CHECK(Number(lo.tree["a"]) == 2);
  CHECK(Number(hi.tree["a"]) == 5);
  CHECK(Number(lo.tree["b"]) == -3);
  CHECK(Number(hi.tree["b"]) == 3);
  CHECK(lo.tree["c"].Scalar() == "p");
  CHECK(hi.tree["c"].Scalar() == "r");
  CHECK(scenarios::Sample(spec, 0, 0, scenarios::SampleMode::kPick, 1).tree["c"].Scalar() == "q");
}

TEST_CASE("bad distributions are rejected with file, line, key and rule", "[scenarios][spec]") {
  CHECK(SampleError("x: 1\na: {uniform: [5, 2]}\n") == "s.yaml:2: a (uniform [5, 2]) needs low < high");
  CHECK(SampleError("a: {log_uniform: [0, 2]}\n") == "s.yaml:1: a (log_uniform [0, 2]) needs 0 < low");
  CHECK(SampleError("a: {normal: [0, -1]}\n") == "s.yaml:1: a (normal [0, -1]) needs std > 0");
  CHECK(SampleError("a: {normal: [0, 1], clip: [3, 1]}\n") ==
        "s.yaml:1: a (normal [0, 1] clip [3, 1]) needs clip low < high");
  CHECK(SampleError("a: {uniform: [1]}\n") == "s.yaml:1: a (a list of 1) uniform needs [a, b] of two finite numbers");
  CHECK(SampleError("a: {choice: []}\n") == "s.yaml:1: a (a list of 0) choice needs a non-empty list of options");
  CHECK(SampleError("a: {choice: [1, 2], weights: [1]}\n") ==
        "s.yaml:1: a (a list of 1) weights needs one number per option (2)");
  CHECK(SampleError("a: {uniform: [0, 1], spread: 2}\n") ==
        "s.yaml:1: a (spread) is not a key of a uniform distribution (known: uniform, easy)");
  CHECK(SampleError("a: {uniform: [0, 1], normal: [0, 1]}\n") ==
        "s.yaml:1: a (uniform and normal) a distribution has one kind");
}

TEST_CASE("extends merges maps deeply, replaces the rest, and names the file each key came from", "[scenarios][spec]") {
  const fs::path dir = fs::temp_directory_path() / "alight_test_extends";
  fs::create_directories(dir);
  std::ofstream(dir / "base.yaml")
      << "seed: 3\nname: base\nwind:\n  mean: {speed: 4, direction_deg: 90}\nlist: [1, 2, 3]\n";
  std::ofstream(dir / "mid.yaml") << "extends: base.yaml\nname: mid\nwind:\n  mean: {speed: {uniform: [1, 2]}}\n";
  std::ofstream(dir / "top.yaml") << "extends: mid.yaml\nlist: [9]\n";
  const auto spec = scenarios::LoadScenarioSpec((dir / "top.yaml").string());
  CHECK(spec.seed == 3);
  CHECK(spec.tree["name"].Scalar() == "mid");
  CHECK(spec.tree["wind"]["mean"]["direction_deg"].Scalar() == "90");
  CHECK(scenarios::IsDistribution(spec.tree["wind"]["mean"]["speed"]));
  CHECK(spec.tree["list"].size() == 1);
  CHECK(spec.origins.at("wind.mean.direction_deg").where == (dir / "base.yaml").string() + ":4");
  CHECK(spec.origins.at("wind.mean.speed").where == (dir / "mid.yaml").string() + ":4");
  CHECK(spec.origins.at("list").where == (dir / "top.yaml").string() + ":2");
  CHECK(spec.origins.count("list[2]") == 0);  // replaced along with its list
  // Cycles and missing parents are errors.
  std::ofstream(dir / "loop.yaml") << "extends: loop.yaml\n";
  CHECK_THROWS_WITH(scenarios::LoadScenarioSpec((dir / "loop.yaml").string()), Catch::Contains("cycle of extends"));
  std::ofstream(dir / "orphan.yaml") << "name: x\nextends: nowhere.yaml\n";
  CHECK_THROWS_WITH(scenarios::LoadScenarioSpec((dir / "orphan.yaml").string()),
                    Catch::StartsWith((dir / "orphan.yaml").string() + ":2: extends (nowhere.yaml) cannot be opened"));
  fs::remove_all(dir);
}

TEST_CASE("a bad seed and an empty file are named", "[scenarios][spec]") {
  CHECK_THROWS_WITH(Spec("seed: -4\n"), "s.yaml:1: seed (-4) must be an integer in [0, 9e15]");
  CHECK_THROWS_WITH(Spec(""), "s.yaml: the scenario file is empty");
  CHECK_THROWS_WITH(Spec("[1, 2]"), Catch::StartsWith("s.yaml:1: document (a list of 2) must be a map"));
}

TEST_CASE("A curriculum's easy starts widen to the full ranges with the difficulty", "[scenarios][spec][curriculum]") {
  const std::string text = R"(
a: {uniform: [0, 8], easy: [2, 3]}
b: {normal: [5, 2], easy: [0, 0], clip: [-10, 10]}
c: {choice: [x, y, z, w], easy: 1}
d: {log_uniform: [0.1, 10], easy: [1, 1]}
)";
  const auto easy = Spec(text);
  const auto plain = Spec(R"(
a: {uniform: [0, 8]}
b: {normal: [5, 2], clip: [-10, 10]}
c: {choice: [x, y, z, w]}
d: {log_uniform: [0.1, 10]}
)");
  bool saw_late_option = false;
  for (std::uint64_t e = 0; e < 200; ++e) {
    // Difficulty 0: the easy starts (a point where the start is one).
    const auto t0 = scenarios::Sample(easy, 3, e, scenarios::SampleMode::kRandom, 0, 0.0).tree;
    CHECK(Number(t0["a"]) >= 2.0);
    CHECK(Number(t0["a"]) <= 3.0);
    CHECK(Number(t0["b"]) == 0.0);
    CHECK(t0["c"].Scalar() == "x");
    CHECK(Number(t0["d"]) == Approx(1.0));
    // Difficulty 0.5: halfway ([1, 5.5]; the first 2 of 4 options, 1 + floor(0.5 * 3)).
    const auto t5 = scenarios::Sample(easy, 3, e, scenarios::SampleMode::kRandom, 0, 0.5).tree;
    CHECK(Number(t5["a"]) >= 1.0);
    CHECK(Number(t5["a"]) <= 5.5);
    CHECK((t5["c"].Scalar() == "x" || t5["c"].Scalar() == "y"));
    // Difficulty 1 is the file without its easy keys, to the bit.
    CHECK(scenarios::EmitConcrete(scenarios::Sample(easy, 3, e)) ==
          scenarios::EmitConcrete(scenarios::Sample(plain, 3, e)));
    saw_late_option = saw_late_option || scenarios::Sample(easy, 3, e).tree["c"].Scalar() == "w";
  }
  CHECK(saw_late_option);
  // Bad starts are refused with the file, the key and the rule.
  CHECK_THAT(SampleError("a: {uniform: [0, 8], easy: [3, 2]}"), Catch::Contains("a.easy") || Catch::Contains("easy ["));
  CHECK_THAT(SampleError("a: {uniform: [0, 8], easy: [3, 2]}"), Catch::Contains("needs low <= high"));
  CHECK_THAT(SampleError("c: {choice: [x, y], easy: 3}"),
             Catch::Contains("easy needs a whole number of options in [1, 2]"));
  CHECK_THAT(SampleError("c: {choice: [x, y], weights: [0, 1], easy: 1}"),
             Catch::Contains("easy needs a positive weight"));
  CHECK_THAT(SampleError("a: {uniform: [0, 8], hard: [3, 2]}"), Catch::Contains("known: uniform, easy"));
}
