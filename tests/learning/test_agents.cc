// DDPG, TD3 and PPO learn a small control task: the 1-D double integrator, to a stated return within
// a fixed number of updates; PPO's advantages and densities against their closed forms.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <type_traits>

#include "learning/agent.h"
#include "learning/ppo.h"

using namespace alight::learning;

namespace {

// x'' = u, u = a in [-1, 1], dt = 0.1, 50 steps from x0 in [-1, 1], v0 = 0; reward -(x^2 + 0.1 v^2 + 0.01 u^2).
struct DoubleIntegrator {
  float x = 0, v = 0;
  int t = 0;
  Eigen::VectorXf Obs() const { return Eigen::Vector2f(x, v); }
  float Step(float u) {
    v += 0.1f * u;
    x += 0.1f * v;
    ++t;
    return -(x * x + 0.1f * v * v + 0.01f * u * u);
  }
  bool Done() const { return t >= 50; }
};

// The mean return of the deterministic policy over fixed starts.
template <typename AgentT>
double EvaluatePolicy(const AgentT& agent, bool position_only = false) {
  double total = 0.0;
  const float starts[] = {-1.0f, -0.6f, -0.2f, 0.3f, 0.7f, 1.0f};
  for (float x0 : starts) {
    DoubleIntegrator env;
    env.x = x0;
    Eigen::MatrixXf memory;
    if constexpr (std::is_same_v<AgentT, PpoAgent>) memory = Eigen::MatrixXf::Zero(agent.memory_size(), 1);
    while (!env.Done()) {
      Eigen::MatrixXf a;
      const Eigen::VectorXf o = env.Obs().head(position_only ? 1 : 2);
      if constexpr (std::is_same_v<AgentT, PpoAgent>) {
        if (agent.recurrent()) {
          agent.Act(o, &memory, &a);
          total += env.Step(a(0, 0));
          continue;
        }
      }
      agent.Act(o, &a);
      total += env.Step(a(0, 0));
    }
  }
  return total / 6.0;
}

double Train(TrainConfig c, int episodes) {
  Agent agent(2, 1, c, 42);
  ReplayBuffer buffer(100000, 2, 1);
  Normaliser norm(2);
  Rng rng(5);
  long long steps = 0;
  for (int e = 0; e < episodes; ++e) {
    DoubleIntegrator env;
    env.x = static_cast<float>(rng.Uniform(-1, 1));
    while (!env.Done()) {
      const Eigen::VectorXf s = env.Obs();
      Eigen::MatrixXf a(1, 1);
      if (steps < c.start_steps) {
        a(0, 0) = static_cast<float>(rng.Uniform(-1, 1));
      } else {
        agent.Act(s, &a);
        a(0, 0) = std::clamp(a(0, 0) + 0.2f * static_cast<float>(rng.Normal()), -1.0f, 1.0f);
      }
      const float r = env.Step(a(0, 0));
      // The time limit is not a terminal state.
      buffer.Add(s, a.col(0), r, env.Obs(), false);
      ++steps;
      if (buffer.size() >= c.update_after) agent.Update(buffer, norm);
    }
  }
  return EvaluatePolicy(agent);
}

// PPO on the double integrator: small networks, a short horizon.
TrainConfig PpoIntegratorConfig() {
  TrainConfig c;
  c.algo = Algo::kPpo;
  c.actor_hidden = {32, 32};
  c.critic_hidden = {32, 32};
  c.gamma = 0.95f;
  c.actor_lr = c.critic_lr = 1e-3f;
  c.ppo_minibatch = 200;
  return c;
}

// PPO: rounds of `envs` episodes, each round one update (as the trainer does). `position_only`: the
// agent sees x alone (its velocity needs memory: a recurrent actor, TrainConfig::actor_memory).
double TrainPpo(const TrainConfig& c, int rounds, int envs, bool position_only = false) {
  const int obs = position_only ? 1 : 2;
  PpoAgent agent(obs, 1, c, 42);
  Rollout rollout(obs, 1, 0, c.actor_memory);
  Rng rng(5);
  auto observe = [&](const DoubleIntegrator& env) -> Eigen::VectorXf { return env.Obs().head(obs); };
  for (int round = 0; round < rounds; ++round) {
    rollout.Clear(envs);
    for (int e = 0; e < envs; ++e) {
      DoubleIntegrator env;
      env.x = static_cast<float>(rng.Uniform(-1, 1));
      Eigen::MatrixXf memory = Eigen::MatrixXf::Zero(c.actor_memory, 1);
      while (!env.Done()) {
        Rollout::Step step;
        step.obs = observe(env);
        Eigen::MatrixXf mean;
        if (agent.recurrent()) {
          step.memory = memory.col(0);
          agent.Act(step.obs, &memory, &mean);
        } else {
          agent.Act(step.obs, &mean);
        }
        step.logp = agent.Sample(mean.col(0), &rng, &step.action);
        step.reward = env.Step(std::clamp(step.action[0], -1.0f, 1.0f));
        step.truncated = env.Done();
        step.next_obs = observe(env);
        rollout.Add(e, std::move(step));
      }
    }
    agent.Update(rollout);
  }
  return EvaluatePolicy(agent, position_only);
}

}  // namespace

