// Scenario specs: YAML files that may extend others and hold distributions, and Sample(), which
// draws one concrete scenario from a spec for a seed and an episode index (docs/scenario-format.md).
#pragma once

#include <cstdint>
#include <map>
#include <string>

#include <yaml-cpp/yaml.h>

#include "common/yaml_reader.h"

namespace alight::scenarios {

/// A spec: `extends` resolved and merged, distributions still in place.
struct ScenarioSpec {
  std::string source;  ///< the top file
  YAML::Node tree;
  std::map<std::string, common::YamlReader::Origin> origins;  ///< path -> "FILE:LINE" of the node that won
  std::uint64_t seed = 0;                                     ///< the file's `seed` (0 if absent)
};

/// Reads a spec; `extends: FILE` (relative to the including file) is merged under it, deeply for
/// maps, replacing anything else. Throws common::InputError "FILE:LINE: key (value) rule".
ScenarioSpec LoadScenarioSpec(const std::string& path);
/// The same from text; `extends` paths are relative to `base_dir`.
ScenarioSpec ParseScenarioSpec(const std::string& text, const std::string& source, const std::string& base_dir);

/// How Sample() resolves distributions: drawn at random, or a fixed corner of each (for `check`).
enum class SampleMode {
  kRandom,
  kLow,   ///< lower bound (normal: clip low, else mean - 3 std); choice: first
  kHigh,  ///< upper bound (normal: clip high, else mean + 3 std); choice: last
  kPick,  ///< middle (normal: mean); choice: option `pick` modulo its count
};

/// A scenario with every distribution drawn: plain values only.
struct ConcreteScenario {
  std::string source;
  YAML::Node tree;
  std::map<std::string, common::YamlReader::Origin> origins;  ///< drawn values say what they came from
  std::uint64_t seed = 0;
  std::uint64_t episode = 0;
};

/// Draws the concrete scenario of episode `episode` under `seed` (same inputs: same scenario).
/// `difficulty` in [0, 1] is the training curriculum's level: a distribution with an `easy:` start
/// draws from between that start (0) and its full range (1: the file's meaning, what evaluation
/// flies); the number of draws does not depend on it. Only kRandom uses it.
ConcreteScenario Sample(const ScenarioSpec& spec, std::uint64_t seed, std::uint64_t episode,
                        SampleMode mode = SampleMode::kRandom, int pick = 0, double difficulty = 1.0);

/// The concrete scenario as YAML, with `seed` and `episode` set: loading it again and sampling with
/// the same seed and episode gives the same scenario (numbers in shortest round-trip form).
std::string EmitConcrete(const ConcreteScenario& scenario);

/// True for a distribution node: a map keyed by one of uniform, normal, log_uniform, choice.
bool IsDistribution(const YAML::Node& node);

}  // namespace alight::scenarios
