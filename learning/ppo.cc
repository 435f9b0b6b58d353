// PPO's rollout, advantages and clipped-surrogate update.
#include "learning/ppo.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace alight::learning {

namespace {

constexpr float kHalfLog2Pi = 0.91893853320467274f;  // 0.5 log(2 pi)
constexpr float kMinLogStd = -5.0f, kMaxLogStd = 1.0f;

std::vector<LayerShape> Layers(const std::vector<int>& hidden, Activation out_act, int out) {
  std::vector<LayerShape> l;
  for (int w : hidden) l.push_back({w, Activation::kRelu});
  l.push_back({out, out_act});
  return l;
}

/// Scales the concatenated gradients down to `max_norm` when their global norm exceeds it (0: no clip).
void ClipGlobalNorm(std::initializer_list<std::vector<float>*> grads, float max_norm) {
  if (max_norm <= 0.0f) return;
  double sq = 0.0;
  for (const auto* g : grads)
    for (float x : *g) sq += static_cast<double>(x) * x;
  const double norm = std::sqrt(sq);
  if (norm <= max_norm) return;
  const float s = static_cast<float>(max_norm / norm);
  for (auto* g : grads)
    for (float& x : *g) x *= s;
}

}  // namespace

Rollout::Rollout(int obs_size, int act_size, int critic_extra, int memory)
    : obs_(obs_size), act_(act_size), extra_(critic_extra), memory_(memory) {}

void Rollout::Clear(int envs) {
  steps_.resize(envs);
  for (auto& s : steps_) s.clear();
}

void Rollout::Add(int env, Step step) {
  step.truncated = step.truncated && !step.terminal;
  if (!step.truncated) {
    step.next_obs.resize(0);
    step.next_extra.resize(0);
  }
  steps_.at(env).push_back(std::move(step));
}

int Rollout::size() const {
  size_t n = 0;
  for (const auto& s : steps_) n += s.size();
  return static_cast<int>(n);
}

void GeneralisedAdvantages(const std::vector<float>& rewards, const std::vector<float>& values, float bootstrap,
                           float gamma, float lambda, std::vector<float>* advantages) {
  const size_t n = rewards.size();
  advantages->assign(n, 0.0f);
  float next_value = bootstrap, next_adv = 0.0f;
  for (size_t k = n; k-- > 0;) {
    const float delta = rewards[k] + gamma * next_value - values[k];
    next_adv = delta + gamma * lambda * next_adv;
    (*advantages)[k] = next_adv;
    next_value = values[k];
  }
}

float GaussianLogProb(const Eigen::VectorXf& a, const Eigen::VectorXf& mean, const Eigen::VectorXf& log_std) {
  float lp = 0.0f;
  for (Eigen::Index k = 0; k < a.size(); ++k) {
    const float z = (a[k] - mean[k]) * std::exp(-log_std[k]);
    lp += -0.5f * z * z - log_std[k] - kHalfLog2Pi;
  }
  return lp;
}

PpoAgent::PpoAgent(int obs_size, int act_size, const TrainConfig& config, std::uint64_t seed, int critic_extra)
    : config_(config), obs_(obs_size), act_(act_size), extra_(critic_extra), rng_(seed) {
  Validate(config_);
  // A recurrent actor's layers see [obs; the GRU's state] (actor_memory 0: the observation alone).
  actor_ = Mlp(obs_size + config_.actor_memory, Layers(config_.actor_hidden, Activation::kTanh, act_size));
  actor_.Init(&rng_);
  critic_ = Mlp(obs_size + critic_extra, Layers(config_.critic_hidden, Activation::kLinear, 1));
  critic_.Init(&rng_, 1.0f / std::sqrt(static_cast<float>(config_.critic_hidden.back())));
  log_std_ = Eigen::VectorXf::Constant(act_size, config_.ppo_log_std_init);
  const AdamConfig actor_adam{config_.actor_lr, config_.adam_beta1, config_.adam_beta2, config_.adam_eps};
  const AdamConfig critic_adam{config_.critic_lr, config_.adam_beta1, config_.adam_beta2, config_.adam_eps};
  actor_opt_ = Adam(actor_.param_count(), actor_adam);
  log_std_opt_ = Adam(act_size, actor_adam);
  critic_opt_ = Adam(critic_.param_count(), critic_adam);
  actor_grad_.assign(actor_.param_count(), 0.0f);
  log_std_grad_.assign(act_size, 0.0f);
  critic_grad_.assign(critic_.param_count(), 0.0f);
  if (config_.actor_memory > 0) {
    // Drawn last: memoryless runs draw nothing more (their streams are unchanged).
    memory_ = Gru(obs_size, config_.actor_memory);
    memory_.Init(&rng_);
    memory_opt_ = Adam(memory_.param_count(), actor_adam);
    memory_grad_.assign(memory_.param_count(), 0.0f);
  }
}

