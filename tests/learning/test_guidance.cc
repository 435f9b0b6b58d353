// The camera pilots' shared parts: the pad filter against the truth, the terminal guidance on a
// moving truck, residual policies over the PID baseline, the actor's burn-in, and the evaluator's
// per-limit touchdown counts.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <vector>

#include "guidance/baselines.h"
#include "guidance/pad_filter.h"
#include "learning/agent.h"
#include "learning/env.h"
#include "learning/evaluator.h"
#include "learning/policy_file.h"
#include "learning/train_config.h"
#include "scenarios/scenario_file.h"
#include "tests/common/temp_dir.h"

using namespace alight;
using namespace alight::learning;
using namespace alight::guidance;
namespace fs = std::filesystem;

namespace {

std::string Library(const std::string& name) { return std::string(ALIGHT_SOURCE_DIR) + "/scenarios/library/" + name; }

// The true pad-from-UAV offset and relative velocity in heading axes (forward, left).
Eigen::Vector2d ToHeading(const Eigen::Vector3d& w, double yaw) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  return {c * w.x() + s * w.y(), -s * w.x() + c * w.y()};
}

// Flies the true-state pilot through the environment, calling fn on every observation.
template <class Fn>
const engine::UavOutcome& FlyCheater(LandingEnv* env, const std::string& file, std::uint64_t seed,
                                     std::uint64_t episode, Fn fn) {
  env->Reset(0, seed, episode);
  StateFeedbackPilot cheat(scenarios::LoadScenario(Library(file), seed, episode));
  while (!env->done()) {
    fn(env->raw_observation());
    const engine::PilotAction a = cheat.Act(env->raw_observation());
    env->Step(Eigen::Vector2f(static_cast<float>(a.roll), static_cast<float>(a.pitch)));
  }
  return env->outcome();
}

}  // namespace

TEST_CASE("The pad filter follows the truth on a moving truck in turbulence", "[learning][guidance]") {
  const std::string file = "truck_moderate_turbulence.yaml";
  LandingEnv env({Library(file)}, ObservationKind::kScenario);
  PadFilter pad(scenarios::LoadScenario(Library(file), 3, 1));
  double pos_sq = 0.0, vel_sq = 0.0;
  int n = 0;
  FlyCheater(&env, file, 3, 1, [&](const engine::Observation& o) {
    pad.Update(o);
    if (o.t < 2.0 || !pad.HasFix()) return;  // the deck-velocity estimate settles in about a second
    const double yaw = o.euler[2];
    pos_sq += (pad.RelativePosition() - ToHeading(o.pad_W - o.p_W, yaw)).squaredNorm();
    vel_sq += (pad.RelativeVelocity() - ToHeading(o.pad_v_W - o.v_W, yaw)).squaredNorm();
    ++n;
  });
  REQUIRE(n > 100);
  // Measured: 0.9 cm and 5.6 cm/s (0.5 px noise, 50 ms latency, 5 m/s deck, 0.02 m/s velocity noise),
  // no fix gated out. (The low-passed estimate this filter replaced was noted at about 2 cm and 4 cm/s.)
  CHECK(std::sqrt(pos_sq / n) < 0.03);
  CHECK(std::sqrt(vel_sq / n) < 0.1);
  CHECK(pad.FixesRejected() == 0);
}

TEST_CASE("The estimated observation carries the pad filter's relative velocity", "[learning][guidance]") {
  const std::string file = "truck_moderate_turbulence.yaml";
  const engine::Scenario s = scenarios::LoadScenario(Library(file), 3, 1);
  LandingEnv env({Library(file)}, ObservationKind::kEstimated);
  CHECK(env.observation_size() == 13);
  PolicyInput input(ObservationKind::kEstimated, {}, s);
  PadFilter pad(s);
  int checked = 0;
  FlyCheater(&env, file, 3, 1, [&](const engine::Observation& o) {
    const Eigen::VectorXf x = input.Observe(o);
    pad.Update(o);
    CHECK(x.head<9>() == PaperVector(o, s.episode_spec).cast<float>());
    CHECK(x.tail<2>() == o.last_action.cast<float>());  // the previous action
    const Eigen::Vector2d v = (pad.RelativeVelocity() / 2.0).cwiseMax(-1.0).cwiseMin(1.0);
    CHECK(x.segment<2>(9) == v.cast<float>());
    ++checked;
  });
  CHECK(checked > 100);
}

