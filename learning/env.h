// The learning environment over scenario files (the paper's pilot problem): Reset samples a
// concrete scenario for (seed, episode); Step holds the action for one pilot period of 1 ms physics
// steps and returns eq. (11)'s reward of the observation it leads to. One UAV is the learner's (UAV 0
// unless SetLearner chose another); every other UAV of the scenario waits or follows the deck
// (guidance::HoldPilot in follow mode).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/episode.h"
#include "guidance/handoff.h"
#include "learning/policy_input.h"
#include "scenarios/scenario_spec.h"

namespace alight::learning {

struct EnvStep {
  float reward = 0.0f;  ///< eq. (11) of the observation after the step (0 when the pad is not seen)
  /// Ended by target loss, a non-finite state, or reaching the blind height (the learner's control
  /// ends there: the hand-off flies the rest, which earns no reward, and the episode's outcome is
  /// the touchdown it makes).
  bool terminal = false;
  bool truncated = false;  ///< ended by the time limit (not a terminal state: bootstrap through it)
  bool done() const { return terminal || truncated; }
};

/// Called after each episode is built, before it runs, on the thread that owns it (e.g. to switch its
/// cameras to the rendered pipeline: apps/rendered_cameras.h); what it returns is kept alive until
/// the next episode replaces it.
using EpisodeAttach = std::function<std::shared_ptr<void>(engine::Episode&, const engine::Scenario&)>;

/// One environment. Build and step it on one thread (its Bullet world belongs to that thread).
class LandingEnv {
 public:
  /// `scenario_paths`: the spec files episodes are drawn from; `observation` which vector to expose
  /// (kScenario: each file's task.observation; all files must then agree).
  LandingEnv(const std::vector<std::string>& scenario_paths, ObservationKind observation, BaseSpec base = {});
  ~LandingEnv();

  int scenario_count() const { return static_cast<int>(specs_.size()); }
  int observation_size() const { return obs_size_; }
  ObservationKind observation_kind() const { return kind_; }

  /// Starts episode `episode` of scenario `scenario` under `seed` (the same triple: the same episode),
  /// drawn at the curriculum's `difficulty` (scenarios::Sample; 1: the file as written).
  void Reset(int scenario, std::uint64_t seed, std::uint64_t episode, double difficulty = 1.0);
  /// The current observation (after Reset or a Step that did not end the episode).
  const Eigen::VectorXf& observation() const { return obs_; }
  const engine::Observation& raw_observation() const { return raw_; }
  /// Applies the normalised (roll, pitch) action for one pilot period.
  EnvStep Step(const Eigen::Vector2f& action);
  /// The PID baseline's command for the current observation (demonstrations): call it at every step
  /// of an episode or at none (the PID keeps state from step to step).
  Eigen::Vector2f DemoAction();

  /// Which UAV of the scenario the agent flies from the next Reset on (default 0; Reset throws
  /// common::InputError when the scenario has no such UAV).
  void SetLearner(int uav) { learner_ = uav; }
  int learner() const { return learner_; }

  /// The hook every later Reset calls on its new episode (empty: none, the oracle camera).
  void SetAttach(EpisodeAttach attach) { attach_ = std::move(attach); }
  /// Drops what the hook attached to the current episode (call on the owning thread, when no more
  /// steps follow: the episode's cameras point into it).
  void ReleaseAttached() { attached_.reset(); }

  bool done() const { return done_; }
  const engine::Episode& episode() const { return *episode_; }
  const engine::UavOutcome& outcome() const { return episode_->outcome(learner_); }

 private:
  void ObserveLearner();
  void FlyHandoff();

  std::vector<scenarios::ScenarioSpec> specs_;
  ObservationKind kind_;
  int obs_size_ = 0;
  int learner_ = 0;
  std::unique_ptr<engine::Episode> episode_;
  EpisodeAttach attach_;
  std::shared_ptr<void> attached_;                        // what attach_ returned for episode_
  std::vector<std::unique_ptr<guidance::Pilot>> others_;  // nullptr for UAV 0
  std::vector<guidance::Pilot*> other_pilots_;
  std::unique_ptr<guidance::BlindHandoff> handoff_;
  BaseSpec base_;
  std::unique_ptr<PolicyInput> input_;
  std::unique_ptr<guidance::Pilot> demo_;
  engine::Observation raw_;
  Eigen::VectorXf obs_;
  bool done_ = true;
};

/// The size of PrivilegedState.
inline constexpr int kPrivilegedSize = 6;
/// What an asymmetric critic sees beside the observation (TrainConfig::privileged_critic): the true
/// position and velocity of the learner's UAV relative to the pad, horizontal parts in the UAV's
/// heading axes (forward, left), over 5 m and 2 m/s; the vertical parts over 10 m and 2 m/s. Only the
/// simulator knows them; the actor never sees them.
Eigen::VectorXf PrivilegedState(const LandingEnv& env);

}  // namespace alight::learning
