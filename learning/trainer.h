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

/// One finished training episode (a row of metrics.csv, a record of checkpoint.bin).
struct EpisodeRecord {
  /// The one list of the fields, in file order, with metrics.csv's column names: the CSV header, row
  /// writer and reader and the checkpoint's record writer and reader all visit it, so a new field is
  /// one line here (appended to the binary records it changes the checkpoint layout: bump its version).
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("episode", &episode);
    a->Visit("scenario", &scenario);
    a->Visit("return", &episode_return);
    a->Visit("steps", &steps);
    a->Visit("end", &end);
    a->Visit("success", &success);
    a->Visit("touchdown_distance", &touchdown_distance);
    a->Visit("env_steps", &env_steps);
    a->Visit("updates", &updates);
    a->Visit("wall_s", &wall_s);
    a->Visit("critic_loss", &critic_loss);
  }

  long long episode = 0;
  int scenario = 0;
  double episode_return = 0.0;       ///< sum of eq. (11) rewards
  int steps = 0;                     ///< pilot steps
  std::string end;                   ///< engine::EndReasonName
  bool success = false;              ///< touchdown success (docs/training.md)
  double touchdown_distance = -1.0;  ///< [m], -1 when no touchdown
  long long env_steps = 0;           ///< pilot steps of all environments so far
  long long updates = 0;             ///< gradient steps so far
  double wall_s = 0.0;               ///< [s] training wall time so far (across resumes)
  float critic_loss = 0.0f;          ///< mean over this round's updates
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

/// Reads the metrics file's rows (for plots and resume checks).
std::vector<EpisodeRecord> ReadMetrics(const std::string& path);

}  // namespace alight::learning