void PpoAgent::Act(const Eigen::MatrixXf& obs_normalised, Eigen::MatrixXf* actions) const {
  if (recurrent()) throw std::logic_error("a recurrent actor acts with its memory");
  actor_.Predict(obs_normalised, actions);
}

void PpoAgent::Act(const Eigen::MatrixXf& obs_normalised, Eigen::MatrixXf* memory, Eigen::MatrixXf* actions) const {
  Eigen::MatrixXf next;
  memory_.Predict(obs_normalised, *memory, &next);
  Eigen::MatrixXf in(obs_ + memory_.hidden(), obs_normalised.cols());
  in.topRows(obs_) = obs_normalised;
  in.bottomRows(memory_.hidden()) = next;
  actor_.Predict(in, actions);
  *memory = std::move(next);
}

float PpoAgent::Sample(const Eigen::VectorXf& mean, Rng* rng, Eigen::VectorXf* action) const {
  action->resize(act_);
  for (int k = 0; k < act_; ++k) (*action)[k] = mean[k] + std::exp(log_std_[k]) * static_cast<float>(rng->Normal());
  return GaussianLogProb(*action, mean, log_std_);
}

Eigen::RowVectorXf PpoAgent::Value(const Eigen::MatrixXf& critic_input) const {
  Eigen::MatrixXf v;
  critic_.Predict(critic_input, &v);
  return (v.row(0).array() * ReturnScale() + ReturnMean()).matrix();
}

float PpoAgent::ReturnScale() const {
  if (return_count_ < 2) return 1.0f;
  return std::max(std::sqrt(return_stats_[1] / static_cast<float>(return_count_ - 1)), 1e-2f);
}

void PpoAgent::AddReturn(float g) {
  ++return_count_;
  const float delta = g - return_stats_[0];
  return_stats_[0] += delta / static_cast<float>(return_count_);
  return_stats_[1] += delta * (g - return_stats_[0]);
}

/// The round's steps as columns, with the advantages (normalised over the batch) and the critic's
/// normalised targets; the return statistics take this round's returns.
void PpoAgent::BuildBatch(const Rollout& rollout) {
  const int h = memory_.hidden();
  if (rollout.obs_size() != obs_ || rollout.act_size() != act_ || rollout.critic_extra() != extra_ ||
      rollout.memory() != h)
    throw std::invalid_argument("PPO rollout sizes differ from the agent's");
  const int n = rollout.size();
  b_obs_.resize(obs_, n);
  b_critic_.resize(obs_ + extra_, n);
  b_act_.resize(act_, n);
  logp_.resize(n);
  advantages_.resize(n);
  targets_.resize(n);
  b_memory_.resize(h, n);
  sequences_.clear();
  Eigen::VectorXf last(obs_ + extra_);
  std::vector<float> rewards, values, adv;
  int col = 0;
  for (int e = 0; e < rollout.envs(); ++e) {
    const auto& steps = rollout.steps(e);
    if (steps.empty()) continue;
    const int first = col;
    for (const auto& s : steps) {
      b_obs_.col(col) = s.obs;
      b_critic_.col(col).head(obs_) = s.obs;
      if (extra_ > 0) b_critic_.col(col).tail(extra_) = s.extra;
      b_act_.col(col) = s.action;
      if (h > 0) b_memory_.col(col) = s.memory;
      logp_[col] = s.logp;
      ++col;
    }
    const int len = col - first;
    if (h > 0)
      for (int k = 0; k < len; k += config_.ppo_sequence)
        sequences_.emplace_back(first + k, std::min(config_.ppo_sequence, len - k));
    const Eigen::RowVectorXf v = Value(b_critic_.middleCols(first, len));
    float bootstrap = 0.0f;
    const auto& end = steps.back();
    if (end.truncated) {
      last.head(obs_) = end.next_obs;
      if (extra_ > 0) last.tail(extra_) = end.next_extra;
      bootstrap = Value(last)[0];
    }
    rewards.resize(len);
    values.resize(len);
    for (int k = 0; k < len; ++k) {
      rewards[k] = steps[k].reward;
      values[k] = v[k];
    }
    GeneralisedAdvantages(rewards, values, bootstrap, config_.gamma, config_.gae_lambda, &adv);
    for (int k = 0; k < len; ++k) {
      advantages_[first + k] = adv[k];
      targets_[first + k] = adv[k] + values[k];  // the lambda-return
    }
  }
  for (int k = 0; k < n; ++k) AddReturn(targets_[k]);
  targets_ = ((targets_.array() - ReturnMean()) / ReturnScale()).matrix();
  const float mean = advantages_.mean();
  const float sd = std::sqrt((advantages_.array() - mean).square().mean());
  advantages_ = ((advantages_.array() - mean) / (sd + 1e-8f)).matrix();
}

