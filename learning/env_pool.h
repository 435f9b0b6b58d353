// Environments stepped in parallel: each worker thread builds and steps its own contiguous block of
// environments (their Bullet worlds never cross threads). Results do not depend on the thread count.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "learning/env.h"

namespace alight::learning {

class EnvPool {
 public:
  /// `count` environments over `scenario_paths`, on `threads` threads (1: the caller's thread).
  EnvPool(int count, const std::vector<std::string>& scenario_paths, ObservationKind observation, int threads,
          BaseSpec base = {});
  ~EnvPool();
  EnvPool(const EnvPool&) = delete;
  EnvPool& operator=(const EnvPool&) = delete;

  int size() const { return static_cast<int>(envs_.size()); }
  int threads() const { return threads_; }
  LandingEnv& env(int i) { return *envs_[i]; }
  const LandingEnv& env(int i) const { return *envs_[i]; }

  /// Runs fn(i, env i) for every i with `mask[i]` (all when empty), each on the thread that owns it;
  /// returns when all are done. Exceptions are rethrown here (the first by index).
  void ForEach(const std::vector<char>& mask, const std::function<void(int, LandingEnv&)>& fn);

 private:
  void Worker(int t, const std::vector<std::string>* paths, ObservationKind observation);
  void RunBlock(int t);

  int threads_;
  BaseSpec base_;
  std::vector<std::unique_ptr<LandingEnv>> envs_;
  std::vector<int> begin_;  // block of thread t: [begin_[t], begin_[t + 1])
  std::vector<std::thread> workers_;
  std::mutex mu_;
  std::condition_variable cv_, done_cv_;
  long long generation_ = 0;
  int pending_ = 0;
  bool stop_ = false;
  const std::vector<char>* mask_ = nullptr;
  const std::function<void(int, LandingEnv&)>* fn_ = nullptr;
  std::vector<std::exception_ptr> errors_;
};

}  // namespace alight::learning