TEST_CASE("The history observation stacks the estimated vector's last four steps", "[learning][guidance]") {
  const std::string file = "truck_moderate_turbulence.yaml";
  const engine::Scenario s = scenarios::LoadScenario(Library(file), 3, 1);
  LandingEnv env({Library(file)}, ObservationKind::kHistory);
  CHECK(env.observation_size() == 37);
  PolicyInput history(ObservationKind::kHistory, {}, s), estimated(ObservationKind::kEstimated, {}, s);
  std::vector<Eigen::VectorXf> seen;
  FlyCheater(&env, file, 3, 1, [&](const engine::Observation& o) {
    const Eigen::VectorXf x = history.Observe(o);
    const Eigen::VectorXf e = estimated.Observe(o);
    REQUIRE(x.size() == 37);
    CHECK(x.head<13>() == e);
    for (int k = 1; k <= 4; ++k) {
      Eigen::Matrix<float, 6, 1> want = Eigen::Matrix<float, 6, 1>::Zero();
      if (seen.size() >= static_cast<size_t>(k)) {
        const Eigen::VectorXf& p = seen[seen.size() - k];
        want << p[1], p[2], p[9], p[10], p[11], p[12];
      }
      CHECK(x.segment<6>(13 + 6 * (k - 1)) == want);
    }
    seen.push_back(e);
  });
  CHECK(seen.size() > 100);
}

TEST_CASE("The terminal guidance lands on the moving truck from where the approach leaves it", "[learning][guidance]") {
  // The true-state pilot brings the UAV to the blind height; the hand-off lands it on a 5 m/s deck.
  const std::string file = "truck_moderate_turbulence.yaml";
  LandingEnv env({Library(file)}, ObservationKind::kScenario);
  int landed = 0;
  for (std::uint64_t episode = 0; episode < 12; ++episode) {
    const engine::UavOutcome& out = FlyCheater(&env, file, 11, episode, [](const engine::Observation&) {});
    landed += out.touched_down && out.touchdown.success;
  }
  // Measured: 11 of 12 (the cheater itself, flown to touchdown, lands 99 % of this scenario).
  CHECK(landed >= 9);
}

TEST_CASE("A residual policy adds its output to the PID's command", "[learning][guidance]") {
  const engine::Scenario s = scenarios::LoadScenario(Library("paper_moving_target.yaml"), 1, 0);
  LandingEnv env({Library("paper_moving_target.yaml")}, ObservationKind::kPaper);
  env.Reset(0, 1, 0);
  PidGuidancePilot pid(s);
  PolicyInput none(ObservationKind::kPaper, {}, s), base(ObservationKind::kPaper, {BasePilot::kPid, 0.5f}, s);
  const engine::Observation& o = env.raw_observation();
  const Eigen::Vector2d r(0.1, -0.2);  // times the residual scale 0.5
  const engine::PilotAction p = pid.Act(o);
  const Eigen::VectorXf with_base = base.Observe(o);
  const Eigen::VectorXf plain = none.Observe(o);
  const Eigen::Vector2d sum = base.Command(r);
  CHECK(with_base.size() == 11);
  CHECK(with_base[10] == static_cast<float>(p.pitch));
  CHECK(plain.size() == 9);
  CHECK(plain == PaperVector(o, s.episode_spec).cast<float>());
  CHECK(sum.x() == Approx(std::clamp(p.roll + 0.05, -1.0, 1.0)));
  CHECK(sum.y() == Approx(std::clamp(p.pitch - 0.1, -1.0, 1.0)));
  CHECK(none.Command(Eigen::Vector2d(3.0, -0.2)) == Eigen::Vector2d(1.0, -0.2));  // clipped
  CHECK(BasePilotFromName("pid") == BasePilot::kPid);
  CHECK_THROWS_WITH(BasePilotFromName("lqr"), Catch::Contains("base_pilot (lqr)"));

  // The policy file keeps the base pilot; a zero actor over the PID flies exactly the PID.
  Policy zero;
  zero.observation = ObservationKind::kPaper;
  zero.base = {BasePilot::kPid, 0.25f};
  zero.actor = Mlp(11, {{4, Activation::kRelu}, {2, Activation::kTanh}});
  zero.obs_mean = Eigen::VectorXf::Zero(11);
  zero.obs_scale = Eigen::VectorXf::Ones(11);
  const alight::testing::TempDir scratch("guidance");
  const fs::path& dir = scratch.path();
  SavePolicy(zero, (dir / "zero.yaml").string());
  const auto loaded = std::make_shared<const Policy>(LoadPolicy((dir / "zero.yaml").string()));
  CHECK(loaded->base == BaseSpec{BasePilot::kPid, 0.25f});
  const PilotFactory as_policy = [&](const engine::Scenario& sc, int) {
    return std::make_unique<PolicyPilot>(loaded, sc);
  };
  const PilotFactory as_pid = [](const engine::Scenario& sc, int) { return std::make_unique<PidGuidancePilot>(sc); };
  EvalOptions eo;
  eo.episodes = 3;
  const auto a = Evaluate(Library("paper_moving_target.yaml"), as_policy, eo);
  const auto b = Evaluate(Library("paper_moving_target.yaml"), as_pid, eo);
  for (size_t i = 0; i < a.size(); ++i) CHECK(a[i].distance == b[i].distance);
  fs::remove_all(dir);
}

