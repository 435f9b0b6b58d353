// The training loop: rounds of one episode per environment (so that a checkpoint at a round's end
// captures everything and --resume continues bit-identically), actions in a batch, environments
// stepped on their threads, transitions stored in environment order, then gradient steps (DDPG and
// TD3 between pilot steps from the replay buffer; PPO once a round, on the round's episodes).
#include "learning/trainer.h"

#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <sstream>
#include <utility>

#include "common/atomic_file.h"
#include "common/input_error.h"
#include "common/seeds.h"
#include "learning/agent.h"
#include "learning/checkpoint.h"
#include "learning/curriculum.h"
#include "learning/env_group.h"
#include "learning/evaluator.h"
#include "learning/policy_file.h"
#include "learning/ppo.h"

namespace alight::learning {
namespace {

constexpr std::uint32_t kCheckpointVersion = 1;
using Clock = std::chrono::steady_clock;

double Since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

/// The run's environments: options.make_envs's (e.g. over MPI ranks), else on this process's threads.
std::unique_ptr<EnvGroup> MakeEnvGroup(const TrainConfig& config, const TrainOptions& options) {
  const EnvGroupSpec spec = TrainEnvSpec(config, options);
  return options.make_envs ? options.make_envs(spec) : std::make_unique<LocalEnvGroup>(spec);
}

/// The scenario seed training episodes are drawn under (never a scenario file's own seed, which
/// evaluation uses by default).
/// The asymmetric critic's inputs beyond the observation (0 without one).
int CriticExtra(const TrainConfig& c) { return c.privileged_critic ? kPrivilegedSize : 0; }

std::uint64_t TrainingSampleSeed(std::uint64_t seed) { return common::Mix64(seed ^ 0x747261696e696e67ull); }
/// The seed of the validation episodes that pick the best policy (neither training's nor a file's).
std::uint64_t ValidationSeed(std::uint64_t seed) { return common::Mix64(seed ^ 0x76616c6964617465ull); }

/// Success rate and mean return of the deterministic policy on the validation episodes.
std::pair<double, double> ValidatePolicy(const Policy& policy, const TrainConfig& c, const TrainOptions& o) {
  auto shared = std::make_shared<const Policy>(policy);
  const PilotFactory factory = [shared](const engine::Scenario& s, int) {
    return std::make_unique<PolicyPilot>(shared, s, "validation");
  };
  EvalOptions eo;
  eo.episodes = c.validate_episodes;
  eo.seed = ValidationSeed(c.seed);
  eo.threads = o.threads;
  eo.attach = o.attach;
  std::vector<TrialResult> all;
  for (const auto& path : o.scenarios) {
    auto t = Evaluate(path, factory, eo);
    all.insert(all.end(), t.begin(), t.end());
  }
  const EvalSummary s = Summarise(all);
  return {s.success_rate.value, s.return_mean};
}

std::string WithoutEpisodes(const std::string& described) {
  std::istringstream in(described);
  std::string out;
  for (std::string line; std::getline(in, line);)
    if (line.rfind("episodes:", 0) != 0) out += line + "\n";
  return out;
}

std::string FirstDifference(const std::string& a, const std::string& b) {
  std::istringstream x(a), y(b);
  for (std::string la, lb; std::getline(x, la) && std::getline(y, lb);)
    if (la != lb) return "'" + lb + "' (checkpoint: '" + la + "')";
  return "the scenario list";
}

/// metrics.csv's first line: what made the run.
std::string MetricsComment(const TrainConfig& c, const TrainOptions& o) {
  std::ostringstream s;
  s << "alight train metrics: seed " << c.seed << ", revision " << o.revision << ", preset " << c.preset << ", algo "
    << AlgoName(c.algo) << ", envs " << c.envs << ", scenarios";
  for (const auto& p : o.scenarios) s << " " << p;
  return s.str();
}

/// Writes Rng::State as the checkpoint has it: the struct's bytes, with its 7 padding bytes (after
/// has_spare) zero. Written straight from the struct they were whatever the stack held (a stack
/// address, in one run), so equal runs could write different bytes; readers ignore them.
void WriteRngState(BinaryWriter* w, const Rng::State& state) {
  unsigned char bytes[sizeof(Rng::State)] = {};
  std::memcpy(bytes + offsetof(Rng::State, s), state.s, sizeof(state.s));
  std::memcpy(bytes + offsetof(Rng::State, has_spare), &state.has_spare, sizeof(state.has_spare));
  std::memcpy(bytes + offsetof(Rng::State, spare), &state.spare, sizeof(state.spare));
  w->Pod(bytes);
}

/// Everything a round boundary needs to continue.
struct RunState {
  long long round = 0;
  long long env_steps = 0;
  double update_credit = 0.0;
  double wall_s = 0.0;                            // across resumes
  double best_success = -1.0, best_return = 0.0;  // validation of the best policy so far
  std::vector<EpisodeRecord> records;
};

/// Checks --out and writes config.yaml there (before the environments load the scenarios).
void PrepareOutFolder(const TrainConfig& c, const TrainOptions& o) {
  if (o.out_dir.empty()) throw common::InputError("--out must name a folder");
  std::filesystem::create_directories(o.out_dir);
  common::WriteFileAtomic((std::filesystem::path(o.out_dir) / "config.yaml").string(), DescribeConfig(c));
}

std::string OutFile(const TrainOptions& o, const char* name) {
  return (std::filesystem::path(o.out_dir) / name).string();
}

/// One training run, in rounds of one episode per environment: reset the round, then, until every
/// episode of it has ended, act (in a batch), step the environments (on their threads), store the
/// transitions (in environment order) and take gradient steps; record the round's episodes, checkpoint
/// when due, report progress.
class Trainer {
 public:
  /// `config` validated and the out folder prepared (Train does both).
  Trainer(const TrainConfig& config, const TrainOptions& options);
  /// Releases what the attach hook made (e.g. renderers) on the threads that own the environments,
  /// while their EGL contexts are still there.
  ~Trainer() {
    try {
      group_->ReleaseAttached();
    } catch (...) {
      // Destruction goes on; the contexts take their GL objects with them.
    }
  }

