// The learning environment over scenario files (ARCHITECTURE.md's "pilot problem"): Reset samples a
// concrete scenario for (seed, episode); Step holds the action for one pilot period of 1 ms physics
// steps and returns eq. (11)'s reward of the observation it leads to. UAV 0 is the learner's; any
// other UAV of the scenario waits or follows the deck (engine::HoldPilot in follow mode).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/episode.h"
#include "learning/handoff.h"
#include "scenarios/scenario_spec.h"

namespace alight::learning {

/// Which observation vector the pilot sees.
enum class ObservationKind { kScenario, kPaper, kExtended };
ObservationKind ObservationKindFromName(const std::string& name);  ///< "scenario", "paper", "extended"
std::string ObservationKindName(ObservationKind kind);
/// The size of the vector for `kind` once resolved (paper 9, extended 13).
int ObservationSize(ObservationKind resolved);
/// Resolves kScenario against a scenario's task.observation.
ObservationKind Resolve(ObservationKind kind, const engine::Scenario& scenario);
/// The observation vector of `kind` (resolved) as floats.
Eigen::VectorXf ObservationVector(const engine::Observation& o, ObservationKind resolved);

/// What the actor's output is added to (residual policy learning: Silver et al. 2018, Johannink et
/// al. 2019): nothing, or the PID baseline's command for the same observation.
enum class BasePilot { kNone, kPid };
BasePilot BasePilotFromName(const std::string& name);  ///< "none", "pid"
std::string BasePilotName(BasePilot base);
/// The base pilot and the size of the residual: the command is base + residual_scale * actor output.
struct BaseSpec {
  BasePilot pilot = BasePilot::kNone;
  float residual_scale = 1.0f;  ///< (0, 1]; a small residual keeps an untrained critic from spoiling the base
  bool operator==(const BaseSpec&) const = default;
};

/// The actor's input size: the observation's, plus the base pilot's command (2) when there is one.
int PolicyInputs(ObservationKind resolved, BasePilot base);

/// The base pilot's part of the command, kept per episode (the PID has state). A residual actor also
/// sees the base command: the PID's integral and deck-velocity estimate are state the observation
/// does not hold, and its command carries them.
class BaseCommand {
 public:
  BaseCommand(const BaseSpec& base, const engine::Scenario& scenario);
  ~BaseCommand();
  /// Runs the base pilot on this pilot step's observation (once per step, in order).
  void Observe(const engine::Observation& o);
  /// The observation vector with the base command appended (unchanged without a base pilot).
  Eigen::VectorXf Extend(const Eigen::VectorXf& observation) const;
  /// The command (roll, pitch): the base command plus residual_scale times the actor's output,
  /// clipped to [-1, 1] (without a base pilot: the actor's output, clipped).
  Eigen::Vector2d Apply(const Eigen::Vector2d& residual) const;

 private:
  std::unique_ptr<engine::Pilot> pid_;
  double scale_ = 1.0;
  Eigen::Vector2d base_ = Eigen::Vector2d::Zero();
};

struct EnvStep {
  float reward = 0.0f;     ///< eq. (11) of the observation after the step (0 when the pad is not seen)
  /// Ended by target loss, a non-finite state, or reaching the blind height (the learner's control
  /// ends there: the hand-off flies the rest, which earns no reward, and the episode's outcome is
  /// the touchdown it makes).
  bool terminal = false;
  bool truncated = false;  ///< ended by the time limit (not a terminal state: bootstrap through it)
  bool done() const { return terminal || truncated; }
};

/// One environment. Build and step it on one thread (its Bullet world belongs to that thread).
class LandingEnv {
 public:
  /// `scenario_paths`: the spec files episodes are drawn from; `observation` which vector to expose
  /// (kScenario: each file's task.observation; all files must then agree).
  LandingEnv(const std::vector<std::string>& scenario_paths, ObservationKind observation,
             BaseSpec base = {});
  ~LandingEnv();

  int scenario_count() const { return static_cast<int>(specs_.size()); }
  int observation_size() const { return obs_size_; }
  ObservationKind observation_kind() const { return kind_; }

  /// Starts episode `episode` of scenario `scenario` under `seed` (the same triple: the same episode).
  void Reset(int scenario, std::uint64_t seed, std::uint64_t episode);
  /// The current observation (after Reset or a Step that did not end the episode).
  const Eigen::VectorXf& observation() const { return obs_; }
  const engine::Observation& raw_observation() const { return raw_; }
  /// Applies the normalised (roll, pitch) action for one pilot period.
  EnvStep Step(const Eigen::Vector2f& action);

  bool done() const { return done_; }
  const engine::Episode& episode() const { return *episode_; }
  const engine::UavOutcome& outcome() const { return episode_->outcome(0); }

 private:
  void ObserveLearner();
  void FlyHandoff();

  std::vector<scenarios::ScenarioSpec> specs_;
  ObservationKind kind_;
  int obs_size_ = 0;
  std::unique_ptr<engine::Episode> episode_;
  std::vector<engine::HoldPilot> others_;
  std::unique_ptr<BlindHandoff> handoff_;
  BaseSpec base_;
  std::unique_ptr<BaseCommand> base_command_;
  long long pilot_every_ = 50;
  engine::Observation raw_;
  Eigen::VectorXf obs_;
  bool done_ = true;
};

}  // namespace alight::learning
