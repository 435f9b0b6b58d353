// The scenario file (docs/scenario-format.md): a concrete scenario parsed and validated into
// engine::Scenario, and the `check` that a spec's every corner is valid.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "engine/scenario.h"
#include "scenarios/scenario_spec.h"

namespace alight::scenarios {

/// Parses and validates a concrete scenario; throws common::InputError "FILE:LINE: key (value) rule"
/// (for a drawn value: "(value, drawn from uniform [a, b])"). Vehicle files are looked up beside the
/// scenario file first, then as shipped names.
engine::Scenario ParseScenario(const ConcreteScenario& concrete);

/// Load, sample and parse in one: the seed is the file's unless given; the episode index likewise
/// (a concrete file carries both).
engine::Scenario LoadScenario(const std::string& path, std::optional<std::uint64_t> seed = std::nullopt,
                              std::optional<std::uint64_t> episode = std::nullopt);

/// What `alight scenario check` verified.
struct CheckReport {
  int corners = 0;  ///< concrete scenarios built from fixed corners of the distributions
  int random = 0;   ///< and from random draws
  int distributions = 0;
};

/// Validates a spec: every distribution at its low and high corners, each choice option, and
/// `random_draws` random episodes. Throws common::InputError on the first problem.
CheckReport CheckScenario(const ScenarioSpec& spec, int random_draws = 16);

/// The episode index a spec asks for (`episode:` in a concrete file), 0 if none.
std::uint64_t SpecEpisode(const ScenarioSpec& spec);

/// Reads a tracker error model file (`alight tracker fit`, models/tracker_error.yaml): its
/// `tracker_error` map, the same keys as a scenario's camera.tracker_error.
engine::TrackerErrorModel LoadTrackerError(const std::string& path);

}  // namespace alight::scenarios
