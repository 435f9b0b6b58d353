// The trainer's environments as a group it resets, steps and reads by index, wherever they run: on
// this process's threads (LocalEnvGroup over an EnvPool), or spread over MPI ranks
// (distributed/mpi_envs.h). The trainer's results depend only on what goes in and comes out here,
// which is the same for both.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "learning/env.h"
#include "learning/env_pool.h"

namespace alight::learning {

/// What the trainer keeps of an environment's ended episode.
struct EpisodeEnd {
  engine::EndReason reason = engine::EndReason::kRunning;
  bool touched_down = false, success = false;
  double touchdown_distance = 0.0;
};

/// Episode `episode` of scenario file `scenario` under `seed`, for one environment.
struct ResetRequest {
  int scenario = 0;
  std::uint64_t seed = 0, episode = 0;
  double difficulty = 1.0;  ///< the curriculum's level (scenarios::Sample); 1: the file as written
};

class EnvGroup {
 public:
  virtual ~EnvGroup() = default;
  virtual int size() const = 0;
  virtual ObservationKind observation_kind() const = 0;
  virtual int observation_size() const = 0;
  virtual int scenario_count() const = 0;

  /// Resets every environment i to requests[i].
  virtual void Reset(const std::vector<ResetRequest>& requests) = 0;
  /// Steps environment i with actions.col(column[i]) where active[i]; writes steps[i].
  virtual void Step(const std::vector<char>& active, const Eigen::MatrixXf& actions, const std::vector<int>& column,
                    std::vector<EnvStep>* steps) = 0;
  /// The PID baseline's action for each active environment (LandingEnv::DemoAction).
  virtual void DemoActions(const std::vector<char>& active, std::vector<Eigen::Vector2f>* actions) = 0;
  virtual const Eigen::VectorXf& observation(int i) const = 0;
  /// Environment i's PrivilegedState, as of its last reset or step.
  virtual Eigen::VectorXf privileged(int i) const = 0;
  virtual bool done(int i) const = 0;
  virtual EpisodeEnd end(int i) const = 0;
  /// LandingEnv::ReleaseAttached on every environment, on its own thread.
  virtual void ReleaseAttached() = 0;
};

/// How the trainer's environments are made: count environments over the scenario files, with
/// `threads` threads in this process, each with the attach hook (may be empty).
struct EnvGroupSpec {
  int count = 1;
  std::vector<std::string> scenarios;
  ObservationKind observation = ObservationKind::kScenario;
  int threads = 1;
  BaseSpec base;
  EpisodeAttach attach;
};
using EnvGroupFactory = std::function<std::unique_ptr<EnvGroup>(const EnvGroupSpec&)>;

/// The environments on this process's threads.
class LocalEnvGroup : public EnvGroup {
 public:
  explicit LocalEnvGroup(const EnvGroupSpec& spec);
  int size() const override { return pool_.size(); }
  ObservationKind observation_kind() const override { return kind_; }
  int observation_size() const override { return obs_size_; }
  int scenario_count() const override { return scenario_count_; }
  void Reset(const std::vector<ResetRequest>& requests) override;
  void Step(const std::vector<char>& active, const Eigen::MatrixXf& actions, const std::vector<int>& column,
            std::vector<EnvStep>* steps) override;
  void DemoActions(const std::vector<char>& active, std::vector<Eigen::Vector2f>* actions) override;
  const Eigen::VectorXf& observation(int i) const override { return pool_.env(i).observation(); }
  Eigen::VectorXf privileged(int i) const override { return PrivilegedState(pool_.env(i)); }
  bool done(int i) const override { return pool_.env(i).done(); }
  EpisodeEnd end(int i) const override;
  void ReleaseAttached() override;

 private:
  EnvPool pool_;
  ObservationKind kind_;
  int obs_size_, scenario_count_;
};

/// The ended episode's summary of one environment.
EpisodeEnd EndOf(const LandingEnv& env);

}  // namespace alight::learning
