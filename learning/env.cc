// LandingEnv: scenario sampling, the pilot period loop and eq. (11)'s reward.
#include "learning/env.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "common/input_error.h"
#include "guidance/baselines.h"
#include "guidance/pilot_loop.h"
#include "scenarios/scenario_file.h"

namespace alight::learning {

LandingEnv::LandingEnv(const std::vector<std::string>& scenario_paths, ObservationKind observation, BaseSpec base)
    : kind_(observation), base_(base) {
  if (scenario_paths.empty()) throw common::InputError("the environment needs at least one scenario file");
  for (const auto& p : scenario_paths) specs_.push_back(scenarios::LoadScenarioSpec(p));
  // Resolve the observation from the first episode of each file; they must agree.
  ObservationKind resolved = ObservationKind::kScenario;
  for (size_t i = 0; i < specs_.size(); ++i) {
    const engine::Scenario s = scenarios::ParseScenario(scenarios::Sample(specs_[i], specs_[i].seed, 0));
    const ObservationKind k = Resolve(kind_, s);
    if (i > 0 && k != resolved)
      throw common::InputError(scenario_paths[i] + ": task.observation (" +
                               std::string(common::NameOf(engine::kTaskObservationNames, s.episode_spec.observation)) +
                               ") differs from " + scenario_paths[0] + "'s; choose one with --observation");
    resolved = k;
  }
  kind_ = resolved;
  obs_size_ = PolicyInputs(kind_, base_.pilot);
}

LandingEnv::~LandingEnv() = default;

void LandingEnv::Reset(int scenario, std::uint64_t seed, std::uint64_t episode, double difficulty) {
  const auto& spec = specs_.at(scenario);
  engine::Scenario s =
      scenarios::ParseScenario(scenarios::Sample(spec, seed, episode, scenarios::SampleMode::kRandom, 0, difficulty));
  if (learner_ >= static_cast<int>(s.uavs.size()))
    throw common::InputError(spec.source + ": uav (" + std::to_string(learner_) +
                             ") must be below the scenario's UAV count (" + std::to_string(s.uavs.size()) + ")");
  // The other UAVs wait or follow the deck; the learner's command is the agent's (or the hand-off's).
  others_.clear();
  for (int i = 0; i < static_cast<int>(s.uavs.size()); ++i)
    others_.push_back(
        i == learner_ ? nullptr : std::make_unique<guidance::HoldPilot>(s.episode_spec.max_tilt_deg, /*follow=*/true));
  other_pilots_.clear();
  for (const auto& p : others_) other_pilots_.push_back(p.get());
  handoff_ = std::make_unique<guidance::BlindHandoff>(s);
  input_ = std::make_unique<PolicyInput>(kind_, base_, s);
  demo_ = std::make_unique<guidance::PidGuidancePilot>(s);
  attached_.reset();
  episode_ = std::make_unique<engine::Episode>(s);
  if (attach_) attached_ = attach_(*episode_, s);
  done_ = false;
  // A learner that starts late waits (the episode holds it) until its start time.
  while (!episode_->Active(learner_) && !episode_->Done()) episode_->StepPhysics();
  if (!episode_->Active(learner_)) {
    done_ = true;
    obs_.setZero(obs_size_);
    return;
  }
  ObserveLearner();
  handoff_->Engaged(raw_);  // the hand-off follows the pad from the first observation
}

void LandingEnv::ObserveLearner() {
  raw_ = episode_->Observe(learner_);
  obs_ = input_->Observe(raw_);
}

void LandingEnv::FlyHandoff() {
  engine::Episode& ep = *episode_;
  while (ep.Active(learner_)) {
    const engine::Observation o = ep.Observe(learner_);
    handoff_->Engaged(o);
    ep.SetAction(learner_, handoff_->Act(o), o);
    guidance::AskPilots(&ep, other_pilots_);
    ep.AdvancePilotPeriod(learner_);
  }
}

Eigen::Vector2f LandingEnv::DemoAction() {
  const engine::PilotAction a = demo_->Act(raw_);
  return Eigen::Vector2f(static_cast<float>(a.roll), static_cast<float>(a.pitch));
}

EnvStep LandingEnv::Step(const Eigen::Vector2f& action) {
  if (done_) throw std::logic_error("LandingEnv::Step after the episode ended; call Reset");
  engine::Episode& ep = *episode_;
  const Eigen::Vector2d command = input_->Command(action.cast<double>());
  engine::PilotAction a;
  a.roll = command.x();
  a.pitch = command.y();
  a.climb_rate = handoff_->ClimbRate();  // the heave-aware descent (guidance/descent.h)
  ep.SetAction(learner_, a, raw_);
  guidance::AskPilots(&ep, other_pilots_);
  ep.AdvancePilotPeriod(learner_);

  EnvStep r;
  const engine::UavOutcome& o = ep.outcome(learner_);
  if (ep.Active(learner_)) {
    ObserveLearner();
    r.reward = raw_.target_seen ? static_cast<float>(engine::PaperReward(raw_.d_norm)) : 0.0f;
    if (!handoff_->Engaged(raw_)) return r;
    // Below the blind height: the hand-off flies to the end; the learner's episode ends here.
    FlyHandoff();
    done_ = true;
    r.terminal = true;
    return r;
  }
  done_ = true;
  r.truncated = o.reason == engine::EndReason::kTimeLimit;
  r.terminal = !r.truncated;
  // The final state: what the camera shows now (the pad's reward if still seen, else nothing).
  raw_ = ep.Observe(learner_);
  obs_ = input_->Observe(raw_);
  if (!obs_.allFinite()) obs_.setZero();  // a non-finite end: nothing of it may reach the networks
  r.reward = raw_.target_seen && o.reason != engine::EndReason::kTargetLost
                 ? static_cast<float>(engine::PaperReward(raw_.d_norm))
                 : 0.0f;
  return r;
}

Eigen::VectorXf PrivilegedState(const LandingEnv& env) {
  const engine::Observation& o = env.raw_observation();
  const double c = std::cos(o.euler.z()), s = std::sin(o.euler.z());
  auto heading = [&](const Eigen::Vector3d& w) {
    return Eigen::Vector2d(c * w.x() + s * w.y(), -s * w.x() + c * w.y());
  };
  const Eigen::Vector3d dp = o.p_W - o.pad_W, dv = o.v_W - o.pad_v_W;
  Eigen::VectorXf x(kPrivilegedSize);
  const Eigen::Vector2d hp = heading(dp) / 5.0, hv = heading(dv) / 2.0;
  x << static_cast<float>(hp.x()), static_cast<float>(hp.y()), static_cast<float>(dp.z() / 10.0),
      static_cast<float>(hv.x()), static_cast<float>(hv.y()), static_cast<float>(dv.z() / 2.0);
  return x;
}

}  // namespace alight::learning