UpdateStats PpoAgent::Update(const Rollout& rollout, double progress) {
  UpdateStats stats;
  if (config_.ppo_anneal_lr) {
    const float f = static_cast<float>(std::clamp(1.0 - progress, 0.0, 1.0));
    actor_opt_.set_lr(config_.actor_lr * f);
    log_std_opt_.set_lr(config_.actor_lr * f);
    critic_opt_.set_lr(config_.critic_lr * f);
  }
  BuildBatch(rollout);
  const int n = static_cast<int>(b_obs_.cols());
  if (n == 0) return stats;
  // Shuffled steps, or (recurrent) shuffled sequences, about ppo_minibatch steps at a time.
  const bool seq = recurrent();
  const int items = seq ? static_cast<int>(sequences_.size()) : n;
  const int per = seq ? std::max(1, config_.ppo_minibatch / config_.ppo_sequence) : config_.ppo_minibatch;
  std::vector<int> index(items);
  int minibatches = 0;
  for (int epoch = 0; epoch < config_.ppo_epochs; ++epoch) {
    std::iota(index.begin(), index.end(), 0);
    for (int k = items - 1; k > 0; --k) std::swap(index[k], index[rng_.Below(static_cast<std::uint64_t>(k) + 1)]);
    for (int from = 0; from < items; from += per) {
      const int to = std::min(items, from + per);
      if (seq)
        SequenceMinibatch(index, from, to, &stats);
      else
        Minibatch(index, from, to, &stats);
      ++minibatches;
    }
  }
  stats.critic_loss /= static_cast<float>(minibatches);
  stats.actor_q /= static_cast<float>(minibatches);
  return stats;
}

/// One gradient step of the actor (clipped surrogate and entropy bonus) and the critic (squared error
/// to the normalised targets) on the batch's columns index[from, to). stats: the critic's loss and
/// the approximate KL divergence from the acting policy (in actor_q), summed.
void PpoAgent::Minibatch(const std::vector<int>& index, size_t from, size_t to, UpdateStats* stats) {
  const int m = static_cast<int>(to - from);
  mb_obs_.resize(obs_, m);
  mb_cols_.assign(index.begin() + static_cast<std::ptrdiff_t>(from), index.begin() + static_cast<std::ptrdiff_t>(to));
  for (int j = 0; j < m; ++j) mb_obs_.col(j) = b_obs_.col(mb_cols_[j]);
  const float kl = PolicyGradient(actor_.Forward(mb_obs_), mb_cols_, m);
  actor_.Backward(dmean_, actor_grad_.data());
  StepActor();
  CriticStep(mb_cols_, stats);
  stats->actor_q += kl / static_cast<float>(m);
}

/// The recurrent actor's step on the sequences order[from, to): each replays ppo_sequence steps
/// (zero-padded past its end) from the GRU state it acted with, side by side as the columns of a
/// batch; the loss back-propagates through the actor's layers and through time in the GRU.
void PpoAgent::SequenceMinibatch(const std::vector<int>& order, size_t from, size_t to, UpdateStats* stats) {
  const int len = config_.ppo_sequence, m = static_cast<int>(to - from), h = memory_.hidden();
  mb_obs_ = Eigen::MatrixXf::Zero(obs_, static_cast<Eigen::Index>(len) * m);
  mb_memory_.resize(h, m);
  mb_cols_.assign(static_cast<size_t>(len) * m, -1);
  std::vector<int> valid;
  for (int j = 0; j < m; ++j) {
    const auto [first, steps] = sequences_[order[from + j]];
    mb_memory_.col(j) = b_memory_.col(first);
    for (int t = 0; t < steps; ++t) {
      mb_obs_.col(t * m + j) = b_obs_.col(first + t);
      mb_cols_[t * m + j] = first + t;
      valid.push_back(first + t);
    }
  }
  memory_.Forward(mb_obs_, len, mb_memory_, &mb_hs_);
  Eigen::MatrixXf in(obs_ + h, mb_obs_.cols());
  in.topRows(obs_) = mb_obs_;
  in.bottomRows(h) = mb_hs_;
  const int count = static_cast<int>(valid.size());
  const float kl = PolicyGradient(actor_.Forward(in), mb_cols_, count);
  const Eigen::MatrixXf& din = actor_.Backward(dmean_, actor_grad_.data());
  memory_.Backward(din.bottomRows(h), memory_grad_.data());
  StepActor();
  CriticStep(valid, stats);
  stats->actor_q += kl / static_cast<float>(count);
}

