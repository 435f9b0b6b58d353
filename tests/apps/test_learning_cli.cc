// train, eval, export and simulate --pilot policy: end to end through the binary, and their one-line errors.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <sstream>
#include <string>

#include "tests/apps/cli_runner.h"

using namespace alight_test;

namespace {
const std::string kPaper = kSource + "/scenarios/library/paper_fixed_target.yaml";
}

TEST_CASE("train writes a policy that eval, simulate and export use", "[apps][learning]") {
  const fs::path out = Dir() / "train";
  fs::remove_all(out);
  Result r =
      Run("train " + kPaper + " --out " + out.string() +
          " --config td3 --episodes 4 --envs 2 --threads 2 --set start_steps=60 --set update_after=32 --set batch=32"
          " --set validate_episodes=1 --set checkpoint_every=2");
  INFO(r.err);
  REQUIRE(r.code == 0);
  CHECK_THAT(r.out, Catch::Contains("finished, 4 episodes") && Catch::Contains("env steps"));
  for (const char* f : {"policy.yaml", "last.yaml", "metrics.csv", "checkpoint.bin", "config.yaml"})
    CHECK(fs::exists(out / f));
  CHECK(Lines(Slurp(out / "metrics.csv")) == 2 + 4);  // comment, header, one row an episode

  const fs::path report = Dir() / "eval.json";
  r = Run("eval " + (out / "policy.yaml").string() + " " + kPaper + " --episodes 2 --baselines --report " +
          report.string() + " --quiet");
  INFO(r.err);
  REQUIRE(r.code == 0);
  const std::string json = Slurp(report);
  CHECK_THAT(json, Catch::Contains("\"pilot\": \"policy:policy.yaml\"") && Catch::Contains("\"pilot\": \"pid\"") &&
                       Catch::Contains("\"pilot\": \"cheater\"") && Catch::Contains("\"success_rate\""));
  CHECK(fs::exists(Dir() / "eval.md"));

  r = Run("simulate " + kPaper + " --pilot policy:" + (out / "policy.yaml").string() + " --duration 3 --quiet --log " +
          (Dir() / "policy_flight.csv").string());
  CHECK(r.code == 0);
  r = Run("export " + (out / "policy.yaml").string() + " --onnx " + (Dir() / "actor.onnx").string());
  INFO(r.err);
  CHECK(r.code == 0);
  CHECK_THAT(r.out, Catch::Contains("onnx::checker passed"));
}

TEST_CASE("A recurrent PPO policy flies through eval, and export refuses it in one line", "[apps][learning]") {
  const fs::path out = Dir() / "train_gru";
  fs::remove_all(out);
  Result r = Run("train " + kPaper + " --out " + out.string() +
                 " --episodes 4 --envs 4 --set actor_memory=4 --set validate_episodes=1 --quiet");
  INFO(r.err);
  REQUIRE(r.code == 0);
  CHECK_THAT(Slurp(out / "config.yaml"), Catch::Contains("actor_memory: 4"));
  r = Run("eval " + (out / "policy.yaml").string() + " " + kPaper + " --episodes 2 --report " +
          (Dir() / "eval_gru.json").string() + " --quiet");
  INFO(r.err);
  CHECK(r.code == 0);
  r = Run("export " + (out / "policy.yaml").string() + " --onnx " + (Dir() / "gru.onnx").string());
  CHECK(r.code == 2);
  CHECK(r.err == "alight export: " + (out / "policy.yaml").string() +
                     ": memory (gru, 4 units): ONNX export takes memoryless actors only\n");
}

TEST_CASE("train and eval refuse bad input in one line", "[apps][learning]") {
  Result r = Run("train " + kPaper + " --out " + (Dir() / "bad").string() + " --set gamma=2");
  CHECK(r.code == 2);
  CHECK(r.err == "alight train: training config: gamma (2) must be in (0, 1)\n");
  r = Run("train " + kPaper + " --out " + (Dir() / "bad").string() + " --set base_pilot=lqr");
  CHECK(r.code == 2);
  CHECK(r.err == "alight train: training config: base_pilot (lqr) must be none or pid\n");
  r = Run("train " + kPaper + " --out " + (Dir() / "bad").string() + " --set colour=red");
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Catch::Contains("unknown key 'colour'"));
  r = Run("train " + (Dir() / "missing.yaml").string() + " --out " + (Dir() / "bad").string());
  CHECK(r.code == 2);
  CHECK(Lines(r.err) == 1);
  r = Run("eval genius " + kPaper + " --report " + (Dir() / "r.json").string());
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Catch::StartsWith("alight eval: pilot (genius) must be one of"));
  const fs::path bad = Write("bad_policy.yaml", "format: alight-policy\nversion: 1\nobservation: sideways\n");
  r = Run("eval " + bad.string() + " " + kPaper + " --report " + (Dir() / "r.json").string());
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Catch::Contains(
                        "bad_policy.yaml:3: observation (sideways) must be paper, extended, estimated or history"));
  CHECK_FALSE(fs::exists(Dir() / "r.json"));
}

TEST_CASE("rendered eval in worker processes matches one thread and loses nothing when a worker dies",
          "[apps][render]") {
  const std::string scenario = kSource + "/scenarios/library/paper_fixed_target.yaml";
  const std::string common = "eval pid " + scenario + " --episodes 3 --camera rendered --quiet --report ";
  auto report = [](const std::string& name) {
    std::string text = Slurp(Dir() / name), out;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);)
      if (line.find("\"revision\"") == std::string::npos) out += line + "\n";
    return out;
  };
  const Result one = Run(common + (Dir() / "rendered1.json").string() + " --threads 1");
  REQUIRE(one.code == 0);
  const Result two = Run(common + (Dir() / "rendered2.json").string() + " --threads 2");
  REQUIRE(two.code == 0);
  CHECK(report("rendered2.json") == report("rendered1.json"));
  // Each first worker dies after its first episode; the one with two has its second flown again.
  setenv("ALIGHT_TEST_WORKER_DIES_AFTER", "1", 1);
  const Result dies = Run(common + (Dir() / "rendered3.json").string() + " --threads 2");
  unsetenv("ALIGHT_TEST_WORKER_DIES_AFTER");
  REQUIRE(dies.code == 0);
  CHECK_THAT(dies.err, Catch::Contains("after 1 of 2 episodes; flying the other 1 again"));
  CHECK(report("rendered3.json") == report("rendered1.json"));
  CHECK(report("rendered1.json").find("\"trials\": 3") != std::string::npos);
}
