// The curriculum's promotion rule.
#include "learning/curriculum.h"

#include <algorithm>

namespace alight::learning {

CurriculumState StartCurriculum(const TrainConfig& config) {
  CurriculumState s;
  s.difficulty = std::clamp(static_cast<double>(config.curriculum_start), 0.0, 1.0);
  return s;
}

bool AdvanceCurriculum(const TrainConfig& config, std::span<const EpisodeRecord> records, CurriculumState* state) {
  if (state->difficulty >= 1.0) return false;
  const long long n = static_cast<long long>(records.size());
  const long long window = config.curriculum_window;
  if (n - state->since < window) return false;
  long long successes = 0;
  for (long long k = n - window; k < n; ++k) successes += records[k].success ? 1 : 0;
  if (static_cast<double>(successes) < static_cast<double>(config.curriculum_success) * static_cast<double>(window))
    return false;
  state->difficulty = std::min(1.0, state->difficulty + static_cast<double>(config.curriculum_step));
  state->since = n;
  return true;
}

CurriculumState ReplayCurriculum(const TrainConfig& config, std::span<const EpisodeRecord> records) {
  CurriculumState s = StartCurriculum(config);
  const size_t round = static_cast<size_t>(config.envs);
  for (size_t end = round; end <= records.size(); end += round) AdvanceCurriculum(config, records.first(end), &s);
  return s;
}

}  // namespace alight::learning
