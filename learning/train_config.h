// Every hyperparameter of a training run in one struct (CleanRL's habit), saved in each checkpoint
// and policy file. Presets: `default` is PPO with the asymmetric critic (learning/ppo.h), `td3` is
// TD3 (the struct's own defaults), `paper` the paper's DDPG (Section III.A).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "common/enum_names.h"

namespace alight::learning {

enum class Algo { kDdpg, kTd3, kPpo };
inline constexpr auto kAlgoNames =
    std::to_array<common::EnumName<Algo>>({{Algo::kDdpg, "ddpg"}, {Algo::kTd3, "td3"}, {Algo::kPpo, "ppo"}});
enum class Exploration { kGaussian, kOrnsteinUhlenbeck };
inline constexpr auto kExplorationNames = std::to_array<common::EnumName<Exploration>>(
    {{Exploration::kGaussian, "gaussian"}, {Exploration::kOrnsteinUhlenbeck, "ornstein_uhlenbeck"}});

struct TrainConfig {
  std::string preset = "td3";  ///< "default" (PPO), "td3" (these defaults) or "paper" (the paper's DDPG)
  Algo algo = Algo::kTd3;
  // Networks.
  std::vector<int> actor_hidden = {64, 64};   ///< ReLU layers; tanh output
  std::vector<int> critic_hidden = {64, 64};  ///< ReLU layers after the input; linear output
  /// >0: the paper's critic: the first layer splits into `critic_split_state` units from the state
  /// and critic_hidden[0] - critic_split_state from the action, concatenated.
  int critic_split_state = 0;
  // Optimisation.
  float actor_lr = 1e-3f, critic_lr = 1e-3f;
  float adam_beta1 = 0.9f, adam_beta2 = 0.999f, adam_eps = 1e-8f;
  float gamma = 0.99f;
  int n_step = 1;  ///< n-step returns (Sutton and Barto ch. 7; D4PG and Ape-X use 3-5 with DDPG)
  /// Added to the reward of the step on which the pad leaves the view (0: eq. 11 alone, the paper's).
  /// Eq. (11) is negative near the image edges, so without it ending the episode by losing the pad
  /// is worth more to the learner than staying near an edge (docs/training.md).
  float lost_penalty = 0.0f;
  /// Added to the learner's reward on its last step when the episode ends in a successful landing
  /// (>= 0). Eq. (11) pays for keeping the pad centred until the blind height, never for the touchdown
  /// the hand-off then makes from the state the learner left it; with it the learner is paid for
  /// arriving where the terminal guidance lands (docs/training.md).
  float landing_bonus = 0.0f;
  /// Subtracted from the learner's reward at each step, times |a|^2 of the actor's clipped output
  /// (roll and pitch in [-1, 1]; without a base pilot that is the command flown, with one it is the
  /// residual over the base's command): a tilt held at the limit costs this much per axis and step.
  /// 0: none. The spatial half of smoothness regularisation (Mysore et al. 2021, CAPS).
  float action_penalty = 0.0f;
  /// Subtracted from the learner's reward at each step after the first, times |a_t - a_{t-1}|^2 of the
  /// same output: a switch from one limit to the other costs 4 times this. 0: none. The temporal half
  /// (without a base pilot the `estimated` and `extended` observations carry a_{t-1}, so the reward
  /// stays a function of them).
  float action_rate_penalty = 0.0f;
  float tau = 0.005f;  ///< target network soft update
  int batch = 128;
  int buffer_capacity = 400000;
  int start_steps = 0;            ///< uniform random actions before the policy acts
  int demo_episodes = 0;          ///< the first episodes are flown by the PID baseline (demonstrations)
  int update_after = 2000;        ///< transitions in the buffer before the first update
  float updates_per_step = 0.5f;  ///< gradient steps per environment step
  /// Gradient steps that train only the critics before the actor learns (the burn-in of residual
  /// policy learning, Silver et al. 2018: a good initial actor is not spoiled by an untrained critic).
  int actor_burn_in = 0;
  /// > 0: TD3+BC's alpha (Fujimoto and Gu 2021): the actor's loss adds (pi(s) - a)^2 over the buffer's
  /// actions, its Q term scaled by alpha / mean |Q| (2.5 in the paper). 0: plain TD3/DDPG.
  float bc_alpha = 0.0f;
  // TD3.
  int policy_delay = 2;
  float target_noise = 0.2f, target_noise_clip = 0.5f;
  // PPO (algo: ppo; learning/ppo.h). Each round of episodes (one per environment) is one batch.
  int ppo_epochs = 10;             ///< passes over a round's steps
  int ppo_minibatch = 256;         ///< steps per gradient step
  float ppo_clip = 0.2f;           ///< the surrogate's ratio clip epsilon
  float gae_lambda = 0.95f;        ///< GAE's lambda
  float entropy_coef = 0.0f;       ///< the entropy bonus's weight
  float max_grad_norm = 0.5f;      ///< global gradient-norm clip of each network (0: none)
  float ppo_log_std_init = -0.5f;  ///< the policy's initial log standard deviation (per action)
  bool ppo_anneal_lr = false;      ///< step sizes fall linearly to 0 over `episodes` (CleanRL's anneal_lr)
  /// The asymmetric critic (Pinto et al. 2018): the critic also sees the true relative state of the
  /// deck (learning::PrivilegedState), the actor only the observation. PPO only.
  bool privileged_critic = false;
  /// A recurrent actor (PPO only): > 0 puts a GRU of this many units (learning/gru.h) before the actor's
  /// layers, which then see the observation and the GRU's state; 0: a memoryless actor.
  int actor_memory = 0;
  int ppo_sequence = 16;  ///< recurrent actor: [steps] of back-propagation through time per sequence
  // The curriculum (learning/curriculum.h): the scenario files' `easy:` starts widen to their full
  // ranges as the training success rises. curriculum_start 1: none (the files as written).
  float curriculum_start = 1.0f;    ///< the difficulty of the first episodes, in [0, 1]
  float curriculum_step = 0.1f;     ///< added to the difficulty at each promotion
  float curriculum_success = 0.8f;  ///< training success over the window that promotes
  int curriculum_window = 100;      ///< [episodes] at the current difficulty before a promotion
  // Exploration (DDPG and TD3; PPO samples its own Gaussian policy).
  Exploration exploration = Exploration::kGaussian;
  float exploration_sigma = 0.1f;  ///< Gaussian std, or OU sigma
  float ou_theta = 0.15f;
  // Observation normalisation: `running` keeps a running mean/std (frozen in the policy file);
  // `none` uses the scenario's [-1, 1] normalisation as the paper does.
  bool running_normalisation = false;
  // The run.
  std::string observation = "scenario";  ///< scenario, paper or extended
  /// none, or pid: the actor learns a residual added to the PID baseline's command (docs/training.md)
  std::string base_pilot = "none";
  /// With a base pilot: the command is base + residual_scale * the actor's output, in (0, 1].
  float residual_scale = 1.0f;
  int episodes = 1000;
  int envs = 8;  ///< environments stepped together (results depend on this, not on threads)
  std::uint64_t seed = 1;
  int checkpoint_every = 50;  ///< [episodes]
  /// Episodes (per scenario file) on validation seeds flown by the deterministic policy at every
  /// checkpoint; the best so far is policy.yaml (0: no validation, policy.yaml is the latest).
  int validate_episodes = 16;
};

/// The named presets: "default" (PPO with the asymmetric critic, 64-64, 16 environments, running
/// normalisation, Adam 3e-4), "td3" (TD3, 64-64: the struct's defaults) and "paper" (DDPG, actor
/// 300-300, critic 300+300 -> 300, Adam 1e-3, OU noise, tau 0.001, batch 64, as in the paper and its
/// reference [12]).
TrainConfig PresetConfig(const std::string& name);

std::string AlgoName(Algo a);
/// Lines "key: value" (YAML), for checkpoints, policy files and metrics headers.
std::string DescribeConfig(const TrainConfig& c);
/// Reads what DescribeConfig wrote (or any subset of its keys, over `base`); throws common::InputError
/// naming `source`, the key and the rule.
TrainConfig ParseConfig(const std::string& yaml_text, const std::string& source, const TrainConfig& base = {});
/// Throws common::InputError naming the field, the value and the rule.
void Validate(const TrainConfig& c);

}  // namespace alight::learning
