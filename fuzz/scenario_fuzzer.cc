// libFuzzer target for the scenario loader: the bytes are a scenario file. Every bad input must end as
// common::InputError; anything else escaping (or a sanitizer report, hang, NaN) is a finding. See scripts/fuzz.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "common/input_error.h"
#include "engine/episode.h"
#include "guidance/pilot_loop.h"
#include "scenarios/scenario_file.h"
#include "scenarios/scenario_spec.h"

namespace {

namespace e = alight::engine;
namespace s = alight::scenarios;

constexpr const char* kSource = "fuzz.yaml";
constexpr int kMaxSteps = 200;  // [1 ms physics steps] per input, so each input stays fast

[[noreturn]] void Finding(const std::string& what, const std::string& text) {
  std::fprintf(stderr, "scenario_fuzzer: %s\n--- input ---\n%s\n--- end ---\n", what.c_str(), text.c_str());
  std::abort();
}

// Steps a valid scenario for a short while with hold pilots. A UAV ending non-finite is a finding,
// except a runaway (not NaN) with other UAVs about: two that collide at 50 m/s may spin past the
// runaway rate, and the engine recording that is what should happen.
void Fly(e::Scenario scenario, const std::string& text) {
  scenario.episode_spec.time_limit = std::min(scenario.episode_spec.time_limit, kMaxSteps * 0.001);
  e::Episode ep(scenario);
  std::vector<std::unique_ptr<alight::guidance::Pilot>> owned;
  std::vector<alight::guidance::Pilot*> pilots;
  for (int i = 0; i < ep.UavCount(); ++i) {
    owned.push_back(std::make_unique<alight::guidance::HoldPilot>(scenario.episode_spec.max_tilt_deg));
    pilots.push_back(owned.back().get());
  }
  alight::guidance::RunEpisode(&ep, pilots, nullptr);  // the time limit above bounds it
  for (int i = 0; i < ep.UavCount(); ++i) {
    const e::UavOutcome& o = ep.outcome(i);
    const bool collision = ep.UavCount() > 1 && o.detail.find("runaway state") != std::string::npos;
    if (o.reason == e::EndReason::kNonFinite && !collision)
      Finding("uav " + std::to_string(i) + " went non-finite: " + o.detail, text);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  s::ConcreteScenario concrete;
  e::Scenario scenario;
  try {
    const s::ScenarioSpec spec = s::ParseScenarioSpec(text, kSource, ALIGHT_FUZZ_BASE_DIR);
    s::CheckScenario(spec, 2);
    concrete = s::Sample(spec, spec.seed, s::SpecEpisode(spec));
    scenario = s::ParseScenario(concrete);
  } catch (const alight::common::InputError& err) {
    // Rejected with a message: what should happen to bad input. The message is one line.
    if (std::string(err.what()).find_first_of("\n\r") != std::string::npos)
      Finding(std::string("an InputError message spans lines: ") + err.what(), text);
    return 0;
  }
  // A valid scenario's concrete form must load again, to the same concrete text.
  const std::string emitted = s::EmitConcrete(concrete);
  try {
    const s::ScenarioSpec again = s::ParseScenarioSpec(emitted, kSource, ALIGHT_FUZZ_BASE_DIR);
    const s::ConcreteScenario c2 = s::Sample(again, again.seed, s::SpecEpisode(again));
    s::ParseScenario(c2);
    if (s::EmitConcrete(c2) != emitted)
      Finding("the concrete scenario changed on a round trip:\n" + emitted + "--- became ---\n" + s::EmitConcrete(c2),
              text);
  } catch (const alight::common::InputError& err) {
    Finding(std::string("the emitted concrete scenario does not load: ") + err.what() + "\n" + emitted, text);
  }
  Fly(scenario, text);
  return 0;
}
