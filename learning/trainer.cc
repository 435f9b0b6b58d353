// The training loop: rounds of one episode per environment (so that a checkpoint at a round's end
// captures everything and --resume continues bit-identically), actions in a batch, environments
// stepped on their threads, transitions stored in environment order, then gradient steps.
#include "learning/trainer.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/atomic_file.h"
#include "common/csv.h"
#include "engine/flight_log.h"
#include "common/input_error.h"
#include "common/seeds.h"
#include "learning/agent.h"
#include "learning/checkpoint.h"
#include "learning/env_pool.h"
#include "learning/evaluator.h"
#include "learning/policy_file.h"

namespace alight::learning {
namespace {

constexpr std::uint32_t kCheckpointVersion = 1;
using Clock = std::chrono::steady_clock;

double Since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

/// The scenario seed training episodes are drawn under (never a scenario file's own seed, which
/// evaluation uses by default).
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

void WriteMetrics(const std::string& path, const std::vector<EpisodeRecord>& rows, const TrainConfig& c,
                  const TrainOptions& o) {
  std::ostringstream s;
  s << "# alight train metrics: seed " << c.seed << ", revision " << o.revision << ", preset " << c.preset << ", algo "
    << AlgoName(c.algo) << ", envs " << c.envs << ", scenarios";
  for (const auto& p : o.scenarios) s << " " << p;
  s << "\nepisode,scenario,return,steps,end,success,touchdown_distance,env_steps,updates,wall_s,critic_loss\n";
  for (const auto& r : rows) {
    std::string line = std::to_string(r.episode) + "," + std::to_string(r.scenario) + ",";
    engine::AppendNumber(&line, r.episode_return);
    line += "," + std::to_string(r.steps) + "," + r.end + "," + (r.success ? "1" : "0") + ",";
    engine::AppendNumber(&line, r.touchdown_distance);
    line += "," + std::to_string(r.env_steps) + "," + std::to_string(r.updates) + ",";
    engine::AppendNumber(&line, r.wall_s);
    line += ",";
    engine::AppendNumber(&line, r.critic_loss);
    s << line << "\n";
  }
  common::WriteFileAtomic(path, s.str());
}

/// Everything a round boundary needs to continue.
struct RunState {
  long long round = 0;
  long long env_steps = 0;
  double update_credit = 0.0;
  double wall_s = 0.0;  // across resumes
  double best_success = -1.0, best_return = 0.0;  // validation of the best policy so far
  std::vector<EpisodeRecord> records;
};

void SaveCheckpoint(const std::string& path, const TrainConfig& c, const TrainOptions& o, RunState& st, Agent& agent,
                    Normaliser& norm, ReplayBuffer& buf) {
  BinaryWriter w;
  w.String(DescribeConfig(c));
  w.Pod(static_cast<std::uint64_t>(o.scenarios.size()));
  for (const auto& s : o.scenarios) w.String(s);
  w.Pod(st.round);
  w.Pod(st.env_steps);
  w.Pod(st.update_credit);
  w.Pod(st.wall_s);
  w.Pod(st.best_success);
  w.Pod(st.best_return);
  agent.ForEachState([&](float* d, size_t n) { w.Floats(d, n); }, [&](long long& v) { w.Pod(v); });
  w.Pod(agent.rng().state());
  w.Pod(norm.count());
  w.Pod(static_cast<std::uint64_t>(norm.mean_d().size()));
  for (Eigen::Index i = 0; i < norm.mean_d().size(); ++i) {
    w.Pod(norm.mean_d()[i]);
    w.Pod(norm.m2()[i]);
  }
  w.Pod(buf.next_index());
  w.Pod(buf.size_ref());
  const size_t cols = static_cast<size_t>(buf.size());
  w.Floats(buf.states().data(), cols * buf.obs_size());
  w.Floats(buf.actions().data(), cols * buf.act_size());
  w.Floats(buf.rewards().data(), cols);
  w.Floats(buf.next_states().data(), cols * buf.obs_size());
  w.Floats(buf.terminals().data(), cols);
  w.Pod(static_cast<std::uint64_t>(st.records.size()));
  for (const auto& r : st.records) {
    w.Pod(r.episode);
    w.Pod(r.scenario);
    w.Pod(r.episode_return);
    w.Pod(r.steps);
    w.String(r.end);
    w.Pod(r.success);
    w.Pod(r.touchdown_distance);
    w.Pod(r.env_steps);
    w.Pod(r.updates);
    w.Pod(r.wall_s);
    w.Pod(r.critic_loss);
  }
  w.Commit(path, kCheckpointVersion);
}

void LoadCheckpoint(const std::string& path, const TrainConfig& c, const TrainOptions& o, RunState* st, Agent* agent,
                    Normaliser* norm, ReplayBuffer* buf) {
  BinaryReader r(path, kCheckpointVersion);
  const std::string described = r.String();
  if (WithoutEpisodes(described) != WithoutEpisodes(DescribeConfig(c)))
    throw common::InputError(path + ": --resume with a different training config: " +
                             FirstDifference(WithoutEpisodes(described), WithoutEpisodes(DescribeConfig(c))));
  const auto n_scen = r.Pod<std::uint64_t>();
  std::vector<std::string> scen;
  for (std::uint64_t i = 0; i < n_scen && i < 4096; ++i) scen.push_back(r.String());
  if (scen != o.scenarios)
    throw common::InputError(path + ": --resume with different scenario files than the checkpoint's");
  st->round = r.Pod<long long>();
  st->env_steps = r.Pod<long long>();
  st->update_credit = r.Pod<double>();
  st->wall_s = r.Pod<double>();
  st->best_success = r.Pod<double>();
  st->best_return = r.Pod<double>();
  agent->ForEachState([&](float* d, size_t n) { r.Floats(d, n, "network state"); },
                      [&](long long& v) { v = r.Pod<long long>(); });
  agent->rng().set_state(r.Pod<Rng::State>());
  norm->count() = r.Pod<long long>();
  const auto n = r.Pod<std::uint64_t>();
  if (n != static_cast<std::uint64_t>(norm->mean_d().size()))
    throw common::InputError(path + ": normaliser size (" + std::to_string(n) + ") differs from the observation's");
  for (std::uint64_t i = 0; i < n; ++i) {
    norm->mean_d()[i] = r.Pod<double>();
    norm->m2()[i] = r.Pod<double>();
  }
  norm->SyncFloat();
  buf->next_index() = r.Pod<int>();
  buf->size_ref() = r.Pod<int>();
  if (buf->size() < 0 || buf->size() > buf->capacity() || buf->next_index() < 0 || buf->next_index() >= buf->capacity())
    throw common::InputError(path + ": replay buffer indices out of range");
  const size_t cols = static_cast<size_t>(buf->size());
  r.Floats(buf->states().data(), cols * buf->obs_size(), "replay states");
  r.Floats(buf->actions().data(), cols * buf->act_size(), "replay actions");
  r.Floats(buf->rewards().data(), cols, "replay rewards");
  r.Floats(buf->next_states().data(), cols * buf->obs_size(), "replay next states");
  r.Floats(buf->terminals().data(), cols, "replay terminals");
  const auto rows = r.Pod<std::uint64_t>();
  st->records.clear();
  for (std::uint64_t i = 0; i < rows; ++i) {
    EpisodeRecord e;
    e.episode = r.Pod<long long>();
    e.scenario = r.Pod<int>();
    e.episode_return = r.Pod<double>();
    e.steps = r.Pod<int>();
    e.end = r.String();
    e.success = r.Pod<bool>();
    e.touchdown_distance = r.Pod<double>();
    e.env_steps = r.Pod<long long>();
    e.updates = r.Pod<long long>();
    e.wall_s = r.Pod<double>();
    e.critic_loss = r.Pod<float>();
    st->records.push_back(std::move(e));
  }
  if (!r.AtEnd()) throw common::InputError(path + ": trailing bytes after the checkpoint's records");
}

Policy MakePolicy(const Agent& agent, const Normaliser& norm, ObservationKind kind, const TrainConfig& c,
                  const TrainOptions& o, const RunState& st) {
  Policy p;
  p.observation = kind;
  p.base = {BasePilotFromName(c.base_pilot), c.residual_scale};
  p.actor = agent.actor();
  p.obs_mean = norm.mean();
  p.obs_scale = norm.scale();
  p.obs_clip = norm.clip();
  p.config_yaml = DescribeConfig(c);
  p.scenarios = o.scenarios;
  p.episodes = static_cast<long long>(st.records.size());
  p.seed = c.seed;
  p.revision = o.revision;
  p.wall_s = st.wall_s;
  return p;
}

}  // namespace

TrainResult Train(const TrainConfig& config_in, const TrainOptions& o) {
  TrainConfig c = config_in;
  Validate(c);
  if (o.out_dir.empty()) throw common::InputError("--out must name a folder");
  std::filesystem::create_directories(o.out_dir);
  const std::string ckpt = (std::filesystem::path(o.out_dir) / "checkpoint.bin").string();
  const std::string metrics = (std::filesystem::path(o.out_dir) / "metrics.csv").string();
  const std::string policy_path = (std::filesystem::path(o.out_dir) / "policy.yaml").string();
  const std::string last_path = (std::filesystem::path(o.out_dir) / "last.yaml").string();
  common::WriteFileAtomic((std::filesystem::path(o.out_dir) / "config.yaml").string(), DescribeConfig(c));

  const BaseSpec base = {BasePilotFromName(c.base_pilot), c.residual_scale};
  EnvPool pool(c.envs, o.scenarios, ObservationKindFromName(c.observation), o.threads, base);
  const ObservationKind kind = pool.env(0).observation_kind();
  const int obs_size = pool.env(0).observation_size(), act_size = 2;
  const int scen_count = pool.env(0).scenario_count();
  Agent agent(obs_size, act_size, c, common::Mix64(c.seed));
  ReplayBuffer buffer(c.buffer_capacity, obs_size, act_size);
  Normaliser norm(obs_size);
  RunState st;
  if (o.resume) {
    if (!std::filesystem::exists(ckpt)) throw common::InputError(ckpt + ": --resume but there is no checkpoint");
    LoadCheckpoint(ckpt, c, o, &st, &agent, &norm, &buffer);
  } else if (!o.init_policy.empty()) {
    const Policy init = LoadPolicy(o.init_policy);
    if (init.observation != kind)
      throw common::InputError(o.init_policy + ": observation (" + ObservationKindName(init.observation) +
                               ") must be the run's (" + ObservationKindName(kind) + ")");
    if (init.base != base)
      throw common::InputError(o.init_policy + ": base_pilot (" + BasePilotName(init.base.pilot) + ", residual_scale " +
                               std::to_string(init.base.residual_scale) + ") must be the run's (" + c.base_pilot +
                               ", " + std::to_string(c.residual_scale) + ")");
    try {
      agent.InitActor(init.actor);
    } catch (const std::invalid_argument&) {
      throw common::InputError(o.init_policy + ": actor layers must match the run's actor_hidden (" +
                               std::to_string(c.actor_hidden.size()) + " hidden layers)");
    }
    norm.Set(init.obs_mean, init.obs_scale, init.obs_clip);
  }

  TrainResult result;
  const auto t_start = Clock::now();
  const double wall_before = st.wall_s;
  const long long env_steps0 = st.env_steps, updates0 = agent.updates();
  const std::uint64_t sample_seed = TrainingSampleSeed(c.seed);
  const int n = c.envs;
  const long long total_rounds = (c.episodes + n - 1) / n;

  // Round workspace.
  std::vector<Rng> noise_rng(n);
  std::vector<Eigen::Vector2f> ou(n);
  std::vector<char> active(n);
  std::vector<EnvStep> steps(n);
  std::vector<Eigen::VectorXf> prev(n);
  std::vector<NStepWindow> windows(n, NStepWindow(c.n_step, c.gamma, obs_size, act_size));
  std::vector<double> returns(n);
  std::vector<int> pilot_steps(n);
  std::vector<int> column(n);
  Eigen::MatrixXf obs_batch, actions;
  auto last_progress = Clock::now();

  while (st.round < total_rounds) {
    if (o.max_wall_seconds > 0 && Since(t_start) >= o.max_wall_seconds) break;
    // Reset: episode e of the run is episode e of scenario file e mod count.
    const long long first = st.round * n;
    auto tr = Clock::now();
    pool.ForEach({}, [&](int i, LandingEnv& env) {
      const long long e = first + i;
      env.Reset(static_cast<int>(e % scen_count), sample_seed, static_cast<std::uint64_t>(e));
    });
    result.env_seconds += Since(tr);
    for (int i = 0; i < n; ++i) {
      noise_rng[i].Seed(common::Mix64(c.seed) ^ common::Mix64(static_cast<std::uint64_t>(first + i) + 1));
      ou[i].setZero();
      active[i] = !pool.env(i).done();
      returns[i] = 0.0;
      windows[i].Clear();
      pilot_steps[i] = 0;
    }
    double loss_sum = 0.0;
    long long loss_count = 0;
    for (;;) {
      int count = 0;
      for (int i = 0; i < n; ++i)
        if (active[i]) column[i] = count++;
      if (count == 0) break;
      // Actions for the active environments, in one batch.
      auto ta = Clock::now();
      obs_batch.resize(obs_size, count);
      for (int i = 0; i < n; ++i)
        if (active[i]) obs_batch.col(column[i]) = pool.env(i).observation();
      const bool random = st.env_steps < c.start_steps;
      // Demonstration rounds: the PID baseline flies (with the exploration noise), the learner learns
      // from its transitions off-policy.
      const bool demo = first < c.demo_episodes;
      if (demo) {
        actions.resize(act_size, count);
        for (int i = 0; i < n; ++i)
          if (active[i]) {
            // Element by element: GCC 12 reports a false array-bounds warning on the vector copy.
            const Eigen::Vector2f d = pool.env(i).DemoAction();
            actions(0, column[i]) = d.x();
            actions(1, column[i]) = d.y();
          }
      } else if (!random) {
        Eigen::MatrixXf normed = obs_batch;
        norm.Apply(&normed);
        agent.Act(normed, &actions);
      } else {
        actions.resize(act_size, count);
      }
      for (int i = 0; i < n; ++i) {
        if (!active[i]) continue;
        auto a = actions.col(column[i]);
        if (random && !demo) {
          for (int k = 0; k < act_size; ++k) a[k] = static_cast<float>(noise_rng[i].Uniform(-1.0, 1.0));
        } else if (c.exploration == Exploration::kGaussian) {
          for (int k = 0; k < act_size; ++k) a[k] += c.exploration_sigma * static_cast<float>(noise_rng[i].Normal());
        } else {
          for (int k = 0; k < act_size; ++k) {
            ou[i][k] += -c.ou_theta * ou[i][k] + c.exploration_sigma * static_cast<float>(noise_rng[i].Normal());
            a[k] += ou[i][k];
          }
        }
        a = a.cwiseMax(-1.0f).cwiseMin(1.0f);
        prev[i] = pool.env(i).observation();
      }
      result.act_seconds += Since(ta);
      // Step them, each on its thread.
      auto te = Clock::now();
      pool.ForEach(active, [&](int i, LandingEnv& env) { steps[i] = env.Step(actions.col(column[i])); });
      result.env_seconds += Since(te);
      // Store in environment order; finished episodes leave the round.
      for (int i = 0; i < n; ++i) {
        if (!active[i]) continue;
        const LandingEnv& env = pool.env(i);
        // The learner's reward: eq. (11), plus lost_penalty when the pad left the view (the metrics keep
        // eq. (11)'s return).
        const bool lost = steps[i].terminal && env.outcome().reason == engine::EndReason::kTargetLost;
        const float learner_reward = steps[i].reward + (lost ? c.lost_penalty : 0.0f);
        windows[i].Push(prev[i], actions.col(column[i]), learner_reward, env.observation(), steps[i].terminal,
                        steps[i].truncated, &buffer);
        if (c.running_normalisation) norm.Update(prev[i]);
        returns[i] += steps[i].reward;
        ++pilot_steps[i];
        if (steps[i].done()) active[i] = 0;
      }
      st.env_steps += count;
      // Gradient steps.
      auto tu = Clock::now();
      st.update_credit += c.updates_per_step * count;
      while (st.update_credit >= 1.0 && buffer.size() >= c.update_after) {
        loss_sum += agent.Update(buffer, norm).critic_loss;
        ++loss_count;
        st.update_credit -= 1.0;
      }
      if (buffer.size() < c.update_after) st.update_credit = std::min(st.update_credit, 1.0);
      result.update_seconds += Since(tu);
    }
    // Record the round's episodes.
    st.wall_s = wall_before + Since(t_start);
    for (int i = 0; i < n; ++i) {
      const engine::UavOutcome& out = pool.env(i).outcome();
      EpisodeRecord r;
      r.episode = first + i;
      r.scenario = static_cast<int>((first + i) % scen_count);
      r.episode_return = returns[i];
      r.steps = pilot_steps[i];
      r.end = engine::EndReasonName(out.reason);
      r.success = out.touched_down && out.touchdown.success;
      r.touchdown_distance = out.touched_down ? out.touchdown.distance : -1.0;
      r.env_steps = st.env_steps;
      r.updates = agent.updates();
      r.wall_s = st.wall_s;
      r.critic_loss = loss_count ? static_cast<float>(loss_sum / loss_count) : 0.0f;
      st.records.push_back(r);
    }
    ++st.round;
    const long long done = st.round * n;
    const bool finished = st.round >= total_rounds;
    const bool checkpoint = finished || (done / c.checkpoint_every) != ((done - n) / c.checkpoint_every) ||
                            (o.max_wall_seconds > 0 && Since(t_start) >= o.max_wall_seconds);
    std::string validation;
    if (checkpoint) {
      // The latest policy; validated, it replaces policy.yaml when it is the best so far.
      const Policy latest = MakePolicy(agent, norm, kind, c, o, st);
      SavePolicy(latest, last_path);
      bool best = c.validate_episodes == 0;
      if (c.validate_episodes > 0) {
        const auto tv = Clock::now();
        const auto [success, ret] = ValidatePolicy(latest, c, o);
        result.validate_seconds += Since(tv);
        best = success > st.best_success || (success == st.best_success && ret > st.best_return);
        char b[96];
        std::snprintf(b, sizeof(b), "  validation %.0f%% return %.1f%s", 100 * success, ret, best ? " (best)" : "");
        validation = b;
        if (best) {
          st.best_success = success;
          st.best_return = ret;
        }
      }
      if (best) SavePolicy(latest, policy_path);
      SaveCheckpoint(ckpt, c, o, st, agent, norm, buffer);
      WriteMetrics(metrics, st.records, c, o);
    }
    if (o.progress && (Since(last_progress) >= 5.0 || finished || !validation.empty())) {
      last_progress = Clock::now();
      const size_t window = std::min<size_t>(st.records.size(), 50);
      double ret = 0.0;
      int succ = 0;
      for (size_t k = st.records.size() - window; k < st.records.size(); ++k) {
        ret += st.records[k].episode_return;
        succ += st.records[k].success;
      }
      const double elapsed = Since(t_start);
      char line[256];
      std::snprintf(line, sizeof(line),
                    "episode %6lld/%lld  env steps %8lld (%5.0f/s)  updates %8lld (%5.0f/s)  return %7.1f  "
                    "success %3.0f%% (last %zu)  loss %.4f%s%s",
                    done, total_rounds * n, st.env_steps, (st.env_steps - env_steps0) / elapsed, agent.updates(),
                    (agent.updates() - updates0) / elapsed,
                    window ? ret / window : 0.0, window ? 100.0 * succ / window : 0.0, window,
                    loss_count ? loss_sum / loss_count : 0.0, checkpoint ? "  [checkpoint]" : "", validation.c_str());
      o.progress(line);
    }
  }
  result.wall_s = Since(t_start);
  result.episodes = st.records;
  result.env_steps = st.env_steps;
  result.updates = agent.updates();
  result.finished = st.round >= total_rounds;
  result.policy_path = policy_path;
  return result;
}

std::vector<EpisodeRecord> ReadMetrics(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw common::InputError(path + ": cannot read the metrics file");
  std::vector<EpisodeRecord> rows;
  std::string line;
  int lineno = 0;
  bool header = false;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty() || line[0] == '#') continue;
    if (!header) {
      header = true;
      continue;
    }
    const auto f = common::SplitCsvLine(line);
    if (f.size() != 11) throw common::InputError(path + ":" + std::to_string(lineno) + ": a row needs 11 fields");
    EpisodeRecord r;
    double v[11];
    for (int k = 0; k < 11; ++k)
      if (k != 4 && !common::ParseDouble(f[k], &v[k]))
        throw common::InputError(path + ":" + std::to_string(lineno) + ": field " + std::to_string(k + 1) + " (" +
                                 f[k] + ") must be a number");
    r.episode = static_cast<long long>(v[0]);
    r.scenario = static_cast<int>(v[1]);
    r.episode_return = v[2];
    r.steps = static_cast<int>(v[3]);
    r.end = f[4];
    r.success = v[5] != 0.0;
    r.touchdown_distance = v[6];
    r.env_steps = static_cast<long long>(v[7]);
    r.updates = static_cast<long long>(v[8]);
    r.wall_s = v[9];
    r.critic_loss = static_cast<float>(v[10]);
    rows.push_back(r);
  }
  return rows;
}

}  // namespace alight::learning
