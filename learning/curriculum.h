// The training curriculum over the scenario files' own ranges: every distribution with an `easy:`
// start (docs/scenario-format.md) draws from between that start and its full range, at a difficulty
// that begins at curriculum_start and rises by curriculum_step each time the training success over
// the last curriculum_window episodes at the current difficulty reaches curriculum_success. What is
// easy is the files' to say, not the code's. The difficulty is a function of the episode records
// alone (which do not depend on threads or ranks), so a run's schedule follows from its seed and
// --resume recomputes it from the checkpoint's records.
#pragma once

#include <span>

#include "learning/train_config.h"
#include "learning/trainer.h"

namespace alight::learning {

struct CurriculumState {
  double difficulty = 1.0;
  long long since = 0;  ///< episodes recorded when the difficulty last changed (or the run began)
};

/// The state at the start of a run.
CurriculumState StartCurriculum(const TrainConfig& config);
/// After a round's records are appended (records holds every episode so far, in order): promotes
/// when the rule says so. Returns true on a promotion.
bool AdvanceCurriculum(const TrainConfig& config, std::span<const EpisodeRecord> records, CurriculumState* state);
/// The state after `records` (rounds of config.envs episodes), replaying the rule round by round.
CurriculumState ReplayCurriculum(const TrainConfig& config, std::span<const EpisodeRecord> records);

}  // namespace alight::learning