TEST_CASE("TD3 (6,000 updates) and DDPG (12,000) learn the double integrator", "[learning][agents]") {
  // Doing nothing from these starts returns about -23.8; the LQR-like optimum is about -4.
  TrainConfig c;
  c.actor_hidden = {32, 32};
  c.critic_hidden = {32, 32};
  c.batch = 64;
  c.start_steps = 500;
  c.update_after = 500;
  c.gamma = 0.95f;
  c.tau = 0.01f;
  Agent untrained(2, 1, c, 42);
  const double before = EvaluatePolicy(untrained);
  INFO("untrained return " << before);
  CHECK(before < -15.0);
  for (Algo algo : {Algo::kTd3, Algo::kDdpg}) {
    c.algo = algo;
    // 50 steps an episode, one update a step from step 500: 6,000 updates for TD3, 12,000 for DDPG.
    const double ret = Train(c, algo == Algo::kTd3 ? 130 : 250);
    INFO(AlgoName(algo) << " return " << ret);
    CHECK(ret > -8.0);
  }
}

TEST_CASE("TD3+BC with a vanishing Q weight clones the demonstrations in the buffer", "[learning][agents]") {
  // Demonstrations of u = clip(-x - 1.5 v) on random states: the actor's loss is then
  // (pi(s) - a)^2 and it must reproduce the demonstrator.
  TrainConfig c;
  c.actor_hidden = {32, 32};
  c.critic_hidden = {32, 32};
  c.bc_alpha = 1e-6f;
  c.policy_delay = 1;
  c.actor_lr = 3e-3f;
  Agent agent(2, 1, c, 7);
  ReplayBuffer buffer(4000, 2, 1);
  Normaliser norm(2);
  Rng rng(3);
  auto demo = [](float x, float v) { return std::clamp(-x - 1.5f * v, -1.0f, 1.0f); };
  for (int i = 0; i < 4000; ++i) {
    const Eigen::Vector2f s(static_cast<float>(rng.Uniform(-1, 1)), static_cast<float>(rng.Uniform(-1, 1)));
    Eigen::VectorXf a(1);
    a << demo(s.x(), s.y());
    buffer.Add(s, a, 0.0f, s, true);
  }
  for (int i = 0; i < 3000; ++i) agent.Update(buffer, norm);
  double err = 0.0;
  int n = 0;
  for (float x = -0.8f; x <= 0.8f; x += 0.4f)
    for (float v = -0.8f; v <= 0.8f; v += 0.4f) {
      Eigen::MatrixXf a;
      agent.Act(Eigen::Vector2f(x, v), &a);
      err += std::abs(a(0, 0) - demo(x, v));
      ++n;
    }
  CHECK(err / n < 0.1);
}

