// GymEnv and VectorGymEnv: the Python module's environments in C++.
#include "python/gym_core.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "apps/rendered_cameras.h"
#include "learning/policy_input.h"
#include "render/egl_context.h"
#include "render/rendered_source.h"

namespace alight::python {

namespace {

std::unique_ptr<learning::LandingEnv> MakeEnv(const EnvConfig& c) {
  const learning::BaseSpec base{learning::BasePilotFromName(c.base_pilot), c.residual_scale};
  auto env =
      std::make_unique<learning::LandingEnv>(c.scenarios, learning::ObservationKindFromName(c.observation), base);
  env->SetLearner(c.uav);
  return env;
}

void CheckConfig(const EnvConfig& c) {
  if (c.camera != "oracle" && c.camera != "rendered")
    throw std::invalid_argument("camera (" + c.camera + ") must be oracle or rendered");
  if (c.uav < 0) throw std::invalid_argument("uav (" + std::to_string(c.uav) + ") must be 0 or more");
  if (!(c.residual_scale > 0.0f && c.residual_scale <= 1.0f))
    throw std::invalid_argument("residual_scale (" + std::to_string(c.residual_scale) + ") must be in (0, 1]");
  if (!(c.processing >= 0.0 && c.processing <= 2.0))
    throw std::invalid_argument("processing_latency (" + std::to_string(c.processing) + ") must be in [0, 2] s");
}

}  // namespace

Eigen::Vector2f CheckedAction(const float* action, int env_index) {
  if (!std::isfinite(action[0]) || !std::isfinite(action[1])) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "action (%g, %g)%s must be 2 finite numbers (normalised roll, pitch)",
                  static_cast<double>(action[0]), static_cast<double>(action[1]),
                  env_index >= 0 ? (" of environment " + std::to_string(env_index)).c_str() : "");
    throw std::invalid_argument(buf);
  }
  return Eigen::Vector2f(action[0], action[1]).cwiseMax(-1.0f).cwiseMin(1.0f);
}

EnvInfo InfoOf(const learning::LandingEnv& env, int scenario, std::uint64_t episode) {
  EnvInfo info;
  info.scenario = scenario;
  info.episode = episode;
  const engine::Observation& o = env.raw_observation();
  info.t = o.t;
  info.relative_position = o.p_W - o.pad_W;
  info.relative_velocity = o.v_W - o.pad_v_W;
  if (env.done()) {
    const engine::UavOutcome& out = env.outcome();
    info.end = engine::EndReasonName(out.reason);
    info.t = out.t_end;
    info.touched_down = out.touched_down;
    info.target_lost = out.target_ever_lost;
    if (out.touched_down) {
      info.success = out.touchdown.success;
      info.touchdown_distance = out.touchdown.distance;
      info.vertical_speed = out.touchdown.vertical_speed;
      info.horizontal_speed = out.touchdown.horizontal_speed;
      info.tilt_deg = out.touchdown.tilt_deg;
    }
  }
  return info;
}

// The renderer of GymEnv::Render: one per episode (the appearance is the episode's).
struct GymEnv::View {
  std::uint64_t episode = 0;
  int scenario = -1;
  std::unique_ptr<render::Renderer> renderer;
};

GymEnv::GymEnv(const EnvConfig& config) : config_(config) {
  CheckConfig(config_);
  env_ = MakeEnv(config_);
  if (config_.camera == "rendered") env_->SetAttach(apps::RenderedCameras(config_.processing));
  seed_ = config_.seed;
}

GymEnv::~GymEnv() = default;

std::string GymEnv::observation_kind() const { return learning::ObservationKindName(env_->observation_kind()); }

void GymEnv::Reset(std::optional<std::uint64_t> seed, std::optional<std::uint64_t> episode,
                   std::optional<int> scenario) {
  if (seed) {
    seed_ = *seed;
    next_episode_ = 0;
  }
  episode_ = episode.value_or(next_episode_);
  next_episode_ = episode_ + 1;
  const int count = env_->scenario_count();
  scenario_ = scenario.value_or(static_cast<int>(episode_ % static_cast<std::uint64_t>(count)));
  if (scenario_ < 0 || scenario_ >= count)
    throw std::invalid_argument("options['scenario'] (" + std::to_string(scenario_) + ") must be in [0, " +
                                std::to_string(count) + ")");
  env_->Reset(scenario_, seed_, episode_);
}

StepResult GymEnv::Step(const Eigen::Vector2f& action) {
  if (env_->done()) throw std::logic_error("step() after the episode ended: call reset()");
  const learning::EnvStep s = env_->Step(action);
  return {s.reward, s.terminal, s.truncated};
}

EnvInfo GymEnv::Info() const { return InfoOf(*env_, scenario_, episode_); }

