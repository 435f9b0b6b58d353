// PPO (Schulman et al. 2017): the on-policy actor-critic beside DDPG and TD3. A Gaussian policy whose
// mean is the actor (the same tanh network a policy file keeps; evaluation flies the mean) and whose
// log standard deviations are free parameters; a state-value critic trained on normalised targets
// (running statistics of the returns); generalised advantage estimation (GAE, Schulman et al. 2016);
// the clipped surrogate objective, several epochs of minibatches over each round's episodes, and a
// global gradient-norm clip. With an asymmetric critic (TrainConfig::privileged_critic) the critic
// also sees the true state that only the simulator knows, while the actor sees the camera's view.
// With a recurrent actor (TrainConfig::actor_memory) a GRU carries the actor's memory from step to step;
// the update replays each episode in sequences of ppo_sequence steps from the states the GRU had when
// it acted, and back-propagates through time within them (the recurrent PPO of Pleines et al. 2023).
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "learning/agent.h"
#include "learning/gru.h"
#include "learning/mlp.h"
#include "learning/train_config.h"

namespace alight::learning {

/// A round's on-policy experience: for each environment, its episode's steps in order. Observations
/// are stored as the actor saw them (normalised), so every epoch scores the same inputs.
class Rollout {
 public:
  Rollout(int obs_size, int act_size, int critic_extra = 0, int memory = 0);
  void Clear(int envs);

  /// A step: the actor's input, the critic's extra input (the privileged state; empty without an
  /// asymmetric critic), the recurrent actor's state before the step (empty without one), the sampled
  /// action before clipping and its log-probability, the reward, and how the step ended. A truncated
  /// episode bootstraps from V(next_obs, next_extra) (the time limit is not a terminal state).
  struct Step {
    Eigen::VectorXf obs, extra, memory, action;
    float logp = 0.0f, reward = 0.0f;
    bool terminal = false, truncated = false;
    Eigen::VectorXf next_obs, next_extra;  ///< only on a truncated step
  };
  /// Appends a step of environment `env` (next_obs and next_extra are dropped unless it was truncated).
  void Add(int env, Step step);
  int size() const;  ///< steps of every environment
  int envs() const { return static_cast<int>(steps_.size()); }

  const std::vector<Step>& steps(int env) const { return steps_[env]; }
  int obs_size() const { return obs_; }
  int act_size() const { return act_; }
  int critic_extra() const { return extra_; }
  int memory() const { return memory_; }

 private:
  int obs_, act_, extra_, memory_;
  std::vector<std::vector<Step>> steps_;
};

/// Generalised advantage estimates of one trajectory, in place of `advantages` (same length as
/// rewards): delta_t = r_t + gamma V(s_t+1) - V(s_t), A_t = delta_t + gamma lambda A_t+1, where
/// V(s_T) is `bootstrap` (0 after a terminal step) and values[t] = V(s_t).
void GeneralisedAdvantages(const std::vector<float>& rewards, const std::vector<float>& values, float bootstrap,
                           float gamma, float lambda, std::vector<float>* advantages);

/// Log-density of a diagonal Gaussian at `a` (sum over the dimensions).
float GaussianLogProb(const Eigen::VectorXf& a, const Eigen::VectorXf& mean, const Eigen::VectorXf& log_std);

class PpoAgent {
 public:
  /// `critic_extra`: inputs the critic gets after the observation (the privileged state, 0: none).
  PpoAgent(int obs_size, int act_size, const TrainConfig& config, std::uint64_t seed, int critic_extra = 0);

