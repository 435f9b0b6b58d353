// A preallocated ring buffer of transitions (s, a, r, s', terminal) and a running observation
// normaliser; nothing is allocated while training.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Core>

#include "learning/rng.h"

namespace alight::learning {

class ReplayBuffer {
 public:
  ReplayBuffer() = default;
  ReplayBuffer(int capacity, int obs_size, int act_size)
      : capacity_(capacity),
        obs_(obs_size),
        act_(act_size),
        s_(obs_size, capacity),
        a_(act_size, capacity),
        r_(capacity),
        s2_(obs_size, capacity),
        d_(capacity) {}

  void Add(const Eigen::VectorXf& s, const Eigen::VectorXf& a, float r, const Eigen::VectorXf& s2, bool terminal) {
    s_.col(next_) = s;
    a_.col(next_) = a;
    r_[next_] = r;
    s2_.col(next_) = s2;
    d_[next_] = terminal ? 1.0f : 0.0f;
    next_ = (next_ + 1) % capacity_;
    size_ = std::min(size_ + 1, capacity_);
  }

  /// Fills the batch matrices (columns: samples) with `n` transitions drawn uniformly.
  void Sample(int n, Rng* rng, Eigen::MatrixXf* s, Eigen::MatrixXf* a, Eigen::RowVectorXf* r, Eigen::MatrixXf* s2,
              Eigen::RowVectorXf* d) const {
    s->resize(obs_, n);
    a->resize(act_, n);
    r->resize(n);
    s2->resize(obs_, n);
    d->resize(n);
    for (int j = 0; j < n; ++j) {
      const int i = static_cast<int>(rng->Below(static_cast<std::uint64_t>(size_)));
      s->col(j) = s_.col(i);
      a->col(j) = a_.col(i);
      (*r)[j] = r_[i];
      s2->col(j) = s2_.col(i);
      (*d)[j] = d_[i];
    }
  }

  int size() const { return size_; }
  int capacity() const { return capacity_; }
  int obs_size() const { return obs_; }
  int act_size() const { return act_; }

  // Raw access for checkpoints.
  Eigen::MatrixXf& states() { return s_; }
  Eigen::MatrixXf& actions() { return a_; }
  Eigen::VectorXf& rewards() { return r_; }
  Eigen::MatrixXf& next_states() { return s2_; }
  Eigen::VectorXf& terminals() { return d_; }
  int& next_index() { return next_; }
  int& size_ref() { return size_; }

 private:
  int capacity_ = 0, obs_ = 0, act_ = 0;
  Eigen::MatrixXf s_, a_;
  Eigen::VectorXf r_;
  Eigen::MatrixXf s2_;
  Eigen::VectorXf d_;
  int next_ = 0, size_ = 0;
};

/// n-step returns for one environment: transitions (s_t, a_t, r_t + g r_t+1 + ... + g^(n-1) r_t+n-1,
/// s_t+n) go to the buffer as their window completes (the learner bootstraps them with g^n); at a
/// terminal step every pending window is written with what it has (no bootstrap follows); at a
/// truncation the incomplete windows are dropped (their bootstrap would need a shorter discount).
/// n = 1 writes exactly the one-step transitions. Preallocated: nothing is allocated per step.
class NStepWindow {
 public:
  NStepWindow() = default;
  NStepWindow(int n, float gamma, int obs_size, int act_size)
      : n_(n), gamma_(gamma), s_(n, Eigen::VectorXf(obs_size)), a_(n, Eigen::VectorXf(act_size)), r_(n) {}

  void Clear() { first_ = count_ = 0; }

  void Push(const Eigen::VectorXf& s, const Eigen::VectorXf& a, float r, const Eigen::VectorXf& s2, bool terminal,
            bool truncated, ReplayBuffer* buffer) {
    const int at = (first_ + count_) % n_;
    s_[at] = s;
    a_[at] = a;
    r_[at] = r;
    ++count_;
    if (terminal) {
      while (count_ > 0) Emit(s2, true, buffer);
      return;
    }
    if (count_ == n_) Emit(s2, false, buffer);
    if (truncated) count_ = 0;
  }

 private:
  // Writes the oldest pending window ending at s2 and drops it.
  void Emit(const Eigen::VectorXf& s2, bool terminal, ReplayBuffer* buffer) {
    float ret = 0.0f, g = 1.0f;
    for (int k = 0; k < count_; ++k) {
      ret += g * r_[(first_ + k) % n_];
      g *= gamma_;
    }
    buffer->Add(s_[first_], a_[first_], ret, s2, terminal);
    first_ = (first_ + 1) % n_;
    --count_;
  }

  int n_ = 1;
  float gamma_ = 0.99f;
  std::vector<Eigen::VectorXf> s_, a_;
  std::vector<float> r_;
  int first_ = 0, count_ = 0;
};

/// Observation normalisation x_n = clip((x - mean) / scale, -clip, clip). Either fixed (mean 0,
/// scale 1: the scenario's own [-1, 1] normalisation) or running (Welford's mean and variance).
class Normaliser {
 public:
  Normaliser() = default;
  explicit Normaliser(int n, float clip = 5.0f)
      : clip_(clip),
        count_(0),
        mean_d_(Eigen::VectorXd::Zero(n)),
        m2_(Eigen::VectorXd::Zero(n)),
        mean_(Eigen::VectorXf::Zero(n)),
        scale_(Eigen::VectorXf::Ones(n)) {}

  void Update(const Eigen::VectorXf& x) {
    ++count_;
    const Eigen::VectorXd xd = x.cast<double>();
    const Eigen::VectorXd delta = xd - mean_d_;
    mean_d_ += delta / static_cast<double>(count_);
    m2_ += delta.cwiseProduct(xd - mean_d_);
    mean_ = mean_d_.cast<float>();
    if (count_ > 1) {
      for (int i = 0; i < mean_.size(); ++i)
        scale_[i] = static_cast<float>(std::max(std::sqrt(m2_[i] / static_cast<double>(count_ - 1)), 1e-2));
    }
  }
  /// Normalises the columns of x in place.
  void Apply(Eigen::MatrixXf* x) const {
    for (int j = 0; j < x->cols(); ++j)
      x->col(j) = ((x->col(j) - mean_).cwiseQuotient(scale_)).cwiseMax(-clip_).cwiseMin(clip_);
  }

  const Eigen::VectorXf& mean() const { return mean_; }
  const Eigen::VectorXf& scale() const { return scale_; }
  float clip() const { return clip_; }
  void Set(const Eigen::VectorXf& mean, const Eigen::VectorXf& scale, float clip) {
    mean_ = mean;
    scale_ = scale;
    clip_ = clip;
  }
  // Checkpoint state.
  long long& count() { return count_; }
  Eigen::VectorXd& mean_d() { return mean_d_; }
  Eigen::VectorXd& m2() { return m2_; }
  void SyncFloat() {
    mean_ = mean_d_.cast<float>();
    if (count_ > 1)
      for (int i = 0; i < mean_.size(); ++i)
        scale_[i] = static_cast<float>(std::max(std::sqrt(m2_[i] / static_cast<double>(count_ - 1)), 1e-2));
  }

 private:
  float clip_ = 5.0f;
  long long count_ = 0;
  Eigen::VectorXd mean_d_, m2_;
  Eigen::VectorXf mean_, scale_;
};

}  // namespace alight::learning