std::vector<std::uint8_t> GymEnv::Render(int* rows, int* cols) {
  const engine::Episode& ep = env_->episode();
  const engine::Scenario& s = ep.scenario();
  if (!view_) view_ = std::make_unique<View>();
  if (!view_->renderer || view_->episode != episode_ || view_->scenario != scenario_) {
    view_->renderer =
        std::make_unique<render::Renderer>(render::ThreadEglContext(), s.camera, render::AppearanceFor(s));
    view_->episode = episode_;
    view_->scenario = scenario_;
  }
  const engine::FrameRequest req = ep.CameraRequest(env_->learner(), ep.time());
  const cv::Mat bgr = view_->renderer->Render(render::SceneFor(req, s.carrier));
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  *rows = rgb.rows;
  *cols = rgb.cols;
  const cv::Mat contiguous = rgb.isContinuous() ? rgb : rgb.clone();
  return std::vector<std::uint8_t>(contiguous.data, contiguous.data + contiguous.total() * 3);
}

VectorGymEnv::VectorGymEnv(int n, const EnvConfig& config, int threads) : config_(config) {
  CheckConfig(config_);
  if (n < 1 || n > 4096) throw std::invalid_argument("num_envs (" + std::to_string(n) + ") must be in [1, 4096]");
  if (threads < 1 || threads > 256)
    throw std::invalid_argument("threads (" + std::to_string(threads) + ") must be in [1, 256]");
  const learning::BaseSpec base{learning::BasePilotFromName(config_.base_pilot), config_.residual_scale};
  pool_ = std::make_unique<learning::EnvPool>(
      n, config_.scenarios, learning::ObservationKindFromName(config_.observation), std::min(threads, n), base);
  obs_size_ = pool_->env(0).observation_size();
  for (int i = 0; i < n; ++i) {
    pool_->env(i).SetLearner(config_.uav);
    if (config_.camera == "rendered") pool_->env(i).SetAttach(apps::RenderedCameras(config_.processing));
  }
  seed_ = config_.seed;
  round_.assign(n, 0);
  episode_.assign(n, 0);
  ended_.assign(n, 0);
  final_obs_.assign(n, Eigen::VectorXf::Zero(obs_size_));
  final_info_.resize(n);
}

VectorGymEnv::~VectorGymEnv() = default;

void VectorGymEnv::ResetEnv(int i, learning::LandingEnv& env) {
  const std::uint64_t n = static_cast<std::uint64_t>(pool_->size());
  episode_[i] = round_[i]++ * n + static_cast<std::uint64_t>(i);
  env.Reset(static_cast<int>(episode_[i] % static_cast<std::uint64_t>(env.scenario_count())), seed_, episode_[i]);
}

void VectorGymEnv::Reset(std::optional<std::uint64_t> seed, float* observations) {
  if (seed) {
    seed_ = *seed;
    std::fill(round_.begin(), round_.end(), 0);
  }
  pool_->ForEach({}, [&](int i, learning::LandingEnv& env) {
    ResetEnv(i, env);
    std::copy_n(env.observation().data(), obs_size_, observations + static_cast<size_t>(i) * obs_size_);
    ended_[i] = 0;
  });
}

void VectorGymEnv::Step(const float* actions, float* observations, double* rewards, bool* terminated, bool* truncated,
                        double* true_state) {
  std::vector<Eigen::Vector2f> checked(pool_->size());
  for (int i = 0; i < pool_->size(); ++i) checked[i] = CheckedAction(actions + 2 * i, i);
  pool_->ForEach({}, [&](int i, learning::LandingEnv& env) {
    // An environment whose episode ended at its start (a learner that never starts) is reset first.
    if (env.done()) ResetEnv(i, env);
    const learning::EnvStep s = env.Step(checked[i]);
    rewards[i] = s.reward;
    terminated[i] = s.terminal;
    truncated[i] = s.truncated;
    ended_[i] = s.done();
    if (s.done()) {
      final_obs_[i] = env.observation();
      final_info_[i] = InfoOf(env, static_cast<int>(episode_[i] % env.scenario_count()), episode_[i]);
      ResetEnv(i, env);
    }
    std::copy_n(env.observation().data(), obs_size_, observations + static_cast<size_t>(i) * obs_size_);
    const engine::Observation& o = env.raw_observation();  // the current episode's truth
    for (int k = 0; k < 3; ++k) {
      true_state[6 * i + k] = o.p_W[k] - o.pad_W[k];
      true_state[6 * i + 3 + k] = o.v_W[k] - o.pad_v_W[k];
    }
  });
}

EnvInfo VectorGymEnv::Info(int i) const {
  const learning::LandingEnv& env = pool_->env(i);
  return InfoOf(env, static_cast<int>(episode_[i] % env.scenario_count()), episode_[i]);
}

double StepWithoutPython(int n, const EnvConfig& config, int threads, int steps) {
  VectorGymEnv v(n, config, threads);
  const int d = v.observation_size();
  std::vector<float> obs(static_cast<size_t>(n) * d), actions(2 * n, 0.0f);
  std::vector<double> rewards(n), state(6 * n);
  std::unique_ptr<bool[]> terminated(new bool[n]), truncated(new bool[n]);
  v.Reset(std::nullopt, obs.data());
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < steps; ++k)
    v.Step(actions.data(), obs.data(), rewards.data(), terminated.get(), truncated.get(), state.data());
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace alight::python