TEST_CASE("n-step windows write discounted sums, flush at a terminal and drop at a truncation", "[learning][agents]") {
  ReplayBuffer buffer(16, 1, 1);
  NStepWindow w(3, 0.5f, 1, 1);
  auto v = [](float x) {
    Eigen::VectorXf e(1);
    e << x;
    return e;
  };
  // States 0, 1, 2, 3 with rewards 1, 2, 3, 4; the episode ends (terminal) on the fourth step.
  for (int t = 0; t < 4; ++t) w.Push(v(t), v(0), static_cast<float>(t + 1), v(t + 1), t == 3, false, &buffer);
  REQUIRE(buffer.size() == 4);
  const float expect_r[] = {1 + 0.5f * 2 + 0.25f * 3, 2 + 0.5f * 3 + 0.25f * 4, 3 + 0.5f * 4, 4};
  const float expect_s2[] = {3, 4, 4, 4};
  const float expect_d[] = {0, 1, 1, 1};
  for (int i = 0; i < 4; ++i) {
    CHECK(buffer.states()(0, i) == static_cast<float>(i));
    CHECK(buffer.rewards()[i] == expect_r[i]);
    CHECK(buffer.next_states()(0, i) == expect_s2[i]);
    CHECK(buffer.terminals()[i] == expect_d[i]);
  }
  // A truncation after two steps: no window of 3 completed, nothing is written.
  w.Clear();
  w.Push(v(0), v(0), 1.0f, v(1), false, false, &buffer);
  w.Push(v(1), v(0), 1.0f, v(2), false, true, &buffer);
  CHECK(buffer.size() == 4);
  // n = 1 is the one-step transition.
  NStepWindow one(1, 0.99f, 1, 1);
  one.Push(v(7), v(0), 2.5f, v(8), false, false, &buffer);
  CHECK(buffer.size() == 5);
  CHECK(buffer.rewards()[4] == 2.5f);
  CHECK(buffer.next_states()(0, 4) == 8.0f);
}

TEST_CASE("PPO learns the double integrator to the same bar as TD3 and DDPG", "[learning][agents][ppo]") {
  const TrainConfig c = PpoIntegratorConfig();
  PpoAgent untrained(2, 1, c, 42);
  CHECK(EvaluatePolicy(untrained) < -15.0);
  // 120 rounds of 8 episodes (48,000 steps; 10 epochs of 2 minibatches a round: 2,400 updates).
  const double ret = TrainPpo(c, 120, 8);
  INFO("ppo return " << ret);
  CHECK(ret > -8.0);
}

TEST_CASE("PPO's recurrent actor infers the velocity it does not see", "[learning][agents][ppo][gru]") {
  // The double integrator observed through its position alone: a memoryless actor cannot damp the
  // motion it cannot see; a GRU can difference the positions.
  TrainConfig c = PpoIntegratorConfig();
  const double memoryless = TrainPpo(c, 120, 8, /*position_only=*/true);
  c.actor_memory = 16;
  c.ppo_sequence = 25;
  const double recurrent = TrainPpo(c, 120, 8, /*position_only=*/true);
  INFO("memoryless " << memoryless << ", recurrent " << recurrent);
  CHECK(memoryless < -10.0);  // measured -15.1: the task needs memory
  CHECK(recurrent > -6.0);    // measured -3.6 (-3.0 with the full state)
}

TEST_CASE("GAE and the Gaussian log-density against their closed forms", "[learning][ppo]") {
  const std::vector<float> r = {1.0f, 0.0f, 2.0f}, v = {0.5f, 1.0f, -1.0f};
  std::vector<float> adv;
  // lambda = 1: the discounted return (bootstrapped by V(s_T) = 3) minus V(s_t).
  GeneralisedAdvantages(r, v, 3.0f, 0.9f, 1.0f, &adv);
  REQUIRE(adv.size() == 3);
  CHECK(adv[2] == Approx(2.0 + 0.9 * 3.0 - (-1.0)));
  CHECK(adv[1] == Approx(0.0 + 0.9 * 2.0 + 0.81 * 3.0 - 1.0));
  CHECK(adv[0] == Approx(1.0 + 0.9 * 0.0 + 0.81 * 2.0 + 0.729 * 3.0 - 0.5));
  // lambda = 0: one-step TD errors; after a terminal step the bootstrap is 0.
  GeneralisedAdvantages(r, v, 0.0f, 0.9f, 0.0f, &adv);
  CHECK(adv[0] == Approx(1.0 + 0.9 * 1.0 - 0.5));
  CHECK(adv[1] == Approx(0.0 + 0.9 * -1.0 - 1.0));
  CHECK(adv[2] == Approx(2.0 - (-1.0)));
  // A diagonal Gaussian's log-density: sum of -z^2/2 - log sigma - log(2 pi)/2.
  const Eigen::Vector2f a(0.3f, -0.2f), mean(0.1f, 0.1f), log_std(std::log(0.5f), std::log(0.2f));
  const double z0 = 0.2 / 0.5, z1 = -0.3 / 0.2;
  const double expected = -0.5 * (z0 * z0 + z1 * z1) - std::log(0.5) - std::log(0.2) - std::log(2.0 * M_PI);
  CHECK(GaussianLogProb(a, mean, log_std) == Approx(expected).epsilon(1e-5));
}