  /// The policy's mean actions for normalised observations (columns), in [-1, 1]: what it flies in
  /// evaluation (a memoryless actor).
  void Act(const Eigen::MatrixXf& obs_normalised, Eigen::MatrixXf* actions) const;
  /// The recurrent actor's: `memory` (memory_size() x columns) is each column's GRU state before the
  /// step (zeros at an episode's start) and after it on return.
  void Act(const Eigen::MatrixXf& obs_normalised, Eigen::MatrixXf* memory, Eigen::MatrixXf* actions) const;
  bool recurrent() const { return !memory_.empty(); }
  int memory_size() const { return memory_.hidden(); }
  /// Draws an action around `mean` with noise from `rng` (before clipping to the actuator range) and
  /// returns its log-probability.
  float Sample(const Eigen::VectorXf& mean, Rng* rng, Eigen::VectorXf* action) const;
  /// The clipped-surrogate update over a round's experience: ppo_epochs passes of ppo_minibatch steps.
  /// `progress` in [0, 1] is how far the run is (episodes done over its episodes): with ppo_anneal_lr
  /// the step sizes fall linearly from their configured values to 0 at 1.
  UpdateStats Update(const Rollout& rollout, double progress = 0.0);

  const Mlp& actor() const { return actor_; }
  const Gru& memory() const { return memory_; }  ///< empty without a recurrent actor
  const Eigen::VectorXf& log_std() const { return log_std_; }
  long long updates() const { return updates_; }
  Rng& rng() { return rng_; }
  void InitActor(const Mlp& actor) { actor_.SetLayers(actor.Layers()); }
  void InitMemory(const Gru& memory) { memory_.SetWeights(memory.Weights()); }
  /// The value of normalised observations (and extra inputs), in return units (tests, progress).
  Eigen::RowVectorXf Value(const Eigen::MatrixXf& critic_input) const;

  /// As Agent::ForEachState: every float array and counter of the state, in a fixed order.
  template <typename F, typename G>
  void ForEachState(F&& f, G&& g) {
    auto net = [&](Mlp& m) { VisitState(m, f); };
    auto adam = [&](Adam& o) { VisitState(o, f, g); };
    net(actor_);
    f(log_std_.data(), static_cast<size_t>(log_std_.size()));
    adam(actor_opt_);
    if (recurrent()) {
      f(memory_.params(), static_cast<size_t>(memory_.param_count()));
      adam(memory_opt_);
    }
    adam(log_std_opt_);
    net(critic_);
    adam(critic_opt_);
    f(return_stats_.data(), return_stats_.size());
    g(return_count_);
    g(updates_);
  }

 private:
  void BuildBatch(const Rollout& rollout);
  void Minibatch(const std::vector<int>& index, size_t from, size_t to, UpdateStats* stats);
  void SequenceMinibatch(const std::vector<int>& order, size_t from, size_t to, UpdateStats* stats);
  float PolicyGradient(const Eigen::MatrixXf& mean, const std::vector<int>& cols, int count);
  void StepActor();
  void CriticStep(const std::vector<int>& cols, UpdateStats* stats);
  float ReturnMean() const { return return_stats_[0]; }
  float ReturnScale() const;
  void AddReturn(float g);

  TrainConfig config_;
  int obs_, act_, extra_;
  Gru memory_;  ///< the recurrent actor's GRU (empty: none); the actor's layers then see [obs; its state]
  Mlp actor_, critic_;
  Eigen::VectorXf log_std_;
  Adam actor_opt_, log_std_opt_, critic_opt_, memory_opt_;
  std::vector<float> actor_grad_, critic_grad_, log_std_grad_, memory_grad_;
  std::vector<float> return_stats_ = {0.0f, 0.0f};  ///< Welford's mean and M2 of the returns
  long long return_count_ = 0;
  Rng rng_;
  long long updates_ = 0;
  // The batch of one update (every step of the round, environment by environment) and a minibatch.
  Eigen::MatrixXf b_obs_, b_critic_, b_act_, b_memory_;
  Eigen::RowVectorXf logp_, advantages_, targets_;
  std::vector<std::pair<int, int>> sequences_;  ///< recurrent: (first column, steps) of each sequence
  Eigen::MatrixXf mb_obs_, mb_critic_, mb_memory_, mb_hs_, dmean_, dv_;
  std::vector<int> mb_cols_;  ///< the batch column of each minibatch column (-1: padding)
};

}  // namespace alight::learning
