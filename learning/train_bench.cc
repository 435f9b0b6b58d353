// RunTrainBench and the update-throughput measurement.
#include "learning/train_bench.h"

#include <chrono>
#include <filesystem>

#include "guidance/baselines.h"
#include "learning/agent.h"
#include "learning/policy_file.h"

namespace alight::learning {

std::vector<TrainBenchTask> TrainBenchTasks(const std::string& source_dir) {
  const std::string lib = source_dir + "/scenarios/library/";
  return {
      {"paper", lib + "paper_fixed_target.yaml", 1200, 600.0, 0.95},
      // Issue 14's: the policy of a run stopped after 20 s of training.
      {"paper_20s", lib + "paper_fixed_target.yaml", 100000, 20.0, 0.95},
      {"truck", lib + "truck_moderate_turbulence.yaml", 12000, 1800.0, 0.90},
  };
}

double MeasureUpdatesPerSecond(const TrainConfig& config, int obs_size, double seconds) {
  Agent agent(obs_size, 2, config, 1);
  ReplayBuffer buffer(std::max(config.batch * 4, 4096), obs_size, 2);
  Normaliser norm(obs_size);
  Rng rng(2);
  Eigen::VectorXf s(obs_size), a(2), s2(obs_size);
  for (int i = 0; i < buffer.capacity(); ++i) {
    for (int k = 0; k < obs_size; ++k) s[k] = static_cast<float>(rng.Uniform(-1, 1)), s2[k] = s[k];
    a << static_cast<float>(rng.Uniform(-1, 1)), static_cast<float>(rng.Uniform(-1, 1));
    buffer.Add(s, a, static_cast<float>(rng.Uniform(-1, 1)), s2, false);
  }
  using Clock = std::chrono::steady_clock;
  agent.Update(buffer, norm);  // warm-up (sizes the workspace)
  const auto t0 = Clock::now();
  long long n = 0;
  while (std::chrono::duration<double>(Clock::now() - t0).count() < seconds) {
    for (int k = 0; k < 8; ++k) agent.Update(buffer, norm);
    n += 8;
  }
  return n / std::chrono::duration<double>(Clock::now() - t0).count();
}

TrainBenchResult RunTrainBench(const std::vector<TrainBenchTask>& tasks, const std::string& out_dir, int threads,
                               int eval_episodes, const std::function<void(const std::string&)>& progress,
                               const std::string& revision) {
  TrainBenchResult result;
  // The speed baseline: the paper's configuration against the default, on the same machine now.
  result.paper_updates_per_s = MeasureUpdatesPerSecond(PresetConfig("paper"), 9, 3.0);
  result.default_updates_per_s = MeasureUpdatesPerSecond(PresetConfig("td3"), 9, 3.0);
  for (const TrainBenchTask& task : tasks) {
    TrainBenchRow row;
    row.task = task;
    TrainConfig c = PresetConfig("default");
    c.episodes = task.episodes;
    TrainOptions o;
    o.scenarios = {task.scenario};
    o.out_dir = (std::filesystem::path(out_dir) / task.name).string();
    std::filesystem::remove_all(o.out_dir);
    o.threads = threads;
    o.max_wall_seconds = task.budget_s;
    o.progress = progress;
    o.revision = revision;
    row.train = Train(c, o);
    // Held-out evaluation: the scenario file's own seed (training and validation never draw from it).
    auto policy = std::make_shared<const Policy>(LoadPolicy(row.train.policy_path));
    EvalOptions eo;
    eo.episodes = eval_episodes;
    eo.threads = threads;
    const PilotFactory learned = [policy](const engine::Scenario& s, int) {
      return std::make_unique<PolicyPilot>(policy, s, "learned");
    };
    const PilotFactory pid = [](const engine::Scenario& s, int) {
      return std::make_unique<guidance::PidGuidancePilot>(s);
    };
    row.learned = Summarise(Evaluate(task.scenario, learned, eo));
    row.pid = Summarise(Evaluate(task.scenario, pid, eo));
    row.eval_episodes = eval_episodes;
    result.rows.push_back(std::move(row));
  }
  return result;
}

}  // namespace alight::learning
