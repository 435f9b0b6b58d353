// DDPG and TD3 updates.
#include "learning/agent.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace alight::learning {

namespace {

std::vector<LayerShape> Hidden(const std::vector<int>& widths, size_t from, Activation out_act, int out) {
  std::vector<LayerShape> l;
  for (size_t i = from; i < widths.size(); ++i) l.push_back({widths[i], Activation::kRelu});
  l.push_back({out, out_act});
  return l;
}

}  // namespace

Critic::Critic(int obs, int act, const TrainConfig& c) : split_(c.critic_split_state > 0), obs_(obs), act_(act) {
  if (split_) {
    nets_.emplace_back(obs, std::vector<LayerShape>{{c.critic_split_state, Activation::kRelu}});
    nets_.emplace_back(act, std::vector<LayerShape>{{c.critic_hidden[0] - c.critic_split_state, Activation::kRelu}});
    nets_.emplace_back(c.critic_hidden[0], Hidden(c.critic_hidden, 1, Activation::kLinear, 1));
  } else {
    nets_.emplace_back(obs + act, Hidden(c.critic_hidden, 0, Activation::kLinear, 1));
  }
  for (auto& n : nets_) grads_.emplace_back(n.param_count(), 0.0f);
}

void Critic::Init(Rng* rng) {
  for (size_t i = 0; i < nets_.size(); ++i) nets_[i].Init(rng, i + 1 == nets_.size() ? 3e-3f : 1.0f);
  if (split_) {
    // The branches are hidden layers: fan-in initialisation for them too.
    for (int i = 0; i < 2; ++i) {
      Mlp& m = nets_[i];
      const double r = 1.0 / std::sqrt(static_cast<double>(m.inputs()));
      for (int k = 0; k < m.param_count(); ++k) m.params()[k] = static_cast<float>(rng->Uniform(-r, r));
    }
  }
}

const Eigen::MatrixXf& Critic::Forward(const Eigen::MatrixXf& s, const Eigen::MatrixXf& a) {
  const Eigen::Index n = s.cols();
  if (split_) {
    const Eigen::MatrixXf& hs = nets_[0].Forward(s);
    const Eigen::MatrixXf& ha = nets_[1].Forward(a);
    x_.resize(hs.rows() + ha.rows(), n);
    x_.topRows(hs.rows()) = hs;
    x_.bottomRows(ha.rows()) = ha;
    return nets_[2].Forward(x_);
  }
  x_.resize(obs_ + act_, n);
  x_.topRows(obs_) = s;
  x_.bottomRows(act_) = a;
  return nets_[0].Forward(x_);
}

const Eigen::MatrixXf& Critic::Backward(const Eigen::MatrixXf& dq, bool param_grads) {
  if (split_) {
    dx_ = nets_[2].Backward(dq, param_grads ? grads_[2].data() : nullptr);
    const int hs = nets_[0].outputs();
    if (param_grads) nets_[0].Backward(dx_.topRows(hs), grads_[0].data());
    da_ = nets_[1].Backward(dx_.bottomRows(dx_.rows() - hs), param_grads ? grads_[1].data() : nullptr);
    return da_;
  }
  const Eigen::MatrixXf& dx = nets_[0].Backward(dq, param_grads ? grads_[0].data() : nullptr);
  da_ = dx.bottomRows(act_);
  return da_;
}

void Critic::SoftUpdate(const Critic& other, float tau) {
  for (size_t i = 0; i < nets_.size(); ++i) nets_[i].SoftUpdate(other.nets_[i], tau);
}

Agent::Agent(int obs_size, int act_size, const TrainConfig& config, std::uint64_t seed)
    : config_(config), obs_(obs_size), act_(act_size), rng_(seed) {
  Validate(config_);
  actor_ = Mlp(obs_size, Hidden(config_.actor_hidden, 0, Activation::kTanh, act_size));
  actor_.Init(&rng_);
  actor_target_ = actor_;
  actor_grad_.assign(actor_.param_count(), 0.0f);
  const AdamConfig actor_adam{config_.actor_lr, config_.adam_beta1, config_.adam_beta2, config_.adam_eps};
  const AdamConfig critic_adam{config_.critic_lr, config_.adam_beta1, config_.adam_beta2, config_.adam_eps};
  actor_opt_ = Adam(actor_.param_count(), actor_adam);
  const int n_critics = config_.algo == Algo::kTd3 ? 2 : 1;
  for (int k = 0; k < n_critics; ++k) {
    critics_.emplace_back(obs_size, act_size, config_);
    critics_.back().Init(&rng_);
    critic_targets_.push_back(critics_.back());
    critic_opts_.emplace_back();
    for (auto& n : critics_.back().nets()) critic_opts_.back().emplace_back(n.param_count(), critic_adam);
  }
}

