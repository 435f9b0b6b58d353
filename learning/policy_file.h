// The policy file (docs/policy-format.md): a trained actor with its observation normalisation and
// the configuration that made it (YAML, numbers in shortest round-trip form), and the pilot that
// flies it (`policy:FILE`).
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "guidance/handoff.h"
#include "guidance/pilot.h"
#include "learning/env.h"
#include "learning/gru.h"
#include "learning/mlp.h"

namespace alight::learning {

struct Policy {
  ObservationKind observation = ObservationKind::kPaper;  ///< paper or extended (resolved)
  BaseSpec base;                                          ///< what the actor's output is added to
  Mlp actor;                                              ///< tanh output: normalised roll, pitch
  /// A recurrent actor's GRU (empty: memoryless). It reads the normalised observation; the actor's
  /// layers then read [normalised observation; the GRU's new state].
  Gru memory;
  Eigen::VectorXf obs_mean, obs_scale;  ///< x_n = clip((x - mean) / scale, +-obs_clip)
  float obs_clip = 5.0f;
  // Provenance.
  std::string config_yaml;             ///< DescribeConfig of the run
  std::vector<std::string> scenarios;  ///< what it was trained on
  long long episodes = 0;
  std::uint64_t seed = 0;
  std::string revision = "unknown";
  double wall_s = 0.0;

  /// The normalised action for one raw observation vector. A recurrent actor needs `state`: its GRU
  /// state (memory.hidden() values, zeros at an episode's start), advanced in place.
  Eigen::Vector2f Act(const Eigen::VectorXf& obs, Eigen::VectorXf* state = nullptr) const;
  bool recurrent() const { return !memory.empty(); }
};

/// Writes the policy atomically.
void SavePolicy(const Policy& policy, const std::string& path);
/// Reads a policy; throws common::InputError "FILE:LINE: key (value) rule".
Policy LoadPolicy(const std::string& path);

/// What a pilot's actor computes: the normalised (roll, pitch) action for one observation vector.
using ActorFunction = std::function<Eigen::Vector2f(const Eigen::VectorXf&)>;

/// Flies an actor: builds the observation vector it was trained on (PolicyInput), runs the actor, adds
/// the base pilot's command; below the task's blind height it hands over to the terminal guidance
/// (guidance/handoff.h). A policy file's actor, or any other (the Python bindings' callables).
class PolicyPilot : public guidance::Pilot {
 public:
  PolicyPilot(std::shared_ptr<const Policy> policy, const engine::Scenario& scenario, std::string name = "policy");
  /// `resolved`: the observation kind the actor expects (paper, extended, estimated or history).
  PolicyPilot(ActorFunction actor, ObservationKind resolved, const BaseSpec& base, const engine::Scenario& scenario,
              std::string name);
  engine::PilotAction Act(const engine::Observation& observation) override;
  std::string Name() const override { return name_; }

 private:
  ActorFunction actor_;
  guidance::BlindHandoff handoff_;
  PolicyInput input_;
  std::string name_;
};

}  // namespace alight::learning
