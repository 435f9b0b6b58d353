// `mpirun -n K alight eval`: the episodes of each scenario and pilot dealt over the ranks, the trials
// gathered on rank 0 in the order one process flies them, so its report is the one-process report
// to the bit.
#pragma once

#include <functional>
#include <vector>

#include "learning/evaluator.h"

namespace alight::distributed {

using FlyEpisodes = std::function<std::vector<learning::TrialResult>(const learning::EvalOptions&)>;

/// Rank r flies the episodes at positions r, r + K, ... of the options' list (episode_list, else
/// first_episode + [0, episodes)) with `fly`; rank 0 returns every trial in the list's order (then by
/// UAV), the other ranks an empty list. Collective: every rank calls it with the same options. A rank
/// whose `fly` throws ends every rank (MPI_Abort) with its message, rather than leave them waiting.
std::vector<learning::TrialResult> EvaluateAcrossRanks(const learning::EvalOptions& options, const FlyEpisodes& fly);

}  // namespace alight::distributed