void Agent::Act(const Eigen::MatrixXf& obs_normalised, Eigen::MatrixXf* actions) const {
  actor_.Predict(obs_normalised, actions);
}

UpdateStats Agent::Update(const ReplayBuffer& buffer, const Normaliser& norm) {
  const TrainConfig& c = config_;
  const bool td3 = c.algo == Algo::kTd3;
  const int n = c.batch;
  buffer.Sample(n, &rng_, &s_, &a_, &r_, &s2_, &d_);
  norm.Apply(&s_);
  norm.Apply(&s2_);

  // Target: y = r + gamma (1 - terminal) min_k Q'_k(s', a'), a' = pi'(s') (+ clipped noise for TD3).
  actor_target_.Predict(s2_, &a2_);
  if (td3) {
    noise_.resize(act_, n);
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < act_; ++i)
        noise_(i, j) =
            std::clamp(static_cast<float>(rng_.Normal()) * c.target_noise, -c.target_noise_clip, c.target_noise_clip);
    a2_ = (a2_ + noise_).cwiseMax(-1.0f).cwiseMin(1.0f);
  }
  q_target_ = critic_targets_[0].Forward(s2_, a2_);
  for (size_t k = 1; k < critic_targets_.size(); ++k)
    q_target_ = q_target_.cwiseMin(critic_targets_[k].Forward(s2_, a2_));
  // n-step transitions bootstrap with gamma^n (n = 1: gamma itself).
  const float gamma_n = static_cast<float>(std::pow(static_cast<double>(c.gamma), c.n_step));
  q_target_ = (r_.array() + gamma_n * (1.0f - d_.array()) * q_target_.row(0).array()).matrix();

  // Critics: minimise mean (Q_k(s, a) - y)^2.
  UpdateStats stats;
  for (size_t k = 0; k < critics_.size(); ++k) {
    const Eigen::MatrixXf& q = critics_[k].Forward(s_, a_);
    dq_ = q - q_target_;
    stats.critic_loss += dq_.squaredNorm() / static_cast<float>(n);
    dq_ *= 2.0f / static_cast<float>(n);
    critics_[k].Backward(dq_, true);
    auto& nets = critics_[k].nets();
    for (size_t i = 0; i < nets.size(); ++i) critic_opts_[k][i].Step(nets[i].params(), critics_[k].grads()[i].data());
  }
  ++updates_;

  // Actor (every policy_delay updates for TD3): maximise Q_1(s, pi(s)); then the targets follow.
  // During the burn-in only the critics learn (they first learn the value of the initial actor).
  if (updates_ % (td3 ? c.policy_delay : 1) == 0) {
    if (updates_ > c.actor_burn_in) {
      pi_ = actor_.Forward(s_);
      const Eigen::MatrixXf& q = critics_[0].Forward(s_, pi_);
      stats.actor_q = q.mean();
      const float q_abs = q.array().abs().mean();
      dq_.setConstant(1, n, -1.0f / static_cast<float>(n));
      const Eigen::MatrixXf& da = critics_[0].Backward(dq_, false);
      if (c.bc_alpha > 0.0f) {
        // TD3+BC (Fujimoto and Gu 2021): maximise lambda Q(s, pi(s)) - (pi(s) - a)^2, lambda = alpha /
        // mean |Q|: the actor stays near the actions in the buffer (demonstrations, its own past), where
        // the critic has seen data, instead of chasing the critic's extrapolation.
        const float lambda = c.bc_alpha / std::max(1e-6f, q_abs);
        bc_da_ = lambda * da + (2.0f / static_cast<float>(n)) * (pi_ - a_);
        actor_.Backward(bc_da_, actor_grad_.data());
      } else {
        actor_.Backward(da, actor_grad_.data());
      }
      actor_opt_.Step(actor_.params(), actor_grad_.data());
      actor_target_.SoftUpdate(actor_, c.tau);
    }
    for (size_t k = 0; k < critics_.size(); ++k) critic_targets_[k].SoftUpdate(critics_[k], c.tau);
  }
  return stats;
}

}  // namespace alight::learning