TEST_CASE("During the actor's burn-in only the critics learn", "[learning][agents]") {
  TrainConfig c;
  c.actor_hidden = {8};
  c.critic_hidden = {8};
  c.batch = 16;
  c.actor_burn_in = 20;
  Agent agent(2, 1, c, 3);
  ReplayBuffer buffer(1000, 2, 1);
  Normaliser norm(2);
  Rng rng(1);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector2f s(static_cast<float>(rng.Uniform(-1, 1)), static_cast<float>(rng.Uniform(-1, 1)));
    Eigen::VectorXf a(1);
    a << static_cast<float>(rng.Uniform(-1, 1));
    buffer.Add(s, a, -s.squaredNorm(), s, false);
  }
  const Eigen::Vector2f probe(0.3f, -0.4f);
  Eigen::MatrixXf before, during, after;
  agent.Act(probe, &before);
  for (int i = 0; i < 20; ++i) agent.Update(buffer, norm);
  agent.Act(probe, &during);
  for (int i = 0; i < 20; ++i) agent.Update(buffer, norm);
  agent.Act(probe, &after);
  CHECK(during(0, 0) == before(0, 0));
  CHECK(after(0, 0) != before(0, 0));
  CHECK_THROWS_WITH(Validate([] {
                      TrainConfig b;
                      b.actor_burn_in = -1;
                      return b;
                    }()),
                    Catch::Contains("actor_burn_in"));
  CHECK_THROWS_WITH(Validate([] {
                      TrainConfig b;
                      b.lost_penalty = 5;
                      return b;
                    }()),
                    Catch::Contains("lost_penalty"));
  CHECK_THROWS_WITH(Validate([] {
                      TrainConfig b;
                      b.landing_bonus = -1;
                      return b;
                    }()),
                    Catch::Contains("landing_bonus"));
  CHECK_THROWS_WITH(Validate([] {
                      TrainConfig b;
                      b.action_penalty = -0.5f;
                      return b;
                    }()),
                    Catch::Contains("action_penalty (-0.5) must be in [0, 1000]"));
  CHECK_THROWS_WITH(Validate([] {
                      TrainConfig b;
                      b.action_rate_penalty = std::nanf("");
                      return b;
                    }()),
                    Catch::Contains("action_rate_penalty"));
  CHECK_THROWS_WITH(Validate([] {
                      TrainConfig b;
                      b.base_pilot = "lqr";
                      return b;
                    }()),
                    Catch::Contains("base_pilot"));
  CHECK_THROWS_WITH(Validate([] {
                      TrainConfig b;
                      b.bc_alpha = -1;
                      return b;
                    }()),
                    Catch::Contains("bc_alpha"));
  CHECK_THROWS_WITH(Validate([] {
                      TrainConfig b;
                      b.n_step = 0;
                      return b;
                    }()),
                    Catch::Contains("n_step"));
  CHECK_THROWS_WITH(Validate([] {
                      TrainConfig b;
                      b.demo_episodes = -3;
                      return b;
                    }()),
                    Catch::Contains("demo_episodes"));
  CHECK_THROWS_WITH(Validate([] {
                      TrainConfig b;
                      b.demo_episodes = 4;
                      b.base_pilot = "pid";
                      return b;
                    }()),
                    Catch::Contains("with a base pilot"));
  CHECK_THROWS_WITH(Validate([] {
                      TrainConfig b;
                      b.residual_scale = 0;
                      return b;
                    }()),
                    Catch::Contains("residual_scale"));
  // The new keys survive the config's text form.
  TrainConfig k;
  k.base_pilot = "pid";
  k.actor_burn_in = 123;
  k.lost_penalty = -50.0f;
  k.landing_bonus = 75.0f;
  k.action_penalty = 0.125f;
  k.action_rate_penalty = 0.25f;
  k.bc_alpha = 2.5f;
  k.demo_episodes = 0;
  k.residual_scale = 0.25f;
  const TrainConfig back = ParseConfig(DescribeConfig(k), "test");
  CHECK(back.base_pilot == "pid");
  CHECK(back.actor_burn_in == 123);
  CHECK(back.lost_penalty == -50.0f);
  CHECK(back.landing_bonus == 75.0f);
  CHECK(back.action_penalty == 0.125f);
  CHECK(back.action_rate_penalty == 0.25f);
  CHECK(back.bc_alpha == 2.5f);
  CHECK(back.demo_episodes == 0);
  TrainConfig d;
  d.demo_episodes = 40;
  CHECK(ParseConfig(DescribeConfig(d), "test").demo_episodes == 40);
  CHECK(back.residual_scale == 0.25f);
}

