// alight train: trains a landing pilot on scenario files (docs/training.md).
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "apps/cli.h"
#include "apps/commands.h"
#include "apps/rendered_cameras.h"
#include "apps/revision.h"
#include "common/input_error.h"
#include "learning/plots.h"
#include "learning/trainer.h"
#ifdef ALIGHT_HAVE_MPI
#include "distributed/mpi_envs.h"
#include "distributed/mpi_world.h"
#endif

namespace alight::apps {

int RunTrain(int argc, char** argv) {
  CLI::App app(
      "Trains an actor-critic landing pilot on scenario files (docs/training.md): metrics.csv, "
      "checkpoint.bin (atomic, every --checkpoint-every episodes), policy.yaml in --out.",
      "train");
  std::vector<std::string> scenarios;
  std::string out, preset = "default", algo, observation;
  std::optional<int> episodes, envs, checkpoint_every;
  std::optional<std::uint64_t> seed;
  int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  double max_minutes = 0.0;
  bool resume = false, quiet = false;
  std::vector<std::string> sets;
  app.add_option("scenarios", scenarios, "scenario files (episode k draws from file k mod count)")->required();
  app.add_option("--out", out, "output folder")->required();
  app.add_option(
         "--config", preset,
         "default (PPO with the asymmetric critic, 16 environments), td3 (TD3, 64-64) or paper (the paper's DDPG)")
      ->capture_default_str();
  app.add_option("--algo", algo, "ddpg, td3 or ppo (overrides the preset's)");
  app.add_option("--episodes", episodes, "episodes in all (rounded up to a multiple of --envs)");
  app.add_option("--envs", envs, "environments stepped together (the results depend on this)");
  app.add_option("--threads", threads, "threads stepping them (the results do not depend on this)")
      ->capture_default_str();
  app.add_option("--seed", seed, "training seed");
  app.add_option("--observation", observation,
                 "scenario, paper, extended, estimated or history (overrides the preset's)");
  app.add_option("--checkpoint-every", checkpoint_every, "[episodes] between checkpoints");
  app.add_option("--max-minutes", max_minutes,
                 "stop (with a checkpoint) after this much wall time; --resume continues");
  app.add_option("--set", sets, "KEY=VALUE: any training-config key (docs/training.md), repeatable");
  std::string init;
  app.add_option("--init", init, "start the actor from this policy file (fine-tuning; the critics start fresh)");
  std::string camera = "oracle";
  double processing = 0.01;
  app.add_option("--camera", camera,
                 "oracle (the camera model) or rendered (every episode, validation included, through the EGL "
                 "renderer and the tracker: for fine-tuning, docs/benchmarks.md has its cost)")
      ->capture_default_str()
      ->check(CLI::IsMember({"oracle", "rendered"}));
  app.add_option("--processing-latency", processing,
                 "rendered: [s] render+track time added to the camera latency (fixed, so that runs are reproducible)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 2.0));
  app.add_flag("--resume", resume, "continue from --out/checkpoint.bin");
  app.add_flag("--quiet", quiet, "print only errors and the summary");
  if (int rc = ParseArgs(app, argc, argv); rc >= 0) return rc;

  learning::TrainConfig config = learning::PresetConfig(preset);
  if (!algo.empty()) {
    const auto a = common::FromName(learning::kAlgoNames, algo);
    if (!a) throw common::InputError("--algo (" + algo + ") must be " + common::AllowedNames(learning::kAlgoNames));
    config.algo = *a;
  }
  if (episodes) config.episodes = *episodes;
  if (envs) config.envs = *envs;
  if (seed) config.seed = *seed;
  if (!observation.empty()) config.observation = observation;
  if (checkpoint_every) config.checkpoint_every = *checkpoint_every;
  for (const auto& kv : sets) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos) throw common::InputError("--set (" + kv + ") must be KEY=VALUE");
    config = learning::ParseConfig(kv.substr(0, eq) + ": " + kv.substr(eq + 1), "--set", config);
  }
  if (threads < 1 || threads > 256)
    throw common::InputError("--threads (" + std::to_string(threads) + ") must be in [1, 256]");
  if (max_minutes < 0) throw common::InputError("--max-minutes must be >= 0");

  learning::TrainOptions options;
  options.scenarios = scenarios;
  options.out_dir = out;
  options.resume = resume;
  options.init_policy = init;
  options.threads = threads;
  options.revision = SourceRevision();
  options.max_wall_seconds = max_minutes * 60.0;
  if (camera == "rendered") {
    options.attach = RenderedCameras(processing);
  }
  int ranks = 1;
#ifdef ALIGHT_HAVE_MPI
  // mpirun: rank 0 learns and steps its block of the environments, the other ranks step theirs
  // (distributed/mpi_envs.h); the run is the one-process run, whatever the number of ranks.
  if (distributed::MpiWorld::active()) {
    ranks = distributed::MpiWorld::size();
    if (distributed::MpiWorld::rank() > 0) {
      try {
        distributed::ServeEnvs(learning::TrainEnvSpec(config, options));
      } catch (const std::exception& e) {
        distributed::MpiWorld::Abort(
            "alight train (rank " + std::to_string(distributed::MpiWorld::rank()) + "): " + e.what(), kExitBadInput);
      }
      return kExitOk;
    }
    options.make_envs = distributed::MakeMpiEnvGroup;
  }
#endif
  if (!quiet)
    options.progress = [](const std::string& line) { std::printf("%s\n", line.c_str()), std::fflush(stdout); };
  if (!quiet)
    std::printf("train: %s (%s), %d episodes on %d environment%s, %d thread%s%s, seed %llu -> %s\n",
                config.preset.c_str(), learning::AlgoName(config.algo).c_str(), config.episodes, config.envs,
                config.envs == 1 ? "" : "s", threads, threads == 1 ? "" : "s",
                ranks > 1 ? (" on each of " + std::to_string(ranks) + " MPI ranks").c_str() : "",
                (unsigned long long)config.seed, out.c_str());
  learning::TrainResult r;
  try {
    r = learning::Train(config, options);
  } catch (const std::exception& e) {
#ifdef ALIGHT_HAVE_MPI
    // The serving ranks wait for rank 0's next command: end them too.
    if (ranks > 1) distributed::MpiWorld::Abort(std::string("alight train: ") + e.what(), kExitBadInput);
#endif
    throw;
  }
  const double other = r.wall_s - r.env_seconds - r.update_seconds - r.act_seconds - r.validate_seconds;
  std::printf("train: %s %zu episodes in %.1f s: %lld env steps (%.0f/s), %lld updates (%.0f/s)\n",
              r.finished ? "finished," : "stopped (resume with --resume),", r.episodes.size(), r.wall_s, r.env_steps,
              r.wall_s > 0 ? r.env_steps / r.wall_s : 0.0, r.updates, r.wall_s > 0 ? r.updates / r.wall_s : 0.0);
  std::printf("train: time in environments %.1f s, updates %.1f s, acting %.1f s, validation %.1f s, other %.1f s\n",
              r.env_seconds, r.update_seconds, r.act_seconds, r.validate_seconds, other);
  std::printf("train: policy %s (best on validation), %s/last.yaml (latest)\n", r.policy_path.c_str(), out.c_str());
  const std::string curve = (std::filesystem::path(out) / "learning_curve.png").string();
  std::printf("train: %s\n",
              learning::PlotLearningCurve(r.episodes,
                                          "alight train: " + config.preset + " (" + learning::AlgoName(config.algo) +
                                              "), seed " + std::to_string(config.seed),
                                          curve)
                  .c_str());
  return kExitOk;
}

}  // namespace alight::apps