  /// Continues from the checkpoint (--resume) or starts the actor from --init's policy, if any.
  void SetUp();
  /// Trains until all the episodes are done or max_wall_seconds is up.
  TrainResult Run();

 private:
  static constexpr int kActSize = 2;  ///< roll and pitch

  // Setting up.
  void LoadCheckpoint();
  void InitFromPolicy();
  // A round.
  bool OutOfTime() const;
  void ResetRound();
  void PlayRound();
  int AssignColumns();
  void Act(int count);
  void ChooseActions(int count, bool random, bool demo);
  void Explore(bool random, bool demo);
  void StepEnvironments();
  void StoreTransitions(int count);
  void Update(int count);
  void UpdateOnPolicy();
  // PPO's acting and storing.
  void ActOnPolicy(const Eigen::MatrixXf& normed);
  void ActRecurrent(const Eigen::MatrixXf& normed);
  void StoreOnPolicy(int i, float learner_reward);
  float ActionCost(int i);
  /// Calls f on the run's agent (Agent for DDPG and TD3, PpoAgent for PPO).
  template <typename F>
  decltype(auto) WithAgent(F&& f) const {
    return ppo_ ? f(*ppo_) : f(*td_);
  }
  void RecordRound();
  // Between rounds.
  long long Updates() const {
    return WithAgent([](const auto& agent) { return agent.updates(); });
  }
  long long EpisodesDone() const { return state_.round * envs_; }
  bool Finished() const { return state_.round >= total_rounds_; }
  bool CheckpointDue() const;
  std::string Checkpoint();
  bool ValidateLatest(const Policy& latest, std::string* line);
  void SaveCheckpoint();
  Policy LatestPolicy() const;
  void Report(bool checkpoint, const std::string& validation);
  TrainResult Result() const;

  const TrainConfig config_;
  const TrainOptions& options_;
  const std::string checkpoint_path_, metrics_path_, policy_path_, last_path_;
  const BaseSpec base_;
  std::unique_ptr<EnvGroup> group_;
  const ObservationKind kind_;
  const int obs_size_, scenario_count_;
  std::unique_ptr<Agent> td_;      ///< DDPG and TD3
  std::unique_ptr<PpoAgent> ppo_;  ///< PPO
  Rollout rollout_;                ///< PPO: the round's steps
  ReplayBuffer buffer_;
  Normaliser norm_;
  const std::uint64_t sample_seed_;
  const int envs_;
  const long long total_rounds_;
  RunState state_;
  CurriculumState curriculum_;  ///< the difficulty the next round draws at (learning/curriculum.h)
  TrainResult result_;

  // Clocks and this process's starting point (for rates and the wall time across resumes).
  Clock::time_point t_start_, last_progress_;
  double wall_before_ = 0.0;
  long long env_steps0_ = 0, updates0_ = 0;

