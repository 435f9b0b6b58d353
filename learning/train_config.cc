// Presets, validation and the YAML form of TrainConfig.
#include "learning/train_config.h"

#include <sstream>

#include <yaml-cpp/yaml.h>

#include "common/input_error.h"
#include "engine/flight_log.h"
#include "learning/policy_input.h"

namespace alight::learning {

std::string AlgoName(Algo a) { return std::string(common::NameOf(kAlgoNames, a)); }

TrainConfig PresetConfig(const std::string& name) {
  TrainConfig c;  // the struct's defaults: TD3
  if (name == "td3") return c;
  if (name == "default") {
    // PPO with the asymmetric critic: on the paper task and the randomised mixture it learned in
    // seconds and minutes where TD3 needed minutes or never learned (docs/training.md).
    c.preset = "default";
    c.algo = Algo::kPpo;
    c.actor_lr = c.critic_lr = 3e-4f;
    c.envs = 16;
    c.running_normalisation = true;
    c.privileged_critic = true;
    c.ppo_anneal_lr = true;  // without it, long runs on the mixture drifted down (docs/training.md)
    return c;
  }
  if (name != "paper") throw common::InputError("--config (" + name + ") must be default, td3 or paper");
  c.preset = "paper";
  c.algo = Algo::kDdpg;
  c.actor_hidden = {300, 300};
  c.critic_hidden = {600, 300};
  c.critic_split_state = 300;
  c.actor_lr = c.critic_lr = 1e-3f;
  c.tau = 0.001f;
  c.batch = 64;
  c.buffer_capacity = 1000000;
  c.start_steps = 0;
  c.update_after = 64;
  c.updates_per_step = 1.0f;
  c.exploration = Exploration::kOrnsteinUhlenbeck;
  c.exploration_sigma = 0.2f;
  c.ou_theta = 0.15f;
  c.observation = "paper";
  c.episodes = 3000;
  c.envs = 1;
  return c;
}

namespace {

std::string Num(double v) {
  std::string s;
  engine::AppendNumber(&s, v);
  return s;
}

std::string List(const std::vector<int>& v) {
  std::string s = "[";
  for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + std::to_string(v[i]);
  return s + "]";
}

[[noreturn]] void Fail(const std::string& field, const std::string& value, const std::string& rule) {
  throw common::InputError("training config: " + field + " (" + value + ") " + rule);
}

/// PPO's keys, written only for a PPO run (the other algorithms' files stay as they were).
std::string PpoKeys(const TrainConfig& c) {
  if (c.algo != Algo::kPpo) return "";
  std::ostringstream o;
  o << "ppo_epochs: " << c.ppo_epochs << "\n"
    << "ppo_minibatch: " << c.ppo_minibatch << "\n"
    << "ppo_clip: " << Num(c.ppo_clip) << "\n"
    << "gae_lambda: " << Num(c.gae_lambda) << "\n"
    << "entropy_coef: " << Num(c.entropy_coef) << "\n"
    << "max_grad_norm: " << Num(c.max_grad_norm) << "\n"
    << "ppo_log_std_init: " << Num(c.ppo_log_std_init) << "\n"
    << "privileged_critic: " << (c.privileged_critic ? "true" : "false") << "\n"
    << "ppo_anneal_lr: " << (c.ppo_anneal_lr ? "true" : "false") << "\n";
  // Written only for a recurrent actor: the memoryless runs' files stay as they were.
  if (c.actor_memory > 0) o << "actor_memory: " << c.actor_memory << "\nppo_sequence: " << c.ppo_sequence << "\n";
  return o.str();
}

/// The curriculum's keys, written only when it is on.
std::string CurriculumKeys(const TrainConfig& c) {
  if (c.curriculum_start >= 1.0f) return "";
  std::ostringstream o;
  o << "curriculum_start: " << Num(c.curriculum_start) << "\n"
    << "curriculum_step: " << Num(c.curriculum_step) << "\n"
    << "curriculum_success: " << Num(c.curriculum_success) << "\n"
    << "curriculum_window: " << c.curriculum_window << "\n";
  return o.str();
}

}  // namespace

std::string DescribeConfig(const TrainConfig& c) {
  std::ostringstream o;
  o << "preset: " << c.preset << "\n"
    << "algo: " << AlgoName(c.algo) << "\n"
    << "actor_hidden: " << List(c.actor_hidden) << "\n"
    << "critic_hidden: " << List(c.critic_hidden) << "\n"
    << "critic_split_state: " << c.critic_split_state << "\n"
    << "actor_lr: " << Num(c.actor_lr) << "\n"
    << "critic_lr: " << Num(c.critic_lr) << "\n"
    << "adam_beta1: " << Num(c.adam_beta1) << "\n"
    << "adam_beta2: " << Num(c.adam_beta2) << "\n"
    << "adam_eps: " << Num(c.adam_eps) << "\n"
    << "gamma: " << Num(c.gamma) << "\n"
    << "tau: " << Num(c.tau) << "\n"
    << "batch: " << c.batch << "\n"
    << "buffer_capacity: " << c.buffer_capacity << "\n"
    << "start_steps: " << c.start_steps << "\n"
    << "update_after: " << c.update_after << "\n"
    << "updates_per_step: " << Num(c.updates_per_step) << "\n"
    << "actor_burn_in: " << c.actor_burn_in << "\n"
    << "demo_episodes: " << c.demo_episodes << "\n"
    << "bc_alpha: " << Num(c.bc_alpha) << "\n"
    << "lost_penalty: " << Num(c.lost_penalty) << "\n"
    << "landing_bonus: " << Num(c.landing_bonus) << "\n"
    << "action_penalty: " << Num(c.action_penalty) << "\n"
    << "action_rate_penalty: " << Num(c.action_rate_penalty) << "\n"
    << "n_step: " << c.n_step << "\n"
    << "policy_delay: " << c.policy_delay << "\n"
    << "target_noise: " << Num(c.target_noise) << "\n"
    << "target_noise_clip: " << Num(c.target_noise_clip) << "\n"
    << PpoKeys(c) << CurriculumKeys(c) << "exploration: " << common::NameOf(kExplorationNames, c.exploration) << "\n"
    << "exploration_sigma: " << Num(c.exploration_sigma) << "\n"
    << "ou_theta: " << Num(c.ou_theta) << "\n"
    << "running_normalisation: " << (c.running_normalisation ? "true" : "false") << "\n"
    << "observation: " << c.observation << "\n"
    << "base_pilot: " << c.base_pilot << "\n"
    << "residual_scale: " << Num(c.residual_scale) << "\n"
    << "episodes: " << c.episodes << "\n"
    << "envs: " << c.envs << "\n"
    << "seed: " << c.seed << "\n"
    << "checkpoint_every: " << c.checkpoint_every << "\n"
    << "validate_episodes: " << c.validate_episodes << "\n";
  return o.str();
}

TrainConfig ParseConfig(const std::string& text, const std::string& source, const TrainConfig& base) {
  TrainConfig c = base;
  YAML::Node n;
  try {
    n = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw common::InputError(source + ": training config is not valid YAML: " + e.what());
  }
  if (!n.IsMap()) throw common::InputError(source + ": training config must be a map of key: value");
  for (const auto& kv : n) {
    const std::string key = kv.first.as<std::string>();
    const YAML::Node& v = kv.second;
    try {
      if (key == "preset")
        c.preset = v.as<std::string>();
      else if (key == "algo") {
        const auto a = v.as<std::string>();
        const auto algo = common::FromName(kAlgoNames, a);
        if (!algo) Fail(key, a, "must be " + common::AllowedNames(kAlgoNames));
        c.algo = *algo;
      } else if (key == "actor_hidden")
        c.actor_hidden = v.as<std::vector<int>>();
      else if (key == "critic_hidden")
        c.critic_hidden = v.as<std::vector<int>>();
      else if (key == "critic_split_state")
        c.critic_split_state = v.as<int>();
      else if (key == "actor_lr")
        c.actor_lr = v.as<float>();
      else if (key == "critic_lr")
        c.critic_lr = v.as<float>();
      else if (key == "adam_beta1")
        c.adam_beta1 = v.as<float>();
      else if (key == "adam_beta2")
        c.adam_beta2 = v.as<float>();
      else if (key == "adam_eps")
        c.adam_eps = v.as<float>();
      else if (key == "gamma")
        c.gamma = v.as<float>();
      else if (key == "tau")
        c.tau = v.as<float>();
      else if (key == "batch")
        c.batch = v.as<int>();
      else if (key == "buffer_capacity")
        c.buffer_capacity = v.as<int>();
      else if (key == "start_steps")
        c.start_steps = v.as<int>();
      else if (key == "update_after")
        c.update_after = v.as<int>();
      else if (key == "updates_per_step")
        c.updates_per_step = v.as<float>();
      else if (key == "policy_delay")
        c.policy_delay = v.as<int>();
      else if (key == "target_noise")
        c.target_noise = v.as<float>();
      else if (key == "target_noise_clip")
        c.target_noise_clip = v.as<float>();
      else if (key == "exploration") {
        const auto e = v.as<std::string>();
        const auto exploration = common::FromName(kExplorationNames, e);
        if (!exploration) Fail(key, e, "must be " + common::AllowedNames(kExplorationNames));
        c.exploration = *exploration;
      } else if (key == "ppo_epochs")
        c.ppo_epochs = v.as<int>();
      else if (key == "ppo_minibatch")
        c.ppo_minibatch = v.as<int>();
      else if (key == "ppo_clip")
        c.ppo_clip = v.as<float>();
      else if (key == "gae_lambda")
        c.gae_lambda = v.as<float>();
      else if (key == "entropy_coef")
        c.entropy_coef = v.as<float>();
      else if (key == "max_grad_norm")
        c.max_grad_norm = v.as<float>();
      else if (key == "ppo_log_std_init")
        c.ppo_log_std_init = v.as<float>();
      else if (key == "privileged_critic")
        c.privileged_critic = v.as<bool>();
      else if (key == "ppo_anneal_lr")
        c.ppo_anneal_lr = v.as<bool>();
      else if (key == "actor_memory")
        c.actor_memory = v.as<int>();
      else if (key == "ppo_sequence")
        c.ppo_sequence = v.as<int>();
      else if (key == "curriculum_start")
        c.curriculum_start = v.as<float>();
      else if (key == "curriculum_step")
        c.curriculum_step = v.as<float>();
      else if (key == "curriculum_success")
        c.curriculum_success = v.as<float>();
      else if (key == "curriculum_window")
        c.curriculum_window = v.as<int>();
      else if (key == "exploration_sigma")
        c.exploration_sigma = v.as<float>();
      else if (key == "ou_theta")
        c.ou_theta = v.as<float>();
      else if (key == "running_normalisation")
        c.running_normalisation = v.as<bool>();
      else if (key == "observation")
        c.observation = v.as<std::string>();
      else if (key == "base_pilot")
        c.base_pilot = v.as<std::string>();
      else if (key == "residual_scale")
        c.residual_scale = v.as<float>();
      else if (key == "actor_burn_in")
        c.actor_burn_in = v.as<int>();
      else if (key == "demo_episodes")
        c.demo_episodes = v.as<int>();
      else if (key == "bc_alpha")
        c.bc_alpha = v.as<float>();
      else if (key == "lost_penalty")
        c.lost_penalty = v.as<float>();
      else if (key == "landing_bonus")
        c.landing_bonus = v.as<float>();
      else if (key == "action_penalty")
        c.action_penalty = v.as<float>();
      else if (key == "action_rate_penalty")
        c.action_rate_penalty = v.as<float>();
      else if (key == "n_step")
        c.n_step = v.as<int>();
      else if (key == "episodes")
        c.episodes = v.as<int>();
      else if (key == "envs")
        c.envs = v.as<int>();
      else if (key == "seed")
        c.seed = v.as<std::uint64_t>();
      else if (key == "checkpoint_every")
        c.checkpoint_every = v.as<int>();
      else if (key == "validate_episodes")
        c.validate_episodes = v.as<int>();
      else
        throw common::InputError(source + ": training config: unknown key '" + key + "'");
    } catch (const YAML::Exception&) {
      throw common::InputError(source + ":" + std::to_string(v.Mark().line + 1) + ": " + key + " (" + YAML::Dump(v) +
                               ") has the wrong type");
    }
  }
  return c;
}

void Validate(const TrainConfig& c) {
  auto positive = [](const char* f, double v) {
    if (!(v > 0)) Fail(f, Num(v), "must be > 0");
  };
  if (c.actor_hidden.empty()) Fail("actor_hidden", "[]", "needs at least one layer");
  if (c.critic_hidden.empty()) Fail("critic_hidden", "[]", "needs at least one layer");
  for (int w : c.actor_hidden) positive("actor_hidden", w);
  for (int w : c.critic_hidden) positive("critic_hidden", w);
  if (c.critic_split_state < 0 || (c.critic_split_state > 0 && c.critic_split_state >= c.critic_hidden[0]))
    Fail("critic_split_state", std::to_string(c.critic_split_state), "must be 0 or in (0, critic_hidden[0])");
  positive("actor_lr", c.actor_lr);
  positive("critic_lr", c.critic_lr);
  if (!(c.gamma > 0 && c.gamma < 1)) Fail("gamma", Num(c.gamma), "must be in (0, 1)");
  if (!(c.tau > 0 && c.tau <= 1)) Fail("tau", Num(c.tau), "must be in (0, 1]");
  if (c.batch < 1) Fail("batch", std::to_string(c.batch), "must be >= 1");
  if (c.buffer_capacity < c.batch) Fail("buffer_capacity", std::to_string(c.buffer_capacity), "must be >= batch");
  if (c.update_after < c.batch) Fail("update_after", std::to_string(c.update_after), "must be >= batch");
  if (!(c.updates_per_step > 0 && c.updates_per_step <= 16))
    Fail("updates_per_step", Num(c.updates_per_step), "must be in (0, 16]");
  if (c.policy_delay < 1) Fail("policy_delay", std::to_string(c.policy_delay), "must be >= 1");
  if (!(c.exploration_sigma >= 0)) Fail("exploration_sigma", Num(c.exploration_sigma), "must be >= 0");
  if (c.episodes < 1) Fail("episodes", std::to_string(c.episodes), "must be >= 1");
  if (c.envs < 1 || c.envs > 256) Fail("envs", std::to_string(c.envs), "must be in [1, 256]");
  if (c.checkpoint_every < 1) Fail("checkpoint_every", std::to_string(c.checkpoint_every), "must be >= 1");
  if (c.validate_episodes < 0 || c.validate_episodes > 10000)
    Fail("validate_episodes", std::to_string(c.validate_episodes), "must be in [0, 10000]");
  if (!common::FromName(kObservationKindNames, c.observation))
    Fail("observation", c.observation, "must be " + common::AllowedNames(kObservationKindNames));
  if (!(c.lost_penalty >= -1e6f && c.lost_penalty <= 0.0f))
    Fail("lost_penalty", Num(c.lost_penalty), "must be in [-1e6, 0]");
  if (!(c.landing_bonus >= 0.0f && c.landing_bonus <= 1e6f))
    Fail("landing_bonus", Num(c.landing_bonus), "must be in [0, 1e6]");
  if (!(c.action_penalty >= 0.0f && c.action_penalty <= 1e3f))
    Fail("action_penalty", Num(c.action_penalty), "must be in [0, 1000]");
  if (!(c.action_rate_penalty >= 0.0f && c.action_rate_penalty <= 1e3f))
    Fail("action_rate_penalty", Num(c.action_rate_penalty), "must be in [0, 1000]");
  if (!(c.bc_alpha >= 0.0f && c.bc_alpha <= 1e6f)) Fail("bc_alpha", Num(c.bc_alpha), "must be in [0, 1e6]");
  if (c.n_step < 1 || c.n_step > 100) Fail("n_step", std::to_string(c.n_step), "must be in [1, 100]");
  if (c.demo_episodes < 0) Fail("demo_episodes", std::to_string(c.demo_episodes), "must be >= 0");
  if (c.demo_episodes > 0 && c.base_pilot != "none")
    Fail("demo_episodes", std::to_string(c.demo_episodes), "must be 0 with a base pilot (its actions are residuals)");
  if (c.actor_burn_in < 0) Fail("actor_burn_in", std::to_string(c.actor_burn_in), "must be >= 0");
  if (!(c.residual_scale > 0.0f && c.residual_scale <= 1.0f))
    Fail("residual_scale", Num(c.residual_scale), "must be in (0, 1]");
  if (!common::FromName(kBasePilotNames, c.base_pilot))
    Fail("base_pilot", c.base_pilot, "must be " + common::AllowedNames(kBasePilotNames));
  if (c.ppo_epochs < 1 || c.ppo_epochs > 100) Fail("ppo_epochs", std::to_string(c.ppo_epochs), "must be in [1, 100]");
  if (c.ppo_minibatch < 1) Fail("ppo_minibatch", std::to_string(c.ppo_minibatch), "must be >= 1");
  if (!(c.ppo_clip > 0.0f && c.ppo_clip < 1.0f)) Fail("ppo_clip", Num(c.ppo_clip), "must be in (0, 1)");
  if (!(c.gae_lambda >= 0.0f && c.gae_lambda <= 1.0f)) Fail("gae_lambda", Num(c.gae_lambda), "must be in [0, 1]");
  if (!(c.entropy_coef >= 0.0f && c.entropy_coef <= 1.0f))
    Fail("entropy_coef", Num(c.entropy_coef), "must be in [0, 1]");
  if (!(c.max_grad_norm >= 0.0f)) Fail("max_grad_norm", Num(c.max_grad_norm), "must be >= 0");
  if (!(c.ppo_log_std_init >= -5.0f && c.ppo_log_std_init <= 1.0f))
    Fail("ppo_log_std_init", Num(c.ppo_log_std_init), "must be in [-5, 1]");
  if (c.actor_memory < 0 || c.actor_memory > 1024)
    Fail("actor_memory", std::to_string(c.actor_memory), "must be in [0, 1024] (0: a memoryless actor)");
  if (c.ppo_sequence < 1 || c.ppo_sequence > 4096)
    Fail("ppo_sequence", std::to_string(c.ppo_sequence), "must be in [1, 4096]");
  if (!(c.curriculum_start >= 0.0f && c.curriculum_start <= 1.0f))
    Fail("curriculum_start", Num(c.curriculum_start), "must be in [0, 1] (1: no curriculum)");
  if (!(c.curriculum_step > 0.0f && c.curriculum_step <= 1.0f))
    Fail("curriculum_step", Num(c.curriculum_step), "must be in (0, 1]");
  if (!(c.curriculum_success >= 0.0f && c.curriculum_success <= 1.0f))
    Fail("curriculum_success", Num(c.curriculum_success), "must be in [0, 1]");
  if (c.curriculum_window < 1) Fail("curriculum_window", std::to_string(c.curriculum_window), "must be >= 1");
  if (c.algo == Algo::kPpo) {
    if (c.demo_episodes > 0)
      Fail("demo_episodes", std::to_string(c.demo_episodes), "must be 0 with algo ppo (it learns on-policy)");
    if (c.start_steps > 0)
      Fail("start_steps", std::to_string(c.start_steps), "must be 0 with algo ppo (it explores with its own policy)");
    if (c.critic_split_state > 0)
      Fail("critic_split_state", std::to_string(c.critic_split_state), "must be 0 with algo ppo (its critic is V(s))");
  } else if (c.privileged_critic) {
    Fail("privileged_critic", "true", "needs algo ppo");
  } else if (c.actor_memory > 0) {
    Fail("actor_memory", std::to_string(c.actor_memory), "needs algo ppo (a recurrent actor learns on sequences)");
  }
}

}  // namespace alight::learning
