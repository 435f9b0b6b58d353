// Rotation invariance: a scenario turned about the vertical axis (the road, the UAV's start point
// and its heading turned together) is the same problem. The observations are in the UAV's heading
// axes and the image, so the same episode turned gives the same observations and actions to within
// the physics' rounding, and the same landing.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <numbers>
#include <string>

#include "learning/env.h"
#include "learning/evaluator.h"
#include "learning/policy_file.h"
#include "tests/common/temp_dir.h"

using namespace alight;
using namespace alight::learning;
namespace fs = std::filesystem;

namespace {

std::string Source(const std::string& rel) { return std::string(ALIGHT_SOURCE_DIR) + "/" + rel; }

/// truck_straight at 5 m/s with a fixed start (1.2 m behind, 0.6 m left of the pad in the road's
/// axes), everything turned by `deg` about the vertical.
std::string TurnedTruck(double deg) {
  static const alight::testing::TempDir scratch("rotation");
  const fs::path& dir = scratch.path();
  const double a = deg * std::numbers::pi / 180.0, x = -1.2, y = 0.6;
  const fs::path p = dir / ("truck_" + std::to_string(static_cast<int>(deg)) + ".yaml");
  std::ofstream f(p);
  f << "extends: " << Source("scenarios/library/truck_straight.yaml") << "\n"
    << "name: truck_turned\n"
    << "uavs:\n  - vehicle: paper-quad\n"
    << "    position: [" << std::cos(a) * x - std::sin(a) * y << ", " << std::sin(a) * x + std::cos(a) * y << ", 10]\n"
    << "    yaw_deg: " << deg << "\n    drag: [0.1, 0.1, 0.15]\n"
    << "carrier:\n  truck:\n    path: {type: straight, start: [0, 0], heading_deg: " << deg << "}\n"
    << "task:\n  observation: estimated\n";
  return p.string();
}

}  // namespace

TEST_CASE("The same episode turned about the vertical gives the same observations, actions and landing",
          "[learning][rotation]") {
  const std::string base = TurnedTruck(0);
  for (double deg : {90.0, 225.0}) {
    const std::string turned = TurnedTruck(deg);
    // Step by step: the learner's observations in the two worlds, under the same actions.
    LandingEnv a({base}, ObservationKind::kEstimated), b({turned}, ObservationKind::kEstimated);
    a.Reset(0, 7, 0);
    b.Reset(0, 7, 0);
    double worst = 0.0;
    int steps = 0;
    while (!a.done() && !b.done() && steps < 120) {
      worst = std::max(worst, static_cast<double>((a.observation() - b.observation()).cwiseAbs().maxCoeff()));
      const Eigen::Vector2f u(0.3f * std::sin(0.1f * steps), -0.2f);  // a fixed excitation
      a.Step(u);
      b.Step(u);
      ++steps;
    }
    INFO("turned by " << deg << " deg: " << steps << " steps, worst observation difference " << worst);
    CHECK(steps >= 40);
    CHECK(worst < 1e-3);

    // Whole landings with the shipped learned pilots (pure and residual): the same outcome, trial by trial.
    for (const char* file : {"policies/ppo.yaml", "policies/ppo_residual.yaml"}) {
      const auto policy = std::make_shared<const Policy>(LoadPolicy(Source(file)));
      INFO(file);
      EvalOptions eo;
      eo.episodes = 4;
      eo.seed = 3;
      eo.threads = 2;
      const PilotFactory pilot = [policy](const engine::Scenario& s, int) {
        return std::make_unique<PolicyPilot>(policy, s, "learned");
      };
      const auto ta = Evaluate(base, pilot, eo), tb = Evaluate(turned, pilot, eo);
      REQUIRE(ta.size() == tb.size());
      for (size_t i = 0; i < ta.size(); ++i) {
        INFO("episode " << ta[i].episode << ": " << ta[i].distance << " m against " << tb[i].distance << " m");
        CHECK(ta[i].success == tb[i].success);
        CHECK(ta[i].end == tb[i].end);
        CHECK(std::abs(ta[i].distance - tb[i].distance) < 0.02);
        CHECK(std::abs(ta[i].time - tb[i].time) < 0.1);
      }
    }
  }
}
