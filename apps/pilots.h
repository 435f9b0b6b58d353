// The pilots a subcommand can fly, by name: hold, follow, script:FILE, policy:FILE (or a policy
// file's path), pid, cheater (docs/pilots.md). One place for simulate, render and eval.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "learning/evaluator.h"

namespace alight::apps {

/// The pilot factory for `spec`; loads files once (throws common::InputError on a bad name or file).
learning::PilotFactory MakePilotFactory(const std::string& spec);
/// The pilots of one episode, owned, and the list the pilot loop takes (one per UAV).
struct EpisodePilots {
  std::vector<std::unique_ptr<guidance::Pilot>> owned;
  std::vector<guidance::Pilot*> pilots;
};
/// Every UAV of `scenario` flies `spec` (simulate); with `others_follow`, UAV 0 flies it and the
/// others keep their start offset over the deck (render: only UAV 0 sees through the renderer).
EpisodePilots MakeEpisodePilots(const std::string& spec, const engine::Scenario& scenario, bool others_follow = false);
/// A short name for reports ("policy:out/policy.yaml" -> "policy.yaml").
std::string PilotDisplayName(const std::string& spec);
/// The names known, for --help.
inline constexpr const char* kPilotHelp =
    "hold, follow (keep the start offset over the deck), pid (visual-servoing baseline), cheater "
    "(true-state upper bound), script:FILE (attitude-level script), policy:FILE (a trained policy)";

}  // namespace alight::apps
