// The curriculum's promotion rule.
#include "learning/curriculum.h"

#include <algorithm>

namespace alight::learning {

CurriculumState StartCurriculum(const TrainConfig& config) {
  CurriculumState s;
  s.difficulty = std::clamp(static_cast<double>(config.curriculum_start), 0.0, 1.0);
  return s;
}

bool AdvanceCurriculum(const TrainConfig& config, const std::vector<EpisodeRecord>& records, CurriculumState* state) {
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

CurriculumState ReplayCurriculum(const TrainConfig& config, const std::vector<EpisodeRecord>& records) {
  CurriculumState s = StartCurriculum(config);
  std::vector<EpisodeRecord> so_far;
  so_far.reserve(records.size());
  for (size_t k = 0; k < records.size(); ++k) {
    so_far.push_back(records[k]);
    if (so_far.size() % static_cast<size_t>(config.envs) == 0) AdvanceCurriculum(config, so_far, &s);
  }
  return s;
}

}  // namespace alight::learning
