// The actor-critic agents: DDPG (Lillicrap et al., the paper's learner) and TD3 (Fujimoto et al.:
// twin critics, target policy smoothing, delayed actor updates), on learning::Mlp.
#pragma once

#include <memory>
#include <vector>

#include <Eigen/Core>

#include "learning/mlp.h"
#include "learning/replay_buffer.h"
#include "learning/train_config.h"

namespace alight::learning {

/// Q(s, a): a joint MLP on [s; a], or the paper's split first layer (state units and action units,
/// concatenated) followed by the rest.
class Critic {
 public:
  Critic() = default;
  Critic(int obs, int act, const TrainConfig& c);
  void Init(Rng* rng);
  /// Q for a batch (1 x n).
  const Eigen::MatrixXf& Forward(const Eigen::MatrixXf& s, const Eigen::MatrixXf& a);
  /// Back-propagates dL/dQ: parameter gradients into grads() (when `param_grads`), and dL/da.
  const Eigen::MatrixXf& Backward(const Eigen::MatrixXf& dq, bool param_grads);
  std::vector<Mlp>& nets() { return nets_; }
  const std::vector<Mlp>& nets() const { return nets_; }
  std::vector<std::vector<float>>& grads() { return grads_; }
  void SoftUpdate(const Critic& other, float tau);

 private:
  bool split_ = false;
  int obs_ = 0, act_ = 0;
  std::vector<Mlp> nets_;  // joint: {head}; split: {state branch, action branch, head}
  std::vector<std::vector<float>> grads_;
  Eigen::MatrixXf x_, dx_, da_;
};

/// Statistics of one update call, for progress lines.
struct UpdateStats {
  float critic_loss = 0.0f;
  float actor_q = 0.0f;  ///< mean Q(s, pi(s)) at the last actor update
};

class Agent {
 public:
  Agent(int obs_size, int act_size, const TrainConfig& config, std::uint64_t seed);

  /// Deterministic actions for normalised observations (columns), in [-1, 1].
  void Act(const Eigen::MatrixXf& obs_normalised, Eigen::MatrixXf* actions) const;
  /// One gradient step on a batch from `buffer` (observations in the buffer are raw; `norm` applies).
  UpdateStats Update(const ReplayBuffer& buffer, const Normaliser& norm);

  const Mlp& actor() const { return actor_; }
  const TrainConfig& config() const { return config_; }
  long long updates() const { return updates_; }

  /// Visits every float array of the agent's state (networks, targets, Adam moments) and every
  /// counter in a fixed order: f(float* data, size_t n) and g(long long& counter) (checkpoints).
  template <typename F, typename G>
  void ForEachState(F&& f, G&& g) {
    auto net = [&](Mlp& m) { VisitState(m, f); };
    auto adam = [&](Adam& o) { VisitState(o, f, g); };
    net(actor_);
    net(actor_target_);
    adam(actor_opt_);
    for (size_t k = 0; k < critics_.size(); ++k) {
      for (auto& m : critics_[k].nets()) net(m);
      for (auto& m : critic_targets_[k].nets()) net(m);
      for (auto& o : critic_opts_[k]) adam(o);
    }
    g(updates_);
  }
  Rng& rng() { return rng_; }
  /// Starts from another actor's weights (and its target from the same); throws
  /// std::invalid_argument when the shapes differ.
  void InitActor(const Mlp& actor) {
    actor_.SetLayers(actor.Layers());
    actor_target_ = actor_;
  }

 private:
  TrainConfig config_;
  int obs_, act_;
  Mlp actor_, actor_target_;
  std::vector<float> actor_grad_;
  Adam actor_opt_;
  std::vector<Critic> critics_, critic_targets_;  // 1 (DDPG) or 2 (TD3)
  std::vector<std::vector<Adam>> critic_opts_;
  Rng rng_;
  long long updates_ = 0;
  // Batch workspace (no allocation once sized).
  Eigen::MatrixXf s_, a_, s2_, a2_, noise_, q_target_, dq_, pi_, bc_da_;
  Eigen::RowVectorXf r_, d_;
};

}  // namespace alight::learning
