// MakePilotFactory: pilot names to pilots.
#include "apps/pilots.h"

#include <filesystem>

#include "common/input_error.h"
#include "engine/command_script.h"
#include "guidance/baselines.h"
#include "learning/policy_file.h"

namespace alight::apps {

learning::PilotFactory MakePilotFactory(const std::string& spec) {
  if (spec == "hold" || spec == "follow") {
    const bool follow = spec == "follow";
    return [follow](const engine::Scenario& s, int) {
      return std::make_unique<guidance::HoldPilot>(s.episode_spec.max_tilt_deg, follow);
    };
  }
  if (spec == "pid")
    return [](const engine::Scenario& s, int) { return std::make_unique<guidance::PidGuidancePilot>(s); };
  if (spec == "cheater")
    return [](const engine::Scenario& s, int) { return std::make_unique<guidance::StateFeedbackPilot>(s); };
  if (spec.rfind("script:", 0) == 0) {
    const std::string file = spec.substr(7);
    return [file](const engine::Scenario& s, int uav) {
      const auto script = engine::LoadCommandScript(file, *s.uavs.at(uav).model);
      if (script.kind != engine::CommandScript::Kind::kAttitude)
        throw common::InputError(
            file + ": a pilot script must be attitude-level (t, roll_deg, pitch_deg, yaw_deg, climb_rate)");
      return std::make_unique<guidance::ScriptPilot>(script, s.episode_spec.max_tilt_deg);
    };
  }
  std::string file = spec.rfind("policy:", 0) == 0 ? spec.substr(7) : spec;
  if (spec.rfind("policy:", 0) == 0 || std::filesystem::is_regular_file(file)) {
    auto policy = std::make_shared<const learning::Policy>(learning::LoadPolicy(file));
    const std::string name = PilotDisplayName(spec);
    return [policy, name](const engine::Scenario& s, int) {
      return std::make_unique<learning::PolicyPilot>(policy, s, name);
    };
  }
  throw common::InputError("pilot (" + spec + ") must be one of: " + kPilotHelp);
}

EpisodePilots MakeEpisodePilots(const std::string& spec, const engine::Scenario& scenario, bool others_follow) {
  const learning::PilotFactory factory = MakePilotFactory(spec);
  EpisodePilots out;
  for (size_t i = 0; i < scenario.uavs.size(); ++i) {
    if (i > 0 && others_follow)
      out.owned.push_back(std::make_unique<guidance::HoldPilot>(scenario.episode_spec.max_tilt_deg, /*follow=*/true));
    else
      out.owned.push_back(factory(scenario, static_cast<int>(i)));
    out.pilots.push_back(out.owned.back().get());
  }
  return out;
}

std::string PilotDisplayName(const std::string& spec) {
  const std::string file = spec.rfind("policy:", 0) == 0 ? spec.substr(7) : spec;
  if (spec.rfind("policy:", 0) == 0 || std::filesystem::is_regular_file(file))
    return "policy:" + std::filesystem::path(file).filename().string();
  return spec;
}

}  // namespace alight::apps
