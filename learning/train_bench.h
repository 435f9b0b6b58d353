// The training benchmark behind `alight bench train`: trains the default pilot on a task within a
// wall-clock budget, evaluates it on 200 held-out episodes beside the PID baseline flown on the same
// episodes, and times the paper's DDPG configuration's updates in the same run as the speed baseline.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "learning/evaluator.h"
#include "learning/trainer.h"

namespace alight::learning {

struct TrainBenchTask {
  std::string name;             ///< "paper", "paper_20s" or "truck"
  std::string scenario;         ///< the scenario file
  int episodes = 0;             ///< training episodes (the run stops earlier at the budget)
  double budget_s = 0.0;        ///< [s] wall-clock budget for training
  double target_success = 0.0;  ///< the issue's target on 200 held-out episodes
};

/// The shipped tasks, with paths under `source_dir`.
std::vector<TrainBenchTask> TrainBenchTasks(const std::string& source_dir);

struct TrainBenchRow {
  TrainBenchTask task;
  TrainResult train;         ///< wall time, steps, updates and where the time went
  EvalSummary learned, pid;  ///< on the same held-out episodes
  int eval_episodes = 0;
};

struct TrainBenchResult {
  std::vector<TrainBenchRow> rows;
  double paper_updates_per_s = 0.0;    ///< the paper's DDPG (300-300 actor, 600-300 critic, batch 64)
  double default_updates_per_s = 0.0;  ///< TD3 (64-64, batch 128: the td3 preset), same measurement
};

/// Runs the tasks; `out_dir` keeps each run's folder (policy, metrics); progress lines to `progress`.
/// `revision` goes into the metrics and policy files.
TrainBenchResult RunTrainBench(const std::vector<TrainBenchTask>& tasks, const std::string& out_dir, int threads,
                               int eval_episodes, const std::function<void(const std::string&)>& progress,
                               const std::string& revision = "unknown");

/// Gradient steps per second of `config`'s agent on random transitions (one thread).
double MeasureUpdatesPerSecond(const TrainConfig& config, int obs_size, double seconds);

}  // namespace alight::learning
