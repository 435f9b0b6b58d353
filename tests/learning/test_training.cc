// The environment (reward, termination, hand-off), training determinism across thread counts,
// checkpoint/resume, policy files, evaluation statistics and the baselines.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "common/input_error.h"
#include "guidance/baselines.h"
#include "learning/env.h"
#include "learning/evaluator.h"
#include "learning/gru.h"
#include "learning/policy_file.h"
#include "learning/policy_input.h"
#include "learning/trainer.h"
#include "learning/trial_line.h"
#include "scenarios/scenario_file.h"
#include "tests/common/temp_dir.h"

using namespace alight;
using namespace alight::learning;
using namespace alight::guidance;
namespace fs = std::filesystem;

namespace {

std::string Library(const std::string& name) { return std::string(ALIGHT_SOURCE_DIR) + "/scenarios/library/" + name; }

// A fresh folder `name` inside this process's scratch folder (removed when the process exits).
fs::path TempDir(const std::string& name) {
  static const alight::testing::TempDir root("training");
  fs::path p = root.path() / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A policy file without its wall-time line (the only thing that may differ between runs).
std::string PolicyText(const fs::path& p) {
  std::istringstream in(Slurp(p));
  std::string out;
  for (std::string line; std::getline(in, line);)
    if (line.find("wall_s:") == std::string::npos) out += line + "\n";
  return out;
}

TrainConfig SmallConfig() {
  TrainConfig c;
  c.actor_hidden = {16, 16};
  c.critic_hidden = {16, 16};
  c.batch = 32;
  c.start_steps = 300;
  c.update_after = 200;
  c.envs = 4;
  c.episodes = 8;
  c.checkpoint_every = 4;
  return c;
}

TrainResult RunSmall(const TrainConfig& c, const fs::path& out, int threads, bool resume = false) {
  TrainOptions o;
  o.scenarios = {Library("paper_fixed_target.yaml")};
  o.out_dir = out.string();
  o.threads = threads;
  o.resume = resume;
  o.revision = "test";
  return Train(c, o);
}

}  // namespace

TEST_CASE("The environment's reward is eq. (11) of what the camera shows", "[learning][env]") {
  LandingEnv env({Library("paper_fixed_target.yaml")}, ObservationKind::kScenario);
  REQUIRE(env.observation_size() == 9);
  env.Reset(0, 5, 0);
  const engine::EpisodeSpec task = env.episode().scenario().episode_spec;
  int seen = 0;
  for (int k = 0; k < 40 && !env.done(); ++k) {
    const EnvStep s = env.Step(Eigen::Vector2f(0.0f, 0.0f));
    const auto& o = env.raw_observation();
    if (o.target_seen) {
      ++seen;
      CHECK(s.reward == Approx(engine::PaperReward(o.d_norm)).epsilon(1e-6));
    } else {
      CHECK(s.reward == 0.0f);
    }
    CHECK(env.observation().cast<double>().isApprox(PaperVector(o, task), 1e-6));
  }
  CHECK(seen > 30);
}

TEST_CASE("The episode ends when the pad leaves the field of view", "[learning][env]") {
  LandingEnv env({Library("paper_fixed_target.yaml")}, ObservationKind::kPaper);
  env.Reset(0, 5, 1);
  EnvStep s;
  int steps = 0;
  while (!env.done() && steps < 400) {
    s = env.Step(Eigen::Vector2f(1.0f, 0.0f));  // full roll: flies out of view
    ++steps;
  }
  REQUIRE(env.done());
  CHECK(s.terminal);
  CHECK(s.reward == 0.0f);
  CHECK(env.outcome().reason == engine::EndReason::kTargetLost);
  CHECK(steps < 120);
}

TEST_CASE("Below the blind height the hand-off lands and the learner's episode ends", "[learning][env]") {
  LandingEnv env({Library("paper_fixed_target.yaml")}, ObservationKind::kPaper);
  env.Reset(0, 5, 2);
  // A pilot from the true state stands in for a trained one.
  StateFeedbackPilot cheat(scenarios::LoadScenario(Library("paper_fixed_target.yaml"), 5, 2));
  EnvStep s;
  while (!env.done()) {
    const engine::PilotAction a = cheat.Act(env.raw_observation());
    s = env.Step(Eigen::Vector2f(static_cast<float>(a.roll), static_cast<float>(a.pitch)));
  }
  CHECK(s.terminal);
  CHECK(env.outcome().reason == engine::EndReason::kTouchdown);
  CHECK(env.outcome().touchdown.success);
  CHECK(env.outcome().touchdown.distance < 0.2);
}

TEST_CASE("Training is bit-identical for a seed, whatever the thread count", "[learning][train]") {
  const TrainConfig c = SmallConfig();
  const fs::path a = TempDir("threads1"), b = TempDir("threads2");
  const TrainResult ra = RunSmall(c, a, 1);
  const TrainResult rb = RunSmall(c, b, 2);
  REQUIRE(ra.episodes.size() == 8);
  CHECK(ra.updates > 0);
  CHECK(PolicyText(a / "policy.yaml") == PolicyText(b / "policy.yaml"));
  // The columns (EpisodeRecord::Serialize's names, in its order) are the file format old runs have.
  {
    std::istringstream lines(Slurp(a / "metrics.csv"));
    std::string comment, header;
    std::getline(lines, comment);
    std::getline(lines, header);
    CHECK(header ==
          "episode,scenario,return,steps,end,success,touchdown_distance,env_steps,updates,wall_s,critic_loss");
  }
  // metrics.csv differs only in wall times: compare every other column.
  const auto ma = ReadMetrics((a / "metrics.csv").string()), mb = ReadMetrics((b / "metrics.csv").string());
  REQUIRE(ma.size() == mb.size());
  for (size_t i = 0; i < ma.size(); ++i) {
    CHECK(ma[i].episode_return == mb[i].episode_return);
    CHECK(ma[i].end == mb[i].end);
    CHECK(ma[i].updates == mb[i].updates);
    CHECK(ma[i].critic_loss == mb[i].critic_loss);
  }
}

TEST_CASE("A resumed run continues exactly where the checkpoint left it", "[learning][train]") {
  TrainConfig c = SmallConfig();
  const fs::path whole = TempDir("whole"), split = TempDir("split");
  RunSmall(c, whole, 2);
  // The "killed" run: the first half, then --resume to the full count.
  TrainConfig half = c;
  half.episodes = 4;
  RunSmall(half, split, 2);
  const TrainResult resumed = RunSmall(c, split, 2, /*resume=*/true);
  CHECK(resumed.episodes.size() == 8);
  CHECK(PolicyText(whole / "policy.yaml") == PolicyText(split / "policy.yaml"));
  const auto mw = ReadMetrics((whole / "metrics.csv").string()), ms = ReadMetrics((split / "metrics.csv").string());
  REQUIRE(mw.size() == ms.size());
  for (size_t i = 0; i < mw.size(); ++i) CHECK(mw[i].episode_return == ms[i].episode_return);
  // A different config is refused with the key that differs; a corrupt checkpoint is refused.
  TrainConfig other = c;
  other.gamma = 0.9f;
  CHECK_THROWS_WITH(RunSmall(other, split, 2, true), Catch::Contains("gamma"));
  {
    std::fstream f(split / "checkpoint.bin", std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(100);
    f.put('\x55');
  }
  CHECK_THROWS_WITH(RunSmall(c, split, 2, true), Catch::Contains("checksum"));
  CHECK_THROWS_WITH(RunSmall(c, TempDir("none"), 2, true), Catch::Contains("no checkpoint"));
}

TEST_CASE("PPO with the asymmetric critic trains bit-identically for any thread count and resumes exactly",
          "[learning][train][ppo]") {
  // Memoryless, and with a recurrent actor (its GRU states travel with the episodes and the policy).
  for (const int memory : {0, 8}) {
    INFO("actor_memory " << memory);
    TrainConfig c = SmallConfig();
    c.algo = Algo::kPpo;
    c.start_steps = 0;
    c.privileged_critic = true;
    c.running_normalisation = true;
    c.ppo_minibatch = 64;
    c.ppo_epochs = 2;
    c.actor_memory = memory;
    c.ppo_sequence = 8;
    const std::string tag = std::to_string(memory);
    const fs::path a = TempDir("ppo1_" + tag), b = TempDir("ppo2_" + tag), split = TempDir("ppo_split_" + tag);
    const TrainResult ra = RunSmall(c, a, 1);
    RunSmall(c, b, 2);
    REQUIRE(ra.episodes.size() == 8);
    CHECK(ra.updates > 0);
    CHECK(PolicyText(a / "policy.yaml") == PolicyText(b / "policy.yaml"));
    CHECK(PolicyText(a / "last.yaml") == PolicyText(b / "last.yaml"));
    TrainConfig half = c;
    half.episodes = 4;
    RunSmall(half, split, 2);
    RunSmall(c, split, 2, /*resume=*/true);
    CHECK(PolicyText(a / "last.yaml") == PolicyText(split / "last.yaml"));
    const auto ma = ReadMetrics((a / "metrics.csv").string()), ms = ReadMetrics((split / "metrics.csv").string());
    REQUIRE(ma.size() == ms.size());
    for (size_t i = 0; i < ma.size(); ++i) {
      CHECK(ma[i].episode_return == ms[i].episode_return);
      CHECK(ma[i].critic_loss == ms[i].critic_loss);
    }
    const Policy last = LoadPolicy((a / "last.yaml").string());
    CHECK(last.memory.hidden() == memory);
    CHECK(last.actor.inputs() == last.obs_mean.size() + memory);
  }
  // PPO's own rules: no demonstrations, no random start; the asymmetric critic and the recurrent
  // actor are PPO's.
  TrainConfig bad = SmallConfig();
  bad.algo = Algo::kPpo;
  bad.demo_episodes = 4;
  CHECK_THROWS_WITH(Validate(bad), Catch::Contains("demo_episodes") && Catch::Contains("ppo"));
  bad = SmallConfig();
  bad.privileged_critic = true;
  CHECK_THROWS_WITH(Validate(bad), Catch::Contains("privileged_critic"));
  bad = SmallConfig();
  bad.actor_memory = 8;
  CHECK_THROWS_WITH(Validate(bad), Catch::Contains("actor_memory (8) needs algo ppo"));
  bad.algo = Algo::kPpo;
  bad.ppo_sequence = 0;
  CHECK_THROWS_WITH(Validate(bad), Catch::Contains("ppo_sequence (0) must be in [1, 4096]"));
}

TEST_CASE("The landing bonus and the action costs reach the learner's reward, not the metrics' return",
          "[learning][train][ppo]") {
  TrainConfig c = SmallConfig();
  c.algo = Algo::kPpo;
  c.start_steps = 0;
  c.ppo_minibatch = 64;
  c.ppo_epochs = 2;
  // A small residual over the PID: the first round's episodes land on the fixed pad.
  c.base_pilot = "pid";
  c.residual_scale = 0.1f;
  const fs::path plain = TempDir("reward_plain");
  const TrainResult r0 = RunSmall(c, plain, 2);
  const Policy p0 = LoadPolicy((plain / "last.yaml").string());
  int landed = 0;
  for (int i = 0; i < c.envs; ++i) landed += r0.episodes[i].success;
  REQUIRE(landed > 0);
  auto check_changed = [&](const TrainConfig& changed, const std::string& name) {
    INFO(name);
    const fs::path dir = TempDir("reward_" + name);
    const TrainResult r1 = RunSmall(changed, dir, 2);
    // The first round's episodes fly the same initial actor, and the metrics keep eq. (11)'s return.
    REQUIRE(r0.episodes.size() == r1.episodes.size());
    for (int i = 0; i < c.envs; ++i) CHECK(r0.episodes[i].episode_return == r1.episodes[i].episode_return);
    // The changed reward changed the update, so the actor differs (its weights: the files' configs
    // differ anyway).
    const Policy p1 = LoadPolicy((dir / "last.yaml").string());
    const Eigen::VectorXf probe = Eigen::VectorXf::LinSpaced(p0.obs_mean.size(), -0.5f, 0.5f);
    CHECK(p0.obs_mean == p1.obs_mean);
    CHECK(p0.Act(probe) != p1.Act(probe));
  };
  TrainConfig bonus = c;
  bonus.landing_bonus = 50.0f;
  check_changed(bonus, "bonus");
  TrainConfig tilt = c;
  tilt.action_penalty = 0.5f;
  check_changed(tilt, "action");
  TrainConfig rate = c;
  rate.action_rate_penalty = 0.5f;
  check_changed(rate, "action_rate");
}

TEST_CASE("The curriculum rises with the training success, the same for any thread count and on resume",
          "[learning][train][curriculum]") {
  // The paper's task with its start offsets widening from the pad's centre.
  const fs::path dir = TempDir("curriculum");
  const fs::path scenario = dir / "widening.yaml";
  {
    std::ofstream f(scenario);
    f << "extends: " << Library("paper_fixed_target.yaml") << "\n"
      << "uavs:\n  - vehicle: paper-quad\n"
      << "    position: [{uniform: [-3, 3], easy: [0, 0]}, {uniform: [-2, 2], easy: [0, 0]}, 10]\n";
  }
  TrainConfig c = SmallConfig();
  c.curriculum_start = 0.0f;
  c.curriculum_step = 0.5f;
  c.curriculum_success = 0.0f;  // promote after every window (4 episodes: one round): 0, 0.5, 1
  c.curriculum_window = 4;
  auto run = [&](const TrainConfig& cfg, const fs::path& out, int threads, bool resume) {
    TrainOptions o;
    o.scenarios = {scenario.string()};
    o.out_dir = out.string();
    o.threads = threads;
    o.resume = resume;
    o.revision = "test";
    return Train(cfg, o);
  };
  const TrainResult a = run(c, dir / "a", 1, false);
  CHECK(a.difficulty == 1.0);
  // Resumed: the difficulty is recomputed from the records, and the run continues as if unbroken.
  TrainConfig half = c;
  half.episodes = 4;
  CHECK(run(half, dir / "c", 2, false).difficulty == 0.5);
  const TrainResult resumed = run(c, dir / "c", 2, true);
  CHECK(resumed.difficulty == 1.0);
  CHECK(PolicyText(dir / "a" / "last.yaml") == PolicyText(dir / "c" / "last.yaml"));
  // Thread counts: the same run.
  const TrainResult b2 = run(c, dir / "d", 2, false);
  CHECK(PolicyText(dir / "a" / "last.yaml") == PolicyText(dir / "d" / "last.yaml"));
  REQUIRE(a.episodes.size() == b2.episodes.size());
  for (size_t i = 0; i < a.episodes.size(); ++i) CHECK(a.episodes[i].episode_return == b2.episodes[i].episode_return);
  // The first round started at the pad's centre (difficulty 0): a different episode than at 1.
  TrainConfig flat = c;
  flat.curriculum_start = 1.0f;
  const TrainResult f = run(flat, dir / "e", 2, false);
  CHECK(f.episodes[0].episode_return != a.episodes[0].episode_return);
  TrainConfig bad = c;
  bad.curriculum_start = 1.5f;
  CHECK_THROWS_WITH(Validate(bad), Catch::Contains("curriculum_start (1.5) must be in [0, 1]"));
}

TEST_CASE("Policy files round-trip exactly and bad ones are refused by file, line and key", "[learning][policy]") {
  Policy p;
  p.observation = ObservationKind::kExtended;
  p.actor = Mlp(13, {{8, Activation::kRelu}, {2, Activation::kTanh}});
  Rng rng(9);
  p.actor.Init(&rng, 0.3f);
  p.obs_mean = Eigen::VectorXf::Constant(13, 0.1f);
  p.obs_scale = Eigen::VectorXf::Constant(13, 0.7f);
  p.obs_clip = 4.0f;
  p.config_yaml = "preset: default\nalgo: td3\n";
  p.scenarios = {"a.yaml"};
  const fs::path dir = TempDir("policy");
  const std::string path = (dir / "p.yaml").string();
  SavePolicy(p, path);
  const Policy q = LoadPolicy(path);
  CHECK(q.observation == ObservationKind::kExtended);
  const Eigen::VectorXf x = Eigen::VectorXf::LinSpaced(13, -1.0f, 1.0f);
  CHECK(q.Act(x) == p.Act(x));
  // Bad files.
  std::string text = Slurp(path);
  auto write_bad = [&](const std::string& from, const std::string& to) {
    std::string t = text;
    const size_t at = t.find(from);
    REQUIRE(at != std::string::npos);
    t.replace(at, from.size(), to);
    std::ofstream(dir / "bad.yaml") << t;
    return (dir / "bad.yaml").string();
  };
  CHECK_THROWS_WITH(LoadPolicy(write_bad("inputs: 13", "inputs: 9")),
                    Catch::Contains("bad.yaml:") && Catch::Contains("inputs (9)"));
  CHECK_THROWS_WITH(LoadPolicy(write_bad("activation: relu", "activation: gelu")),
                    Catch::Contains("actor[0].activation (gelu)"));
  CHECK_THROWS_WITH(LoadPolicy(write_bad("format: alight-policy", "format: other")), Catch::Contains("format"));
  CHECK_THROWS_WITH(LoadPolicy((dir / "missing.yaml").string()), Catch::Contains("cannot read"));

  // A recurrent actor: the GRU round-trips, its state carries the episode, and bad memory is refused.
  Policy r = p;
  r.memory = Gru(13, 4);
  r.memory.Init(&rng);
  r.actor = Mlp(13 + 4, {{8, Activation::kRelu}, {2, Activation::kTanh}});
  r.actor.Init(&rng, 0.3f);
  const std::string rpath = (dir / "r.yaml").string();
  SavePolicy(r, rpath);
  const Policy rq = LoadPolicy(rpath);
  REQUIRE(rq.recurrent());
  Eigen::VectorXf s1 = Eigen::VectorXf::Zero(4), s2 = s1;
  const Eigen::Vector2f first = r.Act(x, &s1);
  CHECK(rq.Act(x, &s2) == first);
  CHECK(s1 == s2);
  CHECK(s1.norm() > 0.0f);
  CHECK(r.Act(x, &s1) != first);  // the same input, another state: another action
  CHECK_THROWS_AS(r.Act(x), std::logic_error);
  text = Slurp(rpath);
  CHECK_THROWS_WITH(LoadPolicy(write_bad("kind: gru", "kind: lstm")),
                    Catch::Contains("memory.kind (lstm) must be gru"));
  CHECK_THROWS_WITH(LoadPolicy(write_bad("units: 4", "units: 5")),
                    Catch::Contains("memory.input_weights (156 values) must have 195"));
}

TEST_CASE("Wilson intervals and summaries", "[learning][eval]") {
  const Interval w = Wilson(95, 100);
  CHECK(w.value == 0.95);
  CHECK(w.lo == Approx(0.8882).margin(1e-3));  // the textbook interval for 95/100
  CHECK(w.hi == Approx(0.9785).margin(1e-3));
  const Interval all = Wilson(200, 200);
  CHECK(all.hi == 1.0);
  CHECK(all.lo == Approx(0.9812).margin(1e-3));
  std::vector<TrialResult> t(4);
  for (int i = 0; i < 4; ++i) {
    t[i].touched_down = true;
    t[i].distance = 0.1 * (i + 1);
    t[i].vertical_speed = i == 0 ? -0.8 : 0.2 * i;  // |v_z| 0.8, 0.2, 0.4, 0.6
    t[i].success = i < 3;
    t[i].time = 20.0;
    t[i].end = "touchdown";
  }
  const EvalSummary s = Summarise(t);
  CHECK(s.successes == 3);
  CHECK(s.touchdown_error.value == Approx(0.25));
  CHECK(s.touchdown_error_p95 == Approx(0.385));
  CHECK(s.touchdown_error_median == Approx(0.25));  // between 0.2 and 0.3
  CHECK(s.vertical_speed_median == Approx(0.5));    // of the magnitudes: between 0.4 and 0.6
}

TEST_CASE("Paired success: two runs on the same episodes, trial by trial", "[learning][eval]") {
  // 10 trials: 6 succeed in both, 1 in the first only, 3 in the second only, 0 in neither.
  std::vector<TrialResult> first(10), second(10);
  for (int i = 0; i < 10; ++i) {
    first[i].episode = second[9 - i].episode = static_cast<std::uint64_t>(i);  // any order
    first[i].success = i < 7;
    second[9 - i].success = i < 6 || i >= 7;
  }
  const PairedSuccess p = CompareSuccess(first, second);
  CHECK(p.pairs == 10);
  CHECK(p.both == 6);
  CHECK(p.first_only == 1);
  CHECK(p.second_only == 3);
  CHECK(p.first.value == Approx(0.7));
  CHECK(p.second.value == Approx(0.9));
  CHECK(p.difference.value == Approx(0.2));
  // d = +1 three times, -1 once, 0 six times: sample variance (4 - 10 * 0.04) / 9 = 0.4, so the half
  // width is 1.96 * sqrt(0.4 / 10).
  CHECK(p.difference.hi - p.difference.value == Approx(1.959964 * std::sqrt(0.04)).epsilon(1e-6));
  // Identical runs: no difference, and no spread.
  const PairedSuccess same = CompareSuccess(first, first);
  CHECK(same.difference.value == 0.0);
  CHECK(same.difference.lo == 0.0);
  CHECK(same.difference.hi == 0.0);
  second.pop_back();
  CHECK_THROWS_AS(CompareSuccess(first, second), std::invalid_argument);
  second.push_back(first[0]);
  second.back().episode = 99;
  CHECK_THROWS_WITH(CompareSuccess(first, second), Catch::Contains("episode 99"));
}

TEST_CASE("The sign test's p value is the exact binomial tail", "[learning][eval]") {
  // 6 against 14 of 20: 2 * (C(20,0) + ... + C(20,6)) / 2^20 = 2 * 60460 / 1048576 (math.comb).
  CHECK(SignTestP(14, 20) == Approx(2.0 * 60460.0 / 1048576.0).epsilon(1e-12));
  CHECK(SignTestP(6, 20) == SignTestP(14, 20));  // two-sided: either way round
  CHECK(SignTestP(0, 5) == Approx(2.0 / 32.0).epsilon(1e-12));
  CHECK(SignTestP(80, 160) == 1.0);  // an even split: the tail sums past 1/2, capped
  CHECK(SignTestP(0, 0) == 1.0);
  // 13 against 40 of 53: 2 * sum_{i<=13} C(53,i) / 2^53 = 2 * 1209397179048 / 2^53 (Python's math.comb), 0.00027.
  CHECK(SignTestP(13, 53) == Approx(2.0 * 1209397179048.0 / 9007199254740992.0).epsilon(1e-9));
}

TEST_CASE("The null draws' summary: range, mean, and how many are as far as the observed gap", "[learning][eval]") {
  CHECK(SummariseNulls(0.05, {}).as_far == 0);
  CHECK(SummariseNulls(0.05, {}).mean_success == 0.0);
  auto null = [](int first_only, int second_only, double second) {
    PairedSuccess p;
    p.pairs = 200;
    p.first_only = first_only;
    p.second_only = second_only;
    p.difference.value = (second_only - first_only) / 200.0;
    p.second.value = second;
    return p;
  };
  // Gaps -2, +1, +3.5 and -3.5 pp against an observed -3.5 pp: two are as far from zero.
  const NullSummary s =
      SummariseNulls(-0.035, {null(5, 1, 0.80), null(1, 3, 0.83), null(0, 7, 0.855), null(9, 2, 0.785)});
  CHECK(s.lo == Approx(-3.5));
  CHECK(s.hi == Approx(3.5));
  CHECK(s.mean_abs == Approx((2.0 + 1.0 + 3.5 + 3.5) / 4));
  CHECK(s.first_only == Approx(15.0 / 4));
  CHECK(s.second_only == Approx(13.0 / 4));
  CHECK(s.differ == Approx(28.0 / 4));
  CHECK(s.as_far == 2);
  CHECK(s.mean_success == Approx((0.80 + 0.83 + 0.855 + 0.785) / 4));
}

TEST_CASE("A trial survives its line exactly - bad lines name the field", "[learning][eval]") {
  TrialResult t;
  t.episode = 12345678901ull;
  t.uav = 1;
  t.end = "touchdown";
  t.success = true;
  t.touched_down = true;
  t.distance = 0.1 + 0.2;  // not a short decimal
  t.vertical_speed = -1.0 / 3.0;
  t.horizontal_speed = 1e-300;
  t.tilt_deg = 7.25;
  t.time = 19.951;
  t.target_lost = true;
  t.missed = {true, false, false, true};
  t.episode_return = -123.456789;
  t.delay = 0.06;
  t.appearance = "water/dusk";
  t.trajectory = {{0.05, 1.0 / 7.0, -2.5, 10.0}, {0.1, 0.0, -0.0, 9.95}};
  const TrialResult u = ParseTrialLine(TrialLine(t));
  CHECK(u.episode == t.episode);
  CHECK(u.uav == 1);
  CHECK(u.end == t.end);
  CHECK(u.success);
  CHECK(u.touched_down);
  CHECK(u.distance == t.distance);
  CHECK(u.vertical_speed == t.vertical_speed);
  CHECK(u.horizontal_speed == t.horizontal_speed);
  CHECK(u.tilt_deg == t.tilt_deg);
  CHECK(u.time == t.time);
  CHECK(u.target_lost);
  CHECK(u.missed == t.missed);
  CHECK(u.episode_return == t.episode_return);
  CHECK(u.delay == t.delay);
  CHECK(u.appearance == t.appearance);
  REQUIRE(u.trajectory.size() == 2);
  CHECK(u.trajectory[0] == t.trajectory[0]);
  CHECK(u.trajectory[1] == t.trajectory[1]);
  const TrialResult empty = ParseTrialLine(TrialLine(TrialResult{}));
  CHECK(empty.trajectory.empty());
  CHECK(empty.end.empty());

  std::string bad = TrialLine(t);
  bad.replace(bad.find("touchdown"), 9, "touchdown\tx");
  CHECK_THROWS_WITH(ParseTrialLine(bad), Catch::Contains("fields"));
  bad = TrialLine(t);
  bad.replace(bad.find("7.25"), 4, "7.2x");
  CHECK_THROWS_WITH(ParseTrialLine(bad), Catch::Contains("tilt_deg (7.2x)"));
  CHECK_THROWS_AS(ParseTrialLine("trial-v0"), std::invalid_argument);
}

TEST_CASE("Evaluation flies the same episodes for any thread count - the PID baseline lands", "[learning][eval]") {
  const PilotFactory pid = [](const engine::Scenario& s, int) { return std::make_unique<PidGuidancePilot>(s); };
  EvalOptions o;
  o.episodes = 6;
  o.threads = 1;
  o.trajectories = 2;
  const auto a = Evaluate(Library("paper_fixed_target.yaml"), pid, o);
  o.threads = 3;
  const auto b = Evaluate(Library("paper_fixed_target.yaml"), pid, o);
  REQUIRE(a.size() == 6);
  for (size_t i = 0; i < a.size(); ++i) {
    CHECK(a[i].distance == b[i].distance);
    CHECK(a[i].episode == i);
  }
  CHECK(!a[0].trajectory.empty());
  CHECK(a[3].trajectory.empty());
  CHECK(Summarise(a).successes == 6);
}

TEST_CASE("The paper's observation normalises the raw measurement as eq. 9 says", "[learning][env]") {
  engine::EpisodeSpec task;
  task.norm_height = 10.0;
  task.norm_velocity = 5.0;
  task.norm_rate = 1.0;
  task.norm_angle_deg = 30.0;
  engine::Observation o;
  o.h = 8.0;
  o.d_norm = {0.25, -2.0};
  o.uv_B = {2.5, -10.0};
  o.pq_B = {0.5, 3.0};
  o.euler = {15.0 * std::numbers::pi / 180.0, -45.0 * std::numbers::pi / 180.0, 1.0};
  o.d_rate = {0.5, -3.0};
  o.last_action = {0.25, -1.0};
  const Eigen::Matrix<double, 9, 1> x = PaperVector(o, task);
  Eigen::Matrix<double, 9, 1> expected;
  expected << 0.6, 0.25, -1.0, 0.5, -1.0, 0.5, 1.0, 0.5, -1.0;  // each clipped to [-1, 1]
  CHECK(x.isApprox(expected, 1e-12));
  o.h = std::nan("");  // no range: read as norm_height
  CHECK(PaperVector(o, task)[0] == Approx(1.0));
  const Eigen::Matrix<double, 13, 1> e = ExtendedVector(o, task);
  CHECK(e.head<9>() == PaperVector(o, task));
  CHECK(e.segment<2>(9) == Eigen::Vector2d(0.5, -1.0));
  CHECK(e.tail<2>() == o.last_action);
}