TEST_CASE("The evaluator counts which touchdown limit each failed landing broke", "[learning][eval]") {
  std::vector<TrialResult> t(3);
  t[0].touched_down = t[1].touched_down = true;
  t[0].missed = {true, false, false, true};
  t[1].missed = {true, false, true, false};
  t[0].episode = 7;
  t[1].episode = 3;
  t[2].episode = 5;
  t[2].success = true;
  t[0].end = t[1].end = "touchdown";
  const EvalSummary s = Summarise(t);
  CHECK(s.missed == std::array<int, 4>{2, 0, 1, 1});
  // The failures, in episode order, and in the report: which episodes to replay, and why they failed.
  REQUIRE(s.failures.size() == 2);
  CHECK(s.failures[0].episode == 3);
  CHECK(s.failures[1].episode == 7);
  ScenarioEval sc;
  sc.scenario_name = "x";
  sc.pilots.emplace_back("hold", s);
  const std::string json = EvalReportJson({sc}, 3, "test");
  CHECK_THAT(json, Catch::Contains("\"failures\": [{\"episode\": 3, \"uav\": 0, \"end\": \"touchdown\"") &&
                       Catch::Contains("\"missed\": [\"radius\", \"horizontal_speed\"]}, {\"episode\": 7") &&
                       Catch::Contains("\"missed\": [\"radius\", \"tilt\"]}]"));
  // From real episodes: a success breaks no limit, a touchdown that is not a success (with the pad in
  // view throughout) breaks at least one.
  const PilotFactory hold = [](const engine::Scenario& sc, int) {
    return std::make_unique<guidance::HoldPilot>(sc.episode_spec.max_tilt_deg);
  };
  EvalOptions eo;
  eo.episodes = 4;
  for (const auto& r : Evaluate(Library("paper_moving_target.yaml"), hold, eo)) {
    const bool any = r.missed[0] || r.missed[1] || r.missed[2] || r.missed[3];
    if (r.success) CHECK(!any);
    if (r.touched_down && !r.success && !r.target_lost) CHECK(any);
  }
}

TEST_CASE("Evaluate's added latency makes the oracle's frames later, and the trials report it", "[learning]") {
  const PilotFactory pid = [](const engine::Scenario& sc, int) { return std::make_unique<PidGuidancePilot>(sc); };
  EvalOptions eo;
  eo.episodes = 3;
  const auto plain = Evaluate(Library("paper_moving_target.yaml"), pid, eo);
  eo.added_latency = 0.05;
  const auto later = Evaluate(Library("paper_moving_target.yaml"), pid, eo);
  REQUIRE(plain.size() == later.size());
  int differ = 0;
  for (size_t i = 0; i < plain.size(); ++i) {
    CHECK(later[i].delay == Approx(plain[i].delay + 0.05));
    differ += later[i].distance != plain[i].distance || later[i].time != plain[i].time;
  }
  CHECK(differ > 0);  // the flights themselves see the later frames
}
