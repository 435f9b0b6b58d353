// LocalEnvGroup: the trainer's environments on this process's threads.
#include "learning/env_group.h"

namespace alight::learning {

LocalEnvGroup::LocalEnvGroup(const EnvGroupSpec& spec)
    : pool_(spec.count, spec.scenarios, spec.observation, spec.threads, spec.base),
      kind_(pool_.env(0).observation_kind()),
      obs_size_(pool_.env(0).observation_size()),
      scenario_count_(pool_.env(0).scenario_count()) {
  for (int i = 0; i < pool_.size(); ++i) pool_.env(i).SetAttach(spec.attach);
}

void LocalEnvGroup::Reset(const std::vector<ResetRequest>& requests) {
  pool_.ForEach({}, [&](int i, LandingEnv& env) {
    env.Reset(requests[i].scenario, requests[i].seed, requests[i].episode, requests[i].difficulty);
  });
}

void LocalEnvGroup::Step(const std::vector<char>& active, const Eigen::MatrixXf& actions,
                         const std::vector<int>& column, std::vector<EnvStep>* steps) {
  pool_.ForEach(active, [&](int i, LandingEnv& env) { (*steps)[i] = env.Step(actions.col(column[i])); });
}

void LocalEnvGroup::DemoActions(const std::vector<char>& active, std::vector<Eigen::Vector2f>* actions) {
  // On the caller's thread, as the trainer always asked it (the PID is cheap).
  for (int i = 0; i < pool_.size(); ++i)
    if (active[i]) (*actions)[i] = pool_.env(i).DemoAction();
}

EpisodeEnd LocalEnvGroup::end(int i) const { return EndOf(pool_.env(i)); }

void LocalEnvGroup::ReleaseAttached() {
  pool_.ForEach({}, [](int, LandingEnv& env) { env.ReleaseAttached(); });
}

EpisodeEnd EndOf(const LandingEnv& env) {
  const engine::UavOutcome& out = env.outcome();
  EpisodeEnd e;
  e.reason = out.reason;
  e.touched_down = out.touched_down;
  e.success = out.touched_down && out.touchdown.success;
  e.touchdown_distance = out.touched_down ? out.touchdown.distance : -1.0;
  return e;
}

}  // namespace alight::learning