/// dL/dmean (into dmean_, a column per entry of `cols`; zero where it is -1, padding) and dL/dlog_std
/// of L = -(1 / count) sum_j min(r_j A_j, clip(r_j, 1 - eps, 1 + eps) A_j) - c_H * entropy, for the
/// policy means `mean` of the batch columns `cols`; returns the summed approximate KL divergence.
float PpoAgent::PolicyGradient(const Eigen::MatrixXf& mean, const std::vector<int>& cols, int count) {
  const Eigen::ArrayXf inv_std = (-log_std_.array()).exp();
  dmean_.setZero(act_, static_cast<Eigen::Index>(cols.size()));
  std::fill(log_std_grad_.begin(), log_std_grad_.end(), 0.0f);
  const float eps = config_.ppo_clip;
  float kl = 0.0f;
  for (size_t j = 0; j < cols.size(); ++j) {
    const int c = cols[j];
    if (c < 0) continue;
    const float lp = GaussianLogProb(b_act_.col(c), mean.col(static_cast<Eigen::Index>(j)), log_std_);
    const float ratio = std::exp(lp - logp_[c]);
    kl += logp_[c] - lp;
    const float a = advantages_[c];
    const bool active = a >= 0.0f ? ratio <= 1.0f + eps : ratio >= 1.0f - eps;
    const float dlogp = active ? -ratio * a / static_cast<float>(count) : 0.0f;  // dL/dlog pi
    for (int k = 0; k < act_; ++k) {
      const float z = (b_act_(k, c) - mean(k, static_cast<Eigen::Index>(j))) * inv_std[k];
      dmean_(k, static_cast<Eigen::Index>(j)) = dlogp * z * inv_std[k];
      log_std_grad_[k] += dlogp * (z * z - 1.0f);
    }
  }
  for (int k = 0; k < act_; ++k) log_std_grad_[k] -= config_.entropy_coef;  // entropy: sum of log_std + const
  return kl;
}

/// The actor's (and the GRU's) gradients, clipped together, into their Adam steps.
void PpoAgent::StepActor() {
  if (recurrent())
    ClipGlobalNorm({&actor_grad_, &log_std_grad_, &memory_grad_}, config_.max_grad_norm);
  else
    ClipGlobalNorm({&actor_grad_, &log_std_grad_}, config_.max_grad_norm);
  actor_opt_.Step(actor_.params(), actor_grad_.data());
  log_std_opt_.Step(log_std_.data(), log_std_grad_.data());
  log_std_ = log_std_.cwiseMax(kMinLogStd).cwiseMin(kMaxLogStd);
  if (recurrent()) memory_opt_.Step(memory_.params(), memory_grad_.data());
}

/// The critic's step: 0.5 mean (V_j - target_j)^2 in normalised units over the batch columns `cols`.
void PpoAgent::CriticStep(const std::vector<int>& cols, UpdateStats* stats) {
  const int m = static_cast<int>(cols.size());
  mb_critic_.resize(obs_ + extra_, m);
  for (int j = 0; j < m; ++j) mb_critic_.col(j) = b_critic_.col(cols[j]);
  const Eigen::MatrixXf& v = critic_.Forward(mb_critic_);
  dv_.resize(1, m);
  float loss = 0.0f;
  for (int j = 0; j < m; ++j) {
    const float d = v(0, j) - targets_[cols[j]];
    loss += 0.5f * d * d;
    dv_(0, j) = d / static_cast<float>(m);
  }
  critic_.Backward(dv_, critic_grad_.data());
  ClipGlobalNorm({&critic_grad_}, config_.max_grad_norm);
  critic_opt_.Step(critic_.params(), critic_grad_.data());
  ++updates_;
  stats->critic_loss += loss / static_cast<float>(m);
}

}  // namespace alight::learning
