// PolicyInput, the observation kinds and the base pilots.
#include "learning/policy_input.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "common/input_error.h"
#include "guidance/baselines.h"

namespace alight::learning {

ObservationKind ObservationKindFromName(const std::string& name) {
  if (const auto kind = common::FromName(kObservationKindNames, name)) return *kind;
  throw common::InputError("observation (" + name + ") must be " + common::AllowedNames(kObservationKindNames));
}

std::string ObservationKindName(ObservationKind kind) {
  return std::string(common::NameOf(kObservationKindNames, kind));
}

int ObservationSize(ObservationKind resolved) {
  if (resolved == ObservationKind::kHistory) return 37;
  return resolved == ObservationKind::kPaper ? 9 : 13;
}

ObservationKind Resolve(ObservationKind kind, const engine::Scenario& scenario) {
  if (kind != ObservationKind::kScenario) return kind;
  switch (scenario.episode_spec.observation) {
    case engine::TaskObservation::kPaper: return ObservationKind::kPaper;
    case engine::TaskObservation::kExtended: return ObservationKind::kExtended;
    case engine::TaskObservation::kEstimated: return ObservationKind::kEstimated;
  }
  return ObservationKind::kPaper;
}

Eigen::Matrix<double, 9, 1> PaperVector(const engine::Observation& o, const engine::EpisodeSpec& e) {
  constexpr double kDegToRad = std::numbers::pi / 180.0;
  auto clip = [](double v) { return std::clamp(v, -1.0, 1.0); };
  const double h = std::isnan(o.h) ? e.norm_height : o.h;
  Eigen::Matrix<double, 9, 1> x;
  x << clip(2.0 * h / e.norm_height - 1.0), clip(o.d_norm.x()), clip(o.d_norm.y()), clip(o.uv_B.x() / e.norm_velocity),
      clip(o.uv_B.y() / e.norm_velocity), clip(o.pq_B.x() / e.norm_rate), clip(o.pq_B.y() / e.norm_rate),
      clip(o.euler[0] / (e.norm_angle_deg * kDegToRad)), clip(o.euler[1] / (e.norm_angle_deg * kDegToRad));
  return x;
}

Eigen::Matrix<double, 13, 1> ExtendedVector(const engine::Observation& o, const engine::EpisodeSpec& task) {
  Eigen::Matrix<double, 13, 1> x;
  x.head<9>() = PaperVector(o, task);
  x.segment<2>(9) = o.d_rate.cwiseMax(-1.0).cwiseMin(1.0);
  x.tail<2>() = o.last_action;
  return x;
}

Eigen::VectorXf ObservationVector(const engine::Observation& o, ObservationKind resolved,
                                  const engine::EpisodeSpec& task) {
  if (resolved == ObservationKind::kExtended) return ExtendedVector(o, task).cast<float>();
  return PaperVector(o, task).cast<float>();
}

BasePilot BasePilotFromName(const std::string& name) {
  if (const auto base = common::FromName(kBasePilotNames, name)) return *base;
  throw common::InputError("base_pilot (" + name + ") must be " + common::AllowedNames(kBasePilotNames));
}

std::string BasePilotName(BasePilot base) { return std::string(common::NameOf(kBasePilotNames, base)); }

PolicyInput::PolicyInput(ObservationKind resolved, const BaseSpec& base, const engine::Scenario& scenario)
    : kind_(resolved), task_(scenario.episode_spec) {
  if (kind_ == ObservationKind::kEstimated || kind_ == ObservationKind::kHistory)
    pad_ = std::make_unique<guidance::PadFilter>(scenario);
  for (auto& p : past_) p.setZero();
  if (base.pilot == BasePilot::kPid) {
    pid_ = std::make_unique<guidance::PidGuidancePilot>(scenario);
    scale_ = base.residual_scale;
  }
}

PolicyInput::~PolicyInput() = default;

int PolicyInputs(ObservationKind resolved, BasePilot base) {
  return ObservationSize(resolved) + (base == BasePilot::kNone ? 0 : 2);
}

const Eigen::VectorXf& PolicyInput::Observe(const engine::Observation& o) {
  if (pid_) {
    const engine::PilotAction b = pid_->Act(o);
    base_ = Eigen::Vector2d(b.roll, b.pitch);
  }
  const int n = ObservationSize(kind_);
  x_.resize(n + (pid_ ? 2 : 0));
  if (pad_) {
    pad_->Update(o);
    x_.head<13>() = ExtendedVector(o, task_).cast<float>();
    const Eigen::Vector2d rel_v = (pad_->RelativeVelocity() / kRelativeVelocityScale).cwiseMax(-1.0).cwiseMin(1.0);
    x_.segment<2>(9) = rel_v.cast<float>();
    if (kind_ == ObservationKind::kHistory) {
      for (int k = 0; k < kHistorySteps; ++k) x_.segment<6>(13 + 6 * k) = past_[k];
      for (int k = kHistorySteps - 1; k > 0; --k) past_[k] = past_[k - 1];
      past_[0] << x_[1], x_[2], x_[9], x_[10], x_[11], x_[12];
    }
  } else {
    x_.head(n) = ObservationVector(o, kind_, task_);
  }
  if (pid_) x_.tail<2>() = base_.cast<float>();
  return x_;
}

Eigen::Vector2d PolicyInput::Command(const Eigen::Vector2d& actor_output) const {
  return (base_ + scale_ * actor_output).cwiseMax(-1.0).cwiseMin(1.0);
}

}  // namespace alight::learning