  // Round workspace, one entry per environment.
  std::vector<Rng> noise_rng_;
  std::vector<Eigen::Vector2f> ou_;
  std::vector<char> active_;
  std::vector<EnvStep> steps_;
  std::vector<Eigen::VectorXf> prev_;  ///< the observation the pending action answers
  std::vector<NStepWindow> windows_;
  std::vector<double> returns_;
  std::vector<int> pilot_steps_;
  std::vector<int> column_;                   ///< the active environment's column in obs_batch_ and actions_
  std::vector<Eigen::Vector2f> demo_;         ///< the demonstrator's actions
  std::vector<Eigen::Vector2f> last_action_;  ///< the command of each environment's previous step (NaN: none)
  std::vector<Eigen::VectorXf> prev_normed_, prev_extra_, sampled_;  ///< PPO: what each action answered
  std::vector<float> logp_;                                          ///< PPO: the sampled action's log-probability
  Eigen::MatrixXf memory_;                    ///< PPO's recurrent actor: each environment's GRU state (a column)
  std::vector<Eigen::VectorXf> prev_memory_;  ///< the state each pending action was chosen from
  Eigen::MatrixXf obs_batch_, actions_;
  long long first_ = 0;  ///< the round's first episode
  double loss_sum_ = 0.0;
  long long loss_count_ = 0;
};

Trainer::Trainer(const TrainConfig& config, const TrainOptions& options)
    : config_(config),
      options_(options),
      checkpoint_path_(OutFile(options, "checkpoint.bin")),
      metrics_path_(OutFile(options, "metrics.csv")),
      policy_path_(OutFile(options, "policy.yaml")),
      last_path_(OutFile(options, "last.yaml")),
      base_{BasePilotFromName(config.base_pilot), config.residual_scale},
      group_(MakeEnvGroup(config, options)),
      kind_(group_->observation_kind()),
      obs_size_(group_->observation_size()),
      scenario_count_(group_->scenario_count()),
      td_(config.algo == Algo::kPpo ? nullptr
                                    : std::make_unique<Agent>(obs_size_, kActSize, config, common::Mix64(config.seed))),
      ppo_(config.algo != Algo::kPpo ? nullptr
                                     : std::make_unique<PpoAgent>(obs_size_, kActSize, config,
                                                                  common::Mix64(config.seed), CriticExtra(config))),
      rollout_(obs_size_, kActSize, CriticExtra(config), config.actor_memory),
      buffer_(config.algo == Algo::kPpo ? 1 : config.buffer_capacity, obs_size_, kActSize),
      norm_(obs_size_),
      sample_seed_(TrainingSampleSeed(config.seed)),
      envs_(config.envs),
      total_rounds_((config.episodes + envs_ - 1) / envs_),
      curriculum_(StartCurriculum(config)),
      noise_rng_(envs_),
      ou_(envs_),
      active_(envs_),
      steps_(envs_),
      prev_(envs_),
      windows_(envs_, NStepWindow(config.n_step, config.gamma, obs_size_, kActSize)),
      returns_(envs_),
      pilot_steps_(envs_),
      column_(envs_),
      demo_(envs_),
      last_action_(envs_),
      prev_normed_(envs_),
      prev_extra_(envs_),
      sampled_(envs_),
      logp_(envs_),
      prev_memory_(envs_) {}

void Trainer::SetUp() {
  if (options_.resume) {
    if (!std::filesystem::exists(checkpoint_path_))
      throw common::InputError(checkpoint_path_ + ": --resume but there is no checkpoint");
    LoadCheckpoint();
  } else if (!options_.init_policy.empty()) {
    InitFromPolicy();
  }
}

void Trainer::LoadCheckpoint() {
  const std::string& path = checkpoint_path_;
  BinaryReader r(path, kCheckpointVersion);
  // The checkpoint's config read back over the defaults, so that a key added since it was written
  // (whose default keeps the old behaviour) does not count as a difference.
  const std::string saved = WithoutEpisodes(DescribeConfig(ParseConfig(r.String(), path)));
  const std::string now = WithoutEpisodes(DescribeConfig(config_));
  if (saved != now)
    throw common::InputError(path + ": --resume with a different training config: " + FirstDifference(saved, now));
  const auto n_scen = r.Pod<std::uint64_t>();
  std::vector<std::string> scen;
  for (std::uint64_t i = 0; i < n_scen && i < 4096; ++i) scen.push_back(r.String());
  if (scen != options_.scenarios)
    throw common::InputError(path + ": --resume with different scenario files than the checkpoint's");
  state_.round = r.Pod<long long>();
  state_.env_steps = r.Pod<long long>();
  state_.update_credit = r.Pod<double>();
  state_.wall_s = r.Pod<double>();
  state_.best_success = r.Pod<double>();
  state_.best_return = r.Pod<double>();
  WithAgent([&](auto& agent) {
    agent.ForEachState([&](float* d, size_t n) { r.Floats(d, n, "network state"); },
                       [&](long long& v) { v = r.Pod<long long>(); });
    agent.rng().set_state(r.Pod<Rng::State>());
  });
  norm_.count() = r.Pod<long long>();
  const auto n = r.Pod<std::uint64_t>();
  if (n != static_cast<std::uint64_t>(norm_.mean_d().size()))
    throw common::InputError(path + ": normaliser size (" + std::to_string(n) + ") differs from the observation's");
  for (std::uint64_t i = 0; i < n; ++i) {
    norm_.mean_d()[i] = r.Pod<double>();
    norm_.m2()[i] = r.Pod<double>();
  }
  norm_.SyncFloat();
  buffer_.next_index() = r.Pod<int>();
  buffer_.size_ref() = r.Pod<int>();
  if (buffer_.size() < 0 || buffer_.size() > buffer_.capacity() || buffer_.next_index() < 0 ||
      buffer_.next_index() >= buffer_.capacity())
    throw common::InputError(path + ": replay buffer indices out of range");
  const size_t cols = static_cast<size_t>(buffer_.size());
  r.Floats(buffer_.states().data(), cols * buffer_.obs_size(), "replay states");
  r.Floats(buffer_.actions().data(), cols * buffer_.act_size(), "replay actions");
  r.Floats(buffer_.rewards().data(), cols, "replay rewards");
  r.Floats(buffer_.next_states().data(), cols * buffer_.obs_size(), "replay next states");
  r.Floats(buffer_.terminals().data(), cols, "replay terminals");
  const auto rows = r.Pod<std::uint64_t>();
  state_.records.clear();
  for (std::uint64_t i = 0; i < rows; ++i) {
    EpisodeRecord e;
    e.Serialize(&r);
    state_.records.push_back(std::move(e));
  }
  if (!r.AtEnd()) throw common::InputError(path + ": trailing bytes after the checkpoint's records");
  curriculum_ = ReplayCurriculum(config_, state_.records);
}

void Trainer::InitFromPolicy() {
  const std::string& path = options_.init_policy;
  const Policy init = LoadPolicy(path);
  if (init.observation != kind_)
    throw common::InputError(path + ": observation (" + ObservationKindName(init.observation) +
                             ") must be the run's (" + ObservationKindName(kind_) + ")");
  if (init.base != base_)
    throw common::InputError(path + ": base_pilot (" + BasePilotName(init.base.pilot) + ", residual_scale " +
                             std::to_string(init.base.residual_scale) + ") must be the run's (" + config_.base_pilot +
                             ", " + std::to_string(config_.residual_scale) + ")");
  if (init.memory.hidden() != config_.actor_memory)
    throw common::InputError(path + ": memory (" + std::to_string(init.memory.hidden()) +
                             " units) must be the run's actor_memory (" + std::to_string(config_.actor_memory) + ")");
  try {
    WithAgent([&](auto& agent) { agent.InitActor(init.actor); });
    if (ppo_ && ppo_->recurrent()) ppo_->InitMemory(init.memory);
  } catch (const std::invalid_argument&) {
    throw common::InputError(path + ": actor layers must match the run's actor_hidden (" +
                             std::to_string(config_.actor_hidden.size()) + " hidden layers)");
  }
  norm_.Set(init.obs_mean, init.obs_scale, init.obs_clip);
}

TrainResult Trainer::Run() {
  t_start_ = Clock::now();
  wall_before_ = state_.wall_s;
  env_steps0_ = state_.env_steps;
  updates0_ = Updates();
  last_progress_ = Clock::now();
  while (!Finished() && !OutOfTime()) {
    ResetRound();
    PlayRound();
    if (ppo_) UpdateOnPolicy();
    RecordRound();
    const bool checkpoint = CheckpointDue();
    const std::string validation = checkpoint ? Checkpoint() : std::string();
    Report(checkpoint, validation);
  }
  return Result();
}

bool Trainer::OutOfTime() const {
  return options_.max_wall_seconds > 0 && Since(t_start_) >= options_.max_wall_seconds;
}

void Trainer::ResetRound() {
  // Reset: episode e of the run is episode e of scenario file e mod count.
  first_ = state_.round * envs_;
  const auto t0 = Clock::now();
  std::vector<ResetRequest> requests(envs_);
  for (int i = 0; i < envs_; ++i) {
    const long long e = first_ + i;
    requests[i] = {static_cast<int>(e % scenario_count_), sample_seed_, static_cast<std::uint64_t>(e),
                   curriculum_.difficulty};
  }
  group_->Reset(requests);
  result_.env_seconds += Since(t0);
  for (int i = 0; i < envs_; ++i) {
    noise_rng_[i].Seed(common::Mix64(config_.seed) ^ common::Mix64(static_cast<std::uint64_t>(first_ + i) + 1));
    ou_[i].setZero();
    active_[i] = !group_->done(i);
    returns_[i] = 0.0;
    windows_[i].Clear();
    pilot_steps_[i] = 0;
    last_action_[i].setConstant(std::numeric_limits<float>::quiet_NaN());
  }
  rollout_.Clear(envs_);
  memory_.setZero(config_.actor_memory, envs_);
  loss_sum_ = 0.0;
  loss_count_ = 0;
}

void Trainer::PlayRound() {
  for (;;) {
    const int count = AssignColumns();
    if (count == 0) break;
    Act(count);
    StepEnvironments();
    StoreTransitions(count);
    Update(count);
  }
}

/// Gives each active environment its column in the batch; returns how many are active.
int Trainer::AssignColumns() {
  int count = 0;
  for (int i = 0; i < envs_; ++i)
    if (active_[i]) column_[i] = count++;
  return count;
}

/// Actions for the active environments, in one batch.
void Trainer::Act(int count) {
  const auto t0 = Clock::now();
  obs_batch_.resize(obs_size_, count);
  for (int i = 0; i < envs_; ++i)
    if (active_[i]) obs_batch_.col(column_[i]) = group_->observation(i);
  const bool random = state_.env_steps < config_.start_steps;
  // Demonstration rounds: the PID baseline flies (with the exploration noise), the learner learns
  // from its transitions off-policy.
  const bool demo = first_ < config_.demo_episodes;
  ChooseActions(count, random, demo);
  Explore(random, demo);
  for (int i = 0; i < envs_; ++i)
    if (active_[i]) prev_[i] = group_->observation(i);
  result_.act_seconds += Since(t0);
}

/// The actions before exploration: the demonstrator's, the actor's or (random) none yet.
void Trainer::ChooseActions(int count, bool random, bool demo) {
  if (demo) {
    actions_.resize(kActSize, count);
    group_->DemoActions(active_, &demo_);
    for (int i = 0; i < envs_; ++i)
      if (active_[i]) {
        // Element by element: GCC 12 reports a false array-bounds warning on the vector copy.
        const Eigen::Vector2f d = demo_[i];
        actions_(0, column_[i]) = d.x();
        actions_(1, column_[i]) = d.y();
      }
  } else if (!random) {
    Eigen::MatrixXf normed = obs_batch_;
    norm_.Apply(&normed);
    if (ppo_ && ppo_->recurrent())
      ActRecurrent(normed);
    else
      WithAgent([&](auto& agent) { agent.Act(normed, &actions_); });
    if (ppo_) ActOnPolicy(normed);
  } else {
    actions_.resize(kActSize, count);
  }
}

/// PPO's recurrent actor: the means from each active environment's GRU state, which it then advances.
void Trainer::ActRecurrent(const Eigen::MatrixXf& normed) {
  Eigen::MatrixXf memory(memory_.rows(), normed.cols());
  for (int i = 0; i < envs_; ++i)
    if (active_[i]) {
      prev_memory_[i] = memory_.col(i);
      memory.col(column_[i]) = memory_.col(i);
    }
  ppo_->Act(normed, &memory, &actions_);
  for (int i = 0; i < envs_; ++i)
    if (active_[i]) memory_.col(i) = memory.col(column_[i]);
}

/// PPO: each active environment's action drawn from the Gaussian policy around the actor's mean (in
/// actions_), kept with its log-probability and the inputs it answered; actions_ gets it clipped.
void Trainer::ActOnPolicy(const Eigen::MatrixXf& normed) {
  for (int i = 0; i < envs_; ++i) {
    if (!active_[i]) continue;
    const int c = column_[i];
    logp_[i] = ppo_->Sample(actions_.col(c), &noise_rng_[i], &sampled_[i]);
    actions_.col(c) = sampled_[i].cwiseMax(-1.0f).cwiseMin(1.0f);
    prev_normed_[i] = normed.col(c);
    if (config_.privileged_critic) prev_extra_[i] = group_->privileged(i);
  }
}

/// Uniform random actions (before start_steps) or the exploration noise added, then clipped to [-1, 1]
/// (PPO's policy draws its own: ActOnPolicy).
void Trainer::Explore(bool random, bool demo) {
  if (ppo_) return;
  for (int i = 0; i < envs_; ++i) {
    if (!active_[i]) continue;
    auto a = actions_.col(column_[i]);
    if (random && !demo) {
      for (int k = 0; k < kActSize; ++k) a[k] = static_cast<float>(noise_rng_[i].Uniform(-1.0, 1.0));
    } else if (config_.exploration == Exploration::kGaussian) {
      for (int k = 0; k < kActSize; ++k) a[k] += config_.exploration_sigma * static_cast<float>(noise_rng_[i].Normal());
    } else {
      for (int k = 0; k < kActSize; ++k) {
        ou_[i][k] +=
            -config_.ou_theta * ou_[i][k] + config_.exploration_sigma * static_cast<float>(noise_rng_[i].Normal());
        a[k] += ou_[i][k];
      }
    }
    a = a.cwiseMax(-1.0f).cwiseMin(1.0f);
  }
}

/// Steps the active environments, each on its thread.
void Trainer::StepEnvironments() {
  const auto t0 = Clock::now();
  group_->Step(active_, actions_, column_, &steps_);
  result_.env_seconds += Since(t0);
}

/// Stores the transitions in environment order; finished episodes leave the round.
void Trainer::StoreTransitions(int count) {
  for (int i = 0; i < envs_; ++i) {
    if (!active_[i]) continue;
    // The learner's reward: eq. (11), plus lost_penalty when the pad left the view and landing_bonus
    // when the episode ended in a successful landing, less the action's costs (the metrics keep
    // eq. (11)'s return).
    const bool lost = steps_[i].terminal && group_->end(i).reason == engine::EndReason::kTargetLost;
    const bool landed = steps_[i].terminal && group_->end(i).success;
    const float learner_reward = steps_[i].reward + (lost ? config_.lost_penalty : 0.0f) +
                                 (landed ? config_.landing_bonus : 0.0f) - ActionCost(i);
    if (ppo_)
      StoreOnPolicy(i, learner_reward);
    else
      windows_[i].Push(prev_[i], actions_.col(column_[i]), learner_reward, group_->observation(i), steps_[i].terminal,
                       steps_[i].truncated, &buffer_);
    if (config_.running_normalisation) norm_.Update(prev_[i]);
    returns_[i] += steps_[i].reward;
    ++pilot_steps_[i];
    if (steps_[i].done()) active_[i] = 0;
  }
  state_.env_steps += count;
}

/// action_penalty |a|^2 + action_rate_penalty |a - a_prev|^2 of environment i's actor output this step
/// (the residual, with a base pilot; the rate term from its second step on); remembers it for the next.
float Trainer::ActionCost(int i) {
  const Eigen::Vector2f a = actions_.col(column_[i]);
  float cost = config_.action_penalty * a.squaredNorm();
  if (last_action_[i].allFinite()) cost += config_.action_rate_penalty * (a - last_action_[i]).squaredNorm();
  last_action_[i] = a;
  return cost;
}

/// PPO: environment i's step into the round's rollout (a truncated step keeps the next inputs, to
/// bootstrap from).
void Trainer::StoreOnPolicy(int i, float learner_reward) {
  const EnvStep& s = steps_[i];
  Rollout::Step r;
  r.obs = prev_normed_[i];
  r.extra = prev_extra_[i];
  if (ppo_->recurrent()) r.memory = prev_memory_[i];
  r.action = sampled_[i];
  r.logp = logp_[i];
  r.reward = learner_reward;
  r.terminal = s.terminal;
  r.truncated = s.truncated;
  if (s.truncated && !s.terminal) {
    Eigen::MatrixXf o = group_->observation(i);
    norm_.Apply(&o);
    r.next_obs = o.col(0);
    if (config_.privileged_critic) r.next_extra = group_->privileged(i);
  }
  rollout_.Add(i, std::move(r));
}

/// PPO: the round's update, on its episodes.
void Trainer::UpdateOnPolicy() {
  const auto t0 = Clock::now();
  // This round's episodes count as done: progress is the share of the run after this update.
  const double progress = static_cast<double>(EpisodesDone() + envs_) / static_cast<double>(total_rounds_ * envs_);
  loss_sum_ += ppo_->Update(rollout_, progress).critic_loss;
  ++loss_count_;
  result_.update_seconds += Since(t0);
}

/// Gradient steps: updates_per_step per environment step, once the buffer holds update_after (DDPG and
/// TD3; PPO updates once a round).
void Trainer::Update(int count) {
  if (ppo_) return;
  const auto t0 = Clock::now();
  state_.update_credit += config_.updates_per_step * count;
  while (state_.update_credit >= 1.0 && buffer_.size() >= config_.update_after) {
    loss_sum_ += td_->Update(buffer_, norm_).critic_loss;
    ++loss_count_;
    state_.update_credit -= 1.0;
  }
  if (buffer_.size() < config_.update_after) state_.update_credit = std::min(state_.update_credit, 1.0);
  result_.update_seconds += Since(t0);
}

/// Records the round's episodes.
void Trainer::RecordRound() {
  state_.wall_s = wall_before_ + Since(t_start_);
  for (int i = 0; i < envs_; ++i) {
    const EpisodeEnd out = group_->end(i);
    EpisodeRecord r;
    r.episode = first_ + i;
    r.scenario = static_cast<int>((first_ + i) % scenario_count_);
    r.episode_return = returns_[i];
    r.steps = pilot_steps_[i];
    r.end = engine::EndReasonName(out.reason);
    r.success = out.success;
    r.touchdown_distance = out.touchdown_distance;
    r.env_steps = state_.env_steps;
    r.updates = Updates();
    r.wall_s = state_.wall_s;
    r.critic_loss = loss_count_ ? static_cast<float>(loss_sum_ / loss_count_) : 0.0f;
    state_.records.push_back(r);
  }
  ++state_.round;
  AdvanceCurriculum(config_, state_.records, &curriculum_);
}

/// At the end, every checkpoint_every episodes and when the wall time is up.
bool Trainer::CheckpointDue() const {
  const long long done = EpisodesDone();
  return Finished() || (done / config_.checkpoint_every) != ((done - envs_) / config_.checkpoint_every) || OutOfTime();
}

/// Saves last.yaml, policy.yaml (when the best so far), checkpoint.bin and metrics.csv; returns the
/// validation's progress text ("" without validation).
std::string Trainer::Checkpoint() {
  // The latest policy; validated, it replaces policy.yaml when it is the best so far.
  const Policy latest = LatestPolicy();
  SavePolicy(latest, last_path_);
  std::string validation;
  bool best = config_.validate_episodes == 0;
  if (config_.validate_episodes > 0) best = ValidateLatest(latest, &validation);
  if (best) SavePolicy(latest, policy_path_);
  SaveCheckpoint();
  WriteMetrics(metrics_path_, state_.records, MetricsComment(config_, options_));
  return validation;
}

/// Validates `latest`; true (and it becomes the best) when it beats the best so far on success rate,
/// then on return. `line`: the progress text.
bool Trainer::ValidateLatest(const Policy& latest, std::string* line) {
  const auto t0 = Clock::now();
  const auto [success, ret] = ValidatePolicy(latest, config_, options_);
  result_.validate_seconds += Since(t0);
  const bool best = success > state_.best_success || (success == state_.best_success && ret > state_.best_return);
  char b[96];
  std::snprintf(b, sizeof(b), "  validation %.0f%% return %.1f%s", 100 * success, ret, best ? " (best)" : "");
  *line = b;
  if (best) {
    state_.best_success = success;
    state_.best_return = ret;
  }
  return best;
}

void Trainer::SaveCheckpoint() {
  BinaryWriter w;
  w.String(DescribeConfig(config_));
  w.Pod(static_cast<std::uint64_t>(options_.scenarios.size()));
  for (const auto& s : options_.scenarios) w.String(s);
  w.Pod(state_.round);
  w.Pod(state_.env_steps);
  w.Pod(state_.update_credit);
  w.Pod(state_.wall_s);
  w.Pod(state_.best_success);
  w.Pod(state_.best_return);
  WithAgent([&](auto& agent) {
    agent.ForEachState([&](float* d, size_t n) { w.Floats(d, n); }, [&](long long& v) { w.Pod(v); });
    WriteRngState(&w, agent.rng().state());
  });
  w.Pod(norm_.count());
  w.Pod(static_cast<std::uint64_t>(norm_.mean_d().size()));
  for (Eigen::Index i = 0; i < norm_.mean_d().size(); ++i) {
    w.Pod(norm_.mean_d()[i]);
    w.Pod(norm_.m2()[i]);
  }
  w.Pod(buffer_.next_index());
  w.Pod(buffer_.size_ref());
  const size_t cols = static_cast<size_t>(buffer_.size());
  w.Floats(buffer_.states().data(), cols * buffer_.obs_size());
  w.Floats(buffer_.actions().data(), cols * buffer_.act_size());
  w.Floats(buffer_.rewards().data(), cols);
  w.Floats(buffer_.next_states().data(), cols * buffer_.obs_size());
  w.Floats(buffer_.terminals().data(), cols);
  w.Pod(static_cast<std::uint64_t>(state_.records.size()));
  for (const auto& r : state_.records) VisitForWriting(r, &w);
  w.Commit(checkpoint_path_, kCheckpointVersion);
}

Policy Trainer::LatestPolicy() const {
  Policy p;
  p.observation = kind_;
  p.base = base_;
  p.actor = WithAgent([](const auto& agent) -> const Mlp& { return agent.actor(); });
  if (ppo_) p.memory = ppo_->memory();
  p.obs_mean = norm_.mean();
  p.obs_scale = norm_.scale();
  p.obs_clip = norm_.clip();
  p.config_yaml = DescribeConfig(config_);
  p.scenarios = options_.scenarios;
  p.episodes = static_cast<long long>(state_.records.size());
  p.seed = config_.seed;
  p.revision = options_.revision;
  p.wall_s = state_.wall_s;
  return p;
}

/// A progress line every few seconds, at the end and after each validation: rates and the last 50 episodes.
void Trainer::Report(bool checkpoint, const std::string& validation) {
  if (!options_.progress || !(Since(last_progress_) >= 5.0 || Finished() || !validation.empty())) return;
  last_progress_ = Clock::now();
  const auto& records = state_.records;
  const size_t window = std::min<size_t>(records.size(), 50);
  double ret = 0.0;
  int succ = 0;
  for (size_t k = records.size() - window; k < records.size(); ++k) {
    ret += records[k].episode_return;
    succ += records[k].success;
  }
  const double elapsed = Since(t_start_);
  char difficulty[48] = "";
  if (config_.curriculum_start < 1.0f)
    std::snprintf(difficulty, sizeof(difficulty), "  difficulty %.2f", curriculum_.difficulty);
  char line[320];
  std::snprintf(line, sizeof(line),
                "episode %6lld/%lld  env steps %8lld (%5.0f/s)  updates %8lld (%5.0f/s)  return %7.1f  "
                "success %3.0f%% (last %zu)  loss %.4f%s%s%s",
                EpisodesDone(), total_rounds_ * envs_, state_.env_steps, (state_.env_steps - env_steps0_) / elapsed,
                Updates(), (Updates() - updates0_) / elapsed, window ? ret / window : 0.0,
                window ? 100.0 * succ / window : 0.0, window, loss_count_ ? loss_sum_ / loss_count_ : 0.0, difficulty,
                checkpoint ? "  [checkpoint]" : "", validation.c_str());
  options_.progress(line);
}

TrainResult Trainer::Result() const {
  TrainResult result = result_;
  result.wall_s = Since(t_start_);
  result.episodes = state_.records;
  result.env_steps = state_.env_steps;
  result.updates = Updates();
  result.finished = Finished();
  result.policy_path = policy_path_;
  result.difficulty = curriculum_.difficulty;
  return result;
}

}  // namespace

EnvGroupSpec TrainEnvSpec(const TrainConfig& config, const TrainOptions& options) {
  EnvGroupSpec spec;
  spec.count = config.envs;
  spec.scenarios = options.scenarios;
  spec.observation = ObservationKindFromName(config.observation);
  spec.threads = options.threads;
  spec.base = {BasePilotFromName(config.base_pilot), config.residual_scale};
  spec.attach = options.attach;
  return spec;
}

TrainResult Train(const TrainConfig& config, const TrainOptions& options) {
  Validate(config);
  PrepareOutFolder(config, options);
  Trainer trainer(config, options);
  trainer.SetUp();
  return trainer.Run();
}

}  // namespace alight::learning
