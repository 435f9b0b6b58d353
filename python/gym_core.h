// The Gymnasium-shaped environments of the Python module, in plain C++ (no Python here, so they are
// tested and benchmarked without an interpreter): episode numbering by seed, the action checks, the
// `info` contents, autoreset, and the camera image for render(). python/module.cc binds them.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "learning/env.h"
#include "learning/env_pool.h"

namespace alight::python {

/// How an environment is built (the keyword arguments of alight.LandingEnv).
struct EnvConfig {
  std::vector<std::string> scenarios;
  int uav = 0;                           ///< the UAV the agent flies
  std::string observation = "scenario";  ///< learning::ObservationKind name
  std::string camera = "oracle";         ///< oracle or rendered
  double processing = 0.01;              ///< [s] rendered: the render+track time added to the latency
  std::string base_pilot = "none";       ///< residual policies: none or pid
  float residual_scale = 1.0f;
  std::uint64_t seed = 0;  ///< the scenario sample seed until reset(seed=...)
};

/// What `info` carries after a reset or a step (python/module.cc turns it into a dict).
struct EnvInfo {
  int scenario = 0;
  std::uint64_t episode = 0;
  double t = 0.0;
  std::string end = "running";  ///< engine::EndReasonName
  /// The truth, for asymmetric critics: the UAV minus the pad centre, position [m] and velocity [m/s], W.
  Eigen::Vector3d relative_position = Eigen::Vector3d::Zero(), relative_velocity = Eigen::Vector3d::Zero();
  bool touched_down = false, success = false, target_lost = false;
  double touchdown_distance = 0.0, vertical_speed = 0.0, horizontal_speed = 0.0, tilt_deg = 0.0;
};

/// One transition's numbers.
struct StepResult {
  double reward = 0.0;
  bool terminated = false, truncated = false;
};

/// Throws std::invalid_argument "action (…) must be 2 finite numbers in [-1, 1]…" for a non-finite
/// action; values outside [-1, 1] are clipped, as Gymnasium's Box documents for continuous actions.
Eigen::Vector2f CheckedAction(const float* action, int env_index = -1);

/// One environment: episode e of a run is episode e of scenario file e mod count, under the seed.
class GymEnv {
 public:
  explicit GymEnv(const EnvConfig& config);
  ~GymEnv();

  int observation_size() const { return env_->observation_size(); }
  std::string observation_kind() const;
  int scenario_count() const { return env_->scenario_count(); }

  /// reset(seed, options): a seed restarts the numbering at episode 0 under it; `episode` and
  /// `scenario` pick one exactly (`alight eval`'s held-out episodes are the file's seed and index).
  void Reset(std::optional<std::uint64_t> seed, std::optional<std::uint64_t> episode, std::optional<int> scenario);
  StepResult Step(const Eigen::Vector2f& action);
  const Eigen::VectorXf& observation() const { return env_->observation(); }
  EnvInfo Info() const;
  /// The PID baseline's action for the current observation (demonstrations; call at every step or none).
  Eigen::Vector2f DemoAction() { return env_->DemoAction(); }
  bool done() const { return env_->done(); }
  /// The camera's view of the current state, RGB, rows x cols x 3 (the renderer, whatever the camera).
  std::vector<std::uint8_t> Render(int* rows, int* cols);
  learning::LandingEnv& env() { return *env_; }

 private:
  EnvConfig config_;
  std::unique_ptr<learning::LandingEnv> env_;
  std::uint64_t seed_ = 0, next_episode_ = 0, episode_ = 0;
  int scenario_ = 0;
  struct View;
  std::unique_ptr<View> view_;  // the renderer for Render, made on its first call
};

/// `n` environments on C++ threads. Environment i flies episodes i, i + n, i + 2n, ... under the seed
/// (the trainer's numbering), so the results depend on neither the thread count nor the timing.
/// Autoreset: a step that ends an episode returns the next episode's first observation, with the last
/// one kept for `final_observation`.
class VectorGymEnv {
 public:
  VectorGymEnv(int n, const EnvConfig& config, int threads);
  ~VectorGymEnv();

  int size() const { return pool_->size(); }
  int observation_size() const { return obs_size_; }
  /// Resets every environment (a seed restarts the numbering under it); writes n x obs_size floats.
  void Reset(std::optional<std::uint64_t> seed, float* observations);
  /// Steps every environment with actions (n x 2, row-major) and writes the results into the caller's
  /// buffers (n x obs_size, n, n, n, n x 6 true relative state). Ended environments are reset.
  void Step(const float* actions, float* observations, double* rewards, bool* terminated, bool* truncated,
            double* true_state);
  /// Of the last Step: which environments ended, their final observation and info.
  bool ended(int i) const { return ended_[i]; }
  const Eigen::VectorXf& final_observation(int i) const { return final_obs_[i]; }
  const EnvInfo& final_info(int i) const { return final_info_[i]; }
  /// Of the current episode of environment i.
  EnvInfo Info(int i) const;

 private:
  void ResetEnv(int i, learning::LandingEnv& env);

  EnvConfig config_;
  std::unique_ptr<learning::EnvPool> pool_;
  int obs_size_ = 0;
  std::uint64_t seed_ = 0;
  std::vector<std::uint64_t> round_;  // the next episode of environment i is round_[i] * n + i
  std::vector<std::uint64_t> episode_;
  std::vector<char> ended_;
  std::vector<Eigen::VectorXf> final_obs_;
  std::vector<EnvInfo> final_info_;
};

/// The information of a LandingEnv's current state (shared by both).
EnvInfo InfoOf(const learning::LandingEnv& env, int scenario, std::uint64_t episode);

/// C++-only stepping of `n` environments for `steps` vector steps with zero actions and autoreset:
/// the baseline of the Python binding's benchmark. Returns the wall time [s].
double StepWithoutPython(int n, const EnvConfig& config, int threads, int steps);

}  // namespace alight::python
