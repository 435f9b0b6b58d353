// Every shipped scenario checks, samples, and flies an episode (smoke tests).
#include <catch2/catch.hpp>

#include <filesystem>

#include "engine/episode.h"
#include "guidance/pilot_loop.h"
#include "scenarios/scenario_file.h"

using namespace alight;
namespace fs = std::filesystem;

namespace {
const std::vector<std::string> kShipped = {"paper_fixed_target", "paper_moving_target", "truck_straight",
                                           "truck_curve",        "truck_stop_and_go",   "boat_sea_state_3",
                                           "boat_sea_state_5",   "gusty_fixed_target",  "truck_severe_turbulence",
                                           "two_uavs_one_ship",  "train_randomized"};
std::string Path(const std::string& name) {
  return std::string(ALIGHT_SOURCE_DIR) + "/scenarios/library/" + name + ".yaml";
}
}  // namespace

TEST_CASE("every shipped scenario passes check", "[scenarios][shipped]") {
  for (const auto& name : kShipped) {
    INFO(name);
    const auto spec = scenarios::LoadScenarioSpec(Path(name));
    const auto r = scenarios::CheckScenario(spec, 8);
    CHECK(r.corners >= 2);
    CHECK(scenarios::ParseScenario(scenarios::Sample(spec, spec.seed, 0)).name == name);
  }
}

TEST_CASE("every probe scenario passes check", "[scenarios][shipped]") {
  int probes = 0;
  for (const auto& entry : fs::directory_iterator(std::string(ALIGHT_SOURCE_DIR) + "/scenarios/probes")) {
    if (entry.path().extension() != ".yaml") continue;
    INFO(entry.path().string());
    ++probes;
    const auto spec = scenarios::LoadScenarioSpec(entry.path().string());
    CHECK(scenarios::CheckScenario(spec, 8).corners >= 2);
    CHECK(scenarios::ParseScenario(scenarios::Sample(spec, spec.seed, 0)).name == entry.path().stem().string());
  }
  CHECK(probes >= 1);
}

TEST_CASE("every shipped scenario flies 3 s of an episode with finite states", "[scenarios][shipped]") {
  for (const auto& name : kShipped) {
    INFO(name);
    engine::Scenario s = scenarios::LoadScenario(Path(name));
    s.episode_spec.end_on_target_lost = false;
    engine::Episode ep(s);
    std::vector<std::unique_ptr<guidance::HoldPilot>> pilots;
    std::vector<guidance::Pilot*> raw;
    for (size_t i = 0; i < s.uavs.size(); ++i) {
      pilots.push_back(std::make_unique<guidance::HoldPilot>(s.episode_spec.max_tilt_deg, true));
      raw.push_back(pilots.back().get());
    }
    while (ep.time() < 3.0 - 1e-9 && !ep.Done()) {
      guidance::AskPilots(&ep, raw);
      ep.AdvancePilotPeriod();
    }
    for (int i = 0; i < ep.UavCount(); ++i) {
      CHECK(ep.outcome(i).reason != engine::EndReason::kNonFinite);
      CHECK(ep.Snapshot(i).p_W.allFinite());
    }
  }
}

TEST_CASE("train_randomized draws every kind of carrier", "[scenarios][shipped]") {
  const auto spec = scenarios::LoadScenarioSpec(Path("train_randomized"));
  std::set<int> kinds;
  for (int ep = 0; ep < 40; ++ep)
    kinds.insert(int(scenarios::ParseScenario(scenarios::Sample(spec, spec.seed, ep)).carrier.kind));
  CHECK(kinds.size() == 3);  // pad (fixed and moving), truck, boat
}
