// alight bench train: the learning targets (docs/benchmarks.md), each beside the PID baseline on the
// same held-out episodes and the paper's DDPG update speed measured in the same run.
#include <cstdio>
#include <thread>

#include "apps/commands.h"
#include "apps/revision.h"
#include "learning/train_bench.h"

namespace alight::apps {
namespace {

void PrintInterval(const char* label, const learning::Interval& i) {
  std::printf("%s %.1f %% [%.1f, %.1f]", label, 100 * i.value, 100 * i.lo, 100 * i.hi);
}

}  // namespace

int RunTrainBenchCommand(bool json, const std::string& task, const std::string& out_dir, int eval_episodes) {
  auto tasks = learning::TrainBenchTasks(ALIGHT_SOURCE_DIR);
  if (task != "all") std::erase_if(tasks, [&](const auto& t) { return t.name != task; });
  const int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (!json) {
    std::fprintf(
        stderr, "bench train: %zu task%s, up to %.0f minutes of training, %d threads\n", tasks.size(),
        tasks.size() == 1 ? "" : "s",
        [&] {
          double s = 0;
          for (const auto& t : tasks) s += t.budget_s;
          return s / 60.0;
        }(),
        threads);
  }
  const auto progress = json ? std::function<void(const std::string&)>()
                             : [](const std::string& line) { std::fprintf(stderr, "  %s\n", line.c_str()); };
  const learning::TrainBenchResult r =
      learning::RunTrainBench(tasks, out_dir, threads, eval_episodes, progress, SourceRevision());
  if (json) {
    std::printf(
        "{\n  \"benchmark\": \"train\",\n  \"threads\": %d,\n  \"updates_per_s\": {\"td3\": %.1f, \"paper\": "
        "%.1f},\n  \"tasks\": [\n",
        threads, r.default_updates_per_s, r.paper_updates_per_s);
    for (size_t i = 0; i < r.rows.size(); ++i) {
      const auto& x = r.rows[i];
      std::printf(
          "    {\"task\": \"%s\", \"scenario\": \"%s\", \"episodes\": %zu, \"train_s\": %.1f, \"budget_s\": %.0f, "
          "\"env_steps_per_s\": %.1f, \"updates_per_s\": %.1f, \"env_s\": %.1f, \"update_s\": %.1f, "
          "\"validate_s\": %.1f, \"eval_episodes\": %d, \"success\": %.4f, \"success_ci95\": [%.4f, %.4f], "
          "\"pid_success\": %.4f, \"target\": %.2f}%s\n",
          x.task.name.c_str(), x.task.scenario.c_str(), x.train.episodes.size(), x.train.wall_s, x.task.budget_s,
          x.train.env_steps / x.train.wall_s, x.train.updates / x.train.wall_s, x.train.env_seconds,
          x.train.update_seconds, x.train.validate_seconds, x.eval_episodes, x.learned.success_rate.value,
          x.learned.success_rate.lo, x.learned.success_rate.hi, x.pid.success_rate.value, x.task.target_success,
          i + 1 < r.rows.size() ? "," : "");
    }
    std::printf("  ]\n}\n");
    return kExitOk;
  }
  std::printf("training benchmark (the default preset: PPO with the asymmetric critic; %d threads)\n", threads);
  std::printf(
      "speed baseline, same run: the paper's DDPG networks %.0f updates/s, TD3 (64-64) %.0f updates/s (%.1fx)\n",
      r.paper_updates_per_s, r.default_updates_per_s, r.default_updates_per_s / r.paper_updates_per_s);
  for (const auto& x : r.rows) {
    const auto& t = x.train;
    const double other = t.wall_s - t.env_seconds - t.update_seconds - t.act_seconds - t.validate_seconds;
    std::printf("\n%s (%s): %zu episodes in %.1f s (budget %.0f s)\n", x.task.name.c_str(), x.task.scenario.c_str(),
                t.episodes.size(), t.wall_s, x.task.budget_s);
    std::printf(
        "  %.0f env steps/s, %.0f updates/s; time: environments %.1f s, updates %.1f s, acting %.1f s, "
        "validation %.1f s, other %.1f s\n",
        t.env_steps / t.wall_s, t.updates / t.wall_s, t.env_seconds, t.update_seconds, t.act_seconds,
        t.validate_seconds, other);
    std::printf("  %d held-out episodes: ", x.eval_episodes);
    PrintInterval("learned", x.learned.success_rate);
    std::printf(";  ");
    PrintInterval("pid baseline", x.pid.success_rate);
    std::printf(
        "\n  target: >= %.0f %% success within %.0f s: %.1f %% in %.1f s (%s)\n", 100 * x.task.target_success,
        x.task.budget_s, 100 * x.learned.success_rate.value, t.wall_s,
        x.learned.success_rate.value >= x.task.target_success && t.wall_s <= x.task.budget_s + 60 ? "met" : "NOT met");
  }
  std::printf("\nthe paper: 3,000 episodes in 6 hours on a GTX 1080Ti\n");
  return kExitOk;
}

}  // namespace alight::apps
