// EnvPool: a generation-counted barrier over worker threads that own their environments.
#include "learning/env_pool.h"

#include <algorithm>
#include <exception>

namespace alight::learning {

EnvPool::EnvPool(int count, const std::vector<std::string>& paths, ObservationKind observation, int threads,
                 BaseSpec base)
    : threads_(std::clamp(threads, 1, count)), base_(base), envs_(count), errors_(count) {
  for (int t = 0; t <= threads_; ++t)
    begin_.push_back(static_cast<int>((static_cast<long long>(count) * t) / threads_));
  if (threads_ == 1) {
    for (auto& e : envs_) e = std::make_unique<LandingEnv>(paths, observation, base_);
    return;
  }
  // Each worker builds its own block; wait until all are built (and rethrow a build error).
  pending_ = threads_;
  for (int t = 0; t < threads_; ++t) workers_.emplace_back(&EnvPool::Worker, this, t, &paths, observation);
  std::unique_lock lock(mu_);
  done_cv_.wait(lock, [&] { return pending_ == 0; });
  for (auto& e : errors_)
    if (e) {
      lock.unlock();
      std::exception_ptr first = e;
      stop_ = true;
      {
        std::lock_guard g(mu_);
        ++generation_;
      }
      cv_.notify_all();
      for (auto& w : workers_) w.join();
      workers_.clear();
      std::rethrow_exception(first);
    }
}

EnvPool::~EnvPool() {
  {
    std::lock_guard lock(mu_);
    stop_ = true;
    ++generation_;
  }
  cv_.notify_all();
  for (auto& w : workers_) w.join();
}

void EnvPool::Worker(int t, const std::vector<std::string>* paths, ObservationKind observation) {
  for (int i = begin_[t]; i < begin_[t + 1]; ++i) {
    try {
      envs_[i] = std::make_unique<LandingEnv>(*paths, observation, base_);
    } catch (...) {
      errors_[i] = std::current_exception();
    }
  }
  long long seen = 0;
  {
    std::lock_guard lock(mu_);
    --pending_;
  }
  done_cv_.notify_all();
  for (;;) {
    {
      std::unique_lock lock(mu_);
      cv_.wait(lock, [&] { return generation_ != seen; });
      seen = generation_;
      if (stop_) break;
    }
    RunBlock(t);
    {
      std::lock_guard lock(mu_);
      --pending_;
    }
    done_cv_.notify_all();
  }
  // Worlds are destroyed on the thread that built them.
  for (int i = begin_[t]; i < begin_[t + 1]; ++i) envs_[i].reset();
}

void EnvPool::RunBlock(int t) {
  for (int i = begin_[t]; i < begin_[t + 1]; ++i) {
    if (!mask_->empty() && !(*mask_)[i]) continue;
    try {
      (*fn_)(i, *envs_[i]);
    } catch (...) {
      errors_[i] = std::current_exception();
    }
  }
}

void EnvPool::ForEach(const std::vector<char>& mask, const std::function<void(int, LandingEnv&)>& fn) {
  mask_ = &mask;
  fn_ = &fn;
  std::fill(errors_.begin(), errors_.end(), nullptr);
  if (threads_ == 1) {
    RunBlock(0);
  } else {
    {
      std::lock_guard lock(mu_);
      pending_ = threads_;
      ++generation_;
    }
    cv_.notify_all();
    std::unique_lock lock(mu_);
    done_cv_.wait(lock, [&] { return pending_ == 0; });
  }
  for (auto& e : errors_)
    if (e) std::rethrow_exception(e);
}

}  // namespace alight::learning
