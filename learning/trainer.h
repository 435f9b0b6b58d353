// The training loop (`alight train`): rounds of one episode per environment, stepped in parallel,
// transitions into the replay buffer in environment order, gradient steps between pilot steps,
// metrics CSV, atomic checkpoints every N episodes and --resume from the last one.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "engine/episode.h"
#include "learning/env_group.h"
#include "learning/metrics_file.h"
#include "learning/train_config.h"

namespace alight::learning {

struct TrainOptions {
  std::vector<std::string> scenarios;  ///< spec files; episode k draws from file k mod count
  std::string out_dir;                 ///< checkpoint.bin, metrics.csv, policy.yaml, ...
  bool resume = false;                 ///< continue from out_dir/checkpoint.bin
  /// A policy file whose actor (and normalisation) start the run (fine-tuning, a curriculum); the
  /// critics start fresh. Ignored on --resume (the checkpoint has everything).
  std::string init_policy;
  int threads = 2;                   ///< environment threads (results do not depend on it)
  std::string revision = "unknown";  ///< the source revision, written in every metrics file
  /// Stop (with a checkpoint) after this much wall time [s] (0: no limit); the run can be resumed.
  double max_wall_seconds = 0.0;
  /// Attached to every training episode (and the validation episodes), e.g. the rendered cameras
  /// (`alight train --camera rendered`); empty: the oracle camera.
  std::function<std::shared_ptr<void>(engine::Episode&, const engine::Scenario&)> attach;
  /// Makes the run's environments (empty: on this process's `threads`; `mpirun`: over the ranks,
  /// distributed/mpi_envs.h). The run's results do not depend on which.
  EnvGroupFactory make_envs;
  /// Progress lines (every few seconds); nullptr: silent.
  std::function<void(const std::string&)> progress;
};

struct TrainResult {
  std::vector<EpisodeRecord> episodes;  ///< every episode, including those before a resume
  double wall_s = 0.0;
  double env_seconds = 0.0;       ///< [s] wall time stepping environments (this process)
  double update_seconds = 0.0;    ///< [s] wall time in gradient steps (this process)
  double act_seconds = 0.0;       ///< [s] wall time choosing actions (this process)
  double validate_seconds = 0.0;  ///< [s] wall time validating checkpoints (this process)
  long long env_steps = 0, updates = 0;
  bool finished = false;  ///< all episodes done (false: stopped by max_wall_seconds)
  std::string policy_path;
  double difficulty = 1.0;  ///< the curriculum's difficulty at the end (learning/curriculum.h)
};

/// Trains; writes out_dir/{checkpoint.bin, metrics.csv, policy.yaml (the best validated), last.yaml,
/// config.yaml}. Throws
/// common::InputError on bad scenarios or config, std::runtime_error on I/O failure.
TrainResult Train(const TrainConfig& config, const TrainOptions& options);

/// The environments a run of `config` steps (what MakeEnvGroup gets; the MPI ranks serving a run
/// build their blocks of it).
EnvGroupSpec TrainEnvSpec(const TrainConfig& config, const TrainOptions& options);

}  // namespace alight::learning
