// What the actor sees and what its output means: the observation kinds (the paper's eq. 9 and the
// larger ones for moving decks), residual policies over a base pilot, and the per-episode PolicyInput
// that builds the actor's input and turns its output into a command (docs/training.md).
#pragma once

#include <array>
#include <memory>
#include <string>

#include <Eigen/Core>

#include "common/enum_names.h"
#include "engine/scenario.h"
#include "guidance/pad_filter.h"
#include "guidance/pilot.h"

namespace alight::learning {

/// Which observation vector the pilot sees: kScenario is the scenario's task.observation.
enum class ObservationKind { kScenario, kPaper, kExtended, kEstimated, kHistory };
inline constexpr auto kObservationKindNames =
    std::to_array<common::EnumName<ObservationKind>>({{ObservationKind::kScenario, "scenario"},
                                                      {ObservationKind::kPaper, "paper"},
                                                      {ObservationKind::kExtended, "extended"},
                                                      {ObservationKind::kEstimated, "estimated"},
                                                      {ObservationKind::kHistory, "history"}});
/// By kObservationKindNames; throws common::InputError "observation (NAME) must be scenario, paper, ..."
ObservationKind ObservationKindFromName(const std::string& name);
std::string ObservationKindName(ObservationKind kind);
/// The size of the vector for `kind` once resolved (paper 9, extended and estimated 13, history 37).
int ObservationSize(ObservationKind resolved);
/// Resolves kScenario against a scenario's task.observation.
ObservationKind Resolve(ObservationKind kind, const engine::Scenario& scenario);
/// The paper's state (eq. 9) from the raw observation, each normalised by the task's scales and clipped
/// to [-1, 1]: h, dX_I, dY_I, u, v, p, q, phi, theta (a missing range reads as norm_height).
Eigen::Matrix<double, 9, 1> PaperVector(const engine::Observation& o, const engine::EpisodeSpec& task);
/// The `extended` state for moving carriers: PaperVector, then the image-plane rate of dX_I and dY_I
/// [1/s, clipped to [-1, 1]], then the pilot's previous normalised action (roll, pitch).
Eigen::Matrix<double, 13, 1> ExtendedVector(const engine::Observation& o, const engine::EpisodeSpec& task);
/// The observation vector of a stateless `kind` (paper or extended) as floats.
Eigen::VectorXf ObservationVector(const engine::Observation& o, ObservationKind resolved,
                                  const engine::EpisodeSpec& task);

/// What the actor's output is added to (residual policy learning: Silver et al. 2018, Johannink et
/// al. 2019): nothing, or the PID baseline's command for the same observation.
enum class BasePilot { kNone, kPid };
inline constexpr auto kBasePilotNames =
    std::to_array<common::EnumName<BasePilot>>({{BasePilot::kNone, "none"}, {BasePilot::kPid, "pid"}});
/// By kBasePilotNames; throws common::InputError "base_pilot (NAME) must be none or pid"
BasePilot BasePilotFromName(const std::string& name);
std::string BasePilotName(BasePilot base);
/// The base pilot and the size of the residual: the command is base + residual_scale * actor output.
struct BaseSpec {
  BasePilot pilot = BasePilot::kNone;
  float residual_scale = 1.0f;  ///< (0, 1]; a small residual keeps an untrained critic from spoiling the base
  bool operator==(const BaseSpec&) const = default;
};

/// The actor's input size: the observation's, plus the base pilot's command (2) when there is one.
int PolicyInputs(ObservationKind resolved, BasePilot base);

/// What the actor sees and how its output becomes the command, kept per episode (the pad filter
/// and the PID have state): the observation vector of its kind (`estimated`: eq. 9, then the pad
/// filter's relative velocity of the deck in heading axes over kRelativeVelocityScale (2 m/s), clipped
/// to [-1, 1], then the previous action), with the base pilot's command appended when there is one
/// (the PID's integral and deck-velocity estimate are state the observation does not hold, and its
/// command carries them). `history` is a stacked memory: the estimated vector, then for each of the
/// kHistorySteps previous pilot steps (most recent first; zeros before the episode's first) its image
/// deviation dX_I, dY_I, relative deck velocity and action, so that a memoryless actor can see the
/// deck's and the wind's trend over the last 0.2 s at 20 Hz. Used by the training environment and
/// PolicyPilot alike.
class PolicyInput {
 public:
  PolicyInput(ObservationKind resolved, const BaseSpec& base, const engine::Scenario& scenario);
  ~PolicyInput();
  /// The actor's input for this pilot step's observation (call once per step, in order).
  const Eigen::VectorXf& Observe(const engine::Observation& o);
  /// The command (roll, pitch): the base command plus residual_scale times the actor's output,
  /// clipped to [-1, 1] (without a base pilot: the actor's output, clipped).
  Eigen::Vector2d Command(const Eigen::Vector2d& actor_output) const;

 private:
  ObservationKind kind_;
  engine::EpisodeSpec task_;                             // the normalisation scales of eq. 9
  static constexpr double kRelativeVelocityScale = 2.0;  // [m/s]: a matched deck moves within this
  std::unique_ptr<guidance::PadFilter> pad_;
  std::unique_ptr<guidance::Pilot> pid_;
  double scale_ = 1.0;
  Eigen::Vector2d base_ = Eigen::Vector2d::Zero();
  Eigen::VectorXf x_;
  static constexpr int kHistorySteps = 4;
  using Past = Eigen::Matrix<float, 6, 1>;  // dX_I, dY_I, relative velocity (2), action (2)
  std::array<Past, kHistorySteps> past_{};
};

}  // namespace alight::learning
