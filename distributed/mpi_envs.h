// The trainer's environments over MPI ranks (`mpirun -n K alight train`): rank r steps the block
// Block(envs, K, r) on its own threads, rank 0 also runs the learner. Every pilot step rank 0 sends
// each rank its block's actions and gets back the rewards, ends and observations; the learner sees
// exactly what a one-process run sees, so a run depends on the seed and --envs, never on K.
#pragma once

#include <memory>

#include "learning/env_group.h"

namespace alight::distributed {

/// Rank 0's group (use as TrainOptions::make_envs). Needs spec.count >= the number of ranks.
std::unique_ptr<learning::EnvGroup> MakeMpiEnvGroup(const learning::EnvGroupSpec& spec);

/// Ranks above 0: build this rank's block of `spec` and serve rank 0 until it stops the run.
void ServeEnvs(const learning::EnvGroupSpec& spec);

}  // namespace alight::distributed
